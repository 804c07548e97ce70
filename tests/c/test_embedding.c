/* SPDX-License-Identifier: MIT */
/* Embedding in a game engine (mss.h and types.h: the job system of
 * mss_world_def and mss_rollout_def, mss_set_allocator, the user data).
 * The job-system tests run the library's parallel work on toy job systems
 * (parts one by one on the calling thread, forward and reverse, at once or
 * deferred to finish_task, and a system with its own POSIX threads) and
 * expect the state hash (mss_world_hash) of the library's own threads and of
 * one thread: every part writes only its own memory, so who runs it and in
 * what order changes no bit (types.h). The allocator tests count every block
 * and fail each allocation in turn: every call then returns OK with the
 * result it gives without the failure, or NO_MEMORY with the world
 * unchanged (mss.h: on error the world is left exactly as it was). */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include "cloth.h"
#include "support.h"

/* ---- Toy job systems ----------------------------------------------------- */

typedef enum toy_kind {
  TOY_FORWARD,        /* every part in order, inside enqueue_task (returns NULL) */
  TOY_REVERSE,        /* every part from the last to the first, inside enqueue_task */
  TOY_DEFERRED,       /* nothing in enqueue_task; finish_task runs the parts in reverse */
  TOY_THREADS         /* a thread of its own for each part but part 0, which finish_task runs */
} toy_kind;

#define TOY_MAX_PARTS 16

typedef struct toy_run {
  mss_task_fn task;
  void* task_context;
  int32_t parts;
  pthread_t threads[TOY_MAX_PARTS];
} toy_run;

typedef struct toy_system {
  toy_kind kind;
  int32_t enqueued;  /* runs handed to it */
  int32_t finished;  /* finish_task calls */
  int32_t max_parts;
  toy_run run;       /* one run at a time (types.h) */
} toy_system;

typedef struct toy_part {
  toy_run* run;
  int32_t part;
} toy_part;

static toy_part toy_parts[TOY_MAX_PARTS];

static void* toy_thread(void* arg) {
  const toy_part* p = arg;
  p->run->task(p->part, p->part + 1, p->run->task_context);
  return NULL;
}

static void* toy_enqueue(mss_task_fn task, int32_t parts, void* task_context, void* user_context) {
  toy_system* t = user_context;
  int32_t i;
  t->enqueued++;
  if (parts > t->max_parts) t->max_parts = parts;
  if (parts > TOY_MAX_PARTS) fail_msg("%ld parts: the toy system takes at most %d", (long)parts, TOY_MAX_PARTS);
  t->run.task = task;
  t->run.task_context = task_context;
  t->run.parts = parts;
  switch (t->kind) {
    case TOY_FORWARD:
      for (i = 0; i < parts; i++) task(i, i + 1, task_context);
      return NULL;
    case TOY_REVERSE:
      for (i = parts - 1; i >= 0; i--) task(i, i + 1, task_context);
      return NULL;
    case TOY_DEFERRED:
      return &t->run;
    case TOY_THREADS:
      for (i = 1; i < parts; i++) {
        toy_parts[i].run = &t->run;
        toy_parts[i].part = i;
        if (pthread_create(&t->run.threads[i], NULL, toy_thread, &toy_parts[i]) != 0) fail_msg("pthread_create");
      }
      return &t->run;
  }
  return NULL;
}

static void toy_finish(void* user_task, void* user_context) {
  toy_system* t = user_context;
  toy_run* run = user_task;
  int32_t i;
  t->finished++;
  if (run != &t->run) fail_msg("finish_task got a handle the toy system did not give");
  if (t->kind == TOY_DEFERRED) {
    for (i = run->parts - 1; i >= 0; i--) run->task(i, i + 1, run->task_context);
  } else {
    run->task(0, 1, run->task_context);
    for (i = 1; i < run->parts; i++) pthread_join(run->threads[i], NULL);
  }
}

static mss_world_def toy_def(toy_system* t, toy_kind kind) {
  mss_world_def d = mss_default_world_def();
  memset(t, 0, sizeof *t);
  t->kind = kind;
  d.enqueue_task = toy_enqueue;
  d.finish_task = toy_finish;
  d.user_task_context = t;
  return d;
}

static const char* toy_name(toy_kind k) {
  static const char* const names[] = {"forward", "reverse", "deferred", "threads"};
  return names[k];
}

/* ---- The job system gives the same bits ---------------------------------- */

#define CLOTH_PARTS 4
#define CLOTH_FRAMES 12

/* the hash of w after `frames` frames; w destroyed */
static uint64_t cloth_hash_after(mss_world* w, int32_t frames) {
  int32_t f;
  uint64_t h;
  if (!w) fail_msg("the cloth could not be made");
  for (f = 0; f < frames; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 3));
  h = mss_world_hash(w);
  mss_world_destroy(w);
  return h;
}

/* For every integrator and each wall rule the cloth (8064 springs, over
 * MSS_PARALLEL_MIN_SPRINGS) stepped on 4 parts by each toy job system hashes
 * as on one thread and on the library's own 4 threads; the job system got
 * every run (no own threads meanwhile) cut into the 4 parts of `threads`. */
static void job_systems_give_the_bits_of_one_thread(void** state) {
  int32_t integ, contact, kind;
  (void)state;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    for (contact = 0; contact < MSS_WALL_CONTACT_COUNT_; contact++) {
      const uint64_t one = cloth_hash_after(mss_test_cloth((mss_integrator)integ, 1, (mss_wall_contact)contact),
                                            CLOTH_FRAMES);
      const uint64_t pool = cloth_hash_after(mss_test_cloth((mss_integrator)integ, CLOTH_PARTS,
                                                            (mss_wall_contact)contact), CLOTH_FRAMES);
      if (pool != one) fail_msg("%s: the library's 4 threads differ from 1", mss_integrator_name((mss_integrator)integ));
      for (kind = TOY_FORWARD; kind <= TOY_THREADS; kind++) {
        toy_system t;
        mss_world* w = mss_test_cloth_from(toy_def(&t, (toy_kind)kind), (mss_integrator)integ, CLOTH_PARTS,
                                           (mss_wall_contact)contact);
        const uint64_t got = cloth_hash_after(w, CLOTH_FRAMES);
        if (got != one) {
          fail_msg("%s, wall rule %ld, %s job system: hash %llx, one thread %llx",
                   mss_integrator_name((mss_integrator)integ), (long)contact, toy_name((toy_kind)kind),
                   (unsigned long long)got, (unsigned long long)one);
        }
        /* at least a run a step (implicit Euler: two a step, the explicit ones more) */
        if (t.enqueued < CLOTH_FRAMES) fail_msg("%ld runs", (long)t.enqueued);
        assert_int_equal(t.max_parts, CLOTH_PARTS);
        assert_int_equal(t.finished, kind == TOY_FORWARD || kind == TOY_REVERSE ? 0 : t.enqueued);
      }
    }
  }
}

/* A world below MSS_PARALLEL_MIN_SPRINGS, or with threads 1, steps on the
 * calling thread: the job system is never called. */
static void small_worlds_do_not_call_the_job_system(void** state) {
  toy_system t;
  mss_world_def d = toy_def(&t, TOY_REVERSE);
  mss_world* w = NULL;
  (void)state;
  d.threads = 4;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_add_default_chain(w, NULL));
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 10));
  assert_int_equal(t.enqueued, 0);
  mss_world_destroy(w);
  w = mss_test_cloth_from(toy_def(&t, TOY_REVERSE), MSS_SEMI_IMPLICIT, 1, MSS_WALL_CLAMP);
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 3));
  assert_int_equal(t.enqueued, 0);
  mss_world_destroy(w);
}

#define ROLLOUT_WORLDS 5
#define ROLLOUT_FRAMES 6

/* A rollout of 5 cloths (each its own integrator) on 3 parts by each toy
 * job system records the positions and ends with the hashes of a rollout
 * on one thread. Part 0 running first and alone (forward, deferred order
 * reversed too) must not wait for the others. */
static void rollout_on_a_job_system_gives_the_bits_of_one_thread(void** state) {
  const int32_t records = mss_rollout_records(ROLLOUT_FRAMES, 2);
  const size_t per = (size_t)ROLLOUT_WORLDS * (size_t)records * 2 * MSS_TEST_CLOTH * MSS_TEST_CLOTH;
  double* want = malloc(per * sizeof(double));
  double* got = malloc(per * sizeof(double));
  uint64_t hashes[ROLLOUT_WORLDS];
  int32_t kind, b;
  (void)state;
  assert_non_null(want);
  assert_non_null(got);
  for (kind = -1; kind <= TOY_THREADS; kind++) {
    mss_world* worlds[ROLLOUT_WORLDS];
    mss_result status[ROLLOUT_WORLDS];
    mss_rollout_def r = mss_default_rollout_def();
    toy_system t;
    for (b = 0; b < ROLLOUT_WORLDS; b++) {
      worlds[b] = mss_test_cloth((mss_integrator)(b % MSS_INTEGRATOR_COUNT_), 1, MSS_WALL_CLAMP);
      assert_non_null(worlds[b]);
    }
    r.frames = ROLLOUT_FRAMES;
    r.every = 2;
    r.stride = MSS_TEST_CLOTH * MSS_TEST_CLOTH;
    r.record = MSS_RECORD_POSITIONS;
    r.positions = kind < 0 ? want : got;
    r.status = status;
    r.threads = kind < 0 ? 1 : 3;
    if (kind >= 0) {
      const mss_world_def d = toy_def(&t, (toy_kind)kind);
      r.enqueue_task = d.enqueue_task;
      r.finish_task = d.finish_task;
      r.user_task_context = d.user_task_context;
    }
    MSS_ASSERT_OK(mss_rollout(worlds, ROLLOUT_WORLDS, &r));
    for (b = 0; b < ROLLOUT_WORLDS; b++) {
      if (kind < 0) {
        hashes[b] = mss_world_hash(worlds[b]);
      } else if (mss_world_hash(worlds[b]) != hashes[b]) {
        fail_msg("%s job system: world %ld hashes otherwise than on one thread", toy_name((toy_kind)kind), (long)b);
      }
      mss_world_destroy(worlds[b]);
    }
    if (kind >= 0) {
      assert_int_equal(t.enqueued, 1);
      assert_int_equal(t.max_parts, 3);
      assert_memory_equal(got, want, per * sizeof(double));
    }
  }
  free(want);
  free(got);
}

/* One of the two callbacks without the other is refused, naming it. */
static void a_job_system_needs_both_callbacks(void** state) {
  toy_system t;
  mss_world_def d = toy_def(&t, TOY_REVERSE);
  mss_world* w = NULL;
  mss_rollout_def r = mss_default_rollout_def();
  mss_result status[1];
  (void)state;
  d.finish_task = NULL;
  assert_int_equal(mss_world_create(&d, &w), MSS_ERR_NULL);
  assert_null(w);
  assert_non_null(strstr(mss_last_error(), "finish_task is NULL and enqueue_task is not"));
  d = toy_def(&t, TOY_REVERSE);
  d.enqueue_task = NULL;
  assert_int_equal(mss_world_create(&d, &w), MSS_ERR_NULL);
  assert_non_null(strstr(mss_last_error(), "enqueue_task is NULL and finish_task is not"));
  w = mss_test_default_scene();
  assert_non_null(w);
  r.frames = 1;
  r.status = status;
  r.enqueue_task = toy_enqueue;
  assert_int_equal(mss_rollout(&w, 1, &r), MSS_ERR_NULL);
  assert_non_null(strstr(mss_last_error(), "mss_rollout: finish_task is NULL"));
  mss_world_destroy(w);
}

/* ---- The embedding fields are the world's, not its scene's --------------- */

/* get_def gives them back; set_def leaves them; they are in no hash and no
 * file; a copy keeps the job system and starts with no user data; a loaded
 * world has neither; a load into a world keeps the world's (mss.h). */
static void embedding_fields_are_the_worlds(void** state) {
  toy_system t;
  int owner = 0, other = 0;
  mss_world_def d = toy_def(&t, TOY_REVERSE), got;
  mss_world *w = NULL, *plain = NULL, *copy = NULL, *loaded = NULL;
  static char text[1 << 16], plain_text[1 << 16];
  size_t len = 0, plain_len = 0;
  (void)state;
  d.user_data = &owner;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_add_default_chain(w, NULL));
  {
    mss_world_def bare = d;
    bare.enqueue_task = NULL;
    bare.finish_task = NULL;
    bare.user_task_context = NULL;
    bare.user_data = NULL;
    MSS_ASSERT_OK(mss_world_create(&bare, &plain));
  }
  MSS_ASSERT_OK(mss_world_add_default_chain(plain, NULL));
  assert_ptr_equal(mss_world_user_data(w), &owner);
  assert_null(mss_world_user_data(NULL));
  MSS_ASSERT_OK(mss_world_get_def(w, &got));
  assert_ptr_equal(got.enqueue_task, toy_enqueue);
  assert_ptr_equal(got.finish_task, toy_finish);
  assert_ptr_equal(got.user_task_context, &t);
  assert_ptr_equal(got.user_data, &owner);
  /* the user data moves nothing of the state */
  assert_true(mss_world_hash(w) == mss_world_hash(plain));
  MSS_ASSERT_OK(mss_world_set_user_data(w, &other));
  assert_ptr_equal(mss_world_user_data(w), &other);
  assert_int_equal(mss_world_set_user_data(NULL, &other), MSS_ERR_NULL);
  /* set_def with a def of none leaves them */
  d = mss_default_world_def();
  d.particle_capacity = got.particle_capacity;
  d.spring_capacity = got.spring_capacity;
  d.gravity[1] = -5.0;
  MSS_ASSERT_OK(mss_world_set_def(w, &d));
  MSS_ASSERT_OK(mss_world_get_def(w, &got));
  assert_ptr_equal(got.enqueue_task, toy_enqueue);
  assert_ptr_equal(got.user_task_context, &t);
  assert_ptr_equal(got.user_data, &other);
  /* undo brings the gravity back, not the user data */
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_ptr_equal(mss_world_user_data(w), &other);
  /* the file is the same as a world's without them */
  MSS_ASSERT_OK(mss_world_save_text(w, text, sizeof text, &len));
  MSS_ASSERT_OK(mss_world_save_text(plain, plain_text, sizeof plain_text, &plain_len));
  assert_int_equal(len, plain_len);
  assert_memory_equal(text, plain_text, len);
  /* a copy: the job system, no user data */
  MSS_ASSERT_OK(mss_world_copy(w, &copy));
  MSS_ASSERT_OK(mss_world_get_def(copy, &got));
  assert_ptr_equal(got.enqueue_task, toy_enqueue);
  assert_ptr_equal(got.finish_task, toy_finish);
  assert_ptr_equal(got.user_task_context, &t);
  assert_null(got.user_data);
  mss_world_destroy(copy);
  MSS_ASSERT_OK(mss_world_copy_scene(w, &copy));
  MSS_ASSERT_OK(mss_world_get_def(copy, &got));
  assert_ptr_equal(got.enqueue_task, toy_enqueue);
  assert_null(got.user_data);
  mss_world_destroy(copy);
  /* a loaded world: neither; a load into w: w's */
  MSS_ASSERT_OK(mss_world_load_text(text, len, &loaded, NULL, 0));
  MSS_ASSERT_OK(mss_world_get_def(loaded, &got));
  assert_null(got.enqueue_task);
  assert_null(got.finish_task);
  assert_null(got.user_task_context);
  assert_null(got.user_data);
  mss_world_destroy(loaded);
  MSS_ASSERT_OK(mss_world_load_text_into(w, text, len, NULL, 0));
  MSS_ASSERT_OK(mss_world_get_def(w, &got));
  assert_ptr_equal(got.enqueue_task, toy_enqueue);
  assert_ptr_equal(got.user_data, &other);
  mss_world_destroy(w);
  mss_world_destroy(plain);
}

/* ---- The allocator ------------------------------------------------------- */

/* A counting allocator that can fail its Nth allocation. Each block carries
 * its size in front, so free's size is checked against it. */
typedef struct counter {
  long allocs, frees;
  long long live_bytes;
  long fail_at;  /* 0: never; else the allocation of this number (from 1) fails */
  long failed;   /* allocations refused */
  long bad_sizes;
  int outside_libc; /* blocks from mmap, so the C library's count shows only the library's own */
} counter;

static counter tally;
/* the hook is called from every thread that allocates (mss.h): a rollout's
 * threads, the pool's workers */
static pthread_mutex_t tally_lock = PTHREAD_MUTEX_INITIALIZER;

static void* count_alloc(size_t size, void* user) {
  counter* c = user;
  size_t* b;
  pthread_mutex_lock(&tally_lock);
  if (c->fail_at > 0 && c->allocs + c->failed + 1 == c->fail_at) {
    c->failed++;
    pthread_mutex_unlock(&tally_lock);
    return NULL;
  }
  if (c->outside_libc) {
    void* m = mmap(NULL, size + 16, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    b = m == MAP_FAILED ? NULL : m;
  } else {
    b = malloc(size + 16);
  }
  if (b) {
    b[0] = size;
    c->allocs++;
    c->live_bytes += (long long)size;
  }
  pthread_mutex_unlock(&tally_lock);
  return b ? (char*)b + 16 : NULL;
}

static void count_free(void* block, size_t size, void* user) {
  counter* c = user;
  size_t* b = (size_t*)(void*)((char*)block - 16);
  pthread_mutex_lock(&tally_lock);
  if (b[0] != size) c->bad_sizes++;
  c->frees++;
  c->live_bytes -= (long long)b[0];
  if (c->outside_libc) {
    munmap(b, b[0] + 16);
  } else {
    free(b);
  }
  pthread_mutex_unlock(&tally_lock);
}

static void count_install(void) {
  memset(&tally, 0, sizeof tally);
  MSS_ASSERT_OK(mss_set_allocator(count_alloc, count_free, &tally));
}

static void count_remove(void) { MSS_ASSERT_OK(mss_set_allocator(NULL, NULL, NULL)); }

/* the C library's bytes in use, where glibc says (2.33 on) */
static long long libc_in_use(void) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  return (long long)mallinfo2().uordblks;
#else
  return 0;
#endif
}

/* in the working directory, as the scene-file tests write theirs */
static const char* scene_path(void) {
  static char path[64];
  snprintf(path, sizeof path, "test_embedding_%ld.mss", (long)getpid());
  return path;
}

/* Every block of a life of worlds (create, edits, steps of every integrator
 * with contacts, save and load, undo, a copy, a rollout on two threads,
 * destroy) goes to the hook: as many frees as allocations, of the sizes
 * allocated, no byte left; while the worlds live, the C library holds no
 * more bytes than before (glibc's count; thread stacks are mmap'ed). */
static void a_counting_allocator_sees_every_block(void** state) {
  mss_world *w = NULL, *copy = NULL, *loaded = NULL;
  mss_world* both[2];
  mss_result status[2];
  mss_rollout_def r = mss_default_rollout_def();
  static char text[1 << 16];
  size_t len = 0;
  long long libc_before, libc_during;
  mss_particle_def p = mss_default_particle_def();
  int32_t integ, i;
  (void)state;
  {
    /* a first save makes the C library's own state for the C locale
     * (newlocale), which it keeps: made before the count starts */
    mss_world* warm = mss_test_default_scene();
    assert_non_null(warm);
    MSS_ASSERT_OK(mss_world_save(warm, scene_path(), NULL, 0));
    mss_world_destroy(warm);
  }
  count_install();
  tally.outside_libc = 1;
  libc_before = libc_in_use();
  w = mss_test_default_scene();
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_set_collisions(w, true));
  for (i = 0; i < 5; i++) {
    p.x = -0.5 + 0.2 * i;
    MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  }
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integ));
    MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 4));
  }
  assert_true(mss_world_max_stable_dt(w) > 0.0);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  MSS_ASSERT_OK(mss_world_save(w, scene_path(), NULL, 0));
  MSS_ASSERT_OK(mss_world_load(scene_path(), &loaded, NULL, 0));
  MSS_ASSERT_OK(mss_world_save_text(w, text, sizeof text, &len));
  MSS_ASSERT_OK(mss_world_load_text_into(loaded, text, len, NULL, 0));
  MSS_ASSERT_OK(mss_world_copy(w, &copy));
  both[0] = copy;
  both[1] = loaded;
  r.frames = 5;
  r.threads = 2;
  r.status = status;
  MSS_ASSERT_OK(mss_rollout(both, 2, &r));
  libc_during = libc_in_use();
  assert_true(tally.allocs > 50);
  mss_world_destroy(w);
  mss_world_destroy(copy);
  mss_world_destroy(loaded);
  unlink(scene_path());
  count_remove();
  if (libc_during != libc_before) fail_msg("the C library holds %lld bytes more", libc_during - libc_before);
  assert_int_equal(tally.frees, tally.allocs);
  assert_true(tally.live_bytes == 0);
  assert_int_equal(tally.bad_sizes, 0);
}

/* Blocks made before a hook is set go back to the C library after it
 * (and the hook's blocks to the hook after it is removed). */
static void blocks_go_back_to_their_own_allocator(void** state) {
  mss_world* before = mss_test_default_scene();
  mss_world* during;
  (void)state;
  assert_non_null(before);
  count_install();
  during = mss_test_default_scene();
  assert_non_null(during);
  MSS_ASSERT_OK(mss_world_step(before, 1.0 / 60.0, 1)); /* the initial scene: no new block */
  mss_world_destroy(before);
  assert_int_equal(tally.frees, 0);
  count_remove();
  MSS_ASSERT_OK(mss_world_step(during, 1.0 / 60.0, 1));
  mss_world_destroy(during);
  assert_int_equal(tally.frees, tally.allocs);
  assert_true(tally.live_bytes == 0);
}

static void the_allocator_needs_both_functions(void** state) {
  (void)state;
  assert_int_equal(mss_set_allocator(count_alloc, NULL, NULL), MSS_ERR_NULL);
  assert_non_null(strstr(mss_last_error(), "free is NULL and alloc is not"));
  assert_int_equal(mss_set_allocator(NULL, count_free, NULL), MSS_ERR_NULL);
  assert_non_null(strstr(mss_last_error(), "alloc is NULL and free is not"));
}

/* ---- Every allocation failing in turn ------------------------------------ */

typedef struct op {
  const char* name;
  mss_world* (*make)(void);            /* the world the call runs on (NULL: a call that makes one) */
  mss_result (*call)(mss_world* w, mss_world** made);
} op;

static char op_text[1 << 16];
static size_t op_len;

static mss_world* make_chain(void) { return mss_test_default_scene(); }

/* the chain with collisions, two edits behind it and a step done */
static mss_world* make_edited(void) {
  mss_world* w = mss_test_default_scene();
  mss_particle_def p = mss_default_particle_def();
  if (!w || mss_world_set_collisions(w, true) != MSS_OK || mss_world_add_particle(w, &p, NULL) != MSS_OK ||
      mss_world_step(w, 1.0 / 60.0, 2) != MSS_OK) {
    fail_msg("make_edited");
  }
  return w;
}

/* the chain with collisions, never stepped: its first step makes the contacts' grid */
static mss_world* make_contacts(void) {
  mss_world* w = mss_test_default_scene();
  if (!w || mss_world_set_collisions(w, true) != MSS_OK) fail_msg("make_contacts");
  return w;
}

/* make_edited with its last edit undone */
static mss_world* make_undone(void) {
  mss_world* w = make_edited();
  if (mss_world_undo_edit(w) != MSS_OK) fail_msg("make_undone");
  return w;
}

static mss_world* make_cloth(void) { return mss_test_cloth(MSS_SEMI_IMPLICIT, 2, MSS_WALL_CLAMP); }

static mss_result op_create(mss_world* w, mss_world** made) {
  mss_world_def d = mss_default_world_def();
  (void)w;
  return mss_world_create(&d, made);
}
static mss_result op_add_particle(mss_world* w, mss_world** made) {
  mss_particle_def p = mss_default_particle_def();
  (void)made;
  return mss_world_add_particle(w, &p, NULL);
}
static mss_result op_add_spring(mss_world* w, mss_world** made) {
  mss_spring_def s = mss_default_spring_def();
  (void)made;
  s.a = 0;
  s.b = 3;
  return mss_world_add_spring(w, &s, NULL);
}
static mss_result op_rk4(mss_world* w, mss_world** made) {
  (void)made;
  return mss_world_set_integrator(w, MSS_RK4);
}
static mss_result op_step(mss_world* w, mss_world** made) {
  (void)made;
  return mss_world_step(w, 1.0 / 60.0, 2);
}
static mss_result op_undo(mss_world* w, mss_world** made) {
  (void)made;
  return mss_world_undo_edit(w);
}
static mss_result op_redo(mss_world* w, mss_world** made) {
  (void)made;
  return mss_world_redo_edit(w);
}
static mss_result op_save(mss_world* w, mss_world** made) {
  (void)made;
  return mss_world_save(w, scene_path(), NULL, 0);
}
static mss_result op_load(mss_world* w, mss_world** made) {
  (void)w;
  return mss_world_load_text(op_text, op_len, made, NULL, 0);
}
static mss_result op_load_into(mss_world* w, mss_world** made) {
  (void)made;
  return mss_world_load_text_into(w, op_text, op_len, NULL, 0);
}
static mss_result op_copy(mss_world* w, mss_world** made) { return mss_world_copy(w, made); }
static mss_result op_copy_scene(mss_world* w, mss_world** made) { return mss_world_copy_scene(w, made); }
static mss_result op_rollout(mss_world* w, mss_world** made) {
  mss_world* pair[2];
  mss_result status[2], r;
  mss_rollout_def d = mss_default_rollout_def();
  r = mss_world_copy(w, made);
  /* the copy's first step makes its contacts' grid: a world of a rollout
   * that fails its step stops there while the others go on (mss.h) */
  if (r == MSS_OK) r = mss_world_step(*made, 1.0 / 60.0, 1);
  if (r != MSS_OK) return r;
  pair[0] = w;
  pair[1] = *made;
  d.frames = 3;
  d.threads = 2;
  d.status = status;
  return mss_rollout(pair, 2, &d);
}

/* Each call with allocation N failing, for N = 1, 2, ... until the call
 * makes fewer than N: OK with the hash of the call without failures, or
 * NO_MEMORY with the world's hash unchanged and no world made; after
 * destroy, no block left. */
static void every_failed_allocation_is_no_memory_and_changes_nothing(void** state) {
  static const op ops[] = {
      {"create", NULL, op_create},          {"add_particle", make_chain, op_add_particle},
      {"add_spring", make_chain, op_add_spring}, {"set_integrator rk4", make_chain, op_rk4},
      {"step", make_edited, op_step},        {"step, two threads", make_cloth, op_step},
      {"step with contacts", make_contacts, op_step}, {"undo", make_edited, op_undo},
      {"redo", make_undone, op_redo},        {"save", make_edited, op_save},
      {"load", NULL, op_load},               {"load into", make_chain, op_load_into},
      {"copy", make_edited, op_copy},        {"copy_scene", make_edited, op_copy_scene},
      {"rollout", make_edited, op_rollout},
  };
  size_t k;
  (void)state;
  {
    mss_world* w = make_edited();
    MSS_ASSERT_OK(mss_world_save_text(w, op_text, sizeof op_text, &op_len));
    mss_world_destroy(w);
  }
  for (k = 0; k < sizeof ops / sizeof ops[0]; k++) {
    const op* o = &ops[k];
    uint64_t want_hash = 0, want_made = 0;
    long n, total;
    {
      /* the call without failures: its result, and how many blocks it takes */
      mss_world* w;
      mss_world* made = NULL;
      count_install();
      w = o->make ? o->make() : NULL;
      total = tally.allocs;
      MSS_ASSERT_OK(o->call(w, &made));
      total = tally.allocs - total;
      want_hash = w ? mss_world_hash(w) : 0;
      want_made = made ? mss_world_hash(made) : 0;
      mss_world_destroy(made);
      mss_world_destroy(w);
      count_remove();
      if (tally.frees != tally.allocs) fail_msg("%s: %ld blocks left", o->name, tally.allocs - tally.frees);
    }
    for (n = 1; n <= total; n++) {
      mss_world* w;
      mss_world* made = NULL;
      uint64_t before;
      mss_result r;
      count_install();
      w = o->make ? o->make() : NULL;
      before = w ? mss_world_hash(w) : 0;
      tally.fail_at = tally.allocs + n;
      r = o->call(w, &made);
      tally.fail_at = 0;
      if (r == MSS_OK) {
        if ((w && mss_world_hash(w) != want_hash) || (made ? mss_world_hash(made) : 0) != want_made) {
          fail_msg("%s, allocation %ld of %ld failing: OK, but not the result of the call without failures",
                   o->name, n, total);
        }
      } else if (r == MSS_ERR_NO_MEMORY) {
        if (w && mss_world_hash(w) != before) fail_msg("%s, allocation %ld of %ld failing: the world changed", o->name, n, total);
        if (made && o->call != op_rollout) fail_msg("%s, allocation %ld failing: a world was made", o->name, n);
        /* the world still steps */
        if (w) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
      } else {
        fail_msg("%s, allocation %ld of %ld failing: %s (%s)", o->name, n, total, mss_result_name(r), mss_last_error());
      }
      mss_world_destroy(made);
      mss_world_destroy(w);
      count_remove();
      if (tally.frees != tally.allocs) fail_msg("%s, allocation %ld failing: %ld blocks left", o->name, n, tally.allocs - tally.frees);
    }
  }
  unlink(scene_path());
}

/* Issue 26, found in review: max_stable_dt and omega_max allocated O(n) on
 * every call. Their working memory is the world's now, made at creation:
 * a hundred calls of each on the default chain and on a 64 x 64 cloth
 * (tests/c/cloth.h) allocate nothing (the counting allocator's count is
 * unchanged); and adding a particle or a spring with the edit history on
 * records a level of a few counts, so a run of them allocates at most one
 * block per call (the level; none once the stack is full and recycles its
 * oldest). */
static void stability_reads_and_single_adds_allocate_little(void** state) {
  mss_world* chain;
  mss_world* cloth;
  long before;
  int k;
  (void)state;
  count_install();
  chain = mss_test_default_scene();
  cloth = mss_test_cloth(MSS_SEMI_IMPLICIT, 1, MSS_WALL_CLAMP);
  assert_non_null(chain);
  assert_non_null(cloth);
  before = tally.allocs;
  for (k = 0; k < 100; k++) {
    assert_true(mss_world_max_stable_dt(chain) > 0.0);
    assert_true(mss_world_max_stable_dt(cloth) > 0.0);
    assert_true(mss_world_omega_max(chain) > 0.0);
    assert_true(mss_world_omega_max(cloth) > 0.0);
  }
  assert_int_equal(tally.allocs, before);
  {
    mss_world_def d = mss_default_world_def();
    mss_world* w = NULL;
    mss_particle_def p = mss_default_particle_def();
    d.particle_capacity = 2000;
    MSS_ASSERT_OK(mss_world_create(&d, &w));
    before = tally.allocs;
    for (k = 0; k < 1000; k++) {
      p.x = -0.9 + 0.0018 * k;
      MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
    }
    /* the index of the stacks (two blocks) and at most one level a call,
     * none past the 256th (the oldest is recycled) */
    assert_true(tally.allocs - before <= 2 + MSS_HISTORY_DEFAULT_LEVELS);
    mss_world_destroy(w);
  }
  mss_world_destroy(chain);
  mss_world_destroy(cloth);
  assert_int_equal(tally.allocs, tally.frees);
  count_remove();
}

/* The first step after edits the history keeps as deltas (adds) takes one
 * snapshot of the scene for them: when that allocation fails the step is
 * refused with NO_MEMORY and nothing changed (the hash, the undo levels),
 * where the levels would otherwise be lost; the next step, with memory,
 * takes the snapshot, and undo then brings back the scene before the adds. */
static void a_step_without_memory_for_the_history_changes_nothing(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_particle_def p = mss_default_particle_def();
  mss_history_info before, after;
  uint64_t hash, start;
  (void)state;
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  MSS_ASSERT_OK(mss_world_clear_history(w));
  start = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  hash = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_history_info(w, &before));
  count_install();
  tally.fail_at = 1; /* the step's first allocation: the history's snapshot */
  EXPECT_REFUSED(w, MSS_ERR_NO_MEMORY, mss_world_step(w, 1.0 / 60.0, 1));
  assert_int_equal(tally.failed, 1);
  assert_true(mss_world_hash(w) == hash);
  MSS_ASSERT_OK(mss_world_history_info(w, &after));
  assert_int_equal(after.undo_levels, before.undo_levels);
  assert_true(after.bytes == before.bytes);
  tally.fail_at = 0;
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == start);
  mss_world_destroy(w);
  count_remove();
}

/* Found in review: the level an undo keeps for its redo holds data of its
 * own (a snapshot of the scene after a step, the particle rows an undone add
 * takes away, a nailed particle's row), and when that data could not be
 * allocated the undo went on with a level holding none: OK, the world
 * changed, and the redo then read through NULL. For each of those three,
 * with allocation N of the undo failing for N = 1, 2, ... until it
 * succeeds: NO_MEMORY with the hash and the levels unchanged (mss.h: "On
 * error nothing changed"), and once it succeeds, the redo gives back the
 * hash before the undo (undo and redo are exact inverses). */
static void an_undo_without_memory_for_its_redo_level_changes_nothing(void** state) {
  int kind;
  (void)state;
  for (kind = 0; kind < 3; kind++) {
    mss_world* w = mss_test_default_scene();
    mss_particle_def p = mss_default_particle_def();
    mss_history_info before, after;
    uint64_t hash;
    mss_result r = MSS_ERR_NO_MEMORY;
    long n;
    assert_non_null(w);
    MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
    MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
    if (kind == 0) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1)); /* the redo keeps a snapshot */
    if (kind == 2) MSS_ASSERT_OK(mss_world_toggle_nail(w, 1));        /* the redo keeps a row */
    hash = mss_world_hash(w);
    MSS_ASSERT_OK(mss_world_history_info(w, &before));
    for (n = 1; r == MSS_ERR_NO_MEMORY; n++) {
      count_install();
      tally.fail_at = n;
      r = mss_world_undo_edit(w);
      tally.fail_at = 0;
      count_remove();
      if (r == MSS_ERR_NO_MEMORY) {
        if (mss_world_hash(w) != hash) fail_msg("kind %d, allocation %ld failing: the world changed", kind, n);
        MSS_ASSERT_OK(mss_world_history_info(w, &after));
        assert_int_equal(after.undo_levels, before.undo_levels);
        assert_int_equal(after.redo_levels, before.redo_levels);
        assert_true(after.bytes == before.bytes);
      } else if (r == MSS_OK && tally.failed > 0) {
        fail_msg("kind %d: undo with allocation %ld failing is OK", kind, n);
      }
    }
    MSS_ASSERT_OK(r);
    MSS_ASSERT_OK(mss_world_redo_edit(w));
    assert_true(mss_world_hash(w) == hash);
    mss_world_destroy(w);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(job_systems_give_the_bits_of_one_thread),
      cmocka_unit_test(small_worlds_do_not_call_the_job_system),
      cmocka_unit_test(rollout_on_a_job_system_gives_the_bits_of_one_thread),
      cmocka_unit_test(a_job_system_needs_both_callbacks),
      cmocka_unit_test(embedding_fields_are_the_worlds),
      cmocka_unit_test(a_counting_allocator_sees_every_block),
      cmocka_unit_test(blocks_go_back_to_their_own_allocator),
      cmocka_unit_test(the_allocator_needs_both_functions),
      cmocka_unit_test(every_failed_allocation_is_no_memory_and_changes_nothing),
      cmocka_unit_test(stability_reads_and_single_adds_allocate_little),
      cmocka_unit_test(a_step_without_memory_for_the_history_changes_nothing),
      cmocka_unit_test(an_undo_without_memory_for_its_redo_level_changes_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* SPDX-License-Identifier: MIT */
/* A world's worker threads (pool.h), or a run handed to the game's job
 * system instead. The threads: created once, when a step first runs on
 * more than one thread, and kept until the world is destroyed; each run hands
 * the same task to every thread, part by part, and returns when all parts
 * are done. Workers spin a little before they sleep, so the two or three
 * runs of a sub-step do not pay a wake-up each. POSIX threads; elsewhere
 * every world runs on one thread. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#define MSS__HAVE_THREADS 1
#else
#define MSS__HAVE_THREADS 0
#endif

#include <stdlib.h>
#include "alloc.h"
#include "errors.h"
#include "fp_modes.h"
#include "pool.h"

/* A run handed to the game's job system: the parts of the range it gives,
 * under the floating-point modes of the thread that handed the run out. */
typedef struct mss__handoff {
  mss__task task;
  void* context;
  int32_t parts;
  unsigned fp_modes;
} mss__handoff;

static void mss__handoff_range(int32_t start, int32_t end, void* task_context) {
  const mss__handoff* h = task_context;
  const unsigned theirs = mss__fp_modes_get();
  int32_t part;
  if (start < 0) start = 0;
  if (end > h->parts) end = h->parts;
  mss__fp_modes_restore(h->fp_modes);
  for (part = start; part < end; part++) h->task(h->context, part, h->parts);
  mss__fp_modes_restore(theirs);
}

mss_result mss__tasks_check(mss_enqueue_task_fn enqueue, mss_finish_task_fn finish, const char* who) {
  if (!enqueue == !finish) return MSS_OK;
  return mss__refuse(NULL, MSS_ERR_NULL, "%s%s is NULL and %s is not: a job system needs both", who,
                     enqueue ? "finish_task" : "enqueue_task", enqueue ? "enqueue_task" : "finish_task");
}

void mss__tasks_run(const mss__tasks* t, int32_t parts, mss__task task, void* context) {
  mss__handoff h;
  void* handle;
  h.task = task;
  h.context = context;
  h.parts = parts;
  h.fp_modes = mss__fp_modes_get();
  handle = t->enqueue(mss__handoff_range, parts, &h, t->context);
  if (handle) t->finish(handle, t->context);
}

#if MSS__HAVE_THREADS

/* Spins of an idle worker before it sleeps (about 0.1 ms). */
#define MSS__SPINS 4000

static void mss__relax(void) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

struct mss__pool {
  int32_t threads;          /* parts of each run: the caller and threads - 1 workers */
  pid_t owner;              /* the process the workers live in */
  pthread_t* workers;
  pthread_mutex_t mutex;    /* only for sleeping and waking */
  pthread_cond_t wake;
  unsigned long generation; /* atomic: one more for every run, and for the end */
  int32_t pending;          /* atomic: parts not finished in this run */
  int32_t quit;             /* atomic */
  mss__task task;           /* written before generation moves, read after */
  void* context;
  unsigned fp_modes;
};

typedef struct mss__worker {
  mss__pool* pool;
  int32_t part;
} mss__worker;

static void* mss__worker_main(void* arg) {
  mss__worker self = *(mss__worker*)arg;
  mss__pool* p = self.pool;
  unsigned long seen = 0;
  mss__free(arg);
  for (;;) {
    unsigned long g;
    int spins = 0;
    while ((g = __atomic_load_n(&p->generation, __ATOMIC_ACQUIRE)) == seen) {
      if (++spins < MSS__SPINS) {
        mss__relax();
        continue;
      }
      pthread_mutex_lock(&p->mutex);
      while (__atomic_load_n(&p->generation, __ATOMIC_ACQUIRE) == seen) pthread_cond_wait(&p->wake, &p->mutex);
      pthread_mutex_unlock(&p->mutex);
    }
    seen = g;
    if (__atomic_load_n(&p->quit, __ATOMIC_ACQUIRE)) break;
    mss__fp_modes_restore(p->fp_modes); /* the floating-point modes of the thread that handed out the task */
    p->task(p->context, self.part, p->threads);
    __atomic_sub_fetch(&p->pending, 1, __ATOMIC_ACQ_REL);
  }
  return NULL;
}

static void mss__advance(mss__pool* p) {
  pthread_mutex_lock(&p->mutex);
  __atomic_add_fetch(&p->generation, 1, __ATOMIC_RELEASE);
  pthread_cond_broadcast(&p->wake);
  pthread_mutex_unlock(&p->mutex);
}

/* Stops and joins the first `started` workers. */
static void mss__stop(mss__pool* p, int32_t started) {
  int32_t i;
  __atomic_store_n(&p->quit, 1, __ATOMIC_RELEASE);
  mss__advance(p);
  for (i = 0; i < started; i++) pthread_join(p->workers[i], NULL);
}

mss__pool* mss__pool_create(int32_t threads) {
  mss__pool* p;
  int32_t i;
  if (threads < 2) return NULL;
  p = mss__calloc(1, sizeof *p);
  if (!p) return NULL;
  p->threads = threads;
  p->owner = getpid();
  p->workers = mss__calloc((size_t)threads - 1, sizeof *p->workers);
  if (!p->workers || pthread_mutex_init(&p->mutex, NULL) != 0) {
    mss__free(p->workers);
    mss__free(p);
    return NULL;
  }
  if (pthread_cond_init(&p->wake, NULL) != 0) {
    pthread_mutex_destroy(&p->mutex);
    mss__free(p->workers);
    mss__free(p);
    return NULL;
  }
  for (i = 0; i < threads - 1; i++) {
    mss__worker* arg = mss__malloc(sizeof *arg);
    if (arg) {
      arg->pool = p;
      arg->part = i + 1;
    }
    if (!arg || pthread_create(&p->workers[i], NULL, mss__worker_main, arg) != 0) {
      mss__free(arg);
      mss__stop(p, i);
      pthread_cond_destroy(&p->wake);
      pthread_mutex_destroy(&p->mutex);
      mss__free(p->workers);
      mss__free(p);
      return NULL;
    }
  }
  return p;
}

void mss__pool_destroy(mss__pool* p) {
  if (!p) return;
  if (p->owner == getpid()) {
    mss__stop(p, p->threads - 1);
    pthread_cond_destroy(&p->wake);
    pthread_mutex_destroy(&p->mutex);
  }
  /* in a forked child the workers do not exist: only the memory is freed */
  mss__free(p->workers);
  mss__free(p);
}

int32_t mss__pool_threads(const mss__pool* p) { return p ? p->threads : 1; }

bool mss__pool_usable(const mss__pool* p) { return p && p->owner == getpid(); }

void mss__pool_run(mss__pool* p, mss__task task, void* context) {
  if (!mss__pool_usable(p)) {
    task(context, 0, 1);
    return;
  }
  p->task = task;
  p->context = context;
  p->fp_modes = mss__fp_modes_get();
  __atomic_store_n(&p->pending, p->threads - 1, __ATOMIC_RELAXED);
  mss__advance(p);
  task(context, 0, p->threads);
  {
    /* the others finish about when this part does; on a busy machine a
     * worker may be waiting for a core: give it ours */
    int spins = 0;
    while (__atomic_load_n(&p->pending, __ATOMIC_ACQUIRE) > 0) {
      if (++spins < MSS__SPINS) {
        mss__relax();
      } else {
        sched_yield();
      }
    }
  }
}

int32_t mss__cores(void) {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n < 1 ? 1 : n > MSS_THREADS_MAX ? MSS_THREADS_MAX : (int32_t)n;
}

#else

mss__pool* mss__pool_create(int32_t threads) {
  (void)threads;
  return NULL;
}
void mss__pool_destroy(mss__pool* p) { (void)p; }
int32_t mss__pool_threads(const mss__pool* p) {
  (void)p;
  return 1;
}
bool mss__pool_usable(const mss__pool* p) {
  (void)p;
  return false;
}
void mss__pool_run(mss__pool* p, mss__task task, void* context) {
  (void)p;
  task(context, 0, 1);
}
int32_t mss__cores(void) { return 1; }

#endif

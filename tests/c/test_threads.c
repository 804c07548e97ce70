/* SPDX-License-Identifier: MIT */
/* Threads. First, const means const: every function that takes a const mss_world* may run on
 * several threads at once over one world. Four threads call each of them
 * repeatedly on a 20,000-spring chain (compressed in places, so the stable
 * step has work to do) and compare every result with the value one thread
 * got before they started: any shared scratch shows up as a different
 * result, and under ThreadSanitizer (./run.sh test builds this test with
 * -fsanitize=thread too) as a reported race. The world has a backup and an
 * initial scene, so mss_world_copy, get_backup and save_initial_text read
 * them too (the copy's hash must be the world's). */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "support.h"
#include "cloth.h"

#define CHAIN 20001
#define THREADS 4
#define ROUNDS 40

typedef struct expected {
  double max_dt, omega;
  mss_energy energy;
  uint64_t hash, copy_hash;
  size_t text_len, initial_len;
  int32_t backup_n;
  int32_t picked, picked_spring;
  bool inside;
  mss_world_def def;
} expected;

typedef struct job {
  const mss_world* w;
  const expected* e;
  char* text;          /* each thread's own buffer */
  int mismatches;
} job;

/* Everything into e; with copies, also the copy's hash, the initial scene's
 * text length and the backup's count (the costliest: every eighth round). */
static void observe(const mss_world* w, expected* e, char* text, bool copies) {
  memset(e, 0, sizeof *e);
  e->max_dt = mss_world_max_stable_dt(w);
  e->omega = mss_world_omega_max(w);
  mss_world_energy(w, &e->energy);
  e->hash = mss_world_hash(w);
  mss_world_save_text(w, text, text ? (size_t)8 << 20 : 0, &e->text_len);
  mss_world_pick(w, 3.0, 0.0, 0.5, &e->picked);
  mss_world_pick_spring(w, 3.005, 0.001, 0.5, &e->picked_spring);
  e->inside = mss_world_inside_walls(w);
  mss_world_get_def(w, &e->def);
  if (copies) {
    const double *x = NULL, *v = NULL;
    mss_world* c = NULL;
    mss_world_save_initial_text(w, NULL, 0, &e->initial_len);
    mss_world_get_backup(w, &e->backup_n, &x, &v);
    if (mss_world_copy(w, &c) == MSS_OK) e->copy_hash = mss_world_hash(c);
    mss_world_destroy(c);
  }
}

static void* worker(void* arg) {
  job* j = arg;
  int r;
  for (r = 0; r < ROUNDS; r++) {
    expected got;
    const bool copies = r % 8 == 0;
    observe(j->w, &got, j->text, copies);
    if (memcmp(&got.max_dt, &j->e->max_dt, sizeof got.max_dt) || memcmp(&got.omega, &j->e->omega, sizeof got.omega) ||
        memcmp(&got.energy, &j->e->energy, sizeof got.energy) || got.hash != j->e->hash ||
        got.text_len != j->e->text_len || got.picked != j->e->picked ||
        got.picked_spring != j->e->picked_spring || got.inside != j->e->inside ||
        memcmp(&got.def, &j->e->def, sizeof got.def) ||
        (copies && (got.copy_hash != j->e->copy_hash || got.initial_len != j->e->initial_len ||
                    got.backup_n != j->e->backup_n))) {
      j->mismatches++;
    }
  }
  return NULL;
}

static void const_functions_agree_across_threads(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  double* xy = malloc(2 * sizeof(double) * CHAIN);
  int32_t* ends = malloc(2 * sizeof(int32_t) * (CHAIN - 1));
  double* rest = malloc(sizeof(double) * (CHAIN - 1));
  char* texts[THREADS];
  pthread_t t[THREADS];
  job jobs[THREADS];
  expected e;
  int32_t i;
  (void)state;
  assert_non_null(xy);
  d.particle_capacity = CHAIN;
  d.spring_capacity = CHAIN;
  d.has_walls = false;
  d.spring_damping = 0.01;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  for (i = 0; i < CHAIN; i++) {
    xy[2 * i] = 0.01 * i;
    xy[2 * i + 1] = 0.0;
  }
  for (i = 0; i + 1 < CHAIN; i++) {
    ends[2 * i] = i;
    ends[2 * i + 1] = i + 1;
    rest[i] = i % 7 == 0 ? 0.05 : 0.01; /* every seventh spring at a fifth of its rest length */
  }
  MSS_ASSERT_OK(mss_world_add_particles(w, CHAIN, xy, NULL, NULL, NULL, NULL, NULL));
  MSS_ASSERT_OK(mss_world_add_springs(w, CHAIN - 1, ends, rest, NULL, NULL));
  MSS_ASSERT_OK(mss_world_nail(w, 0));
  MSS_ASSERT_OK(mss_world_mark_initial(w));
  MSS_ASSERT_OK(mss_world_backup(w));
  texts[0] = malloc((size_t)8 << 20);
  observe(w, &e, texts[0], true);
  assert_true(e.copy_hash == e.hash && e.backup_n == CHAIN && e.initial_len > 0);
  assert_true(e.max_dt > 0.0 && e.max_dt < INFINITY);
  assert_true(e.picked_spring >= 0); /* a spring is within the radius: the pick has work to do */
  for (i = 0; i < THREADS; i++) {
    if (i > 0) texts[i] = malloc((size_t)8 << 20);
    jobs[i].w = w;
    jobs[i].e = &e;
    jobs[i].text = texts[i];
    jobs[i].mismatches = 0;
    assert_int_equal(pthread_create(&t[i], NULL, worker, &jobs[i]), 0);
  }
  for (i = 0; i < THREADS; i++) {
    assert_int_equal(pthread_join(t[i], NULL), 0);
    assert_int_equal(jobs[i].mismatches, 0);
    free(texts[i]);
  }
  mss_world_destroy(w);
  free(xy);
  free(ends);
  free(rest);
}

/* The test cloth (cloth.h), stepped with every integrator on 1, 2, 3 and
 * all threads: the positions and velocities after 20 frames must be the
 * same bits (each particle's force is summed in the plan's order whatever
 * the cut, plan.c). Expected: identical to the one-thread run. */
static void every_thread_count_gives_the_same_bits(void** state) {
  const int32_t counts[] = {2, 3, 0};
  int integ;
  size_t c;
  (void)state;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    mss_world* one = mss_test_cloth((mss_integrator)integ, 1, MSS_WALL_CLAMP);
    int f;
    assert_non_null(one);
    for (f = 0; f < 20; f++) mss_world_step(one, 1.0 / 60.0, 2);
    for (c = 0; c < sizeof counts / sizeof counts[0]; c++) {
      mss_world* many = mss_test_cloth((mss_integrator)integ, counts[c], MSS_WALL_CLAMP);
      assert_non_null(many);
      for (f = 0; f < 20; f++) mss_world_step(many, 1.0 / 60.0, 2);
      if (memcmp(mss_world_positions(one), mss_world_positions(many), 2 * sizeof(double) * MSS_TEST_CLOTH * MSS_TEST_CLOTH) ||
          memcmp(mss_world_velocities(one), mss_world_velocities(many), 2 * sizeof(double) * MSS_TEST_CLOTH * MSS_TEST_CLOTH)) {
        fail_msg("integrator %d: %d threads differ from one", integ, (int)counts[c]);
      }
      mss_world_destroy(many);
    }
    mss_world_destroy(one);
  }
  /* velocity Verlet with point damping alone takes its own path (the force at
   * a zero velocity, the damping per particle, step.c): the same bits too */
  {
    mss_world* one = mss_test_cloth(MSS_VERLET, 1, MSS_WALL_CLAMP);
    mss_world* many = mss_test_cloth(MSS_VERLET, 3, MSS_WALL_CLAMP);
    int f;
    assert_non_null(one);
    assert_non_null(many);
    MSS_ASSERT_OK(mss_world_set_spring_damping(one, 0.0));
    MSS_ASSERT_OK(mss_world_set_spring_damping(many, 0.0));
    for (f = 0; f < 20; f++) {
      MSS_ASSERT_OK(mss_world_step(one, 1.0 / 60.0, 2));
      MSS_ASSERT_OK(mss_world_step(many, 1.0 / 60.0, 2));
    }
    if (memcmp(mss_world_positions(one), mss_world_positions(many), 2 * sizeof(double) * MSS_TEST_CLOTH * MSS_TEST_CLOTH) ||
        memcmp(mss_world_velocities(one), mss_world_velocities(many), 2 * sizeof(double) * MSS_TEST_CLOTH * MSS_TEST_CLOTH)) {
      fail_msg("verlet with point damping: 3 threads differ from one");
    }
    mss_world_destroy(one);
    mss_world_destroy(many);
  }
}

/* A removal on the cloth between frames (a middle particle with its four
 * springs, then a spring far from it) on 2 threads, against the same on one:
 * the plan the threaded pass uses (plan.c: parts, slots, boundary particles)
 * must be rebuilt for the compacted springs, or the bits differ. Expected:
 * identical to one thread. */
static void removal_keeps_threads_bit_identical(void** state) {
  mss_world* one = mss_test_cloth(MSS_SEMI_IMPLICIT, 1, MSS_WALL_CLAMP);
  mss_world* many = mss_test_cloth(MSS_SEMI_IMPLICIT, 2, MSS_WALL_CLAMP);
  mss_world* both[2];
  const int32_t middle = MSS_TEST_CLOTH * (MSS_TEST_CLOTH / 2) + MSS_TEST_CLOTH / 2;
  const int32_t n = MSS_TEST_CLOTH * MSS_TEST_CLOTH - 1;
  int c, f;
  (void)state;
  assert_non_null(one);
  assert_non_null(many);
  both[0] = one;
  both[1] = many;
  for (c = 0; c < 2; c++) {
    for (f = 0; f < 5; f++) MSS_ASSERT_OK(mss_world_step(both[c], 1.0 / 60.0, 2));
    MSS_ASSERT_OK(mss_world_remove_particle(both[c], middle, NULL, 0, NULL, 0));
    for (f = 0; f < 5; f++) MSS_ASSERT_OK(mss_world_step(both[c], 1.0 / 60.0, 2));
    MSS_ASSERT_OK(mss_world_remove_spring(both[c], 10, NULL, 0));
    assert_true(mss_world_spring_count(both[c]) > MSS_PARALLEL_MIN_SPRINGS);
    for (f = 0; f < 10; f++) MSS_ASSERT_OK(mss_world_step(both[c], 1.0 / 60.0, 2));
  }
  assert_int_equal(mss_world_particle_count(many), n);
  if (memcmp(mss_world_positions(one), mss_world_positions(many), 2 * sizeof(double) * (size_t)n) ||
      memcmp(mss_world_velocities(one), mss_world_velocities(many), 2 * sizeof(double) * (size_t)n)) {
    fail_msg("after the removals, 2 threads differ from one");
  }
  mss_world_destroy(many);
  mss_world_destroy(one);
}

/* The thread's message: each of THREADS threads makes a pick that fails with
 * its own radius, -(1 + k), on the same world, ROUNDS times, and must read
 * back its own refusal from mss_last_error (a buffer per thread: a shared
 * one would show another thread's radius here, and a race under TSan). */
typedef struct message_job {
  const mss_world* w;
  int k;
  int mismatches;
} message_job;

/* The step reads springs in its own order from its own copies of their
 * stiffness and rest length (plan.c), taken again after every edit. A
 * cloth stepped 5 frames, then K changed and one spring given its own rest
 * length and k, then 3 frames more; against a cloth given the same values
 * and the first one's state before its first step, so its plan is built
 * from them: the same bits, on one thread and on two. Without the new copy
 * the first cloth would step on the old values. */
static void edits_of_spring_values_reach_the_next_step(void** state) {
  int32_t threads;
  (void)state;
  for (threads = 1; threads <= 2; threads++) {
    mss_world* a = mss_test_cloth(MSS_SEMI_IMPLICIT, threads, MSS_WALL_CLAMP);
    mss_world* b = mss_test_cloth(MSS_SEMI_IMPLICIT, threads, MSS_WALL_CLAMP);
    const size_t bytes = 2 * sizeof(double) * MSS_TEST_CLOTH * MSS_TEST_CLOTH;
    int f;
    assert_non_null(a);
    assert_non_null(b);
    for (f = 0; f < 5; f++) MSS_ASSERT_OK(mss_world_step(a, 1.0 / 60.0, 2));
    MSS_ASSERT_OK(mss_world_set_stiffness(a, 7.0));
    MSS_ASSERT_OK(mss_world_set_spring_stiffness(a, 100, 0.02, 40.0));
    MSS_ASSERT_OK(mss_world_set_stiffness(b, 7.0));
    MSS_ASSERT_OK(mss_world_set_spring_stiffness(b, 100, 0.02, 40.0));
    memcpy(mss_world_positions(b), mss_world_positions(a), bytes);
    memcpy(mss_world_velocities(b), mss_world_velocities(a), bytes);
    for (f = 0; f < 3; f++) {
      MSS_ASSERT_OK(mss_world_step(a, 1.0 / 60.0, 2));
      MSS_ASSERT_OK(mss_world_step(b, 1.0 / 60.0, 2));
    }
    if (memcmp(mss_world_positions(a), mss_world_positions(b), bytes) ||
        memcmp(mss_world_velocities(a), mss_world_velocities(b), bytes)) {
      fail_msg("%d threads: the step after the edit did not use the new values", (int)threads);
    }
    mss_world_destroy(a);
    mss_world_destroy(b);
  }
}

/* Masses written through the state array between steps reach the next
 * step: the state check takes every inverse mass again (step.c), so a world
 * that stepped with the old masses must step exactly as a fresh one that
 * never saw them. Every third particle's mass changes, so groups of four of
 * the wide check have changed and unchanged lanes together; the last change
 * writes back a mass seen two steps before. Expected: the same bits as the
 * fresh world, on one and two threads. */
static void masses_written_between_steps_reach_the_next_step(void** state) {
  int32_t threads;
  (void)state;
  for (threads = 1; threads <= 2; threads++) {
    const int32_t n = MSS_TEST_CLOTH * MSS_TEST_CLOTH;
    const size_t bytes = 2 * sizeof(double) * (size_t)n;
    mss_world* a = mss_test_cloth(MSS_SEMI_IMPLICIT, threads, MSS_WALL_CLAMP);
    double* ma;
    int32_t i;
    int round, f;
    assert_non_null(a);
    ma = mss_world_masses(a);
    for (round = 0; round < 3; round++) {
      mss_world* b = mss_test_cloth(MSS_SEMI_IMPLICIT, threads, MSS_WALL_CLAMP);
      assert_non_null(b);
      for (f = 0; f < 2; f++) MSS_ASSERT_OK(mss_world_step(a, 1.0 / 60.0, 2));
      /* round 0 and 1 scale the masses, round 2 undoes round 1 */
      for (i = 0; i < n; i += 3) ma[i] = round == 2 ? ma[i] / 1.25 : ma[i] * (round == 0 ? 1.5 : 1.25);
      memcpy(mss_world_positions(b), mss_world_positions(a), bytes);
      memcpy(mss_world_velocities(b), mss_world_velocities(a), bytes);
      memcpy(mss_world_masses(b), ma, sizeof(double) * (size_t)n);
      for (f = 0; f < 3; f++) {
        MSS_ASSERT_OK(mss_world_step(a, 1.0 / 60.0, 2));
        MSS_ASSERT_OK(mss_world_step(b, 1.0 / 60.0, 2));
      }
      if (memcmp(mss_world_positions(a), mss_world_positions(b), bytes) ||
          memcmp(mss_world_velocities(a), mss_world_velocities(b), bytes)) {
        fail_msg("%d threads, round %d: the step after the mass change did not use the new masses", (int)threads,
                 round);
      }
      mss_world_destroy(b);
    }
    mss_world_destroy(a);
  }
}

static void* message_worker(void* arg) {
  message_job* job = (message_job*)arg;
  char want[MSS_ERROR_MESSAGE_MAX];
  int32_t index = 0;
  int round;
  snprintf(want, sizeof want, "%s (pick at (0, 0) within radius -%d: finite numbers, radius >= 0)",
           mss_result_string(MSS_ERR_BAD_VALUE), job->k + 1);
  for (round = 0; round < ROUNDS; round++) {
    if (mss_world_pick(job->w, 0.0, 0.0, -(double)(job->k + 1), &index) != MSS_ERR_BAD_VALUE ||
        strcmp(mss_last_error(), want) != 0) {
      job->mismatches++;
    }
  }
  return NULL;
}

static void each_thread_reads_its_own_message(void** state) {
  mss_world* w = mss_test_default_scene();
  pthread_t t[THREADS];
  message_job jobs[THREADS];
  int i;
  (void)state;
  for (i = 0; i < THREADS; i++) {
    jobs[i].w = w;
    jobs[i].k = i;
    jobs[i].mismatches = 0;
    assert_int_equal(pthread_create(&t[i], NULL, message_worker, &jobs[i]), 0);
  }
  for (i = 0; i < THREADS; i++) {
    assert_int_equal(pthread_join(t[i], NULL), 0);
    assert_int_equal(jobs[i].mismatches, 0);
  }
  mss_world_destroy(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(each_thread_reads_its_own_message),
    cmocka_unit_test(const_functions_agree_across_threads),
    cmocka_unit_test(every_thread_count_gives_the_same_bits),
    cmocka_unit_test(removal_keeps_threads_bit_identical),
    cmocka_unit_test(edits_of_spring_values_reach_the_next_step),
    cmocka_unit_test(masses_written_between_steps_reach_the_next_step),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

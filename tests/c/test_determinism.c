/* SPDX-License-Identifier: MIT */
/* Determinism: the same scene stepped the same way gives a bit-identical
 * whole-world hash; any difference in the history changes it. */
#include "support.h"
#include "cloth.h"

static uint64_t run(int integrator, double K, int nudge) {
  mss_world* w = mss_test_default_scene();
  uint64_t h;
  int s;
  mss_world_set_integrator(w, (mss_integrator)integrator);
  mss_world_set_stiffness(w, K);
  mss_world_set_point_damping(w, 0.01);
  if (nudge) mss_world_positions(w)[3] += 1e-15;
  for (s = 0; s < 600; s++) {
    if (s == 100) mss_world_begin_drag(w, 5, -0.3, 0.2);
    if (s == 200) mss_world_end_drag(w);
    if (s == 300) mss_world_remove_all_nails(w);
    mss_world_step(w, 1.0 / 60.0, 3);
  }
  h = mss_world_hash(w);
  mss_world_destroy(w);
  return h;
}

static void same_history_same_hash(void** state) {
  int integ;
  (void)state;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    const uint64_t a = run(integ, 1.0, 0), b = run(integ, 1.0, 0);
    assert_true(a == b);
    assert_true(a != run(integ, 1.0, 1));
    assert_true(a != run(integ, 1.1, 0));
  }
}

/* An interrupt callback counting its calls, which says stop at call
 * stop_at (never for 0). */
typedef struct calls_t {
  int calls, stop_at;
} calls_t;
static bool count_calls(void* user) {
  calls_t* c = user;
  return ++c->calls == c->stop_at;
}

/* A 64 x 64 cloth without walls (the thread tests' cloth, tests/c/cloth.h,
 * out of its box) and 400 springs between random particles besides its own
 * (whose ends complete far apart in the plan), on `threads` threads. */
static mss_world* cloth_without_walls(int32_t threads) {
  enum { N = MSS_TEST_CLOTH, EXTRA = 400 };
  mss_world* cloth = mss_test_cloth(MSS_SEMI_IMPLICIT, threads, MSS_WALL_CLAMP);
  mss_world* w = NULL;
  mss_world_def d;
  unsigned seed = 7u;
  int32_t added = 0;
  assert_non_null(cloth);
  MSS_ASSERT_OK(mss_world_get_def(cloth, &d));
  d.has_walls = false;
  d.spring_capacity += EXTRA;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_add_particles(w, N * N, mss_world_positions(cloth), NULL, NULL, NULL, NULL, NULL));
  MSS_ASSERT_OK(mss_world_nail(w, 0));
  MSS_ASSERT_OK(mss_world_add_springs(w, mss_world_spring_count(cloth), mss_world_spring_ends(cloth), NULL, NULL, NULL));
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 0, 0));
  while (added < EXTRA) {
    mss_spring_def sp = mss_default_spring_def();
    seed = seed * 1103515245u + 12345u;
    sp.a = (int32_t)((seed >> 8) % (N * N));
    seed = seed * 1103515245u + 12345u;
    sp.b = (int32_t)((seed >> 8) % (N * N));
    if (mss_world_add_spring(w, &sp, NULL) == MSS_OK) added++; /* not a repeated pair or a self-spring */
  }
  mss_world_destroy(cloth);
  return w;
}

/* Semi-implicit Euler on one thread without walls runs the sub-steps of a
 * call in waves of up to four (step.c, mss__semi_implicit_wave): sub-step
 * q + 1 goes through the plan's blocks right behind sub-step q, as soon as
 * the ends of a block's springs are integrated. The reference is the same
 * world stepped one sub-step per call (no wave). Expected: after 12 frames
 * of 7 sub-steps (waves of 4 and 3), the reference's hash; the same with
 * an interrupt callback asked every 3 sub-steps (waves of 3, 3 and 1),
 * which is asked 24 times (before sub-steps 3 and 6 of each frame); and
 * with two threads (no waves: the parts' own schedule). Before frame 6 a
 * velocity is written into the nailed particle in every world, which the
 * step zeroes, so its forces are made afresh. And a callback that says
 * stop at its fifth call (before sub-step 3 of frame 3) leaves the world
 * as 17 sub-steps of the reference do. */
static void waves_of_sub_steps_give_the_bits_of_one_sub_step_at_a_time(void** state) {
  const double dt = 1.0 / 60.0;
  mss_world* ref = cloth_without_walls(1);
  mss_world* w[3];
  calls_t calls = {0, 0}, stop = {0, 5};
  int32_t f, s, k;
  (void)state;
  w[0] = cloth_without_walls(1);
  w[1] = cloth_without_walls(1);
  w[2] = cloth_without_walls(2);
  MSS_ASSERT_OK(mss_world_set_interrupt(w[1], count_calls, &calls, 3));
  for (f = 0; f < 12; f++) {
    if (f == 6) {
      mss_world_velocities(ref)[0] = 1.0;
      for (k = 0; k < 3; k++) mss_world_velocities(w[k])[0] = 1.0;
    }
    for (s = 0; s < 7; s++) MSS_ASSERT_OK(mss_world_step(ref, dt / 7, 1));
    for (k = 0; k < 3; k++) MSS_ASSERT_OK(mss_world_step(w[k], dt, 7));
  }
  for (k = 0; k < 3; k++) {
    if (mss_world_hash(w[k]) != mss_world_hash(ref)) fail_msg("world %d: not the reference's bits", (int)k);
  }
  assert_int_equal(calls.calls, 24);
  mss_world_destroy(ref);
  for (k = 0; k < 3; k++) mss_world_destroy(w[k]);
  ref = cloth_without_walls(1);
  w[0] = cloth_without_walls(1);
  MSS_ASSERT_OK(mss_world_set_interrupt(w[0], count_calls, &stop, 3));
  MSS_ASSERT_OK(mss_world_step(w[0], dt, 7));
  MSS_ASSERT_OK(mss_world_step(w[0], dt, 7));
  assert_int_equal(mss_world_step(w[0], dt, 7), MSS_ERR_INTERRUPTED);
  for (s = 0; s < 17; s++) MSS_ASSERT_OK(mss_world_step(ref, dt / 7, 1));
  assert_true(mss_world_hash(w[0]) == mss_world_hash(ref));
  mss_world_destroy(ref);
  mss_world_destroy(w[0]);
}

/* With walls (the clamp rule), one thread tries a step in waves while the
 * last step ran no wall rule, and starts it over sub-step by sub-step from
 * the kept copy when a wave finds some particle reaching a wall (step.c).
 * The cloth of tests/c/cloth.h in its box, which swings into the walls,
 * and a lone particle dropped from 0.35 m that bounces off the floor, so
 * steps with and without contact follow each other; before every frame a
 * velocity is written into the nailed corner, which the step zeroes (again
 * after a start over). Both worlds have an interrupt callback asked every
 * 3 sub-steps, which waves end at and a start over does not ask again.
 * The reference: the same world on two threads, which goes sub-step by
 * sub-step. Expected: the same hash after every one of 90 frames of 7
 * sub-steps, and the callback asked 180 times in each world (before
 * sub-steps 3 and 6 of each frame). */
static void waves_with_walls_give_the_bits_of_one_sub_step_at_a_time(void** state) {
  mss_world* w[2];
  calls_t calls[2] = {{0, 0}, {0, 0}};
  int32_t f, k;
  (void)state;
  for (k = 0; k < 2; k++) {
    mss_world* cloth = mss_test_cloth(MSS_SEMI_IMPLICIT, k + 1, MSS_WALL_CLAMP);
    mss_world_def d;
    const double drop[2] = {1.4, 0.35};
    assert_non_null(cloth);
    MSS_ASSERT_OK(mss_world_get_def(cloth, &d));
    d.particle_capacity += 1;
    MSS_ASSERT_OK(mss_world_create(&d, &w[k]));
    MSS_ASSERT_OK(mss_world_add_particles(w[k], mss_world_particle_count(cloth), mss_world_positions(cloth), NULL,
                                          NULL, NULL, NULL, NULL));
    MSS_ASSERT_OK(mss_world_add_springs(w[k], mss_world_spring_count(cloth), mss_world_spring_ends(cloth), NULL,
                                        NULL, NULL));
    MSS_ASSERT_OK(mss_world_nail(w[k], 0));
    MSS_ASSERT_OK(mss_world_add_particles(w[k], 1, drop, NULL, NULL, NULL, NULL, NULL));
    MSS_ASSERT_OK(mss_world_set_interrupt(w[k], count_calls, &calls[k], 3));
    mss_world_destroy(cloth);
  }
  for (f = 0; f < 90; f++) {
    for (k = 0; k < 2; k++) {
      mss_world_velocities(w[k])[1] = 0.5;
      MSS_ASSERT_OK(mss_world_step(w[k], 1.0 / 60.0, 7));
    }
    if (mss_world_hash(w[0]) != mss_world_hash(w[1])) fail_msg("frame %d: one thread is not two threads' bits", (int)f);
  }
  assert_int_equal(calls[0].calls, 180);
  assert_int_equal(calls[1].calls, 180);
  for (k = 0; k < 2; k++) mss_world_destroy(w[k]);
}

/* A trial in waves that finds a wall in its second wave starts over from
 * the kept copy, sub-step by sub-step, and does not ask the interrupt
 * callback again before a sub-step where the trial asked it already (the
 * answer was go on, with that same state). A lone particle in the default
 * box (the clamp rule) falls at 1 m/s from 4.5 sub-steps above the floor's
 * contact line, without gravity, in a step of 7 sub-steps with a callback
 * every 3: the waves are sub-steps [0, 3), [3, 6) and [6, 7), the callback
 * is asked before sub-step 3, the second wave reaches the floor in its
 * sub-step 5 and the step starts over. Expected: the callback asked twice
 * in all (before sub-steps 3 and 6, once each), and the bits of the same
 * world stepped one sub-step per call. */
static void a_step_started_over_asks_the_callback_once_a_sub_step(void** state) {
  const double dt = 7.0 / 1024.0, h = dt / 7;
  mss_world* w[2];
  calls_t calls = {0, 0};
  int32_t k, s;
  (void)state;
  for (k = 0; k < 2; k++) {
    mss_world_def d = mss_default_world_def();
    mss_particle_def p = mss_default_particle_def();
    d.gravity[0] = d.gravity[1] = 0.0;
    MSS_ASSERT_OK(mss_world_create(&d, &w[k]));
    p.y = d.walls.ymin + p.radius + d.contact_epsilon + 4.5 * h;
    MSS_ASSERT_OK(mss_world_add_particle(w[k], &p, NULL));
    mss_world_velocities(w[k])[1] = -1.0;
  }
  MSS_ASSERT_OK(mss_world_set_interrupt(w[0], count_calls, &calls, 3));
  MSS_ASSERT_OK(mss_world_step(w[0], dt, 7));
  for (s = 0; s < 7; s++) MSS_ASSERT_OK(mss_world_step(w[1], h, 1));
  assert_int_equal(calls.calls, 2);
  assert_true(mss_world_velocities(w[0])[1] > 0.0); /* it bounced */
  assert_true(mss_world_hash(w[0]) == mss_world_hash(w[1]));
  for (k = 0; k < 2; k++) mss_world_destroy(w[k]);
}

#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
#include <string.h>
#include <xmmintrin.h>

static unsigned seen_in_callback;
static bool note_modes(void* user) {
  (void)user;
  seen_in_callback = _mm_getcsr();
  return false;
}

/* A step runs under its own floating-point modes (libmss/src/fp_modes.c):
 * round to nearest with subnormal numbers flushed to zero, whatever the
 * caller's, on every thread of it; the caller's modes are put back when it
 * returns and around the interrupt callback. Expected:
 * - the cloth stepped by a caller that rounds toward zero ends with the
 *   hash of the cloth stepped by a caller in the default modes (the step's
 *   own arithmetic), and both callers' modes are as they were after the
 *   step and inside the callback;
 * - with gravity off and every velocity a subnormal 1e-310 (the springs at
 *   their rest lengths), one frame leaves every velocity +0 exactly: the
 *   flush reads each as 0 and the forces are 0 (docs/physics.md, 2.0), on
 *   one thread and on two alike;
 * - with flush_subnormals off, the same frame keeps IEEE arithmetic: no
 *   velocity of a free particle is 0 (point damping takes 1e-313 of each
 *   per frame), and two threads give the bits of one (the pool's thread
 *   takes the modes of the thread that hands it its part). */
static void a_step_runs_under_its_own_floating_point_modes(void** state) {
  const unsigned caller_modes[2] = {0x1F80u, 0x7F80u}; /* the default; round toward zero */
  uint64_t hash[2];
  int32_t c, threads, i, flush;
  (void)state;
  for (c = 0; c < 2; c++) {
    const unsigned before = _mm_getcsr();
    mss_world* w = mss_test_cloth(MSS_SEMI_IMPLICIT, 2, MSS_WALL_CLAMP);
    int f;
    assert_non_null(w);
    MSS_ASSERT_OK(mss_world_set_interrupt(w, note_modes, NULL, 1));
    seen_in_callback = 0;
    _mm_setcsr(caller_modes[c]);
    for (f = 0; f < 20; f++) {
      if (mss_world_step(w, 1.0 / 60.0, 3) != MSS_OK) break;
    }
    /* the modes, not the exception flags (bits 0 to 5) any arithmetic sets */
    assert_int_equal(_mm_getcsr() & ~0x3Fu, caller_modes[c]);
    assert_int_equal(seen_in_callback & ~0x3Fu, caller_modes[c]);
    _mm_setcsr(before);
    assert_int_equal(f, 20);
    hash[c] = mss_world_hash(w);
    mss_world_destroy(w);
  }
  assert_true(hash[0] == hash[1]);
  /* each world steps with the flush and then without, so its pool's thread,
   * made during the first frame, has to change modes for the second */
  for (threads = 1; threads <= 2; threads++) {
    const int32_t n = MSS_TEST_CLOTH * MSS_TEST_CLOTH;
    mss_world* w = mss_test_cloth(MSS_SEMI_IMPLICIT, threads, MSS_WALL_CLAMP);
    mss_world_def d;
    double* v;
    assert_non_null(w);
    MSS_ASSERT_OK(mss_world_set_gravity(w, 0.0, 0.0));
    v = mss_world_velocities(w);
    for (flush = 1; flush >= 0; flush--) {
      MSS_ASSERT_OK(mss_world_get_def(w, &d));
      d.flush_subnormals = flush != 0;
      MSS_ASSERT_OK(mss_world_set_def(w, &d));
      for (i = 0; i < 2 * n; i++) v[i] = 1e-310;
      MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 2));
      for (i = 2; i < 2 * n; i++) { /* particle 0 is nailed */
        uint64_t bits;
        memcpy(&bits, &v[i], sizeof bits);
        if (flush && bits != 0) fail_msg("%d threads: velocity %d is %g, not +0", (int)threads, (int)i, v[i]);
        if (!flush && !(v[i] > 0.0 && v[i] < 1e-310)) {
          fail_msg("%d threads, no flush: velocity %d is %g, not a subnormal below 1e-310", (int)threads, (int)i,
                   v[i]);
        }
      }
    }
    hash[threads - 1] = mss_world_hash(w);
    mss_world_destroy(w);
  }
  assert_true(hash[0] == hash[1]);
}

static unsigned monitor_modes_wrong;
static bool note_monitor_modes(void* user, int64_t done, int64_t total) {
  const unsigned expected = *(const unsigned*)user;
  (void)done;
  (void)total;
  if ((_mm_getcsr() & ~0x3Fu) != expected) monitor_modes_wrong++;
  return false;
}

/* A rollout sets the step's floating-point modes once for each world's
 * frames (libmss/src/rollout.c) instead of at every step. Expected, for a
 * caller in the default modes and one rounding toward zero: the two cloths
 * rolled out 30 frames end with the hash of the same cloths stepped alone by
 * mss_world_step_frame in the default modes (the step's own arithmetic);
 * world 0's interrupt callback (asked before every sub-step, inside the
 * frames) and the monitor see the caller's modes; and the caller's modes
 * are back after the call. */
static void a_rollout_runs_under_the_steps_modes_and_calls_back_under_the_callers(void** state) {
  const unsigned caller_modes[2] = {0x1F80u, 0x7F80u};
  uint64_t alone[2];
  int32_t c, b, f, used;
  (void)state;
  for (b = 0; b < 2; b++) {
    mss_world* w = mss_test_cloth(MSS_SEMI_IMPLICIT, 1, MSS_WALL_CLAMP);
    assert_non_null(w);
    MSS_ASSERT_OK(mss_world_set_substeps(w, 3));
    for (f = 0; f < 30 + 10 * b; f++) MSS_ASSERT_OK(mss_world_step_frame(w, 1.0 / 60.0, &used));
    alone[b] = mss_world_hash(w);
    mss_world_destroy(w);
  }
  for (c = 0; c < 2; c++) {
    const unsigned before = _mm_getcsr();
    mss_world* w[2];
    mss_result status[2];
    mss_rollout_def d = mss_default_rollout_def();
    unsigned expected = caller_modes[c];
    for (b = 0; b < 2; b++) {
      w[b] = mss_test_cloth(MSS_SEMI_IMPLICIT, 1, MSS_WALL_CLAMP);
      assert_non_null(w[b]);
      MSS_ASSERT_OK(mss_world_set_substeps(w[b], 3));
      /* world 1 runs 10 frames ahead first, so the two differ */
      for (f = 0; f < 10 * b; f++) MSS_ASSERT_OK(mss_world_step_frame(w[b], 1.0 / 60.0, &used));
    }
    MSS_ASSERT_OK(mss_world_set_interrupt(w[0], note_modes, NULL, 1));
    d.frames = 30;
    d.every = 10;
    d.dt = 1.0 / 60.0;
    d.threads = 1;
    d.stride = MSS_TEST_CLOTH * MSS_TEST_CLOTH;
    d.record = 0;
    d.status = status;
    d.monitor = note_monitor_modes;
    d.monitor_user = &expected;
    seen_in_callback = 0;
    monitor_modes_wrong = 0;
    _mm_setcsr(caller_modes[c]);
    MSS_ASSERT_OK(mss_rollout(w, 2, &d));
    assert_int_equal(_mm_getcsr() & ~0x3Fu, caller_modes[c]);
    _mm_setcsr(before);
    assert_int_equal(seen_in_callback & ~0x3Fu, caller_modes[c]);
    assert_int_equal(monitor_modes_wrong, 0);
    for (b = 0; b < 2; b++) {
      if (mss_world_hash(w[b]) != alone[b]) fail_msg("caller modes %#x, world %d: not the bits of stepping alone", caller_modes[c], (int)b);
      mss_world_destroy(w[b]);
    }
  }
}
#endif

/* The specification's behaviour keeps its bits: the default scene (the
 * course's values, semi-implicit Euler, the clamp wall rule) after 600
 * frames of 1/60 s, one sub-step each, has the state hash of the reference
 * run made with 0.3.0 before the stable-step, wall-rest and implicit-Euler
 * changes of this release (commit 28e83bd), whose worlds had the energy
 * guard off. */
static void default_scene_keeps_its_bits(void** state) {
  mss_world* w = mss_test_default_scene();
  int f;
  (void)state;
  /* the hash covers the guard's switch, off in the reference run's world */
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, false, MSS_ENERGY_GUARD_DEFAULT_FACTOR));
  for (f = 0; f < 600; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  assert_true(mss_world_hash(w) == UINT64_C(0x2673ccbbb7dec473));
  mss_world_destroy(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(same_history_same_hash),
    cmocka_unit_test(default_scene_keeps_its_bits),
    cmocka_unit_test(waves_of_sub_steps_give_the_bits_of_one_sub_step_at_a_time),
    cmocka_unit_test(waves_with_walls_give_the_bits_of_one_sub_step_at_a_time),
    cmocka_unit_test(a_step_started_over_asks_the_callback_once_a_sub_step),
#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
    cmocka_unit_test(a_step_runs_under_its_own_floating_point_modes),
    cmocka_unit_test(a_rollout_runs_under_the_steps_modes_and_calls_back_under_the_callers),
#endif
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

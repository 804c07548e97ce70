/* Determinism: the same scene stepped the same way gives a bit-identical
 * whole-world hash; any difference in the history changes it. */
#include "support.h"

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

#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
#include <string.h>
#include <xmmintrin.h>
#include "cloth.h"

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
#endif

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(same_history_same_hash),
#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
    cmocka_unit_test(a_step_runs_under_its_own_floating_point_modes),
#endif
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

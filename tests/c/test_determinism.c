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

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(same_history_same_hash),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* SPDX-License-Identifier: MIT */
/* Stability and accuracy on hard cases: the stable-step estimate against the
 * model problem's exact limits and against trial runs, automatic sub-steps,
 * the stronger integrators, degenerate springs. */
#include <stdlib.h>
#include <string.h>
#include "support.h"

/* One particle of mass m on a spring k from a nail, 1D along x, with point
 * damping giving damping ratio zeta (c_p = 2 zeta sqrt(k m)). The energy
 * guard is off: these tests measure the integrator's own growth (and a
 * stable transient swings 10 x in amplitude, 100 x in energy). */
static mss_world* nail_spring(double m, double k, double zeta, mss_integrator integ) {
  mss_world* w = mss_test_nail_spring(m, k, 0.05);
  mss_world_set_point_damping(w, 2.0 * zeta * sqrt(k * m));
  mss_world_set_integrator(w, integ);
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, false, MSS_ENERGY_GUARD_DEFAULT_FACTOR));
  return w;
}

/* 1 when 4000 steps of h from a displacement of 1e-6 never pass 1e-3: near
 * the limit the transient swings up to 1 / sqrt(1 - a^2 / 4) = 10 x its start
 * on the stable side, while 0.5% past the limit |lambda| >= 1.014 grows it
 * over 1000 x within 500 steps; both stay far inside the linear range. Both
 * of the plane's modes are started: along the spring (omega, gamma), and
 * across it, where the spring at rest has no stiffness (omega = 0) and the
 * point damping leaves lambda = -gamma: a speed of 1e-6 gamma across, which
 * moves the particle 1e-6 in all where that mode is stable. */
static int stays_bounded_with(double m, double k, double zeta, double h, mss_integrator integ, int steps) {
  mss_world* w = nail_spring(m, k, zeta, integ);
  int s, ok = 1;
  mss_world_positions(w)[2] = 1.0 + 1e-6;
  mss_world_velocities(w)[3] = 1e-6 * 2.0 * zeta * sqrt(k / m);
  for (s = 0; s < steps && ok; s++) {
    const double* x = mss_world_positions(w);
    ok = mss_world_step(w, h, 1) == MSS_OK && fabs(x[2] - 1.0) < 1e-3 && fabs(x[3]) < 1e-3;
  }
  mss_world_destroy(w);
  return ok;
}

static int stays_bounded(double m, double k, double zeta, double h) {
  return stays_bounded_with(m, k, zeta, h, MSS_SEMI_IMPLICIT, 4000);
}

/* RK4's limit is where h lambda leaves its stability region |R(z)| <= 1,
 * R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, along the ray of lambda: 2 sqrt 2
 * on the imaginary axis (zeta = 0), as low as 2.6156 near zeta = 0.54 (the
 * old estimate used 2 sqrt 2 for every underdamped pair, up to 8% too
 * generous: 0.99 of it blew up at zeta = 0.5), 2.7853 on the real axis.
 * From zeta = 0.53 on the mode across the spring (lambda = -gamma) sets the
 * limit, 2.7853 / gamma, below the mode along it. For each zeta, 20000 steps
 * at 0.99 of max_stable_dt stay bounded and at 1.02 of it grow 1000 x: the
 * estimate is within 2% of the measured limit and never above it. */
static void rk4_limit_is_its_stability_region(void** state) {
  const double zetas[] = {0.0, 0.2, 0.5, 0.54, 0.7, 0.9, 1.0, 1.5};
  const double m = 0.01, k = 10.0;
  size_t z;
  (void)state;
  for (z = 0; z < sizeof zetas / sizeof zetas[0]; z++) {
    mss_world* w = nail_spring(m, k, zetas[z], MSS_RK4);
    const double h = mss_world_max_stable_dt(w);
    mss_world_destroy(w);
    if (!stays_bounded_with(m, k, zetas[z], 0.99 * h, MSS_RK4, 20000)) fail_msg("zeta %g: 0.99 h grew", zetas[z]);
    if (stays_bounded_with(m, k, zetas[z], 1.02 * h, MSS_RK4, 20000)) fail_msg("zeta %g: 1.02 h stayed", zetas[z]);
  }
}

/* Semi-implicit Euler's limit is omega h = 2 (sqrt(1 + zeta^2) - zeta):
 * max_stable_dt gives it exactly for the model problem (the Gershgorin bound
 * is exact for one spring on a nail), and trial runs just below and just
 * above it (0.5% either side) are bounded and unbounded, so the measured
 * limit equals the formula within 1%; for zeta = 0, 0.1 and 1. */
static void semi_implicit_limit_matches_formula(void** state) {
  const double zetas[] = {0.0, 0.1, 1.0};
  const double m = 0.01, k = 10.0, omega = sqrt(k / m);
  int z;
  (void)state;
  for (z = 0; z < 3; z++) {
    const double zeta = zetas[z];
    const double a = 2.0 * (sqrt(1.0 + zeta * zeta) - zeta);
    mss_world* w = nail_spring(m, k, zeta, MSS_SEMI_IMPLICIT);
    assert_close(mss_world_max_stable_dt(w) * omega, a, 1e-12 * a);
    mss_world_destroy(w);
    assert_true(stays_bounded(m, k, zeta, 0.995 * a / omega));
    assert_false(stays_bounded(m, k, zeta, 1.005 * a / omega));
  }
}

/* Velocity Verlet with the damping predictor (docs/physics.md, 2.3) has,
 * on the model problem (a = omega h, b = gamma h = 2 zeta a), trace
 * 2 - a^2 - b + a^2 b / 4 + b^2 / 2 and determinant 1 - b + b^2 / 2 - a^2 b / 4;
 * Jury's conditions give h < 2 / gamma and, when 4 omega^2 >= 3 gamma^2,
 * h < 4 / (gamma + sqrt(4 omega^2 - 3 gamma^2)): omega h < 2 undamped, 1.75734
 * at zeta = 0.2, 2 at zeta = 0.5 (both bounds meet), 1 / zeta above. The
 * values are the spectral radius's limit found by bisection (an independent
 * check: the eigenvalues of the step's 2x2 matrix). max_stable_dt gives it
 * to 1e-12 (one spring on a nail: the Gershgorin bound is exact) and trial
 * runs 0.5% either side are bounded and unbounded. */
static void verlet_limit_matches_its_stability_region(void** state) {
  const double zetas[] = {0.0, 0.2, 0.3, 0.5, 1.0, 2.0};
  const double limits[] = {2.0, 1.757340838011157, 1.73250117041173, 2.0, 1.0, 0.5};
  const double m = 0.01, k = 10.0, omega = sqrt(k / m);
  size_t z;
  (void)state;
  for (z = 0; z < sizeof zetas / sizeof zetas[0]; z++) {
    const double a = limits[z];
    mss_world* w = nail_spring(m, k, zetas[z], MSS_VERLET);
    assert_close(mss_world_max_stable_dt(w) * omega, a, 1e-9 * a);
    mss_world_destroy(w);
    if (!stays_bounded_with(m, k, zetas[z], 0.995 * a / omega, MSS_VERLET, 4000)) fail_msg("zeta %g: 0.995 grew", zetas[z]);
    if (stays_bounded_with(m, k, zetas[z], 1.005 * a / omega, MSS_VERLET, 4000)) fail_msg("zeta %g: 1.005 stayed", zetas[z]);
  }
}

/* The specification's default scene at K = 10: the stable-step estimate
 * predicts the sub-step count a frame needs (omega_max h < 2 for
 * semi-implicit Euler and Verlet), and the smallest count that stays stable
 * in trial runs (10 s with no energy above 10 x its start, the energy guard's
 * test) is that count: 2 for semi-implicit Euler and velocity Verlet, 1 for
 * RK4 (|lambda| h <= 2 sqrt 2) and implicit Euler. The automatic mode picks
 * it and stays stable. */
static int default_scene_stable(mss_integrator integ, int substeps) {
  mss_world* w = mss_test_default_scene();
  int s, ok = 1;
  mss_world_set_integrator(w, integ);
  mss_world_set_stiffness(w, 10.0);
  mss_world_set_energy_guard(w, true, 10.0);
  for (s = 0; s < 600 && ok; s++) ok = mss_world_step(w, 1.0 / 60.0, substeps) == MSS_OK;
  mss_world_destroy(w);
  return ok;
}

static void default_scene_K10_substeps_predicted_and_measured(void** state) {
  const mss_integrator integs[] = {MSS_SEMI_IMPLICIT, MSS_VERLET, MSS_IMPLICIT, MSS_RK4};
  int i;
  (void)state;
  for (i = 0; i < 4; i++) {
    mss_world* w = mss_test_default_scene();
    double hmax;
    int predicted, measured = 0, n, used = 0, s;
    mss_world_set_integrator(w, integs[i]);
    mss_world_set_stiffness(w, 10.0);
    hmax = mss_world_max_stable_dt(w);
    predicted = isinf(hmax) ? 1 : (int)ceil((1.0 / 60.0) / hmax);
    for (n = 1; n <= 20 && !measured; n++) {
      if (default_scene_stable(integs[i], n)) measured = n;
    }
    assert_int_equal(predicted, measured);
    /* the automatic mode: every frame stable, never more than needed */
    mss_world_set_energy_guard(w, true, 10.0);
    for (s = 0; s < 600; s++) {
      MSS_ASSERT_OK(mss_world_step_auto(w, 1.0 / 60.0, 1.0, 64, &used));
      assert_true(used >= 1 && used <= 64);
    }
    mss_world_destroy(w);
  }
  /* explicit Euler has no stable step for an undamped spring (|lambda| > 1
   * for every h): the estimate says 0 and the automatic mode refuses */
  {
    mss_world* w = mss_test_default_scene();
    mss_world_set_integrator(w, MSS_EULER);
    assert_true(mss_world_max_stable_dt(w) == 0.0);
    assert_int_equal(mss_world_step_auto(w, 1.0 / 60.0, 1.0, 64, NULL), MSS_ERR_SUBSTEP_CAP);
    mss_world_destroy(w);
  }
}

/* A stiffness ratio of 10^4: one edge 10^4 times shorter than the others
 * under k = K / l. The short edge sets the scene's limit (its k is 10^4 times
 * the others'), and stepping with the automatic count stays finite with the
 * short edge's length held near its rest length. */
/* Automatic sub-steps on it at frames of 1/20, 1/60 and 1/240 s (2 s each):
 * every frame stepped (none UNSTABLE) and the energy, which has no source,
 * stays below twice its start (the automatic step's ceiling, mss.h; measured
 * at most 1.04x); at 1/60 s the short spring also stays within its rest
 * length of it (at 1/20 s the stiff mode, resolved by about 2 sub-steps a
 * period, rings up to ten rest lengths: stable, not accurate). */
static void stiffness_ratio_ten_thousand(void** state) {
  const int hz[] = {20, 60, 240};
  int k;
  (void)state;
  for (k = 0; k < 3; k++) {
    mss_world* w = mss_test_empty(-9.8, 1);
    double hmax;
    int s;
    mss_test_particle(w, 0.0, 0.5, 0.0, 0.0, 0.01, 1);
    mss_test_particle(w, 0.5, 0.5, 0.0, 0.0, 0.01, 0);
    mss_test_particle(w, 0.5 + 5e-5, 0.5, 0.0, 0.0, 0.01, 0);
    mss_test_spring(w, 0, 1, -1.0);
    mss_test_spring(w, 1, 2, -1.0);
    assert_close(mss_world_stiffnesses(w)[1] / mss_world_stiffnesses(w)[0], 1e4, 1e-6);
    hmax = mss_world_max_stable_dt(w);
    /* particle 2: one spring to a free particle: omega^2 = 2 k_short / m */
    assert_close(hmax, 2.0 / sqrt(2.0 * (1.0 / 5e-5) / 0.01), 1e-2 * hmax);
    {
      mss_energy e;
      double e0, emax;
      mss_world_energy(w, &e);
      e0 = emax = e.total;
      for (s = 0; s < 2 * hz[k]; s++) {
        MSS_ASSERT_OK(mss_world_step_auto(w, 1.0 / hz[k], 0.9, 100000, NULL));
        mss_world_energy(w, &e);
        if (e.total > emax) emax = e.total;
      }
      assert_true(emax < 2.0 * e0);
    }
    if (hz[k] == 60) {
      assert_true(fabs(hypot(mss_world_positions(w)[4] - mss_world_positions(w)[2],
                             mss_world_positions(w)[5] - mss_world_positions(w)[3]) - 5e-5) < 5e-5);
    }
    mss_world_destroy(w);
  }
}

/* A mass ratio of 1 : 1000 on one spring between two free particles: the
 * light one sets the limit; the automatic count keeps the energy within the
 * semi-implicit bound (1 + a/2) / (1 - a/2) at a = 0.9 * 2 (safety 0.9), at
 * frames of 1/20, 1/60 and 1/240 s (600 frames each). */
static void mass_ratio_one_to_thousand(void** state) {
  const int hz[] = {20, 60, 240};
  int k;
  (void)state;
  for (k = 0; k < 3; k++) {
    mss_world* w = mss_test_empty(0.0, 0);
    double e0, emax = 0.0;
    mss_energy e;
    mss_spring_def sp = mss_default_spring_def();
    int s;
    mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 0);
    mss_test_particle(w, 1.02, 0.0, 0.0, 0.0, 0.001, 0);
    sp.a = 0;
    sp.b = 1;
    sp.rest_from_distance = 0;
    sp.rest_length = 1.0;
    sp.derived_stiffness = 0;
    sp.stiffness = 50.0;
    MSS_ASSERT_OK(mss_world_add_spring(w, &sp, NULL));
    mss_world_energy(w, &e);
    e0 = e.total;
    for (s = 0; s < 600; s++) {
      MSS_ASSERT_OK(mss_world_step_auto(w, 1.0 / hz[k], 0.9, 1000, NULL));
      mss_world_energy(w, &e);
      if (e.total > emax) emax = e.total;
    }
    assert_true(emax <= e0 * (1.0 + 0.9) / (1.0 - 0.9));
    mss_world_destroy(w);
  }
}

/* Coincident particles and zero-length springs: a spring of rest length 0
 * between coincident particles, and one of rest length 0.1 whose ends
 * coincide: no NaN, no division by zero, in every integrator. */
static void coincident_particles_and_zero_length_springs(void** state) {
  int integ;
  (void)state;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    mss_world* w = mss_test_empty(-9.8, 1);
    mss_spring_def s = mss_default_spring_def();
    int st;
    mss_test_particle(w, 0.2, 0.2, 0.0, 0.0, 0.01, 0);
    mss_test_particle(w, 0.2, 0.2, 0.0, 0.0, 0.01, 0);
    mss_test_particle(w, 0.2, 0.2, 0.0, 0.0, 0.01, 0);
    s.a = 0;
    s.b = 1;
    s.rest_from_distance = 0;
    s.rest_length = 0.0;
    s.derived_stiffness = 0;
    s.stiffness = 5.0;
    MSS_ASSERT_OK(mss_world_add_spring(w, &s, NULL));
    s.b = 2;
    s.rest_length = 0.1;
    MSS_ASSERT_OK(mss_world_add_spring(w, &s, NULL));
    MSS_ASSERT_OK(mss_world_set_spring_damping(w, 0.01));
    MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integ));
    assert_true(mss_world_max_stable_dt(w) > 0.0 || integ == MSS_EULER);
    for (st = 0; st < 200; st++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 8));
    mss_world_destroy(w);
  }
}

/* 10^6 undamped semi-implicit steps at omega h = 0.5: no drift. The
 * scheme conserves v^2 + omega^2 x^2 - h omega^2 x v exactly, so after 10^6
 * steps it still equals its start to rounding (1e-9 relative), and the energy
 * stays within its bound (1 + a/2) / (1 - a/2) of the start every step. */
static void million_steps_no_energy_drift(void** state) {
  const double m = 0.01, k = 10.0, omega = sqrt(k / m), h = 0.5 / omega;
  mss_world* w = nail_spring(m, k, 0.0, MSS_SEMI_IMPLICIT);
  double e0, inv0, x, v;
  mss_energy e;
  int s;
  (void)state;
  mss_world_energy(w, &e);
  e0 = e.total;
  x = mss_world_positions(w)[2] - 1.0;
  v = mss_world_velocities(w)[2];
  inv0 = v * v + omega * omega * x * x - h * omega * omega * x * v;
  for (s = 0; s < 1000000; s++) {
    MSS_ASSERT_OK(mss_world_step(w, h, 1));
    if (s % 97 == 0) {
      mss_world_energy(w, &e);
      assert_true(e.total <= e0 * 1.25 / 0.75 && e.total >= e0 * 0.75 / 1.25);
    }
  }
  x = mss_world_positions(w)[2] - 1.0;
  v = mss_world_velocities(w)[2];
  assert_close(v * v + omega * omega * x * x - h * omega * omega * x * v, inv0, 1e-9 * inv0);
  mss_world_destroy(w);
}

/* Implicit Euler at omega h = 100: unconditionally stable, and on the linear
 * model it multiplies the energy by exactly 1 / (1 + (omega h)^2) per step. */
/* Implicit Euler solves backward Euler's equations (docs/physics.md 2.4):
 * the residual v1 - v0 - h F(x1) / m with x1 = x0 + h v1 vanishes, on a
 * linear system (a spring of rest length 0) and on a nonlinear one (rest
 * length 1, the particle circling the nail, so the direction turns within
 * the step), to the Newton tolerance: expected below 1e-9 m/s of a change of
 * 13.6 and 4.5 m/s. (One linearised Newton step, the method before, left
 * 6.3e-3 m/s on the nonlinear one.) */
static double implicit_residual(double rest, double vy) {
  const double h = 0.01, m = 0.01, k = 10.0;
  mss_world_def def = mss_default_world_def();
  mss_particle_def p = mss_default_particle_def();
  mss_spring_def sp = mss_default_spring_def();
  mss_world* w;
  double x1, y1, vx1, vy1, len, fx, fy, rx, ry;
  def.has_walls = false;
  def.gravity[0] = def.gravity[1] = 0.0;
  def.integrator = MSS_IMPLICIT;
  MSS_ASSERT_OK(mss_world_create(&def, &w));
  p.nailed = 1;
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  p.nailed = 0;
  p.x = 1.5;
  p.mass = m;
  p.vy = vy;
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  sp.a = 0;
  sp.b = 1;
  sp.rest_from_distance = false;
  sp.rest_length = rest;
  sp.derived_stiffness = false;
  sp.stiffness = k;
  MSS_ASSERT_OK(mss_world_add_spring(w, &sp, NULL));
  MSS_ASSERT_OK(mss_world_step(w, h, 1));
  x1 = mss_world_positions(w)[2];
  y1 = mss_world_positions(w)[3];
  vx1 = mss_world_velocities(w)[2];
  vy1 = mss_world_velocities(w)[3];
  /* the position update is backward Euler's exactly */
  assert_true(fabs(x1 - (1.5 + h * vx1)) < 1e-15 && fabs(y1 - h * vy1) < 1e-15);
  len = sqrt(x1 * x1 + y1 * y1);
  fx = -k * (len - rest) * x1 / len;
  fy = -k * (len - rest) * y1 / len;
  rx = vx1 - h * fx / m;
  ry = vy1 - vy - h * fy / m;
  mss_world_destroy(w);
  return sqrt(rx * rx + ry * ry);
}

static void implicit_euler_solves_backward_euler(void** state) {
  (void)state;
  assert_true(implicit_residual(0.0, 3.0) < 1e-9);
  assert_true(implicit_residual(1.0, 3.0) < 1e-9);
}

static void implicit_euler_at_omega_h_100(void** state) {
  const double m = 0.01, k = 10.0, omega = sqrt(k / m), a = 100.0;
  mss_world* w = nail_spring(m, k, 0.0, MSS_IMPLICIT);
  mss_energy e;
  double prev;
  int s;
  (void)state;
  mss_world_energy(w, &e);
  prev = e.total;
  for (s = 0; s < 3; s++) {
    MSS_ASSERT_OK(mss_world_step(w, a / omega, 1));
    mss_world_energy(w, &e);
    assert_close(e.total / prev, 1.0 / (1.0 + a * a), 1e-6 / (1.0 + a * a));
    prev = e.total;
  }
  mss_world_destroy(w);
}

/* Velocity Verlet is second order: the period error at h, h/2, h/4 falls by
 * 4 each halving (the observed order log2(e1 / e2) is 2 within 0.1). */
static double verlet_period_error(double h) {
  const double m = 0.01, k = 10.0, omega = sqrt(k / m);
  mss_world* w = nail_spring(m, k, 0.0, MSS_VERLET);
  double prev = mss_world_positions(w)[2] - 1.0, t = 0.0, first = -1.0, last = -1.0;
  int crossings = 0;
  while (crossings <= 20) {
    double cur;
    mss_world_step(w, h, 1);
    t += h;
    cur = mss_world_positions(w)[2] - 1.0;
    if (prev > 0.0 && cur <= 0.0) {
      const double tc = t - h + h * prev / (prev - cur);
      if (first < 0.0) first = tc;
      last = tc;
      crossings++;
    }
    prev = cur;
  }
  mss_world_destroy(w);
  return fabs((last - first) / (crossings - 1) - 2.0 * M_PI / omega);
}

static void verlet_period_error_is_second_order(void** state) {
  const double omega = sqrt(10.0 / 0.01), h = 0.4 / omega;
  const double e1 = verlet_period_error(h), e2 = verlet_period_error(h / 2), e3 = verlet_period_error(h / 4);
  (void)state;
  assert_close(log2(e1 / e2), 2.0, 0.1);
  assert_close(log2(e2 / e3), 2.0, 0.1);
}

/* An n x n cloth of default particles over x in [-0.8, 0.8], y in [0.1, 0.9],
 * structural springs (k = K / l), hanging from its two top corners. */
static mss_world* hanging_cloth(int n, mss_world_def def) {
  mss_world* w = NULL;
  double* xy = malloc(2 * sizeof(double) * n * n);
  int32_t* ends = malloc(2 * sizeof(int32_t) * 2 * n * (n - 1));
  int32_t i, j, s = 0;
  assert_non_null(xy);
  assert_non_null(ends);
  def.particle_capacity = n * n;
  def.spring_capacity = 2 * n * (n - 1);
  MSS_ASSERT_OK(mss_world_create(&def, &w));
  for (i = 0; i < n; i++) {
    for (j = 0; j < n; j++) {
      xy[2 * (i * n + j)] = -0.8 + 1.6 * j / (n - 1);
      xy[2 * (i * n + j) + 1] = 0.9 - 0.8 * i / (n - 1);
      if (j + 1 < n) {
        ends[2 * s] = i * n + j;
        ends[2 * s + 1] = i * n + j + 1;
        s++;
      }
      if (i + 1 < n) {
        ends[2 * s] = i * n + j;
        ends[2 * s + 1] = (i + 1) * n + j;
        s++;
      }
    }
  }
  MSS_ASSERT_OK(mss_world_add_particles(w, n * n, xy, NULL, NULL, NULL, NULL, NULL));
  MSS_ASSERT_OK(mss_world_add_springs(w, s, ends, NULL, NULL, NULL));
  MSS_ASSERT_OK(mss_world_nail(w, 0));
  MSS_ASSERT_OK(mss_world_nail(w, n - 1));
  free(xy);
  free(ends);
  return w;
}

/* A 100 x 100 cloth dropped on the floor with every nail removed: finite and
 * inside the box every frame, with the automatic sub-step count. */
static void cloth_100_dropped_stays_finite_and_inside(void** state) {
  mss_world_def def = mss_default_world_def();
  mss_world* w;
  int f;
  (void)state;
  def.spring_damping = 0.001;
  w = hanging_cloth(100, def);
  MSS_ASSERT_OK(mss_world_remove_all_nails(w));
  for (f = 0; f < 120; f++) {
    MSS_ASSERT_OK(mss_world_step_auto(w, 1.0 / 60.0, 0.9, 256, NULL));
    assert_true(mss_world_inside_walls(w));
  }
  mss_world_destroy(w);
}

/* The energy guard with no walls: a level chain at rest has no energy above
 * its lowest particle, yet its fall is no runaway (energy is conserved; the
 * reference adds gravity's work over the scene's size), while the K = 10
 * blow-up at one sub-step is caught before anything goes non-finite. */
static void energy_guard_without_walls(void** state) {
  mss_world* w = mss_test_default_scene();
  int s;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_has_walls(w, false));
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 2.0));
  for (s = 0; s < 120; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 4));
  MSS_ASSERT_OK(mss_world_remove_all_nails(w)); /* free fall of the whole chain */
  for (s = 0; s < 120; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 4));
  mss_world_destroy(w);

  w = mss_test_default_scene();
  MSS_ASSERT_OK(mss_world_set_has_walls(w, false));
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 10.0));
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 10.0));
  for (s = 0; s < 2000; s++) {
    const mss_result r = mss_world_step(w, 1.0 / 60.0, 1);
    if (r != MSS_OK) {
      int32_t i;
      assert_int_equal(r, MSS_ERR_UNSTABLE);
      for (i = 0; i < 2 * mss_world_particle_count(w); i++) assert_true(isfinite(mss_world_positions(w)[i]));
      break;
    }
  }
  assert_true(s < 2000);
  mss_world_destroy(w);
}

/* Found in review: with walls the guard's floor must be below every free
 * particle, also one placed outside the box (the walls push it in: that is
 * not a runaway), and a particle at rest on the floor with no gap (radius 0,
 * epsilon 0) has a scale to compare its bounces with. */
static void energy_guard_particle_outside_or_at_rest(void** state) {
  mss_world* w = mss_test_empty(-9.8, 1);
  int s;
  (void)state;
  mss_test_particle(w, 0.0, -5.0, 0.0, 0.0, 0.01, 0);
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 10.0));
  for (s = 0; s < 60; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  assert_true(mss_world_inside_walls(w));
  mss_world_destroy(w);

  w = mss_test_empty(-9.8, 1);
  MSS_ASSERT_OK(mss_world_set_contact_epsilon(w, 0.0));
  {
    mss_particle_def p = mss_default_particle_def();
    p.radius = 0.0;
    p.y = -1.0;
    MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  }
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 10.0));
  for (s = 0; s < 600; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  mss_world_destroy(w);
}

/* Implicit Euler's solve converges or says so: a 40 x 40 cloth hanging
 * from two corners at K = 1e5, 10 frames of one sub-step (a 100 x 100 one
 * left relative residuals of 1e-5 to 1.7e-4, unreported, when the solver
 * stopped at 400 iterations). Expected: every step converged (nothing left
 * to gain in Phi beyond rounding), within the caps, the CG cap twice the
 * free particles' unknowns (the two nails not counted). */
static void implicit_solve_converges_on_a_stiff_cloth(void** state) {
  const int n = 40;
  mss_world_def def = mss_default_world_def();
  mss_world* w;
  mss_solver_info info;
  (void)state;
  def.integrator = MSS_IMPLICIT;
  def.stiffness = 1e5;
  def.has_walls = false;
  w = hanging_cloth(n, def);
  MSS_ASSERT_OK(mss_world_solver_info(w, &info));
  assert_int_equal(info.iterations, 0);
  {
    int f, most = 0, newton = 0;
    for (f = 0; f < 10; f++) {
      MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
      MSS_ASSERT_OK(mss_world_solver_info(w, &info));
      assert_true(info.converged);
      assert_true(info.iterations <= info.newton_iterations * info.max_iterations);
      assert_true(info.newton_iterations <= info.max_newton_iterations);
      if (info.iterations > most) most = info.iterations;
      if (info.newton_iterations > newton) newton = info.newton_iterations;
    }
    print_message("most CG iterations in a frame: %d, most Newton iterations: %d\n", most, newton);
  }
  assert_int_equal(info.max_iterations, 2 * 2 * (n * n - 2));
  mss_world_destroy(w);
}

/* Implicit Euler never gains energy on a stiff cloth: a 20 x 20 cloth
 * hanging from two corners, every free particle given 0.5 m/s in a random
 * direction, one step of 1/60 s at K = 1e4, 1e6 and 1e8. One linearised
 * Newton step gained 29.7 J at K = 1e6 (from -0.010 J). Expected: the
 * mechanical energy after is at most its value before (the incremental
 * potential's minimum, docs/physics.md 2.4), beyond rounding: 1e-12 of the
 * sum of the energies' sizes; the solve converged; solver_info's energy
 * change is the change measured here. */
static void implicit_euler_never_gains_energy_on_a_stiff_cloth(void** state) {
  const double stiffness[] = {1e4, 1e6, 1e8};
  size_t k;
  (void)state;
  for (k = 0; k < sizeof stiffness / sizeof stiffness[0]; k++) {
    const int n = 20;
    mss_world_def def = mss_default_world_def();
    mss_world* w;
    mss_solver_info info;
    mss_energy before, after;
    uint32_t seed = 12345u;
    double* v;
    int32_t i;
    def.integrator = MSS_IMPLICIT;
    def.stiffness = stiffness[k];
    def.has_walls = false;
    w = hanging_cloth(n, def);
    v = mss_world_velocities(w);
    for (i = 0; i < n * n; i++) {
      double angle;
      seed = seed * 1664525u + 1013904223u; /* Numerical Recipes' LCG */
      angle = 6.283185307179586 * (seed >> 8) / 16777216.0;
      if (mss_world_nailed(w)[i]) continue;
      v[2 * i] = 0.5 * cos(angle);
      v[2 * i + 1] = 0.5 * sin(angle);
    }
    MSS_ASSERT_OK(mss_world_energy(w, &before));
    MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
    MSS_ASSERT_OK(mss_world_energy(w, &after));
    MSS_ASSERT_OK(mss_world_solver_info(w, &info));
    print_message("K = %g: energy %.6g J -> %.6g J, %d Newton and %d CG iterations\n", stiffness[k], before.total,
                  after.total, info.newton_iterations, info.iterations);
    assert_true(info.converged);
    if (!(after.total <= before.total + 1e-12 * (before.kinetic + fabs(before.gravity) + before.spring))) {
      fail_msg("K = %g: the step gained %g J", stiffness[k], after.total - before.total);
    }
    assert_true(fabs(info.energy_change - (after.total - before.total)) <= 1e-12 * fabs(before.gravity));
    mss_world_destroy(w);
  }
}

/* A damped scene with no drag is held to losing energy by the automatic
 * step. (a) Explicit Euler on one spring from a nail (0.01 kg, k = 10 N/m,
 * displaced 0.05 m, damping ratio 0.2, no gravity, frames of 1/60 s): a
 * stable step still gains energy in a sub-step that starts near a turning
 * point (its map's energy norm is 1 + (omega h)^2 there), and frames that
 * gained up to 14% were kept before (the 5% rule against the reference).
 * (b) The chain of the estimate's finding (10 springs of k = 50 N/m, 0.01
 * kg, rest 0.1 m, from a nail, in a 5 m box) with gravity at damping ratio 2,
 * frames of 1/20 s, under semi-implicit Euler, Verlet and RK4: a kept frame
 * gained 0.046 J before. Expected for every kept frame: the energy above the
 * floor after is at most its value before plus the rule's rounding,
 * 1e-12 (before + reference) (asserted with 2e-12 (before + first), the
 * reference being the first frame's energy: no edit comes between), and
 * auto_info says the frame was held to that (held_to_loss). (a) must rerun
 * some frames (retries > 0). */
static double available_energy(const mss_world* w) {
  mss_energy e;
  mss_world_energy(w, &e);
  return e.kinetic + e.spring + e.gravity;
}

static void automatic_step_keeps_a_damped_scene_losing_energy(void** state) {
  const mss_integrator chain_integrators[] = {MSS_SEMI_IMPLICIT, MSS_VERLET, MSS_RK4};
  size_t k;
  (void)state;
  for (k = 0; k <= sizeof chain_integrators / sizeof chain_integrators[0]; k++) {
    const int single = k == 0;
    mss_world* w;
    mss_auto_info info;
    double first = 0.0, dt = single ? 1.0 / 60.0 : 1.0 / 20.0;
    int f, retries = 0;
    if (single) {
      w = nail_spring(0.01, 10.0, 0.2, MSS_EULER);
    } else {
      mss_world_def d = mss_default_world_def();
      int32_t i;
      d.walls = (mss_walls){-2.5, -2.5, 2.5, 2.5};
      d.integrator = chain_integrators[k - 1];
      d.point_damping = 2.0 * 2.0 * sqrt(50.0 * 0.01);
      MSS_ASSERT_OK(mss_world_create(&d, &w));
      for (i = 0; i <= 10; i++) mss_test_particle(w, -1.0 + 0.1 * i, 1.5, 0.0, 0.0, 0.01, i == 0);
      for (i = 0; i < 10; i++) mss_test_spring(w, i, i + 1, 50.0);
    }
    for (f = 0; f < 200; f++) {
      const double before = available_energy(w);
      int32_t used = 0;
      if (f == 0) first = before;
      MSS_ASSERT_OK(mss_world_step_auto(w, dt, 0.9, 1000, &used));
      MSS_ASSERT_OK(mss_world_auto_info(w, &info));
      assert_true(info.held_to_loss);
      if (!(available_energy(w) <= before + 2e-12 * (fabs(before) + first))) {
        fail_msg("case %d frame %d: energy %.17g J after %.17g J", (int)k, f, available_energy(w), before);
      }
      retries += info.retries;
    }
    if (single) assert_true(retries > 0);
    mss_world_destroy(w);
  }
}

/* Automatic sub-steps never heat a scene silently: the default scene at
 * frames of 1/40 s chose 1 or 2 sub-steps from the estimate at each frame's
 * start, and over 800 frames its energy climbed from 0.235 J to 27.95 J with
 * no error (springs compressed within a frame). The energy cannot rise (no
 * damping; the walls' restitution 0.75 only takes energy), so its maximum
 * may pass its start only by the integrator's error; asserted below 2 x the
 * start, which a frame that heats the scene would pass, and checked for
 * every integrator the estimate limits. */
static void automatic_substeps_never_heat_the_default_scene(void** state) {
  const mss_integrator integrators[] = {MSS_SEMI_IMPLICIT, MSS_VERLET, MSS_RK4};
  size_t k;
  (void)state;
  for (k = 0; k < sizeof integrators / sizeof integrators[0]; k++) {
    mss_world* w = mss_test_default_scene();
    mss_energy e;
    double e0, emax;
    int f;
    MSS_ASSERT_OK(mss_world_set_integrator(w, integrators[k]));
    mss_world_energy(w, &e);
    e0 = emax = e.total;
    int retries = 0;
    for (f = 0; f < 800; f++) {
      mss_auto_info info;
      int32_t used = 0;
      MSS_ASSERT_OK(mss_world_step_auto(w, 1.0 / 40.0, 0.9, 1000, &used));
      mss_world_energy(w, &e);
      emax = e.total > emax ? e.total : emax;
      /* the report: each rerun doubles the estimate's count, and the frame used what it says */
      MSS_ASSERT_OK(mss_world_auto_info(w, &info));
      assert_int_equal(info.substeps, used);
      if (info.reestimates == 0) {
        assert_int_equal(info.substeps, info.estimated << info.retries);
      } else {
        assert_true(info.substeps > info.estimated);
      }
      /* a kept frame ends where its sub-step is stable (the estimate at its end) */
      assert_true(1.0 / 40.0 / info.substeps <= 0.9 * mss_world_max_stable_dt(w) * (1.0 + 1e-12) ||
                  info.substeps == 1000);
      retries += info.retries + info.reestimates;
    }
    if (!(emax < 2.0 * e0)) fail_msg("integrator %d: energy rose from %g J to %g J", (int)integrators[k], e0, emax);
    /* the estimate alone is what heated this scene before (semi-implicit and Verlet): the
     * checks must have rerun some frames there (measured: 7 and 9, counting both kinds of
     * rerun; RK4 none) */
    if (integrators[k] != MSS_RK4) assert_true(retries > 0);
    mss_world_destroy(w);
  }
}

/* Issue 29: a blow-up must not run on silently. The specification's K = 10
 * at one sub-step of a 60 Hz frame (the default scene, which runs away:
 * docs/physics.md, the stability map) with nothing set but K. Expected: the
 * guard is on in a new world (MSS_ENERGY_GUARD_DEFAULT_ON), so a step
 * returns UNSTABLE within 600 frames while every position is finite, the
 * state is the frame's before (bit for bit), and the message names the
 * energy ratio over the factor 10, the sub-step 1/60 s, the largest stable
 * sub-step (mss_world_max_stable_dt at that state) and the cure: the
 * automatic step or at least twice the sub-steps. Before the change the
 * guard was off and the run went on to a non-finite state. */
static void energy_guard_on_by_default_names_ratio_step_and_cure(void** state) {
  mss_world* w = mss_test_default_scene();
  double before[64];
  int s;
  mss_result r = MSS_OK;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 10.0));
  for (s = 0; s < 600 && r == MSS_OK; s++) {
    memcpy(before, mss_world_positions(w), 2 * (size_t)mss_world_particle_count(w) * sizeof(double));
    r = mss_world_step(w, 1.0 / 60.0, 1);
  }
  assert_int_equal(r, MSS_ERR_UNSTABLE);
  assert_memory_equal(mss_world_positions(w), before, 2 * (size_t)mss_world_particle_count(w) * sizeof(double));
  assert_non_null(strstr(mss_world_last_error(w), "dt 0.016666666666666666 in 1 sub-steps: the energy guard"));
  assert_non_null(strstr(mss_world_last_error(w), "times its reference, over the factor 10;"));
  assert_non_null(strstr(mss_world_last_error(w), "the sub-step is 0.016666666666666666 s, the largest stable sub-step "));
  {
    const char* at = strstr(mss_world_last_error(w), "the largest stable sub-step ");
    assert_non_null(at);
    assert_true(strtod(at + strlen("the largest stable sub-step "), NULL) == mss_world_max_stable_dt(w));
  }
  assert_non_null(strstr(mss_world_last_error(w), "use mss_world_step_auto (Python: substeps='auto') or at least "));
  mss_world_destroy(w);
}

/* Found by tests/fuzz/fuzz_api: under RK4 a scene whose spectrum bound is
 * infinite in both omega^2 and gamma (K = 1e306 over a rest length of 0.1 m
 * gives k = 1e307, over 0.01 kg an infinite row sum; c_s = 1e308 an infinite
 * gamma) made the damping ratio gamma / (2 omega) = inf / inf = NaN, whose
 * conversion to the table's index was undefined: the Release build read the
 * table at INT_MIN and crashed. Expected: mss_world_max_stable_dt returns 0
 * (the RK4 limit ray / omega with omega infinite), and so does it for the
 * same scene's other integrators, whose limits divide by the same
 * infinities. */
static void max_stable_dt_of_an_infinite_spectrum_is_zero(void** state) {
  static const mss_integrator integrators[] = {MSS_RK4, MSS_SEMI_IMPLICIT, MSS_EULER, MSS_VERLET};
  size_t i;
  (void)state;
  for (i = 0; i < sizeof integrators / sizeof integrators[0]; i++) {
    mss_world_def d = mss_default_world_def();
    mss_world* w = NULL;
    d.integrator = integrators[i];
    d.stiffness = 1e306;
    d.spring_damping = 1e308;
    MSS_ASSERT_OK(mss_world_create(&d, &w));
    assert_int_equal(mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 0.01, 0), 0);
    assert_int_equal(mss_test_particle(w, 0.1, 0.0, 0.0, 0.0, 0.01, 0), 1);
    assert_int_equal(mss_test_spring(w, 0, 1, -1.0), 0); /* derived: k = K / l */
    assert_true(mss_world_max_stable_dt(w) == 0.0);
    mss_world_destroy(w);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(semi_implicit_limit_matches_formula),
    cmocka_unit_test(verlet_limit_matches_its_stability_region),
    cmocka_unit_test(rk4_limit_is_its_stability_region),
    cmocka_unit_test(implicit_solve_converges_on_a_stiff_cloth),
    cmocka_unit_test(automatic_step_keeps_a_damped_scene_losing_energy),
    cmocka_unit_test(automatic_substeps_never_heat_the_default_scene),
    cmocka_unit_test(default_scene_K10_substeps_predicted_and_measured),
    cmocka_unit_test(stiffness_ratio_ten_thousand),
    cmocka_unit_test(mass_ratio_one_to_thousand),
    cmocka_unit_test(coincident_particles_and_zero_length_springs),
    cmocka_unit_test(million_steps_no_energy_drift),
    cmocka_unit_test(implicit_euler_at_omega_h_100),
    cmocka_unit_test(implicit_euler_solves_backward_euler),
    cmocka_unit_test(implicit_euler_never_gains_energy_on_a_stiff_cloth),
    cmocka_unit_test(verlet_period_error_is_second_order),
    cmocka_unit_test(cloth_100_dropped_stays_finite_and_inside),
    cmocka_unit_test(energy_guard_without_walls),
    cmocka_unit_test(energy_guard_particle_outside_or_at_rest),
    cmocka_unit_test(energy_guard_on_by_default_names_ratio_step_and_cure),
    cmocka_unit_test(max_stable_dt_of_an_infinite_spectrum_is_zero),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* SPDX-License-Identifier: MIT */
/* Physics of the core against closed forms. Each test names the formula it
 * checks and where it comes from (docs/physics.md). */
#include <stdlib.h>
#include "support.h"

/* Semi-implicit Euler free fall from rest: v_n = -g h n and
 * y_n = y0 - g h^2 n (n + 1) / 2 (the sum of the new velocities). */
static void free_fall_semi_implicit_closed_form(void** state) {
  mss_world* w = mss_test_empty(-9.8, 0);
  const double h = 0.01, y0 = 2.0;
  int n;
  (void)state;
  mss_test_particle(w, 0.0, y0, 0.0, 0.0, 1.0, 0);
  for (n = 1; n <= 500; n++) {
    MSS_ASSERT_OK(mss_world_step(w, h, 1));
    assert_close(mss_world_positions(w)[1], y0 - 9.8 * h * h * n * (n + 1) / 2.0, 1e-12);
    assert_close(mss_world_velocities(w)[1], -9.8 * h * n, 1e-12);
  }
  mss_world_destroy(w);
}

/* Explicit Euler free fall: the position uses the old velocity, so
 * y_n = y0 - g h^2 n (n - 1) / 2. Sub-steps: 5 frames of 4 sub-steps equal
 * 20 steps of h / 4. */
static void free_fall_euler_closed_form(void** state) {
  mss_world* w = mss_test_empty(-9.8, 0);
  const double h = 0.01, y0 = 2.0;
  int n;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_integrator(w, MSS_EULER));
  mss_test_particle(w, 0.0, y0, 0.0, 0.0, 1.0, 0);
  for (n = 1; n <= 500; n++) {
    MSS_ASSERT_OK(mss_world_step(w, h, 1));
    assert_close(mss_world_positions(w)[1], y0 - 9.8 * h * h * n * (n - 1) / 2.0, 1e-12);
  }
  mss_world_destroy(w);
  w = mss_test_empty(-9.8, 0);
  MSS_ASSERT_OK(mss_world_set_integrator(w, MSS_EULER));
  mss_test_particle(w, 0.0, y0, 0.0, 0.0, 1.0, 0);
  for (n = 1; n <= 5; n++) MSS_ASSERT_OK(mss_world_step(w, 4 * h, 4));
  assert_close(mss_world_positions(w)[1], y0 - 9.8 * h * h * 20 * 19 / 2.0, 1e-12);
  mss_world_destroy(w);
}

/* A mass on a horizontal spring from a nail (no gravity): returns the mean
 * period measured from upward zero crossings of the displacement, over
 * `periods` periods. */
static double measured_period(mss_integrator integrator, double m, double k, double h, int periods) {
  const double rest = 1.0;
  mss_world* w = mss_test_nail_spring(m, k, 0.1);
  double prev, t = 0.0, first = -1.0, last = -1.0;
  int crossings = 0;
  mss_world_set_integrator(w, integrator);
  prev = mss_world_positions(w)[2] - rest;
  while (crossings <= periods) {
    double cur;
    if (mss_world_step(w, h, 1) != MSS_OK) break;
    t += h;
    cur = mss_world_positions(w)[2] - rest;
    if (prev < 0.0 && cur >= 0.0) {
      const double tc = t - h + h * (-prev) / (cur - prev);
      if (first < 0.0) first = tc;
      last = tc;
      crossings++;
    }
    prev = cur;
  }
  mss_world_destroy(w);
  return (last - first) / (crossings - 1);
}

/* Period of an undamped spring: 2 pi sqrt(m / k). Semi-implicit Euler's
 * numerical frequency is omega_h = (2 / h) asin(omega h / 2), so its period
 * is 2 pi / omega_h exactly (up to the zero-crossing interpolation, O(h^2)),
 * and 2 pi sqrt(m / k) within the phase error (omega h)^2 / 24. */
static void spring_period_semi_implicit(void** state) {
  const double m = 0.01, k = 10.0, omega = sqrt(k / m), h = 0.05 / omega;
  const double T = measured_period(MSS_SEMI_IMPLICIT, m, k, h, 50);
  const double T_h = 2.0 * M_PI / ((2.0 / h) * asin(omega * h / 2.0));
  (void)state;
  assert_close(T, T_h, 1e-4 * T_h);
  assert_close(T, 2.0 * M_PI / omega, (omega * h) * (omega * h) / 24.0 * T + 1e-4 * T);
}

/* Velocity Verlet and RK4 also keep the period within their phase errors
 * ((omega h)^2 / 24 for Verlet, O((omega h)^4) for RK4). */
static void spring_period_higher_integrators(void** state) {
  const double m = 0.01, k = 10.0, omega = sqrt(k / m), h = 0.05 / omega;
  const double T0 = 2.0 * M_PI / omega;
  (void)state;
  assert_close(measured_period(MSS_VERLET, m, k, h, 20), T0, 2e-4 * T0);
  assert_close(measured_period(MSS_RK4, m, k, h, 20), T0, 2e-4 * T0);
}

/* Static stretch under gravity: a mass hanging from a nail on a spring of
 * stiffness k settles at l + m g / k below it (point damping to settle). */
static void static_stretch_under_gravity(void** state) {
  mss_world* w = mss_test_empty(-9.8, 0);
  const double m = 0.05, k = 20.0, rest = 0.3;
  int i;
  (void)state;
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 1);
  mss_test_particle(w, 0.0, -rest, 0.0, 0.0, m, 0);
  mss_test_spring(w, 0, 1, k);
  MSS_ASSERT_OK(mss_world_set_point_damping(w, 0.5));
  for (i = 0; i < 6000; i++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 4));
  assert_close(mss_world_positions(w)[3], -(rest + m * 9.8 / k), 1e-9);
  mss_world_destroy(w);
}

/* The model spring for the energy tests: mass m on spring k from a nail, 1D
 * along x, displaced by x0. Energy 1/2 m v^2 + 1/2 k x^2. The energy guard
 * is off: the tests measure the integrator's own energy growth. */
static mss_world* model_spring(mss_integrator integrator, double m, double k, double x0) {
  mss_world* w = mss_test_nail_spring(m, k, x0);
  mss_world_set_integrator(w, integrator);
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, false, MSS_ENERGY_GUARD_DEFAULT_FACTOR));
  return w;
}

static double model_energy(mss_world* w) {
  mss_energy e;
  mss_world_energy(w, &e);
  return e.total;
}

/* Explicit Euler on an undamped spring multiplies the energy by exactly
 * (1 + (omega h)^2) every step (the amplification matrix's determinant). */
static void euler_energy_grows_by_one_plus_a_squared(void** state) {
  const double m = 0.01, k = 10.0, omega = sqrt(k / m);
  const double a = 0.3, h = a / omega;
  mss_world* w = model_spring(MSS_EULER, m, k, 0.05);
  double e = model_energy(w);
  int i;
  (void)state;
  for (i = 0; i < 20; i++) {
    double e1;
    MSS_ASSERT_OK(mss_world_step(w, h, 1));
    e1 = model_energy(w);
    assert_close(e1 / e, 1.0 + a * a, 1e-9);
    e = e1;
  }
  mss_world_destroy(w);
}

/* Semi-implicit Euler conserves v^2 + omega^2 x^2 - h omega^2 x v exactly,
 * so for omega h < 2 the energy stays within (1 + a/2) / (1 - a/2) of its
 * start forever; above 2 it grows without bound. */
static void semi_implicit_bounded_below_two_unbounded_above(void** state) {
  const double m = 0.01, k = 10.0, omega = sqrt(k / m);
  const double below = 1.9, above = 2.05;
  mss_world* w = model_spring(MSS_SEMI_IMPLICIT, m, k, 0.05);
  const double e0 = model_energy(w);
  double emax = e0, inv0;
  int i;
  (void)state;
  {
    const double x = mss_world_positions(w)[2] - 1.0, v = mss_world_velocities(w)[2], h = below / omega;
    inv0 = v * v + omega * omega * x * x - h * omega * omega * x * v;
  }
  for (i = 0; i < 100000; i++) {
    const double h = below / omega;
    double x, v, e;
    MSS_ASSERT_OK(mss_world_step(w, h, 1));
    x = mss_world_positions(w)[2] - 1.0;
    v = mss_world_velocities(w)[2];
    assert_close(v * v + omega * omega * x * x - h * omega * omega * x * v, inv0, 1e-9 * inv0);
    e = model_energy(w);
    if (e > emax) emax = e;
  }
  assert_true(emax <= e0 * (1.0 + below / 2.0) / (1.0 - below / 2.0));
  mss_world_destroy(w);

  w = model_spring(MSS_SEMI_IMPLICIT, m, k, 0.05);
  for (i = 0; i < 400; i++) MSS_ASSERT_OK(mss_world_step(w, above / omega, 1));
  assert_true(model_energy(w) > 1e6 * e0);
  mss_world_destroy(w);
}

/* Bottom particle of the default scene: its x range and the range of the
 * chain's total length over the last `window` frames of `frames`. */
static void chain_motion(double c_p, double c_s, int frames, int window, double* swing, double* stretch) {
  mss_world* w = mss_test_default_scene();
  double xmin = INFINITY, xmax = -INFINITY, lmin = INFINITY, lmax = -INFINITY;
  int f;
  mss_world_set_point_damping(w, c_p);
  mss_world_set_spring_damping(w, c_s);
  for (f = 0; f < frames; f++) {
    const double* x;
    double len = 0.0;
    int32_t j;
    assert_int_equal(mss_world_step(w, 1.0 / 60.0, 1), MSS_OK);
    if (f < frames - window) continue;
    x = mss_world_positions(w);
    for (j = 0; j + 1 < MSS_TEST_CHAIN; j++) {
      len += hypot(x[2 * j + 2] - x[2 * j], x[2 * j + 3] - x[2 * j + 1]);
    }
    if (x[2 * (MSS_TEST_CHAIN - 1)] < xmin) xmin = x[2 * (MSS_TEST_CHAIN - 1)];
    if (x[2 * (MSS_TEST_CHAIN - 1)] > xmax) xmax = x[2 * (MSS_TEST_CHAIN - 1)];
    if (len < lmin) lmin = len;
    if (len > lmax) lmax = len;
  }
  *swing = xmax - xmin;
  *stretch = lmax - lmin;
  mss_world_destroy(w);
}

/* Specification items 5 and 6 at the course's values (K = 1, c = 0.01).
 * Point damping -c_p v decays every motion at rate c_p / m = 1 /s, so after
 * 30 s (e^-30) the chain hangs still: swing and stretch below 1 mm.
 * Spring damping acts only along the springs: the stretching oscillation dies
 * (below a fifth of the undamped one) while the swing goes on (over 10 cm). */
static void point_damping_stops_all_spring_damping_only_stretch(void** state) {
  double swing0, stretch0, swing_p, stretch_p, swing_s, stretch_s;
  (void)state;
  chain_motion(0.0, 0.0, 1800, 120, &swing0, &stretch0);
  chain_motion(0.01, 0.0, 1800, 120, &swing_p, &stretch_p);
  chain_motion(0.0, 0.01, 1800, 120, &swing_s, &stretch_s);
  assert_true(swing0 > 0.1);
  assert_true(swing_p < 1e-3);
  assert_true(stretch_p < 1e-3);
  assert_true(swing_s > 0.1);
  assert_true(stretch_s < 0.2 * stretch0);
}

/* Wall contact: moving into the floor at speed u, the particle leaves it at
 * restitution * u, its tangent velocity untouched (no gravity, one step). */
static void wall_rebound_is_restitution_times_impact(void** state) {
  mss_world* w = mss_test_empty(0.0, 1);
  (void)state;
  MSS_ASSERT_OK(mss_world_set_restitution(w, 0.6));
  mss_test_particle(w, 0.0, -0.97, 0.3, -2.0, 1.0, 0);
  MSS_ASSERT_OK(mss_world_step(w, 0.05, 1));
  assert_close(mss_world_velocities(w)[1], 0.6 * 2.0, 1e-15);
  assert_close(mss_world_velocities(w)[0], 0.3, 1e-15);
  assert_close(mss_world_positions(w)[1], -1.0 + 0.02 + 1e-6, 1e-15);
  mss_world_destroy(w);
}

/* The world's wall contact rule (the wall_contact row). */
static void set_wall_contact(mss_world* w, mss_wall_contact mode) {
  mss_world_def d;
  MSS_ASSERT_OK(mss_world_get_def(w, &d));
  d.wall_contact = mode;
  MSS_ASSERT_OK(mss_world_set_def(w, &d));
}

/* A particle fired at any speed (up to 1e7 m/s, crossing the box many times
 * per sub-step) never ends a step outside the box, with either wall
 * contact (exact: up to 64 impacts are followed within a sub-step, then the
 * clamp rule), for every integrator. */
static void fast_particles_never_leave_the_box(void** state) {
  int mode, integ;
  (void)state;
  for (mode = 0; mode < MSS_WALL_CONTACT_COUNT_; mode++) {
    for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
      mss_world* w = mss_test_empty(-9.8, 1);
      unsigned seed = 12345u;
      int i, s;
      set_wall_contact(w, (mss_wall_contact)mode);
      MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integ));
      for (i = 0; i < 500; i++) {
        double speed = pow(10.0, (i % 8)), ang;
        seed = seed * 1103515245u + 12345u;
        ang = (seed >> 8) * (2.0 * M_PI / 16777216.0);
        mss_test_particle(w, 0.0, 0.0, speed * cos(ang), speed * sin(ang), 0.01, 0);
      }
      for (s = 0; s < 200; s++) {
        MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
        if (!mss_world_inside_walls(w)) fail_msg("wall_contact %d, integrator %d: outside at step %d", mode, integ, s);
      }
      mss_world_destroy(w);
    }
  }
}

/* The step's integration takes particles four at a time in SIMD registers
 * (step.c), where a nailed particle's clearance to the walls is left out:
 * a nailed particle must not hide a free one of its group from the wall
 * rule. Eight particles, every pattern of nailed and free among them; the
 * free ones fired at the floor at 5 m/s from 0.01 m above their contact
 * line, so they cross it within the first step. Expected: every particle
 * inside the box after every step (the clamp rule's promise), with both
 * wall rules. */
static void a_nailed_particle_never_hides_a_free_one_from_the_walls(void** state) {
  int mode, pattern;
  (void)state;
  for (mode = 0; mode < MSS_WALL_CONTACT_COUNT_; mode++) {
    for (pattern = 1; pattern < 255; pattern++) {
      mss_world* w = mss_test_empty(-9.8, 1);
      int i, s;
      set_wall_contact(w, (mss_wall_contact)mode);
      for (i = 0; i < 8; i++) {
        const int nailed = (pattern >> i) & 1;
        mss_test_particle(w, -0.8 + 0.2 * i, nailed ? 0.0 : -1.0 + 0.02 + 0.01, 0.0, nailed ? 0.0 : -5.0, 0.01, nailed);
      }
      for (s = 0; s < 3; s++) {
        MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
        if (!mss_world_inside_walls(w)) {
          fail_msg("wall_contact %d, nailed pattern %#x: outside at step %d", mode, pattern, s);
        }
      }
      mss_world_destroy(w);
    }
  }
}

/* Exact wall contact: a lone particle (radius 0.02 m, eps 1e-6 m) dropped
 * from rest at y = 0.5 m onto the floor of the default box under g = 9.8,
 * e = 0.75. Its contact line is y_c = -1 + r + eps, the drop H = 0.5 - y_c,
 * the impact at T1 = sqrt(2 H / g) at speed v1 = sqrt(2 g H). After it, the
 * closed form is y = y_c + e v1 s - g s^2 / 2, v = e v1 - g s (s = t - T1),
 * up to the second impact, and the rebound's apex y + v^2 / (2 g) - y_c is
 * e^2 H. Velocity Verlet and RK4 are exact on free flight and the contact
 * finds T1 inside the sub-step, so every step after the bounce matches the
 * closed form to rounding: 1e-12 m and m/s (measured below 2e-13), the apex
 * to 1e-12 relative; at h = 1/100 and 1/400 s, neither a divisor of T1. The
 * clamp rule, at the same steps, misses the apex by 0.9% to 4% (first order). */
static void exact_contact_bounces_to_e_squared_H(void** state) {
  const mss_integrator integs[] = {MSS_VERLET, MSS_RK4};
  const double hs[] = {1.0 / 100.0, 1.0 / 400.0};
  const double g = 9.8, e = 0.75, yc = -1.0 + 0.02 + 1e-6, H = 0.5 - yc;
  const double v1 = sqrt(2.0 * g * H), T1 = sqrt(2.0 * H / g), T2 = T1 + 2.0 * e * v1 / g;
  int i, k;
  (void)state;
  for (i = 0; i < 2; i++) {
    for (k = 0; k < 2; k++) {
      const double h = hs[k];
      mss_world* w = mss_test_empty(-g, 1);
      int n, checked = 0;
      set_wall_contact(w, MSS_WALL_EXACT);
      MSS_ASSERT_OK(mss_world_set_integrator(w, integs[i]));
      MSS_ASSERT_OK(mss_world_set_restitution(w, e));
      mss_test_particle(w, 0.0, 0.5, 0.0, 0.0, 0.01, 0);
      for (n = 1; n * h < T2 - h; n++) {
        const double t = n * h;
        double y, v;
        MSS_ASSERT_OK(mss_world_step(w, h, 1));
        y = mss_world_positions(w)[1];
        v = mss_world_velocities(w)[1];
        if (t <= T1) continue;
        assert_close(y, yc + e * v1 * (t - T1) - 0.5 * g * (t - T1) * (t - T1), 1e-12);
        assert_close(v, e * v1 - g * (t - T1), 1e-12);
        assert_close((y + v * v / (2.0 * g) - yc) / (e * e * H), 1.0, 1e-12);
        checked++;
      }
      assert_true(checked > 50);
      mss_world_destroy(w);
    }
  }
}

/* Exact wall contact in a corner: with no gravity a particle at (0.9, 0.95)
 * moving at (2, 1) m/s toward the corner (1, 1) of the box reaches x's
 * contact line at tx = (1 - gap - 0.9) / 2 and y's at ty = (1 - gap - 0.95)
 * / 1 (gap = r + eps), both within one sub-step of 0.1 s, and each axis
 * reflects at its own time: x = xc - e 2 (h - tx), vx = -2 e, likewise for
 * y; to 1e-15, for every integrator (the flight is uniform). */
static void exact_contact_hits_two_walls_in_one_substep(void** state) {
  const double e = 0.5, h = 0.1, gap = 0.02 + 1e-6, xc = 1.0 - gap, tx = (xc - 0.9) / 2.0, ty = (xc - 0.95) / 1.0;
  int integ;
  (void)state;
  assert_true(tx < h && ty < h && tx != ty);
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    mss_world* w = mss_test_empty(0.0, 1);
    set_wall_contact(w, MSS_WALL_EXACT);
    MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integ));
    MSS_ASSERT_OK(mss_world_set_restitution(w, e));
    mss_test_particle(w, 0.9, 0.95, 2.0, 1.0, 0.01, 0);
    MSS_ASSERT_OK(mss_world_step(w, h, 1));
    assert_close(mss_world_positions(w)[0], xc - e * 2.0 * (h - tx), 1e-14);
    assert_close(mss_world_positions(w)[1], xc - e * 1.0 * (h - ty), 1e-14);
    assert_close(mss_world_velocities(w)[0], -2.0 * e, 1e-14);
    assert_close(mss_world_velocities(w)[1], -1.0 * e, 1e-14);
    mss_world_destroy(w);
  }
}

/* A particle resting on the floor stays on it: y stays at ymin + r + eps
 * within rounding, never below ymin + r; with either wall contact. */
static void resting_particle_stays_on_floor(void** state) {
  int mode;
  (void)state;
  for (mode = 0; mode < MSS_WALL_CONTACT_COUNT_; mode++) {
    mss_world* w = mss_test_empty(-9.8, 1);
    int s;
    set_wall_contact(w, (mss_wall_contact)mode);
    mss_test_particle(w, 0.3, -1.0 + 0.02 + 1e-6, 0.0, 0.0, 0.01, 0);
    for (s = 0; s < 10000; s++) {
      MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
      assert_true(mss_world_positions(w)[1] >= -1.0 + 0.02);
    }
    assert_close(mss_world_positions(w)[1], -1.0 + 0.02 + 1e-6, 1e-3);
    mss_world_destroy(w);
  }
}

/* A nailed particle's position is bit-identical after 10,000 steps of the
 * swinging default scene, for every integrator (the energy guard off:
 * explicit Euler's energy grows, and the nail must hold all the same). */
static void nailed_particle_never_moves(void** state) {
  int integ;
  (void)state;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    mss_world* w = mss_test_default_scene();
    const double x0 = mss_world_positions(w)[0], y0 = mss_world_positions(w)[1];
    int s;
    MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integ));
    MSS_ASSERT_OK(mss_world_set_energy_guard(w, false, MSS_ENERGY_GUARD_DEFAULT_FACTOR));
    for (s = 0; s < 10000; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 2));
    assert_memory_equal(&mss_world_positions(w)[0], &x0, sizeof x0);
    assert_memory_equal(&mss_world_positions(w)[1], &y0, sizeof y0);
    assert_true(mss_world_velocities(w)[0] == 0.0 && mss_world_velocities(w)[1] == 0.0);
    mss_world_destroy(w);
  }
}

/* k = K / l: changing K rescales every derived spring and no explicit one. */
static void changing_K_rescales_derived_springs_only(void** state) {
  mss_world* w = mss_test_empty(0.0, 0);
  (void)state;
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 0.25, 0.0, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 0.0, 0.5, 0.0, 0.0, 1.0, 0);
  mss_test_spring(w, 0, 1, -1.0);
  mss_test_spring(w, 0, 2, 7.0);
  assert_close(mss_world_stiffnesses(w)[0], 1.0 / 0.25, 1e-15);
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 10.0));
  assert_close(mss_world_stiffnesses(w)[0], 10.0 / 0.25, 1e-14);
  assert_close(mss_world_stiffnesses(w)[1], 7.0, 0.0);
  mss_world_destroy(w);
}

/* Coulomb friction at the walls: a particle sliding on the floor at 1 m/s
 * with mu = 0.5 stops after v0^2 / (2 mu g) = 0.10204 m (g = 9.8), within
 * v0 h (the first sub-step moves before the floor brakes it: a first-order
 * lag) at h = 1/960 s, and stays stopped (vx exactly 0); with mu = 0 the
 * floor keeps the tangent speed exactly, as the specification's rule says. */
static void friction_slide(mss_wall_contact mode) {
  const double v0 = 1.0, mu = 0.5, g = 9.8, h = 1.0 / 960.0;
  mss_world* w = mss_test_empty(-g, 1);
  double x0;
  int f;
  set_wall_contact(w, mode);
  MSS_ASSERT_OK(mss_world_set_walls(w, &(mss_walls){-1.0, -1.0, 1.0, 1.0}));
  {
    mss_world_def d;
    MSS_ASSERT_OK(mss_world_get_def(w, &d));
    d.friction = mu;
    MSS_ASSERT_OK(mss_world_set_def(w, &d));
  }
  mss_test_particle(w, -0.9, -1.0 + 0.02 + 1e-6, v0, 0.0, 0.01, 0);
  x0 = mss_world_positions(w)[0];
  for (f = 0; f < 120; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 16));
  assert_close(mss_world_positions(w)[0] - x0, v0 * v0 / (2.0 * mu * g), v0 * h);
  assert_true(mss_world_velocities(w)[0] == 0.0);
  mss_world_destroy(w);
  /* no friction: the slide keeps its speed */
  w = mss_test_empty(-g, 1);
  set_wall_contact(w, mode);
  mss_test_particle(w, -0.9, -1.0 + 0.02 + 1e-6, 0.5, 0.0, 0.01, 0);
  for (f = 0; f < 60; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  assert_true(mss_world_velocities(w)[0] == 0.5);
  mss_world_destroy(w);
}

/* ... with either wall contact: the exact one brakes from the contact's
 * time (0 for a resting particle), the same Coulomb law. */
static void friction_stops_a_slide_where_coulomb_puts_it(void** state) {
  (void)state;
  friction_slide(MSS_WALL_CLAMP);
  friction_slide(MSS_WALL_EXACT);
}

/* The specification's falling item with wall friction 0.5: after the chain
 * lands it comes to rest, kinetic energy below 1e-6 J within 5 s (an impact
 * no faster than g h rests instead of bouncing, and friction stops the
 * slide); without friction the tangential motion would go on. */
/* The integrators a bounce settles under. Explicit Euler is not one: its
 * position moves with the old velocity, so every flight lands g h faster
 * than it left and the bounces settle to a hop of about e 2 g h / (1 - e)
 * instead (0.62 m/s at h = 1/60 s, e = 0.75: docs/physics.md, 3.1). */
static const mss_integrator every_integrator[] = {MSS_SEMI_IMPLICIT, MSS_VERLET, MSS_IMPLICIT, MSS_RK4};

/* The fallen default chain (its nail removed, friction 0.5, the clamp rule,
 * frames of 1/60 s, one sub-step) comes to rest within 10 s under every
 * integrator above: kinetic energy below 1e-9 J at the end (expected: 0, the rest
 * rule and friction stop every particle on the floor; RK4 kept 2.2e-4 J
 * after 30 s and Verlet a kinetic energy that is never 0 before). */
static void fallen_chain_with_friction_comes_to_rest(void** state) {
  size_t k;
  (void)state;
  for (k = 0; k < sizeof every_integrator / sizeof every_integrator[0]; k++) {
    mss_world* w = mss_test_default_scene();
    mss_energy e;
    int f;
    MSS_ASSERT_OK(mss_world_set_friction(w, 0.5));
    MSS_ASSERT_OK(mss_world_set_integrator(w, every_integrator[k]));
    MSS_ASSERT_OK(mss_world_remove_all_nails(w));
    for (f = 0; f < 600; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
    MSS_ASSERT_OK(mss_world_energy(w, &e));
    if (!(e.kinetic < 1e-9)) {
      fail_msg("%s: kinetic energy %g J after 10 s", mss_integrator_name(every_integrator[k]), e.kinetic);
    }
    mss_world_destroy(w);
  }
}

/* A particle dropped from y = -0.5 m onto the floor (walls at -1, radius
 * 0.02 m, restitution 0.75, the clamp rule, frames of 1/60 s) rests on the
 * floor after 30 s under every integrator above: on the contact line, with a
 * velocity of exactly 0 (expected: the bounces shrink by e each and end
 * below the rest threshold g h; before, RK4 still hopped 3.9 mm at 0.21 m/s,
 * the push back to the line adding m g d a bounce, and Verlet reported
 * vy = -g h / 2 for ever). */
static void dropped_particle_rests_with_zero_velocity(void** state) {
  size_t k;
  (void)state;
  for (k = 0; k < sizeof every_integrator / sizeof every_integrator[0]; k++) {
    mss_world* w = mss_test_empty(-9.8, 1);
    const double* x;
    const double* v;
    int f;
    MSS_ASSERT_OK(mss_world_set_integrator(w, every_integrator[k]));
    mss_test_particle(w, 0.3, -0.5, 0.0, 0.0, 0.01, 0);
    for (f = 0; f < 1800; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
    x = mss_world_positions(w);
    v = mss_world_velocities(w);
    if (!(v[0] == 0.0 && v[1] == 0.0 && x[1] == -1.0 + (0.02 + 1e-6))) {
      fail_msg("%s: y %.17g, v (%g, %g) after 30 s", mss_integrator_name(every_integrator[k]), x[1], v[0], v[1]);
    }
    mss_world_destroy(w);
  }
}

/* The damped model problem x'' = -omega^2 x - 2 zeta omega x' (a particle
 * of 1 kg on a spring of k = 1 N/m from a nail, omega = 1 rad/s, released
 * at rest from x0 = 0.05 m; the motion stays on the spring's axis, so the
 * forces are exactly linear), damped by point damping (c_p = 2 zeta) or by
 * spring damping (c_s = 2 zeta: on one spring from a nail the same force).
 * Returns the error hypot(dx, dv / omega) at t = 4 s after steps of h
 * against the closed form of the damped oscillator (docs/physics.md, 1.7):
 * zeta < 1: x = x0 e^(-zeta t) (cos(wd t) + zeta / wd sin(wd t)), wd =
 * sqrt(1 - zeta^2); zeta = 1: x = x0 (1 + t) e^(-t). */
static double damped_spring_error(mss_integrator integ, double zeta, int spring_damping, double h) {
  const double x0 = 0.05, t = 4.0;
  mss_world* w = mss_test_nail_spring(1.0, 1.0, x0);
  double x, v, xe, ve;
  int32_t n, steps = (int32_t)lround(t / h);
  MSS_ASSERT_OK(mss_world_set_integrator(w, integ));
  if (spring_damping) {
    MSS_ASSERT_OK(mss_world_set_spring_damping(w, 2.0 * zeta));
  } else {
    MSS_ASSERT_OK(mss_world_set_point_damping(w, 2.0 * zeta));
  }
  for (n = 0; n < steps; n++) MSS_ASSERT_OK(mss_world_step(w, h, 1));
  x = mss_world_positions(w)[2] - 1.0;
  v = mss_world_velocities(w)[2];
  if (zeta < 1.0) {
    const double wd = sqrt(1.0 - zeta * zeta), d = exp(-zeta * t);
    xe = x0 * d * (cos(wd * t) + zeta / wd * sin(wd * t));
    ve = -x0 * d * sin(wd * t) / wd;
  } else {
    xe = x0 * (1.0 + t) * exp(-t);
    ve = -x0 * t * exp(-t);
  }
  mss_world_destroy(w);
  return hypot(x - xe, v - ve);
}

/* Velocity Verlet is second order with damping too (docs/physics.md, 2.3):
 * the observed order log2(e(h) / e(h / 2)) at h = 1/64 s (omega h = 0.016)
 * is at least 1.95 for damping ratios 0.05, 0.2 and 1, point and spring
 * damping, against the closed form. (The old scheme, which evaluated the
 * damping at the half-step velocity, measured 1.00.) */
static void verlet_second_order_with_damping(void** state) {
  const double zetas[] = {0.05, 0.2, 1.0};
  const double h = 1.0 / 64.0;
  int z, kind;
  (void)state;
  for (kind = 0; kind < 2; kind++) {
    for (z = 0; z < 3; z++) {
      const double e1 = damped_spring_error(MSS_VERLET, zetas[z], kind, h);
      const double e2 = damped_spring_error(MSS_VERLET, zetas[z], kind, h / 2);
      if (!(log2(e1 / e2) >= 1.95)) {
        fail_msg("zeta %g (%s damping): errors %.3g, %.3g, order %.3f", zetas[z], kind ? "spring" : "point", e1, e2,
                 log2(e1 / e2));
      }
    }
  }
}

/* How sub-steps are grouped into calls changes nothing: 1000 calls of
 * step(1e-3, 1) and 10 of step(0.1, 100) (the same h, 0.1 / 100 == 1e-3 in
 * doubles) give bit-identical states, for every integrator, on the default
 * scene with walls undamped, with point damping alone, and with point and
 * spring damping (damping ratio about 0.2 on its springs): velocity Verlet's
 * three paths (step.c). */
static void substep_grouping_is_bit_identical(void** state) {
  int integ, damped, i;
  (void)state;
  assert_true(0.1 / 100 == 1e-3);
  for (damped = 0; damped < 3; damped++) {
    for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
      mss_world* a = mss_test_default_scene();
      mss_world* b = mss_test_default_scene();
      mss_world* ws[2];
      int k;
      ws[0] = a;
      ws[1] = b;
      for (k = 0; k < 2; k++) {
        MSS_ASSERT_OK(mss_world_set_integrator(ws[k], (mss_integrator)integ));
        MSS_ASSERT_OK(mss_world_set_point_damping(ws[k], damped ? 0.004 : 0.0));
        MSS_ASSERT_OK(mss_world_set_spring_damping(ws[k], damped == 2 ? 0.004 : 0.0));
      }
      for (i = 0; i < 1000; i++) MSS_ASSERT_OK(mss_world_step(a, 1e-3, 1));
      for (i = 0; i < 10; i++) MSS_ASSERT_OK(mss_world_step(b, 0.1, 100));
      if (mss_world_hash(a) != mss_world_hash(b)) fail_msg("integrator %d, damped %d: the states differ", integ, damped);
      mss_world_destroy(a);
      mss_world_destroy(b);
    }
  }
}

/* Free fall without walls from (0, 0) at (0.5, 1) m/s under g = 9.8 for 1 s
 * in steps of h: the error hypot(dy, dv) at t = 1 s against the parabola
 * y = t - 4.9 t^2, v = 1 - 9.8 t. */
static double free_fall_error(mss_integrator integ, double h) {
  mss_world* w = mss_test_empty(-9.8, 0);
  const int32_t steps = (int32_t)lround(1.0 / h);
  int32_t n;
  double t, y, v;
  MSS_ASSERT_OK(mss_world_set_integrator(w, integ));
  mss_test_particle(w, 0.0, 0.0, 0.5, 1.0, 0.01, 0);
  for (n = 0; n < steps; n++) MSS_ASSERT_OK(mss_world_step(w, h, 1));
  t = steps * h;
  y = mss_world_positions(w)[1];
  v = mss_world_velocities(w)[1];
  mss_world_destroy(w);
  return hypot(y - (t - 4.9 * t * t), v - (1.0 - 9.8 * t));
}

/* The observed order log2(e(h) / e(h / 2)) of every integrator, the
 * numbers docs/physics.md (2.6) quotes: on the damped spring against its
 * closed form (damped_spring_error; damping ratios 0 and 0.2, point
 * damping; h = 1/64 s, RK4 1/16 s: small enough to be in the asymptotic
 * range, large enough to stay above rounding) explicit, semi-implicit and
 * implicit Euler are within 0.05 of 1 (measured 0.988 to 1.012), Verlet of 2
 * (2.000 to 2.004), RK4 of 4 (4.000); on free fall the three Eulers
 * are first order (1.000: their error is exactly linear in h), Verlet and RK4
 * exact to rounding (below 1e-12; measured 2e-14). */
static void observed_order_of_every_integrator(void** state) {
  const double expect[MSS_INTEGRATOR_COUNT_] = {1.0, 1.0, 2.0, 1.0, 4.0};
  const double zetas[] = {0.0, 0.2};
  int integ, z;
  (void)state;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    const double h = integ == MSS_RK4 ? 1.0 / 16.0 : 1.0 / 64.0;
    for (z = 0; z < 2; z++) {
      const double e1 = damped_spring_error((mss_integrator)integ, zetas[z], 0, h);
      const double e2 = damped_spring_error((mss_integrator)integ, zetas[z], 0, h / 2);
      if (!(fabs(log2(e1 / e2) - expect[integ]) <= 0.05)) {
        fail_msg("integrator %d, zeta %g: order %.3f, expected %g", integ, zetas[z], log2(e1 / e2), expect[integ]);
      }
    }
    if (integ == MSS_VERLET || integ == MSS_RK4) {
      assert_true(free_fall_error((mss_integrator)integ, 1.0 / 64.0) < 1e-12);
      assert_true(free_fall_error((mss_integrator)integ, 1.0 / 128.0) < 1e-12);
    } else {
      const double e1 = free_fall_error((mss_integrator)integ, 1.0 / 64.0);
      const double e2 = free_fall_error((mss_integrator)integ, 1.0 / 128.0);
      assert_close(log2(e1 / e2), 1.0, 0.01);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(friction_stops_a_slide_where_coulomb_puts_it),
    cmocka_unit_test(fallen_chain_with_friction_comes_to_rest),
    cmocka_unit_test(dropped_particle_rests_with_zero_velocity),
    cmocka_unit_test(free_fall_semi_implicit_closed_form),
    cmocka_unit_test(free_fall_euler_closed_form),
    cmocka_unit_test(spring_period_semi_implicit),
    cmocka_unit_test(spring_period_higher_integrators),
    cmocka_unit_test(static_stretch_under_gravity),
    cmocka_unit_test(euler_energy_grows_by_one_plus_a_squared),
    cmocka_unit_test(semi_implicit_bounded_below_two_unbounded_above),
    cmocka_unit_test(point_damping_stops_all_spring_damping_only_stretch),
    cmocka_unit_test(wall_rebound_is_restitution_times_impact),
    cmocka_unit_test(fast_particles_never_leave_the_box),
    cmocka_unit_test(resting_particle_stays_on_floor),
    cmocka_unit_test(nailed_particle_never_moves),
    cmocka_unit_test(changing_K_rescales_derived_springs_only),
    cmocka_unit_test(verlet_second_order_with_damping),
    cmocka_unit_test(substep_grouping_is_bit_identical),
    cmocka_unit_test(a_nailed_particle_never_hides_a_free_one_from_the_walls),
    cmocka_unit_test(exact_contact_bounces_to_e_squared_H),
    cmocka_unit_test(observed_order_of_every_integrator),
    cmocka_unit_test(exact_contact_hits_two_walls_in_one_substep),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

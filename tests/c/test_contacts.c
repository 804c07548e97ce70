/* SPDX-License-Identifier: MIT */
/* Contacts: particle pairs (collisions on) and static obstacles. Each test
 * names what it checks and where its expected value comes from: the laws of
 * an impact (momentum and the restitution), the sliding block's formula, the
 * geometry of the contact, and the API's promise that a refused call
 * changes nothing. */
#include <stdlib.h>
#include <string.h>
#include "cloth.h"
#include "obstacle_field.h"
#include "support.h"

#define DT (1.0 / 60.0)
#define R 0.02
#define M 0.01

static mss_world* contact_world(double gy, int walls, int collisions) {
  mss_world* w = mss_test_empty(gy, walls);
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_set_collisions(w, collisions != 0));
  return w;
}

/* Newton's cradle: five equal discs in a row, touching, no gravity, e = 1;
 * the first comes in at 1 m/s. For equal masses an elastic impact swaps the
 * velocities (momentum and energy: v' = v (1 - e) / 2 and v (1 + e) / 2), so
 * the impact passes down the row: the last leaves at 1 m/s and the others
 * stand still, with every integrator (no force acts but the contacts). */
static void newtons_cradle(void** state) {
  int integrator;
  (void)state;
  for (integrator = 0; integrator < MSS_INTEGRATOR_COUNT_; integrator++) {
    mss_world* w = contact_world(0.0, 0, 1);
    const double* v;
    int i;
    MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integrator));
    MSS_ASSERT_OK(mss_world_set_restitution(w, 1.0));
    assert_int_equal(mss_test_particle(w, -0.2, 0.0, 1.0, 0.0, M, 0), 0);
    for (i = 1; i < 5; i++) assert_int_equal(mss_test_particle(w, 2.0 * R * (i - 1), 0.0, 0.0, 0.0, M, 0), i);
    for (i = 0; i < 60; i++) MSS_ASSERT_OK(mss_world_step(w, DT, 10));
    v = mss_world_velocities_const(w);
    for (i = 0; i < 4; i++) {
      assert_close(v[2 * i], 0.0, 1e-12);
      assert_close(v[2 * i + 1], 0.0, 1e-12);
    }
    assert_close(v[8], 1.0, 1e-12);
    assert_close(v[9], 0.0, 1e-12);
    mss_world_destroy(w);
  }
}

/* A head-on impact of unequal masses, e = 0.75: after it the relative speed
 * is e times the approach, and the momentum is kept:
 * v1' = (m1 v1 + m2 v2 - m2 e (v1 - v2)) / (m1 + m2), the same for v2. */
static void impact_keeps_momentum_and_restitution(void** state) {
  mss_world* w = contact_world(0.0, 0, 1);
  const double m1 = 0.01, m2 = 0.03, v1 = 2.0, v2 = -1.0, e = 0.75;
  const double* v;
  (void)state;
  mss_test_particle(w, -0.1, 0.0, v1, 0.0, m1, 0);
  mss_test_particle(w, 0.1, 0.0, v2, 0.0, m2, 0);
  MSS_ASSERT_OK(mss_world_set_restitution(w, e));
  {
    int f;
    for (f = 0; f < 30; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 8));
  }
  v = mss_world_velocities_const(w);
  assert_close(v[0], (m1 * v1 + m2 * v2 - m2 * e * (v1 - v2)) / (m1 + m2), 1e-12);
  assert_close(v[2], (m1 * v1 + m2 * v2 + m1 * e * (v1 - v2)) / (m1 + m2), 1e-12);
  mss_world_destroy(w);
}

/* A nailed particle is a fixed disc: one thrown at it at 1 m/s comes back
 * at e times that, and the nail does not move. */
static void a_nailed_particle_is_an_immovable_disc(void** state) {
  mss_world* w = contact_world(0.0, 0, 1);
  const double* v;
  const double* x;
  int f;
  (void)state;
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, M, 1);
  mss_test_particle(w, -0.2, 0.0, 1.0, 0.0, M, 0);
  for (f = 0; f < 30; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 8));
  v = mss_world_velocities_const(w);
  x = mss_world_positions_const(w);
  assert_close(v[2], -0.75, 1e-12);
  assert_close(x[0], 0.0, 0.0);
  assert_close(x[1], 0.0, 0.0);
  mss_world_destroy(w);
}

/* Two particles on a collision course pass through each other when
 * collisions is off, when a spring joins them, and when they share a
 * nonzero group; they bounce when the groups differ or one is 0. */
static void springs_and_groups_skip_contact(void** state) {
  int mode;
  (void)state;
  for (mode = 0; mode < 5; mode++) {
    mss_world* w = contact_world(0.0, 0, mode != 0);
    const double* v;
    int f;
    mss_test_particle(w, -0.1, 0.0, 1.0, 0.0, M, 0);
    mss_test_particle(w, 0.1, 0.0, -1.0, 0.0, M, 0);
    if (mode == 1) {
      mss_spring_def s = mss_default_spring_def();
      s.a = 0;
      s.b = 1;
      s.derived_stiffness = 0;
      s.stiffness = 0.0; /* a spring with no force: only the link counts */
      MSS_ASSERT_OK(mss_world_add_spring(w, &s, NULL));
    }
    if (mode == 2) {
      MSS_ASSERT_OK(mss_world_set_group(w, 0, 3));
      MSS_ASSERT_OK(mss_world_set_group(w, 1, 3));
    }
    if (mode == 3) {
      MSS_ASSERT_OK(mss_world_set_group(w, 0, 3));
      MSS_ASSERT_OK(mss_world_set_group(w, 1, 4));
    }
    if (mode == 4) MSS_ASSERT_OK(mss_world_set_group(w, 0, 3));
    for (f = 0; f < 12; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 4));
    v = mss_world_velocities_const(w);
    /* through: each keeps its speed; a bounce at e = 0.75 reverses them */
    assert_close(v[0], mode <= 2 ? 1.0 : -0.75, 1e-12);
    mss_world_destroy(w);
  }
}

/* A particle resting on a tilted segment slides down it with Coulomb
 * friction: distance g (sin a - mu cos a) t^2 / 2 along the slope (the
 * block on an incline), to 1% after 1 s, with every integrator. */
static void sliding_down_a_tilted_segment(void** state) {
  const double a = atan(0.5), mu = 0.2, g = 9.8, t = 1.0;
  const double expected = g * (sin(a) - mu * cos(a)) * t * t / 2.0;
  int integrator;
  (void)state;
  for (integrator = 0; integrator < MSS_INTEGRATOR_COUNT_; integrator++) {
    mss_world* w = contact_world(-g, 0, 0);
    const double nx = -sin(a), ny = cos(a); /* the slope's upward normal */
    const double px = -0.5 + nx * (R + 1e-6), py = 0.25 + ny * (R + 1e-6);
    const double* x;
    double moved;
    int f;
    MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integrator));
    MSS_ASSERT_OK(mss_world_set_friction(w, mu));
    MSS_ASSERT_OK(mss_world_add_segment(w, -2.0, 1.0, 2.0, -1.0, 0.0, NULL));
    mss_test_particle(w, px, py, 0.0, 0.0, M, 0);
    for (f = 0; f < 60; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 20));
    x = mss_world_positions_const(w);
    moved = sqrt((x[0] - px) * (x[0] - px) + (x[1] - py) * (x[1] - py));
    if (!(fabs(moved - expected) <= 0.01 * expected)) {
      fail_msg("integrator %s slid %.6f m, expected %.6f m within 1%%", mss_integrator_name((mss_integrator)integrator),
               moved, expected);
    }
    mss_world_destroy(w);
  }
}

/* A particle at 10 and 100 m/s toward a thin segment (radius 0), one
 * sub-step a frame: 0.17 and 1.7 m per sub-step, far more than its 0.02 m
 * radius; the sweep finds the crossing and it bounces back at e times its
 * speed from above the line, never below it. With each integrator and both
 * wall rules. */
static void no_tunnelling_through_a_thin_segment(void** state) {
  const double speeds[2] = {10.0, 100.0};
  int k, integrator, rule;
  (void)state;
  for (k = 0; k < 2; k++) {
    for (integrator = 0; integrator < MSS_INTEGRATOR_COUNT_; integrator++) {
      for (rule = 0; rule < 2; rule++) {
        mss_world* w = contact_world(0.0, 0, 0);
        mss_contact_info info;
        int f, hit = 0;
        MSS_ASSERT_OK(mss_world_set_integrator(w, (mss_integrator)integrator));
        MSS_ASSERT_OK(mss_world_set_wall_contact(w, (mss_wall_contact)rule));
        MSS_ASSERT_OK(mss_world_add_segment(w, -1.0, 0.0, 1.0, 0.0, 0.0, NULL));
        mss_test_particle(w, 0.0, 0.55, 0.0, -speeds[k], M, 0);
        for (f = 0; f < 20; f++) {
          MSS_ASSERT_OK(mss_world_step(w, DT, 1));
          MSS_ASSERT_OK(mss_world_contact_info(w, &info));
          hit += info.swept > 0;
          if (!(mss_world_positions_const(w)[1] >= R)) {
            fail_msg("at %g m/s (integrator %d, rule %d) the particle reached y = %g, below the segment", speeds[k],
                     integrator, rule, mss_world_positions_const(w)[1]);
          }
        }
        assert_int_equal(hit, 1);
        assert_close(mss_world_velocities_const(w)[1], 0.75 * speeds[k], 1e-9 * speeds[k]);
        mss_world_destroy(w);
      }
    }
  }
}

/* The particle-pair bound: two particles closing at a relative
 * displacement per sub-step just below the sum of their radii (0.039 m of
 * 0.04) always overlap at the end of some sub-step, so they bounce. */
static void particles_within_the_bound_do_not_pass(void** state) {
  mss_world* w = contact_world(0.0, 0, 1);
  const double h = DT, closing = 0.039 / h;
  int f;
  (void)state;
  mss_test_particle(w, -0.5, 0.0, closing / 2.0, 0.0, M, 0);
  mss_test_particle(w, 0.5, 0.0, -closing / 2.0, 0.0, M, 0);
  for (f = 0; f < 60; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  assert_true(mss_world_positions_const(w)[0] < mss_world_positions_const(w)[2]);
  mss_world_destroy(w);
}

/* Each obstacle's distance: a point 0.1 m out from a circle's surface, a
 * segment's capsule and a turned box's face (the geometry of each shape). */
static void obstacle_distances(void** state) {
  mss_world* w = contact_world(0.0, 0, 0);
  double d, n[2];
  const double a = 0.3;
  (void)state;
  MSS_ASSERT_OK(mss_world_add_circle(w, 1.0, 1.0, 0.5, NULL));
  MSS_ASSERT_OK(mss_world_add_segment(w, 0.0, 0.0, 2.0, 0.0, 0.05, NULL));
  MSS_ASSERT_OK(mss_world_add_box(w, 0.0, 0.0, 0.4, 0.2, a, NULL));
  MSS_ASSERT_OK(mss_world_obstacle_distance(w, 0, 1.0, 1.6, &d, n));
  assert_close(d, 0.1, 1e-15);
  assert_close(n[1], 1.0, 0.0);
  MSS_ASSERT_OK(mss_world_obstacle_distance(w, 1, 1.0, -0.15, &d, n));
  assert_close(d, 0.1, 1e-15);
  assert_close(n[1], -1.0, 0.0);
  /* 0.1 m out from the middle of the box's upper face, along its normal */
  MSS_ASSERT_OK(mss_world_obstacle_distance(w, 2, -sin(a) * 0.3, cos(a) * 0.3, &d, n));
  assert_close(d, 0.1, 1e-15);
  assert_close(n[0], -sin(a), 1e-15);
  assert_close(n[1], cos(a), 1e-15);
  /* inside: the depth to the nearest face */
  MSS_ASSERT_OK(mss_world_obstacle_distance(w, 2, 0.0, 0.0, &d, n));
  assert_close(d, -0.2, 1e-15);
  mss_world_destroy(w);
}

/* A tiny particle (radius 0.1 mm) overlapping a turned box's corner by
 * half its radius is met and pushed out (one obstacle contact, and after the
 * sub-step its distance from the box is at least its radius), for the four
 * corners at angles in every quadrant. What it checks: the obstacles' broad
 * phase bounds a turned box by |cos| hw + |sin| hh across and |sin| hw +
 * |cos| hh up (the exact extents of the turned rectangle); a bound short of a
 * corner by more than the particle's reach would miss the contact. */
static void a_particle_at_a_turned_box_corner_is_met(void** state) {
  const double angles[4] = {0.3, 1.9, -2.6, -0.9}, hw = 0.3, hh = 0.05, r = 1e-4;
  int a, corner;
  (void)state;
  for (a = 0; a < 4; a++) {
    for (corner = 0; corner < 4; corner++) {
      mss_world* w = contact_world(0.0, 0, 0);
      mss_particle_def p = mss_default_particle_def();
      mss_contact_info ci;
      const double sx = corner & 1 ? -1.0 : 1.0, sy = corner & 2 ? -1.0 : 1.0;
      const double c = cos(angles[a]), s = sin(angles[a]);
      /* the corner in the box's frame, then out along the diagonal by r / 2 */
      const double lx = sx * hw, ly = sy * hh, len = sqrt(lx * lx + ly * ly);
      const double qx = lx + 0.5 * r * lx / len, qy = ly + 0.5 * r * ly / len;
      double d;
      MSS_ASSERT_OK(mss_world_add_box(w, 0.2, -0.1, hw, hh, angles[a], NULL));
      p.x = 0.2 + c * qx - s * qy;
      p.y = -0.1 + s * qx + c * qy;
      p.radius = r;
      MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
      MSS_ASSERT_OK(mss_world_obstacle_distance(w, 0, p.x, p.y, &d, NULL));
      assert_true(d > 0.0 && d < r); /* the setup: outside the box, within the particle's radius */
      MSS_ASSERT_OK(mss_world_step(w, 1e-3, 1));
      MSS_ASSERT_OK(mss_world_contact_info(w, &ci));
      if (ci.obstacle_hits != 1) fail_msg("angle %g, corner %d: %lld contacts", angles[a], corner, (long long)ci.obstacle_hits);
      MSS_ASSERT_OK(mss_world_obstacle_distance(w, 0, mss_world_positions_const(w)[0], mss_world_positions_const(w)[1],
                                                &d, NULL));
      assert_true(d >= r * (1.0 - 1e-9));
      mss_world_destroy(w);
    }
  }
}

/* A pile of 1000 discs dropped into the box (gravity, e = 0.75, walls):
 * after 8 s no pair is closer than 98% of the sum of its radii, nothing is
 * outside the box, and the energy (kinetic + gravity) is below its start:
 * contacts take energy, they never give it. */
static void a_pile_of_a_thousand_discs_rests_apart(void** state) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  mss_energy e0, e1;
  const double* x;
  double closest = INFINITY;
  int i, j, f;
  uint32_t seed = 12345u;
  (void)state;
  def.particle_capacity = 1000;
  def.collisions = true;
  MSS_ASSERT_OK(mss_world_create(&def, &w));
  for (i = 0; i < 1000; i++) {
    const double jitter = (double)((seed = seed * 1664525u + 1013904223u) >> 8) / 16777216.0 - 0.5;
    mss_test_particle(w, -0.95 + 0.05 * (i % 39) + 0.01 * jitter, -0.9 + 0.05 * (i / 39), 0.0, 0.0, M, 0);
  }
  assert_int_equal(mss_world_particle_count(w), 1000);
  MSS_ASSERT_OK(mss_world_energy(w, &e0));
  for (f = 0; f < 480; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 10));
  MSS_ASSERT_OK(mss_world_energy(w, &e1));
  assert_true(e1.total < e0.total);
  assert_true(mss_world_inside_walls(w));
  x = mss_world_positions_const(w);
  for (i = 0; i < 1000; i++) {
    for (j = i + 1; j < 1000; j++) {
      const double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
      closest = fmin(closest, sqrt(dx * dx + dy * dy) / (2.0 * R));
    }
  }
  if (!(closest >= 0.98)) fail_msg("the closest pair is at %.4f of its radii's sum, expected >= 0.98", closest);
  mss_world_destroy(w);
}

/* The contact step on the thread tests' cloth (cloth.h) with self-contact,
 * falling on a circle, gives the same bits on 1 and 2 threads (the pairs
 * are solved in one order whatever the threads of the springs). */
static void the_same_bits_on_every_thread_count(void** state) {
  uint64_t hashes[2];
  int t;
  (void)state;
  for (t = 0; t < 2; t++) {
    mss_world* w = mss_test_cloth(MSS_SEMI_IMPLICIT, t + 1, MSS_WALL_CLAMP);
    double* r = mss_world_radii(w);
    int32_t i;
    int f;
    assert_non_null(w);
    /* radii below half the 0.015 m spacing: the rows and columns clear, the diagonals touch when it folds */
    for (i = 0; i < mss_world_particle_count(w); i++) r[i] = 0.006;
    MSS_ASSERT_OK(mss_world_set_collisions(w, true));
    MSS_ASSERT_OK(mss_world_add_circle(w, 0.7, -0.4, 0.2, NULL));
    for (f = 0; f < 20; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 8));
    hashes[t] = mss_world_hash(w);
    mss_world_destroy(w);
  }
  assert_true(hashes[0] == hashes[1]);
}

/* Bad obstacles are refused with the world unchanged (its hash), each with
 * the code the header gives. */
static void bad_obstacles_are_refused(void** state) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  const double bad_kind[5] = {0, 0, 1, 1, 0};
  (void)state;
  def.obstacle_capacity = 2;
  MSS_ASSERT_OK(mss_world_create(&def, &w));
  MSS_ASSERT_OK(mss_world_add_circle(w, 0.0, 0.0, 0.1, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_segment(w, 0.1, 0.2, 0.1, 0.2, 0.0, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_RADIUS, mss_world_add_segment(w, 0.0, 0.0, 1.0, 0.0, -0.1, NULL));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_add_segment(w, 0.0, 0.0, 1.0, 0.0, NAN, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_RADIUS, mss_world_add_circle(w, 0.0, 0.0, 0.0, NULL));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_add_circle(w, INFINITY, 0.0, 0.1, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_box(w, 0.0, 0.0, 0.0, 0.1, 0.0, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_box(w, 0.0, 0.0, 0.1, -1.0, 0.0, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_obstacle(w, (mss_obstacle_kind)7, bad_kind, NULL));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_add_obstacle(w, MSS_OBSTACLE_BOX, NULL, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_obstacle(w, 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_obstacle(w, -1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_set_obstacle(w, 3, MSS_OBSTACLE_CIRCLE, bad_kind));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_set_group(w, 0, 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_contact_log(w, -1));
  MSS_ASSERT_OK(mss_world_add_box(w, 0.5, 0.5, 0.1, 0.1, 0.0, NULL));
  EXPECT_REFUSED(w, MSS_ERR_FULL, mss_world_add_circle(w, 0.0, 0.0, 0.1, NULL));
  assert_non_null(strstr(mss_world_last_error(w), "obstacles"));
  mss_world_destroy(w);
}

/* Adding, moving and removing obstacles are edits: undo takes each back
 * to the hash before it, redo forward again. */
static void obstacle_edits_undo_and_redo(void** state) {
  mss_world* w = contact_world(-9.8, 1, 0);
  uint64_t h0, h1, h2, h3;
  const double moved[5] = {0.2, 0.1, 0.3, 0.0, 0.0};
  (void)state;
  h0 = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_add_circle(w, 0.0, 0.0, 0.1, NULL));
  h1 = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_set_obstacle(w, 0, MSS_OBSTACLE_CIRCLE, moved));
  h2 = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_remove_obstacle(w, 0));
  h3 = mss_world_hash(w);
  assert_true(h0 != h1 && h1 != h2 && h3 == h0);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == h2);
  assert_close(mss_world_obstacle_geometry(w)[2], 0.3, 0.0);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == h1);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == h0);
  assert_int_equal(mss_world_obstacle_count(w), 0);
  MSS_ASSERT_OK(mss_world_redo_edit(w));
  assert_true(mss_world_hash(w) == h1);
  mss_world_destroy(w);
}

/* The contact log: a disc dropped on a circle lists the contact (particle
 * 0, obstacle 0 as -1) with a positive impulse, m (1 + e) v at the impact. */
static void the_contact_log_lists_the_last_sub_step(void** state) {
  mss_world* w = contact_world(0.0, 0, 0);
  const int32_t* pairs;
  const double* impulses;
  int32_t n = 0;
  int64_t total = 0;
  int f, found = 0;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_contact_log(w, 16));
  MSS_ASSERT_OK(mss_world_add_circle(w, 0.0, 0.0, 0.1, NULL));
  mss_test_particle(w, 0.0, 0.5, 0.0, -2.0, M, 0);
  for (f = 0; f < 30 && !found; f++) {
    MSS_ASSERT_OK(mss_world_step(w, DT, 1));
    MSS_ASSERT_OK(mss_world_contact_log(w, &n, &total, &pairs, &impulses));
    if (n > 0) {
      found = 1;
      assert_int_equal(pairs[0], 0);
      assert_int_equal(pairs[1], -1);
      assert_close(impulses[0], M * 1.75 * 2.0, 1e-12);
      assert_true(total == 1);
    }
  }
  assert_true(found);
  mss_world_destroy(w);
}

/* A mass ratio of 1000 in contact: a 10 kg disc resting on a 0.01 kg one on
 * the floor. The light one is pressed with a thousand times its weight; it
 * must neither be pushed into the floor nor let the heavy one through:
 * after 3 s both sit stacked (centres 2 r apart to 2%, the light one on the
 * floor line), at rest (speeds below 1e-3 m/s), inside the box. */
static void a_mass_ratio_of_a_thousand_in_contact(void** state) {
  mss_world* w = contact_world(-9.8, 1, 1);
  const double* x;
  const double* v;
  int f;
  (void)state;
  mss_test_particle(w, 0.0, -1.0 + R + 1e-6, 0.0, 0.0, M, 0);
  mss_test_particle(w, 0.0, -1.0 + 3.0 * R + 0.01, 0.0, 0.0, 1000.0 * M, 0);
  for (f = 0; f < 180; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 8));
  x = mss_world_positions_const(w);
  v = mss_world_velocities_const(w);
  assert_close(x[3] - x[1], 2.0 * R, 0.02 * 2.0 * R);
  assert_close(x[1], -1.0 + R + 1e-6, 1e-9);
  assert_close(x[0], x[2], 1e-12);
  assert_true(fabs(v[1]) < 1e-3 && fabs(v[3]) < 1e-3);
  assert_true(mss_world_inside_walls(w));
  mss_world_destroy(w);
}

/* A stack on a nailed particle: five discs dropped in a column onto a
 * nailed disc in mid-air (no walls) come to rest on it, each 2 r above the
 * one below to 2%, the column straight (the same x bit for bit: nothing
 * pushes sideways), the nail where it was. */
static void a_stack_rests_on_a_nailed_particle(void** state) {
  mss_world* w = contact_world(-9.8, 0, 1);
  const double* x;
  const double* v;
  int f, i;
  (void)state;
  mss_test_particle(w, 0.1, 0.0, 0.0, 0.0, M, 1);
  for (i = 1; i <= 5; i++) mss_test_particle(w, 0.1, 0.05 * i, 0.0, 0.0, M, 0);
  for (f = 0; f < 240; f++) MSS_ASSERT_OK(mss_world_step(w, DT, 8));
  x = mss_world_positions_const(w);
  v = mss_world_velocities_const(w);
  assert_close(x[0], 0.1, 0.0);
  assert_close(x[1], 0.0, 0.0);
  for (i = 1; i <= 5; i++) {
    assert_close(x[2 * i], 0.1, 0.0);
    assert_close(x[2 * i + 1] - x[2 * i - 1], 2.0 * R, 0.02 * 2.0 * R);
    assert_true(fabs(v[2 * i + 1]) < 1e-3);
  }
  mss_world_destroy(w);
}

/* The automatic step takes a sub-step short enough for the pair bound:
 * two particles closing at 30 m/s (0.5 m a 60 Hz frame, 12 times the sum of
 * their radii) with collisions on get a sub-step no larger than the
 * smallest radius over the largest speed, so they bounce instead of passing
 * (with collisions off the same frame takes one sub-step). */
static void the_automatic_step_keeps_pairs_from_passing(void** state) {
  int on;
  (void)state;
  for (on = 0; on < 2; on++) {
    mss_world* w = contact_world(0.0, 0, on);
    int32_t n = 0;
    int f;
    mss_test_particle(w, -0.3, 0.0, 15.0, 0.0, M, 0);
    mss_test_particle(w, 0.3, 0.0, -15.0, 0.0, M, 0);
    MSS_ASSERT_OK(mss_world_step_auto(w, DT, MSS_AUTO_SAFETY_DEFAULT, MSS_AUTO_MAX_SUBSTEPS_DEFAULT, &n));
    if (on) {
      assert_true(DT / n <= R / 15.0);
    } else {
      assert_int_equal(n, 1);
    }
    for (f = 0; f < 5; f++) {
      MSS_ASSERT_OK(mss_world_step_auto(w, DT, MSS_AUTO_SAFETY_DEFAULT, MSS_AUTO_MAX_SUBSTEPS_DEFAULT, &n));
    }
    /* bounced: the left one is still on the left, moving left */
    assert_true(on ? mss_world_positions_const(w)[0] < mss_world_positions_const(w)[2]
                   : mss_world_positions_const(w)[0] > mss_world_positions_const(w)[2]);
    mss_world_destroy(w);
  }
}

/* The obstacles' broad phase (obstacle_grid.c) visits, for each particle,
 * the obstacles near it in the order the pass visited all of them before:
 * the cloth falling through 60 obstacles (obstacle_field.h) for 15 frames
 * under two integrators ends with the state hash of the reference run at
 * 0038018, which tested every particle against every obstacle; and the run
 * touches obstacles (the contact counts of its last sub-step, from the same
 * run). */
static void the_obstacle_grid_gives_the_bits_of_testing_every_pair(void** state) {
  const mss_integrator integrators[2] = {MSS_SEMI_IMPLICIT, MSS_VERLET};
  const uint64_t expected[2] = {0x09610cb6148f2e43ull, 0x7b7d0a6032dbfcfbull};
  const int64_t hits[2] = {9551, 9837};
  int k, f;
  (void)state;
  for (k = 0; k < 2; k++) {
    mss_world* w = mss_test_obstacle_field(integrators[k]);
    mss_contact_info ci;
    assert_non_null(w);
    for (f = 0; f < 15; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 3));
    MSS_ASSERT_OK(mss_world_contact_info(w, &ci));
    assert_int_equal(ci.obstacle_hits, hits[k]);
    if (mss_world_hash(w) != expected[k]) fail_msg("integrator %d: hash %016llx", k, (unsigned long long)mss_world_hash(w));
    mss_world_destroy(w);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(newtons_cradle),
      cmocka_unit_test(impact_keeps_momentum_and_restitution),
      cmocka_unit_test(a_nailed_particle_is_an_immovable_disc),
      cmocka_unit_test(springs_and_groups_skip_contact),
      cmocka_unit_test(sliding_down_a_tilted_segment),
      cmocka_unit_test(no_tunnelling_through_a_thin_segment),
      cmocka_unit_test(particles_within_the_bound_do_not_pass),
      cmocka_unit_test(obstacle_distances),
      cmocka_unit_test(a_particle_at_a_turned_box_corner_is_met),
      cmocka_unit_test(a_pile_of_a_thousand_discs_rests_apart),
      cmocka_unit_test(a_mass_ratio_of_a_thousand_in_contact),
      cmocka_unit_test(a_stack_rests_on_a_nailed_particle),
      cmocka_unit_test(the_automatic_step_keeps_pairs_from_passing),
      cmocka_unit_test(the_same_bits_on_every_thread_count),
      cmocka_unit_test(the_obstacle_grid_gives_the_bits_of_testing_every_pair),
      cmocka_unit_test(bad_obstacles_are_refused),
      cmocka_unit_test(obstacle_edits_undo_and_redo),
      cmocka_unit_test(the_contact_log_lists_the_last_sub_step),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

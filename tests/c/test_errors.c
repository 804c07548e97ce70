/* SPDX-License-Identifier: MIT */
/* Bad input: every public function returns its error code for every kind of
 * bad argument and leaves the world exactly as it was (its whole-state hash
 * is unchanged). */
#include <stdlib.h>
#include <string.h>
#include "support.h"
#include "../../libmss/src/kernels.h"

static void create_rejects_bad_definitions(void** state) {
  mss_world* w = NULL;
  mss_world_def d;
  (void)state;
  d = mss_default_world_def();
  assert_int_equal(mss_world_create(NULL, &w), MSS_ERR_NULL);
  assert_int_equal(mss_world_create(&d, NULL), MSS_ERR_NULL);
#define BAD_DEF(field, value, code)         \
  d = mss_default_world_def();              \
  d.field = (value);                        \
  assert_int_equal(mss_world_create(&d, &w), code); \
  assert_null(w)
  BAD_DEF(particle_capacity, 0, MSS_ERR_BAD_VALUE);
  BAD_DEF(particle_capacity, -5, MSS_ERR_BAD_VALUE);
  BAD_DEF(particle_capacity, INT32_MAX, MSS_ERR_BAD_VALUE);
  BAD_DEF(spring_capacity, -1, MSS_ERR_BAD_VALUE);
  BAD_DEF(gravity[1], NAN, MSS_ERR_NOT_FINITE);
  BAD_DEF(gravity[0], INFINITY, MSS_ERR_NOT_FINITE);
  BAD_DEF(restitution, 1.5, MSS_ERR_BAD_VALUE);
  BAD_DEF(restitution, -0.1, MSS_ERR_BAD_VALUE);
  BAD_DEF(restitution, NAN, MSS_ERR_NOT_FINITE);
  BAD_DEF(contact_epsilon, -1e-3, MSS_ERR_BAD_VALUE);
  BAD_DEF(point_damping, -0.01, MSS_ERR_BAD_VALUE);
  BAD_DEF(spring_damping, INFINITY, MSS_ERR_NOT_FINITE);
  BAD_DEF(stiffness, 0.0, MSS_ERR_BAD_VALUE);
  BAD_DEF(drag_stiffness, -1.0, MSS_ERR_BAD_VALUE);
  /* with the default walls, D = 2 sqrt(2) m: k D^2 = 2.4e308 overflows */
  BAD_DEF(drag_stiffness, 1e307 * 3.0, MSS_ERR_BAD_VALUE);
  assert_non_null(strstr(mss_last_error(), "drag_stiffness 3e+307: its energy in the box, k D^2, overflows"));
  BAD_DEF(walls.xmax, -2.0, MSS_ERR_BAD_WALLS);
  BAD_DEF(walls.ymin, NAN, MSS_ERR_BAD_WALLS);
  BAD_DEF(integrator, (mss_integrator)99, MSS_ERR_BAD_INTEGRATOR);
  BAD_DEF(integrator, (mss_integrator)-1, MSS_ERR_BAD_INTEGRATOR);
#undef BAD_DEF
}

static void setters_reject_bad_values(void** state) {
  mss_world* w = mss_test_default_scene();
  const mss_walls inverted = {1.0, -1.0, -1.0, 1.0};
  const mss_walls nan_walls = {NAN, -1.0, 1.0, 1.0};
  (void)state;
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_stiffness(w, 0.0));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_stiffness(w, -1.0));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_stiffness(w, NAN));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_stiffness(w, INFINITY));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_point_damping(w, -1.0));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_point_damping(w, NAN));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_spring_damping(w, -1.0));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_spring_damping(w, -INFINITY));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_gravity(w, 0.0, NAN));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INTEGRATOR, mss_world_set_integrator(w, (mss_integrator)7));
  EXPECT_REFUSED(w, MSS_ERR_BAD_WALLS, mss_world_set_walls(w, &inverted));
  EXPECT_REFUSED(w, MSS_ERR_BAD_WALLS, mss_world_set_walls(w, &nan_walls));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_restitution(w, 1.01));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_restitution(w, NAN));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_contact_epsilon(w, -1.0));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_drag_stiffness(w, 0.0));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_energy_guard(w, true, 1.0));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_energy_guard(w, true, NAN));
  assert_int_equal(mss_world_set_stiffness(NULL, 1.0), MSS_ERR_NULL);
  assert_int_equal(mss_world_get_def(w, NULL), MSS_ERR_NULL);
  mss_world_destroy(w);
}

static void add_particle_rejects_bad_values_and_full_world(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = mss_test_default_scene();
  mss_particle_def p;
  (void)state;
#define BAD_PARTICLE(field, value, code)                     \
  p = mss_default_particle_def();                            \
  p.field = (value);                                         \
  EXPECT_REFUSED(w, code, mss_world_add_particle(w, &p, NULL))
  BAD_PARTICLE(x, NAN, MSS_ERR_NOT_FINITE);
  BAD_PARTICLE(y, INFINITY, MSS_ERR_NOT_FINITE);
  BAD_PARTICLE(vx, -INFINITY, MSS_ERR_NOT_FINITE);
  BAD_PARTICLE(vy, NAN, MSS_ERR_NOT_FINITE);
  BAD_PARTICLE(mass, 0.0, MSS_ERR_BAD_MASS);
  BAD_PARTICLE(mass, -1.0, MSS_ERR_BAD_MASS);
  BAD_PARTICLE(mass, NAN, MSS_ERR_BAD_MASS);
  BAD_PARTICLE(mass, INFINITY, MSS_ERR_BAD_MASS);
  BAD_PARTICLE(radius, -0.1, MSS_ERR_BAD_RADIUS);
  BAD_PARTICLE(radius, INFINITY, MSS_ERR_BAD_RADIUS);
#undef BAD_PARTICLE
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_add_particle(w, NULL, NULL));
  {
    const double xy[4] = {0.0, 0.0, NAN, 0.0};
    const double mass[2] = {1.0, -1.0};
    EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_add_particles(w, 2, xy, NULL, NULL, NULL, NULL, NULL));
    EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_particles(w, -1, xy, NULL, NULL, NULL, NULL, NULL));
    EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_add_particles(w, 2, NULL, NULL, NULL, NULL, NULL, NULL));
    EXPECT_REFUSED(w, MSS_ERR_FULL, mss_world_add_particles(w, 1000, xy, NULL, NULL, NULL, NULL, NULL));
    {
      const double ok_xy[4] = {0.0, 0.0, 0.5, 0.0};
      EXPECT_REFUSED(w, MSS_ERR_BAD_MASS, mss_world_add_particles(w, 2, ok_xy, NULL, mass, NULL, NULL, NULL));
    }
  }
  mss_world_destroy(w);

  d.particle_capacity = 1;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  p = mss_default_particle_def();
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  EXPECT_REFUSED(w, MSS_ERR_FULL, mss_world_add_particle(w, &p, NULL));
  mss_world_destroy(w);
}

static void add_spring_rejects_bad_values(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_spring_def s;
  (void)state;
#define BAD_SPRING(setup, code)                               \
  s = mss_default_spring_def();                               \
  s.a = 0;                                                    \
  s.b = 3;                                                    \
  setup;                                                      \
  EXPECT_REFUSED(w, code, mss_world_add_spring(w, &s, NULL))
  BAD_SPRING(s.a = -1, MSS_ERR_BAD_INDEX);
  BAD_SPRING(s.b = MSS_TEST_CHAIN, MSS_ERR_BAD_INDEX);
  BAD_SPRING(s.b = 0, MSS_ERR_SELF_SPRING);
  BAD_SPRING(s.b = 1, MSS_ERR_DUPLICATE);
  BAD_SPRING((s.rest_from_distance = false, s.rest_length = NAN), MSS_ERR_NOT_FINITE);
  BAD_SPRING((s.rest_from_distance = false, s.rest_length = -0.5), MSS_ERR_BAD_VALUE);
  BAD_SPRING((s.rest_from_distance = false, s.rest_length = 0.0), MSS_ERR_ZERO_LENGTH);
  BAD_SPRING((s.derived_stiffness = false, s.stiffness = -2.0), MSS_ERR_BAD_VALUE);
  BAD_SPRING((s.derived_stiffness = false, s.stiffness = INFINITY), MSS_ERR_NOT_FINITE);
#undef BAD_SPRING
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_add_spring(w, NULL, NULL));
  {
    const int32_t ends[4] = {0, 2, 3, 99};
    EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_add_springs(w, 2, ends, NULL, NULL, NULL));
  }
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_set_spring_derived(w, 99, 1.0));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_spring_derived(w, 0, -1.0));
  EXPECT_REFUSED(w, MSS_ERR_ZERO_LENGTH, mss_world_set_spring_derived(w, 0, 0.0));
  mss_world_destroy(w);

  /* coincident particles: a derived spring has no length to divide by */
  w = mss_test_empty(0.0, 0);
  mss_test_particle(w, 0.5, 0.5, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 0.5, 0.5, 0.0, 0.0, 1.0, 0);
  s = mss_default_spring_def();
  s.a = 0;
  s.b = 1;
  EXPECT_REFUSED(w, MSS_ERR_ZERO_LENGTH, mss_world_add_spring(w, &s, NULL));
  mss_world_destroy(w);

  {
    mss_world_def d = mss_default_world_def();
    d.spring_capacity = 1;
    MSS_ASSERT_OK(mss_world_create(&d, &w));
    mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 0);
    mss_test_particle(w, 0.1, 0.0, 0.0, 0.0, 1.0, 0);
    mss_test_particle(w, 0.2, 0.0, 0.0, 0.0, 1.0, 0);
    assert_true(mss_test_spring(w, 0, 1, -1.0) == 0);
    s = mss_default_spring_def();
    s.a = 1;
    s.b = 2;
    EXPECT_REFUSED(w, MSS_ERR_FULL, mss_world_add_spring(w, &s, NULL));
    mss_world_destroy(w);
  }
}

static void step_rejects_bad_arguments_and_bad_state(void** state) {
  mss_world* w = mss_test_default_scene();
  double saved;
  (void)state;
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step(w, 0.0, 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step(w, -0.01, 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step(w, NAN, 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step(w, INFINITY, 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step(w, 0.01, 0));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step(w, 0.01, -3));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step(w, 1e-320, 1000000000));
  assert_int_equal(mss_world_step(NULL, 0.01, 1), MSS_ERR_NULL);
  /* values written through the state arrays are checked before integrating */
  saved = mss_world_positions(w)[5];
  mss_world_positions(w)[5] = NAN;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 0.01, 1));
  mss_world_positions(w)[5] = saved;
  saved = mss_world_velocities(w)[2];
  mss_world_velocities(w)[2] = INFINITY;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 0.01, 1));
  mss_world_velocities(w)[2] = saved;
  mss_world_masses(w)[3] = 0.0;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 0.01, 1));
  mss_world_masses(w)[3] = 0.01;
  mss_world_radii(w)[3] = -1.0;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 0.01, 1));
  mss_world_radii(w)[3] = 0.02;
  mss_world_nailed(w)[3] = 7;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 0.01, 1));
  mss_world_nailed(w)[3] = 0;
  MSS_ASSERT_OK(mss_world_step(w, 0.01, 1));
  /* auto sub-steps */
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_step_auto(w, 0.01, 0.0, 10, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_step_auto(w, 0.01, 1.5, 10, NULL));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_step_auto(w, 0.01, NAN, 10, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_step_auto(w, 0.01, 0.9, 0, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step_auto(w, -1.0, 0.9, 10, NULL));
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 10.0));
  EXPECT_REFUSED(w, MSS_ERR_SUBSTEP_CAP, mss_world_step_auto(w, 1.0 / 60.0, 0.9, 1, NULL));
  /* a frame by the world's settings: the step's own checks */
  assert_int_equal(mss_world_step_frame(NULL, 0.01, NULL), MSS_ERR_NULL);
  assert_int_equal(mss_world_auto_info(NULL, NULL), MSS_ERR_NULL);
  assert_int_equal(mss_world_auto_info(w, NULL), MSS_ERR_NULL);
  EXPECT_REFUSED(w, MSS_ERR_BAD_STEP, mss_world_step_frame(w, -1.0, NULL));
  mss_world_destroy(w);
}

/* n default particles in a row at y = 0.5, x = -1 + 0.15 i, in a world of
 * the settings d with room for exactly them */
static mss_world* row_of_particles(mss_world_def d, int32_t n) {
  mss_world* w = NULL;
  double* xy = malloc(2 * (size_t)n * sizeof *xy);
  int32_t i;
  assert_non_null(xy);
  d.particle_capacity = n;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  for (i = 0; i < n; i++) {
    xy[2 * i] = -1.0 + 0.15 * i;
    xy[2 * i + 1] = 0.5;
  }
  MSS_ASSERT_OK(mss_world_add_particles(w, n, xy, NULL, NULL, NULL, NULL, NULL));
  free(xy);
  return w;
}

/* The state check runs eight particles at a time where the CPU has AVX-512,
 * four where it has AVX2, and one at a time for the rest (step.c): each bad
 * value a user can write through the state arrays, at every index of a
 * 13-particle world (a group of eight and five left over, or three groups
 * of four and one left over; a CPU with AVX-512 runs both, capped at AVX2
 * the second time), is refused with the world's hash
 * unchanged, and the world steps again once it is put back. A nailed
 * particle's velocity, even -0, is made +0 by the step. All of it with
 * flush_subnormals on and off: with it on, the step reads a subnormal mass
 * as 0 (m > 0 refuses it), with it off only its infinite inverse does.
 * Expected: BAD_STATE for every case (step.c's rules: finite x and v, m > 0 with a finite
 * inverse and a finite weight, r >= 0 fitting the walls, a flag 0 or 1). */
static void bad_values_refused(bool flush) {
  enum { N = 13 };
  mss_world_def d = mss_default_world_def();
  mss_world* w;
  int32_t i, kind;
  d.flush_subnormals = flush;
  w = row_of_particles(d, N);
  MSS_ASSERT_OK(mss_world_step(w, 0.01, 1));
  for (i = 0; i < N; i++) {
    for (kind = 0; kind < 14; kind++) {
      double* x = mss_world_positions(w);
      double* v = mss_world_velocities(w);
      double* m = mss_world_masses(w);
      double* r = mss_world_radii(w);
      uint8_t* nailed = mss_world_nailed(w);
      const double sx = x[2 * i], sy = x[2 * i + 1], svx = v[2 * i], svy = v[2 * i + 1], sm = m[i], sr = r[i];
      uint64_t before;
      switch (kind) {
        case 0: x[2 * i] = NAN; break;
        case 1: x[2 * i + 1] = INFINITY; break;
        case 2: v[2 * i] = NAN; break;
        case 3: v[2 * i + 1] = -INFINITY; break;
        case 4: m[i] = 0.0; break;
        case 5: m[i] = -1.0; break;
        case 6: m[i] = NAN; break;
        case 7: m[i] = 1e-310; break;   /* subnormal: an infinite inverse */
        case 8: m[i] = 1e308; break;    /* its weight m g overflows */
        case 9: r[i] = -1.0; break;
        case 10: r[i] = NAN; break;
        case 11: r[i] = INFINITY; break;
        case 12: r[i] = 1.5; break;     /* does not fit between the walls */
        default: nailed[i] = 2; break;
      }
      before = mss_world_hash(w);
      if (mss_world_step(w, 0.01, 1) != MSS_ERR_BAD_STATE) {
        fail_msg("flush_subnormals %d, particle %d, bad value %d: not refused", (int)flush, i, kind);
      }
      assert_true(mss_world_hash(w) == before);
      x[2 * i] = sx;
      x[2 * i + 1] = sy;
      v[2 * i] = svx;
      v[2 * i + 1] = svy;
      m[i] = sm;
      r[i] = sr;
      nailed[i] = 0;
      MSS_ASSERT_OK(mss_world_step(w, 0.01, 1));
    }
  }
  for (i = 0; i < N; i++) {
    uint64_t bits[2];
    mss_world_nailed(w)[i] = 1;
    mss_world_velocities(w)[2 * i] = i % 2 ? -0.0 : 0.0;
    mss_world_velocities(w)[2 * i + 1] = i % 2 ? 0.0 : 3.0;
    MSS_ASSERT_OK(mss_world_step(w, 0.01, 1));
    memcpy(bits, mss_world_velocities(w) + 2 * i, sizeof bits);
    assert_true(bits[0] == 0 && bits[1] == 0); /* +0 exactly */
    mss_world_nailed(w)[i] = 0;
  }
  mss_world_destroy(w);
}

/* On every kernel target this build has and this CPU runs
 * (libmss/src/kernels.h), the emulated 4- and 8-lane ones included, so
 * every group width's remainders and masks meet each bad value at every
 * index. */
static void every_bad_value_at_every_index_is_refused(void** state) {
  int target, tried = 0;
  (void)state;
  for (target = MSS__TARGET_SCALAR; target < MSS__TARGET_COUNT; target++) {
    if (!mss__kernels_select(target)) continue;
    tried++;
    bad_values_refused(true);
    bad_values_refused(false);
  }
  mss__kernels_select(MSS__TARGET_CPU);
  assert_true(tried >= 3); /* scalar and the two emulated targets at least */
}

/* A step whose end state has an infinite kinetic or gravity energy, m |v|^2
 * or m g . x, though every position and velocity in it is finite, returns
 * UNSTABLE with the state put back. Semi-implicit Euler takes this probe in
 * its last sub-step's integration, four particles at a time where the CPU
 * has AVX-512 (step.c); Euler takes it in a pass of its own after the
 * sub-steps, the reference here. Each case at every index of 13 free
 * particles without walls (three groups of four and one left over; no
 * springs, whose lengths would overflow first):
 * vx = vy = 1e154, each square finite (1e308) and their sum not (2e308 >
 * DBL_MAX), so the energy must be taken of the sum, as the pass does; and
 * x = y = 1e308 under g = (-1.5, -1.5), each of gx x and gy y finite and
 * their sum not. The state put back is the check's copy, kept through the
 * cache in a small world and in streaming stores in a large one (step.c,
 * MSS__COPY_CACHED): so the same cases at the first and last indices, and
 * around the middle and the end of the groups of eight, of 131085
 * particles (a 4 MiB copy). Expected: UNSTABLE and the hash unchanged for
 * both integrators, and an OK step once the value is put back. */
static void undo_infinite_energy(int32_t n, const int32_t* indices, int32_t count) {
  const mss_integrator integrators[2] = {MSS_SEMI_IMPLICIT, MSS_EULER};
  int32_t g, c, kind;
  for (g = 0; g < 2; g++) {
    mss_world_def d = mss_default_world_def();
    mss_world* w;
    d.has_walls = false;
    d.gravity[0] = -1.5;
    d.gravity[1] = -1.5;
    d.integrator = integrators[g];
    w = row_of_particles(d, n);
    MSS_ASSERT_OK(mss_world_step(w, 0.01, 2));
    for (c = 0; c < count; c++) {
      const int32_t i = indices[c];
      for (kind = 0; kind < 2; kind++) {
        double* x = mss_world_positions(w);
        double* v = mss_world_velocities(w);
        const double sx = x[2 * i], sy = x[2 * i + 1], svx = v[2 * i], svy = v[2 * i + 1];
        uint64_t before;
        mss_result r;
        if (kind == 0) {
          v[2 * i] = 1e154;
          v[2 * i + 1] = 1e154;
        } else {
          x[2 * i] = 1e308;
          x[2 * i + 1] = 1e308;
        }
        before = mss_world_hash(w);
        r = mss_world_step(w, 0.01, 2);
        if (r != MSS_ERR_UNSTABLE) {
          fail_msg("%s, %d particles, particle %d, case %d: %s, not UNSTABLE", mss_integrator_name(integrators[g]),
                   n, i, kind, mss_result_name(r));
        }
        assert_true(mss_world_hash(w) == before);
        x[2 * i] = sx;
        x[2 * i + 1] = sy;
        v[2 * i] = svx;
        v[2 * i + 1] = svy;
        MSS_ASSERT_OK(mss_world_step(w, 0.01, 2));
      }
    }
    mss_world_destroy(w);
  }
}

static void an_infinite_energy_after_the_step_is_undone_at_every_index(void** state) {
  enum { N = 13, LARGE = 131085 };
  const int32_t large[8] = {0, 7, 65535, 65536, 131071, 131072, 131079, LARGE - 1};
  int32_t every[N], i;
  (void)state;
  for (i = 0; i < N; i++) every[i] = i;
  undo_infinite_energy(N, every, N);
  undo_infinite_energy(LARGE, large, 8);
}

/* Two free particles without walls joined by a spring too stiff for the
 * sub-step h = 2^-10 s (omega h = 3 > 2: semi-implicit Euler's amplitude
 * grows about 7-fold a sub-step), stretched by `stretch` m. The energy guard
 * is off: these tests are of the non-finite state's probe. */
static mss_world* unstable_pair(double stretch) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  mss_spring_def sp = mss_default_spring_def();
  const double xy[4] = {0.0, 0.0, 0.5 + stretch, 0.0};
  d.has_walls = false;
  d.particle_capacity = 2;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_add_particles(w, 2, xy, NULL, NULL, NULL, NULL, NULL));
  sp.a = 0;
  sp.b = 1;
  sp.rest_from_distance = false;
  sp.rest_length = 0.5;
  sp.derived_stiffness = false;
  sp.stiffness = 9.0 * 1024.0 * 1024.0 * 0.01 / 4.0; /* omega^2 = 2 k / m = (3 / h)^2, m = 0.01 kg */
  MSS_ASSERT_OK(mss_world_add_spring(w, &sp, NULL));
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, false, MSS_ENERGY_GUARD_DEFAULT_FACTOR));
  return w;
}

/* Semi-implicit Euler without walls on one thread runs a call's sub-steps
 * in waves of up to four (step.c), and the wave of the call's last
 * sub-step takes the finite probe in that sub-step's integration. The
 * reference: the pair stepped one sub-step per call until a call returns
 * UNSTABLE, at sub-step s* (the probe of a one-sub-step call is its own
 * sub-step's). Expected, for eight stretches (so that s* falls at several
 * places in its wave): one call of s* sub-steps of h (dt = s* h, so dt / s*
 * is h exactly) returns UNSTABLE with the state put back; one call of
 * s* - 1 returns OK, with the bits the reference has after s* - 1. */
static void the_last_sub_step_of_a_wave_takes_the_probe(void** state) {
  const double h = 1.0 / 1024.0;
  int32_t i, in_wave = 0;
  (void)state;
  for (i = 0; i < 8; i++) {
    mss_world* ref = unstable_pair(0.01 * (i + 1));
    mss_world* w = unstable_pair(0.01 * (i + 1));
    int32_t done = 0;
    uint64_t before;
    mss_result r;
    while ((r = mss_world_step(ref, h, 1)) == MSS_OK) done++;
    assert_int_equal(r, MSS_ERR_UNSTABLE);
    assert_true(done > 4);
    before = mss_world_hash(w);
    assert_int_equal(mss_world_step(w, (done + 1) * h, done + 1), MSS_ERR_UNSTABLE);
    assert_true(mss_world_hash(w) == before);
    MSS_ASSERT_OK(mss_world_step(w, done * h, done));
    assert_true(mss_world_hash(w) == mss_world_hash(ref));
    if (done % 4 != 0) in_wave++; /* s* = done + 1 is not the first of its wave */
    mss_world_destroy(ref);
    mss_world_destroy(w);
  }
  assert_true(in_wave > 0);
}

/* A step that goes non-finite returns UNSTABLE and restores the state from
 * before that step: the specification's K = 10 at one sub-step, without walls
 * (inside walls the blow-up stays finite: the box bounds every length). */
static void unstable_step_restores_previous_state(void** state) {
  mss_world* w = mss_test_default_scene();
  int s, seen = 0;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_has_walls(w, false));
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 10.0));
  for (s = 0; s < 20000 && !seen; s++) {
    const uint64_t before = mss_world_hash(w);
    const mss_result r = mss_world_step(w, 1.0 / 60.0, 1);
    if (r == MSS_ERR_UNSTABLE) {
      seen = 1;
      assert_true(mss_world_hash(w) == before);
    } else {
      MSS_ASSERT_OK(r);
    }
  }
  assert_true(seen);
  mss_world_destroy(w);
}

/* A first step that fails records no initial scene either: a particle at
 * 1e308 m/s overflows to infinity in its first step, and the world's hash,
 * which includes whether an initial scene is recorded, is unchanged. */
static void failed_first_step_leaves_world_unchanged(void** state) {
  mss_world* w = mss_test_empty(0.0, 0);
  (void)state;
  mss_test_particle(w, 0.0, 0.0, 1e308, 0.0, 1.0, 0);
  EXPECT_REFUSED(w, MSS_ERR_UNSTABLE, mss_world_step(w, 10.0, 1));
  MSS_ASSERT_OK(mss_world_restore_initial(w));
  assert_int_equal(mss_world_particle_count(w), 0); /* nothing was recorded */
  mss_world_destroy(w);
}

/* The energy guard catches the runaway inside the walls, where no value ever
 * goes non-finite: at K = 10 and one sub-step, omega_max h = 3.3 > 2, the
 * energy grows every step and passes twice its start within a few seconds. */
static void energy_guard_reports_runaway(void** state) {
  mss_world* w = mss_test_default_scene();
  int s, first = -1;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 10.0));
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 2.0));
  for (s = 0; s < 20000 && first < 0; s++) {
    const uint64_t before = mss_world_hash(w);
    const mss_result r = mss_world_step(w, 1.0 / 60.0, 1);
    if (r == MSS_ERR_UNSTABLE) {
      first = s;
      assert_true(mss_world_hash(w) == before);
    }
  }
  assert_true(first >= 0 && first < 200);
  mss_world_destroy(w);
  /* and stays quiet on a stable run: the course's point damping at K = 1 */
  w = mss_test_default_scene();
  MSS_ASSERT_OK(mss_world_set_point_damping(w, 0.01));
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 2.0));
  for (s = 0; s < 3000; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  mss_world_destroy(w);
}

static void editing_rejects_bad_arguments(void** state) {
  mss_world* w = mss_test_default_scene();
  int32_t out = 0;
  (void)state;
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_pick(w, NAN, 0.0, 0.25, &out));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_pick(w, 0.0, 0.0, -0.25, &out));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_pick(w, 0.0, 0.0, 0.25, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_nail(w, -1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_unnail(w, MSS_TEST_CHAIN));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_toggle_nail(w, 1000));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_begin_drag(w, -2, 0.0, 0.0));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_begin_drag(w, 2, NAN, 0.0));
  EXPECT_REFUSED(w, MSS_ERR_NO_DRAG, mss_world_drag_to(w, 0.0, 0.0));
  EXPECT_REFUSED(w, MSS_ERR_NO_DRAG, mss_world_end_drag(w));
  EXPECT_REFUSED(w, MSS_ERR_NO_BACKUP, mss_world_restore_backup(w));
  MSS_ASSERT_OK(mss_world_begin_drag(w, 2, 0.0, 0.0));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_drag_to(w, 0.0, INFINITY));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_backup(w));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_restore_backup(w));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_restore_initial(w));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_begin_drag(w, 3, 0.0, 0.0));
  {
    mss_spring_def s = mss_default_spring_def();
    s.a = 1;
    s.b = 4;
    EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_add_spring(w, &s, NULL));
  }
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ANCHOR, mss_world_set_spring_derived(w, MSS_TEST_CHAIN - 1, 1.0));
  MSS_ASSERT_OK(mss_world_end_drag(w));
  assert_int_equal(mss_world_energy(w, NULL), MSS_ERR_NULL);
  mss_world_destroy(w);
}

/* Found in review: K = 1e308 is accepted while no spring derives from it,
 * but then K / l overflows: the default chain and a derived spring are
 * refused whole (no particles left behind), with BAD_VALUE. A subnormal mass
 * (whose inverse is infinite) is refused too, when added and when written
 * through the array. A world with no walls and a box that is not one keeps
 * the default box, so every world holds a valid one. */
static void review_overflow_subnormal_and_walls(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  mss_particle_def p = mss_default_particle_def();
  mss_spring_def s = mss_default_spring_def();
  (void)state;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 1e308));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_default_chain(w, NULL));
  assert_int_equal(mss_world_particle_count(w), 0);
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 0.1, 0.0, 0.0, 0.0, 1.0, 0);
  s.a = 0;
  s.b = 1;
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_spring(w, &s, NULL));
  p.mass = 1e-320;
  EXPECT_REFUSED(w, MSS_ERR_BAD_MASS, mss_world_add_particle(w, &p, NULL));
  mss_world_masses(w)[1] = 1e-320;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 0.01, 1));
  mss_world_destroy(w);

  d = mss_default_world_def();
  d.has_walls = 0;
  d.walls.xmin = d.walls.xmax = d.walls.ymin = d.walls.ymax = 0.0;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_get_def(w, &d));
  assert_true(d.walls.xmin < d.walls.xmax && d.walls.ymin < d.walls.ymax);
  mss_world_destroy(w);
}

/* Every code has its own message, from one table. */
static void every_code_has_a_distinct_message(void** state) {
  int a, b;
  (void)state;
  for (a = 0; a < MSS_RESULT_COUNT_; a++) {
    assert_non_null(mss_result_string((mss_result)a));
    assert_string_not_equal(mss_result_string((mss_result)a), "unknown status code");
    for (b = 0; b < a; b++) {
      assert_string_not_equal(mss_result_string((mss_result)a), mss_result_string((mss_result)b));
    }
  }
  assert_string_equal(mss_result_string((mss_result)999), "unknown status code");
}

/* A refused setting names itself and the value (the sentence Python raises
 * too) and leaves the definition as it was. */
static void refused_settings_name_the_value(void** state) {
  mss_world_def d = mss_default_world_def(), before;
  const int32_t ie = MSS_SETTING_ID_restitution, iK = MSS_SETTING_ID_stiffness, ibox = MSS_SETTING_ID_walls;
  const double two = 2.0, zero = 0.0, inverted[4] = {1.0, -1.0, -1.0, 1.0};
  char err[256];
  (void)state;
  before = d;
  assert_int_equal(mss_def_set_setting(&d, ie, &two, err, sizeof err), MSS_ERR_BAD_VALUE);
  assert_string_equal(err, "restitution 2 is outside [0, 1]");
  assert_int_equal(mss_def_set_setting(&d, iK, &zero, err, sizeof err), MSS_ERR_BAD_VALUE);
  assert_string_equal(err, "stiffness 0 must be > 0");
  assert_int_equal(mss_def_set_setting(&d, ibox, inverted, err, sizeof err), MSS_ERR_BAD_WALLS);
  assert_string_equal(err, "walls (1, -1, -1, 1) need xmin < xmax and ymin < ymax");
  assert_int_equal(mss_def_set_setting(&d, mss_setting_count(), &two, err, sizeof err), MSS_ERR_BAD_VALUE);
  assert_memory_equal(&d, &before, sizeof d);
  assert_null(mss_setting_at(-1));
  assert_null(mss_setting_find("no_such_setting"));
}

/* The table's generated ids: MSS_SETTING_ID_<name> is the index of the row
 * called <name>, and the row knows it (expected: every name of the table, in
 * its order, from the X-macro itself). */
static void setting_ids_are_the_rows_indices(void** state) {
  static const char* const names[] = {
#define NAME_(name, kind, ctype, def, lo, hi, flags, unit, names, doc) #name,
      MSS_SETTINGS_TABLE(NAME_)
#undef NAME_
  };
  int32_t i;
  (void)state;
  assert_int_equal(MSS_SETTING_ID_COUNT_, mss_setting_count());
  assert_int_equal((int)(sizeof names / sizeof names[0]), mss_setting_count());
  for (i = 0; i < mss_setting_count(); i++) {
    assert_string_equal(mss_setting_at(i)->name, names[i]);
    assert_int_equal(mss_setting_at(i)->id, i);
    assert_ptr_equal(mss_setting_find(names[i]), mss_setting_at(i));
  }
  assert_string_equal(mss_setting_at(MSS_SETTING_ID_integrator)->name, "integrator");
  /* the alias is the integrator row's column, read by every name lookup */
  assert_string_equal(mss_setting_at(MSS_SETTING_ID_integrator)->alias, "modified_euler");
  assert_int_equal(mss_setting_at(MSS_SETTING_ID_integrator)->alias_value, MSS_SEMI_IMPLICIT);
  assert_null(mss_setting_at(MSS_SETTING_ID_wall_contact)->alias);
}

/* mss_world_set_setting by id: the same world as the one-row shorthand
 * (expected: mss_world_set_stiffness's hash); a bad value, a fixed row and
 * an id outside the table refused with the world's hash unchanged and a
 * message naming the setting. */
static void set_setting_by_id_is_the_shorthands_rule(void** state) {
  mss_world* a = mss_test_default_scene();
  mss_world* b = mss_test_default_scene();
  const double K = 7.5, bad = 2.0, cap = 10.0;
  uint64_t before;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_setting(a, MSS_SETTING_ID_stiffness, &K));
  MSS_ASSERT_OK(mss_world_set_stiffness(b, K));
  assert_true(mss_world_hash(a) == mss_world_hash(b));
  before = mss_world_hash(a);
  assert_int_equal(mss_world_set_setting(a, MSS_SETTING_ID_restitution, &bad), MSS_ERR_BAD_VALUE);
  assert_non_null(strstr(mss_world_last_error(a), "restitution 2 is outside [0, 1]"));
  assert_int_equal(mss_world_set_setting(a, MSS_SETTING_ID_particle_capacity, &cap), MSS_ERR_BAD_VALUE);
  assert_non_null(strstr(mss_world_last_error(a), "particle_capacity is fixed at creation"));
  assert_int_equal(mss_world_set_setting(a, MSS_SETTING_ID_COUNT_, &K), MSS_ERR_BAD_VALUE);
  assert_int_equal(mss_world_set_setting(a, -1, &K), MSS_ERR_BAD_VALUE);
  assert_int_equal(mss_world_set_setting(a, MSS_SETTING_ID_stiffness, NULL), MSS_ERR_NULL);
  assert_true(mss_world_hash(a) == before);
  mss_world_destroy(a);
  mss_world_destroy(b);
}

/* The generated setters (one per row that can change, mss.h): each writes
 * its own field and nothing else (expected: the value given, read back by
 * mss_world_get_def, every other field as before), and refuses a value
 * outside its row's range with the row's message and the world unchanged. */
static void generated_setters_set_their_row(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world_def before, after;
  const mss_walls box = {-2.0, -1.5, 2.0, 1.5};
  uint64_t hash;
  (void)state;
  MSS_ASSERT_OK(mss_world_get_def(w, &before));
  MSS_ASSERT_OK(mss_world_set_friction(w, 0.3));
  MSS_ASSERT_OK(mss_world_set_wall_contact(w, MSS_WALL_EXACT));
  MSS_ASSERT_OK(mss_world_set_substeps(w, 7));
  MSS_ASSERT_OK(mss_world_set_auto_substeps(w, true));
  MSS_ASSERT_OK(mss_world_set_threads(w, 2));
  MSS_ASSERT_OK(mss_world_set_flush_subnormals(w, false));
  MSS_ASSERT_OK(mss_world_set_has_walls(w, false));
  MSS_ASSERT_OK(mss_world_set_walls(w, &box));
  MSS_ASSERT_OK(mss_world_set_gravity(w, 0.5, -3.0));
  MSS_ASSERT_OK(mss_world_get_def(w, &after));
  assert_true(after.friction == 0.3);
  assert_int_equal(after.wall_contact, MSS_WALL_EXACT);
  assert_int_equal(after.substeps, 7);
  assert_true(after.auto_substeps);
  assert_int_equal(after.threads, 2);
  assert_false(after.flush_subnormals);
  assert_false(after.has_walls); /* setting the box does not turn the walls on */
  assert_memory_equal(&after.walls, &box, sizeof box);
  assert_true(after.gravity[0] == 0.5 && after.gravity[1] == -3.0);
  /* the fields no setter above named are untouched */
  after.friction = before.friction, after.wall_contact = before.wall_contact;
  after.substeps = before.substeps, after.auto_substeps = before.auto_substeps;
  after.threads = before.threads, after.flush_subnormals = before.flush_subnormals;
  after.has_walls = before.has_walls, after.walls = before.walls;
  after.gravity[0] = before.gravity[0], after.gravity[1] = before.gravity[1];
  assert_memory_equal(&after, &before, sizeof before);
  hash = mss_world_hash(w);
  assert_int_equal(mss_world_set_substeps(w, 0), MSS_ERR_BAD_VALUE);
  assert_non_null(strstr(mss_world_last_error(w), "substeps 0 is outside [1, 1e+06]"));
  assert_int_equal(mss_world_set_friction(w, -1.0), MSS_ERR_BAD_VALUE);
  assert_non_null(strstr(mss_world_last_error(w), "friction -1"));
  assert_int_equal(mss_world_set_walls(w, NULL), MSS_ERR_NULL);
  assert_int_equal(mss_world_set_stiffness(NULL, 1.0), MSS_ERR_NULL);
  assert_true(mss_world_hash(w) == hash);
  mss_world_destroy(w);
}

/* Each code's kind is its table column (expected: the column, read from the
 * X-macro itself; a few spelled out; ERROR outside the table). */
static void result_kinds_are_the_table_column(void** state) {
  (void)state;
#define KIND_(name, value, kind, text) assert_int_equal(mss_result_kind_of(name), kind);
  MSS_RESULT_TABLE(KIND_)
#undef KIND_
  assert_int_equal(mss_result_kind_of(MSS_ERR_BAD_INDEX), MSS_KIND_INDEX);
  assert_int_equal(mss_result_kind_of(MSS_ERR_FULL), MSS_KIND_CAPACITY);
  assert_int_equal(mss_result_kind_of(MSS_ERR_FILE_FORMAT), MSS_KIND_FILE_FORMAT);
  assert_int_equal(mss_result_kind_of((mss_result)MSS_RESULT_COUNT_), MSS_KIND_ERROR);
  assert_int_equal(mss_result_kind_of((mss_result)-1), MSS_KIND_ERROR);
}

/* The names the bindings, the viewer and the files use come from the core. */
static void names_of_codes_and_integrators(void** state) {
  mss_integrator it = MSS_EULER;
  int i;
  (void)state;
  assert_string_equal(mss_result_name(MSS_ERR_FULL), "MSS_ERR_FULL");
  assert_string_equal(mss_result_name((mss_result)999), "MSS_UNKNOWN");
  for (i = 0; i < MSS_INTEGRATOR_COUNT_; i++) {
    MSS_ASSERT_OK(mss_integrator_from_name(mss_integrator_name((mss_integrator)i), &it));
    assert_int_equal(it, i);
  }
  MSS_ASSERT_OK(mss_integrator_from_name("modified_euler", &it));
  assert_int_equal(it, MSS_SEMI_IMPLICIT);
  assert_int_equal(mss_integrator_from_name("leapfrog", &it), MSS_ERR_BAD_INTEGRATOR);
  assert_null(mss_integrator_name((mss_integrator)MSS_INTEGRATOR_COUNT_));
}

/* Values each in range whose products cannot be simulated are refused, each
 * leaving the state hash unchanged (EXPECT_REFUSED), by the one rule of
 * mss__limits_of (docs/physics.md, 1.8): a weight m g that overflows
 * (1.7e308 kg under 9.8 m/s^2 is 1.67e309 N), a radius whose contact lines
 * leave no room in the box (2 (r + eps) >= its side: 2 m high here), a
 * spring whose energy in the box overflows (k (D + l)^2, D the diagonal);
 * the same values are accepted where they can be simulated (no gravity, no
 * walls). */
static void refuses_what_cannot_be_simulated(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_particle_def p = mss_default_particle_def();
  mss_spring_def sd = mss_default_spring_def();
  double xy[4] = {0.0, 0.0, 0.1, 0.0}, masses[2] = {0.01, 1.7e308};
  mss_walls small = {-0.5, -0.5, 0.5, 0.5};
  (void)state;
  p.mass = 1.7e308;
  EXPECT_REFUSED(w, MSS_ERR_BAD_MASS, mss_world_add_particle(w, &p, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_MASS, mss_world_add_particles(w, 2, xy, NULL, masses, NULL, NULL, NULL));
  p = mss_default_particle_def();
  p.radius = 1.0; /* 2 (1 + 1e-6) >= 2, the box's height */
  EXPECT_REFUSED(w, MSS_ERR_BAD_RADIUS, mss_world_add_particle(w, &p, NULL));
  p.radius = 0.999;
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  /* the settings against the scene: walls too small for that radius, an
   * epsilon that takes the room, gravity that overflows a weight */
  EXPECT_REFUSED(w, MSS_ERR_BAD_WALLS, mss_world_set_walls(w, &small));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_contact_epsilon(w, 0.01)); /* a value, not the walls */
  p = mss_default_particle_def();
  p.mass = 1e300;
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL)); /* 9.8e300 N */
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_gravity(w, 0.0, -1e10));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_gravity(w, 1e10, 0.0));
  /* a spring of k = 1e308 in a box of diagonal 3.33 m */
  sd.a = 1;
  sd.b = 2;
  sd.derived_stiffness = 0;
  sd.stiffness = 1e308;
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_add_spring(w, &sd, NULL));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_drag_stiffness(w, 1e308));
  mss_world_destroy(w);
  /* where they can be simulated they are accepted: no gravity, no walls */
  w = mss_test_empty(0.0, 0);
  p = mss_default_particle_def();
  p.mass = 1.7e308;
  p.radius = 5.0;
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  p.x = 1.0;
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  sd.a = 0;
  sd.b = 1;
  MSS_ASSERT_OK(mss_world_add_spring(w, &sd, NULL));
  /* and the walls or gravity that would make them unsimulatable are refused */
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_gravity(w, 0.0, -9.8));
  MSS_ASSERT_OK(mss_world_set_walls(w, &small)); /* the box is kept while the walls are off */
  EXPECT_REFUSED(w, MSS_ERR_BAD_WALLS, mss_world_set_has_walls(w, true));
  mss_world_destroy(w);
}

/* What the state arrays are written with goes through the same rule at the
 * next step: a mass whose weight overflows, a radius that does not fit, is
 * BAD_STATE and nothing moves. */
static void state_arrays_that_cannot_be_simulated_are_refused(void** state) {
  mss_world* w = mss_test_default_scene();
  (void)state;
  mss_world_masses(w)[2] = 1.7e308;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 1.0 / 60.0, 1));
  mss_world_masses(w)[2] = 0.01;
  mss_world_radii(w)[2] = 1.0;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_step(w, 1.0 / 60.0, 1));
  mss_world_radii(w)[2] = 0.02;
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  mss_world_destroy(w);
}

/* Infinite energy is UNSTABLE, with walls and the guard off: every step
 * either succeeds with a finite energy or returns UNSTABLE with the state as
 * before it. The default scene at K = 1e300 (omega h about 1e149: the first
 * steps fling the particles, which the walls keep in the box at speeds whose
 * kinetic energy overflows) goes UNSTABLE within 50 steps. At gravity -1e307
 * the chain falls onto the floor within the first step and rests there (the
 * resting contact stops the normal speed g h = 1.7e305 m/s): its energy stays
 * finite (-3.9e305 J, all gravity), so stepping on is right. */
static void infinite_energy_is_unstable(void** state) {
  int scene;
  (void)state;
  for (scene = 0; scene < 2; scene++) {
    mss_world* w = mss_test_default_scene();
    int s, unstable = 0;
    if (scene == 0) {
      MSS_ASSERT_OK(mss_world_set_stiffness(w, 1e300));
    } else {
      MSS_ASSERT_OK(mss_world_set_gravity(w, 0.0, -1e307));
    }
    for (s = 0; s < 50 && !unstable; s++) {
      const uint64_t before = mss_world_hash(w);
      const mss_result r = mss_world_step(w, 1.0 / 60.0, 1);
      mss_energy e;
      if (r == MSS_ERR_UNSTABLE) {
        assert_true(mss_world_hash(w) == before);
        unstable = 1;
        continue;
      }
      MSS_ASSERT_OK(r);
      MSS_ASSERT_OK(mss_world_energy(w, &e));
      if (!isfinite(e.total)) fail_msg("scene %d: step %d returned OK with energy %g", scene, s, e.total);
    }
    if (scene == 0 && !unstable) fail_msg("K = 1e300: never UNSTABLE");
    mss_world_destroy(w);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(refused_settings_name_the_value),
    cmocka_unit_test(setting_ids_are_the_rows_indices),
    cmocka_unit_test(result_kinds_are_the_table_column),
    cmocka_unit_test(set_setting_by_id_is_the_shorthands_rule),
    cmocka_unit_test(generated_setters_set_their_row),
      cmocka_unit_test(names_of_codes_and_integrators),
    cmocka_unit_test(create_rejects_bad_definitions),
    cmocka_unit_test(setters_reject_bad_values),
    cmocka_unit_test(add_particle_rejects_bad_values_and_full_world),
    cmocka_unit_test(add_spring_rejects_bad_values),
    cmocka_unit_test(step_rejects_bad_arguments_and_bad_state),
    cmocka_unit_test(every_bad_value_at_every_index_is_refused),
    cmocka_unit_test(an_infinite_energy_after_the_step_is_undone_at_every_index),
    cmocka_unit_test(the_last_sub_step_of_a_wave_takes_the_probe),
    cmocka_unit_test(unstable_step_restores_previous_state),
    cmocka_unit_test(failed_first_step_leaves_world_unchanged),
    cmocka_unit_test(energy_guard_reports_runaway),
    cmocka_unit_test(editing_rejects_bad_arguments),
    cmocka_unit_test(review_overflow_subnormal_and_walls),
    cmocka_unit_test(every_code_has_a_distinct_message),
    cmocka_unit_test(refuses_what_cannot_be_simulated),
    cmocka_unit_test(state_arrays_that_cannot_be_simulated_are_refused),
    cmocka_unit_test(infinite_energy_is_unstable),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

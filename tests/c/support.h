/* SPDX-License-Identifier: MIT */
/* Shared helpers of the C tests: cmocka, a double comparison that prints both
 * values, and the specification's default scene. */
#ifndef MSS_TEST_SUPPORT_H
#define MSS_TEST_SUPPORT_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "mss/mss.h"

#define MSS_ASSERT_OK(expr) assert_int_equal((expr), MSS_OK)

/* `call` must return `code` and leave the whole-state hash of w unchanged:
 * a refused call changes nothing. */
#define EXPECT_REFUSED(w, code, call)                                                      \
  do {                                                                                     \
    const uint64_t before_ = mss_world_hash(w);                                            \
    const mss_result got_ = (call);                                                        \
    if (got_ != (code)) fail_msg("%s returned %d (%s), expected %s", #call, (int)got_,     \
                                 mss_result_string(got_), #code);                          \
    if (mss_world_hash(w) != before_) fail_msg("%s changed the world", #call);             \
  } while (0)

/* |a - b| <= tol, with both values in the failure message. */
#define assert_close(a, b, tol)                                                              \
  do {                                                                                       \
    const double a_ = (a), b_ = (b), t_ = (tol);                                             \
    if (!(fabs(a_ - b_) <= t_)) fail_msg("%s = %.17g, expected %s = %.17g within %.3g", #a, \
                                         a_, #b, b_, t_);                                    \
  } while (0)

/* The specification's default scene, from the library: course values (mass
 * 0.01 kg, radius 0.02 m, gravity (0, -9.8), K = 1, restitution 0.75) in a box
 * x in [-4/3, 4/3] (a 4:3 window), y in [-1, 1]; particle 0 nailed at
 * (-0.3, 0.6), particles 1..4 at (-0.3 + 0.15 i, 0.6); springs i - (i + 1). */
#define MSS_TEST_CHAIN (MSS_DEFAULT_CHAIN_FREE + 1)

static inline mss_world* mss_test_default_scene(void) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  def.walls.xmin = -4.0 / 3.0;
  def.walls.xmax = 4.0 / 3.0;
  def.particle_capacity = 64;
  def.spring_capacity = 64;
  if (mss_world_create(&def, &w) != MSS_OK) return NULL;
  if (mss_world_add_default_chain(w, NULL) != MSS_OK) return NULL;
  return w;
}

/* A world with no walls and no gravity unless asked, for the model problems. */
static inline mss_world* mss_test_empty(double gy, int walls) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  def.gravity[1] = gy;
  def.has_walls = walls;
  if (mss_world_create(&def, &w) != MSS_OK) return NULL;
  return w;
}

static inline int32_t mss_test_particle(mss_world* w, double x, double y, double vx, double vy, double mass,
                                        int nailed) {
  mss_particle_def p = mss_default_particle_def();
  int32_t i = -1;
  p.x = x;
  p.y = y;
  p.vx = vx;
  p.vy = vy;
  p.mass = mass;
  p.nailed = nailed;
  if (mss_world_add_particle(w, &p, &i) != MSS_OK) return -1;
  return i;
}

static inline int32_t mss_test_spring(mss_world* w, int32_t a, int32_t b, double k) {
  mss_spring_def s = mss_default_spring_def();
  int32_t j = -1;
  s.a = a;
  s.b = b;
  if (k >= 0.0) {
    s.derived_stiffness = 0;
    s.stiffness = k;
  }
  if (mss_world_add_spring(w, &s, &j) != MSS_OK) return -1;
  return j;
}

/* The model problem: a particle of mass m at 1 + x0 on the x axis, joined to
 * a nail at the origin by a spring of rest length 1 and stiffness k; no
 * gravity, no walls. */
static inline mss_world* mss_test_nail_spring(double m, double k, double x0) {
  mss_world* w = mss_test_empty(0.0, 0);
  mss_spring_def s = mss_default_spring_def();
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 1);
  mss_test_particle(w, 1.0 + x0, 0.0, 0.0, 0.0, m, 0);
  s.a = 0;
  s.b = 1;
  s.rest_from_distance = 0;
  s.rest_length = 1.0;
  s.derived_stiffness = 0;
  s.stiffness = k;
  mss_world_add_spring(w, &s, NULL);
  return w;
}

#endif

/* SPDX-License-Identifier: MIT */
/* The invariant every fuzz target checks after every call: the world is
 * valid whatever was asked of it. Aborts (a libFuzzer crash) with a message
 * naming what broke. Public API only. */
#ifndef MSS_FUZZ_CHECK_WORLD_H
#define MSS_FUZZ_CHECK_WORLD_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mss/mss.h"

#define MSS_FUZZ_REQUIRE(cond, ...)            \
  do {                                         \
    if (!(cond)) {                             \
      fprintf(stderr, "invariant broken: ");   \
      fprintf(stderr, __VA_ARGS__);            \
      fprintf(stderr, " (%s)\n", #cond);       \
      abort();                                 \
    }                                          \
  } while (0)

static inline int mss_fuzz_finite(double v) { return isfinite(v) != 0; }

/* Counts in range, every value finite and in its domain, every spring end a
 * live particle, no self or duplicate spring, settings valid, the history
 * within its bound. */
static inline void mss_fuzz_check_world(const mss_world* w) {
  const int drag = mss_world_drag_target(w) >= 0;
  const int32_t n = mss_world_particle_count(w), m = mss_world_spring_count(w);
  const double* x = mss_world_positions_const(w);
  const double* v = mss_world_velocities_const(w);
  const double* mass = mss_world_masses_const(w);
  const double* radius = mss_world_radii_const(w);
  const uint8_t* nailed = mss_world_nailed_const(w);
  const int32_t* ends = mss_world_spring_ends(w);
  const double* rest = mss_world_rest_lengths(w);
  const double* k = mss_world_stiffnesses(w);
  const uint8_t* derived = mss_world_derived_flags(w);
  mss_world_def d;
  mss_history_info h;
  int32_t i, j;
  MSS_FUZZ_REQUIRE(mss_world_get_def(w, &d) == MSS_OK, "get_def");
  MSS_FUZZ_REQUIRE(n >= 0 && n <= d.particle_capacity + drag, "particle count %d of %d", (int)n,
                   (int)d.particle_capacity);
  MSS_FUZZ_REQUIRE(m >= 0 && m <= d.spring_capacity + drag, "spring count %d of %d", (int)m, (int)d.spring_capacity);
  MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.gravity[0]) && mss_fuzz_finite(d.gravity[1]), "gravity");
  MSS_FUZZ_REQUIRE(d.has_walls == 0 || d.has_walls == 1, "has_walls");
  if (d.has_walls) {
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.walls.xmin) && mss_fuzz_finite(d.walls.xmax) && d.walls.xmin < d.walls.xmax,
                     "walls x");
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.walls.ymin) && mss_fuzz_finite(d.walls.ymax) && d.walls.ymin < d.walls.ymax,
                     "walls y");
  }
  MSS_FUZZ_REQUIRE(d.restitution >= 0.0 && d.restitution <= 1.0, "restitution");
  MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.contact_epsilon) && d.contact_epsilon >= 0.0, "contact epsilon");
  MSS_FUZZ_REQUIRE((int)d.integrator >= 0 && (int)d.integrator < MSS_INTEGRATOR_COUNT_, "integrator");
  MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.point_damping) && d.point_damping >= 0.0, "point damping");
  MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.spring_damping) && d.spring_damping >= 0.0, "spring damping");
  MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.stiffness) && d.stiffness > 0.0, "K");
  MSS_FUZZ_REQUIRE(mss_fuzz_finite(d.drag_stiffness) && d.drag_stiffness > 0.0, "drag stiffness");
  for (i = 0; i < n; i++) {
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(x[2 * i]) && mss_fuzz_finite(x[2 * i + 1]), "particle %d position", (int)i);
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(v[2 * i]) && mss_fuzz_finite(v[2 * i + 1]), "particle %d velocity", (int)i);
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(mass[i]) && mass[i] > 0.0, "particle %d mass", (int)i);
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(radius[i]) && radius[i] >= 0.0, "particle %d radius", (int)i);
    MSS_FUZZ_REQUIRE(nailed[i] <= 1, "particle %d nailed flag", (int)i);
  }
  for (j = 0; j < m; j++) {
    const int32_t a = ends[2 * j], b = ends[2 * j + 1];
    MSS_FUZZ_REQUIRE(a >= 0 && a < n && b >= 0 && b < n, "spring %d ends %d %d of %d", (int)j, (int)a, (int)b,
                     (int)n);
    MSS_FUZZ_REQUIRE(a != b, "spring %d is a self spring", (int)j);
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(rest[j]) && rest[j] >= 0.0, "spring %d rest length", (int)j);
    MSS_FUZZ_REQUIRE(mss_fuzz_finite(k[j]) && k[j] >= 0.0, "spring %d stiffness %g", (int)j, k[j]);
    MSS_FUZZ_REQUIRE(derived[j] <= 1, "spring %d derived flag", (int)j);
    if (derived[j]) MSS_FUZZ_REQUIRE(k[j] == d.stiffness / rest[j], "spring %d: derived k != K / l", (int)j);
    for (i = 0; i < j; i++) {
      const int32_t c = ends[2 * i], e = ends[2 * i + 1];
      MSS_FUZZ_REQUIRE(!((a == c && b == e) || (a == e && b == c)), "springs %d and %d are duplicates", (int)i,
                       (int)j);
    }
  }
  MSS_FUZZ_REQUIRE(mss_world_history_info(w, &h) == MSS_OK, "history info");
  MSS_FUZZ_REQUIRE(h.bytes <= h.max_bytes, "history uses %zu bytes of %zu", h.bytes, h.max_bytes);
  MSS_FUZZ_REQUIRE(h.undo_levels >= 0 && h.redo_levels >= 0 && h.undo_levels + h.redo_levels <= h.max_levels,
                   "history levels %d + %d of %d", (int)h.undo_levels, (int)h.redo_levels, (int)h.max_levels);
}

#endif

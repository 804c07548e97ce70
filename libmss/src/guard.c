/* SPDX-License-Identifier: MIT */
/* The energy guard: the energy a scene holds above the lowest gravity
 * potential it can reach, and the reference a step compares it with. */
#include <math.h>
#include <stdint.h>
#include "step.h"

/* The energy the scene holds above the lowest gravity potential it can
 * reach: kinetic + spring + (gravity - floor). The sources cannot raise it
 * (walls only take energy away), so a step that multiplies it is a runaway.
 * The floor puts every free particle at the lowest point it can reach: the
 * box corner furthest along g, or where it is if that is lower (a particle
 * placed outside the box); with no walls the fall is unbounded and the floor
 * is the lowest particle of the reference. The reference adds the work
 * gravity does over the scene's own size (the diagonal of the particles'
 * bounding box, at least 1 m), so a scene at rest on its floor, or level with
 * no walls, still has a scale to compare with. */
double mss__available_energy_above(const mss_world* w, double floor) {
  mss_energy e;
  mss_world_energy(w, &e);
  return e.kinetic + e.spring + e.gravity - floor;
}

/* The guard's pass, run at every step: kinetic + gravity + spring energy in
 * four partial sums, so that the additions do not wait on one another (the
 * guard compares the result with a factor, so its last bits do not matter;
 * mss_world_energy, which users and the automatic step read, keeps its sums
 * in order). */
static double mss__guard_energy(const mss_world* w) {
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  const double *x = w->s.x, *v = w->s.v, *m = w->s.mass, *k = w->s.k, *rest = w->s.rest;
  const uint8_t* nailed = w->s.nailed;
  const int32_t* ends = w->s.ends;
  const int32_t n = w->s.n_particles, ns = w->s.n_springs;
  double e[4] = {0.0, 0.0, 0.0, 0.0};
  int32_t i, j, lane;
  for (i = 0; i < n; i += 4) {
    for (lane = 0; lane < 4 && i + lane < n; lane++) {
      const int32_t p = i + lane;
      const double vx = v[2 * p], vy = v[2 * p + 1];
      if (!nailed[p]) e[lane] += m[p] * (0.5 * (vx * vx + vy * vy) - (gx * x[2 * p] + gy * x[2 * p + 1]));
    }
  }
  for (j = 0; j < ns; j += 4) {
    for (lane = 0; lane < 4 && j + lane < ns; lane++) {
      const int32_t s = j + lane, a = ends[2 * s], b = ends[2 * s + 1];
      const double dx = x[2 * b] - x[2 * a], dy = x[2 * b + 1] - x[2 * a + 1];
      const double stretch = sqrt(dx * dx + dy * dy) - rest[s];
      e[lane] += 0.5 * k[s] * stretch * stretch;
    }
  }
  return (e[0] + e[1]) + (e[2] + e[3]);
}

double mss__available_energy(const mss_world* w) {
  return mss__guard_energy(w) - w->guard_floor;
}

/* The floor (lowest reachable gravity potential) of the scene now, and the
 * work gravity does over its size (its scale). */
void mss__energy_floor(const mss_world* w, double* floor_out, double* scale_out) {
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  const double corner = -(gx * (gx > 0.0 ? w->s.def.walls.xmax : w->s.def.walls.xmin) +
                          gy * (gy > 0.0 ? w->s.def.walls.ymax : w->s.def.walls.ymin));
  double lowest = INFINITY, free_mass = 0.0, floor = 0.0;
  double bx0 = INFINITY, by0 = INFINITY, bx1 = -INFINITY, by1 = -INFINITY;
  int32_t i;
  for (i = 0; i < w->s.n_particles; i++) {
    const double u = -(gx * w->s.x[2 * i] + gy * w->s.x[2 * i + 1]);
    bx0 = mss__dmin(bx0, w->s.x[2 * i]);
    by0 = mss__dmin(by0, w->s.x[2 * i + 1]);
    bx1 = mss__dmax(bx1, w->s.x[2 * i]);
    by1 = mss__dmax(by1, w->s.x[2 * i + 1]);
    if (w->s.nailed[i]) continue;
    free_mass += w->s.mass[i];
    floor += w->s.mass[i] * fmin(corner, u);
    lowest = mss__dmin(lowest, u);
  }
  if (!w->s.def.has_walls) floor = free_mass > 0.0 ? free_mass * lowest : 0.0;
  *floor_out = floor;
  *scale_out = free_mass > 0.0 ? free_mass * hypot(gx, gy) * fmax(hypot(bx1 - bx0, by1 - by0), 1.0) : 0.0;
}

void mss__guard_arm(mss_world* w) {
  double scale;
  mss__energy_floor(w, &w->guard_floor, &scale);
  w->guard_ref = mss__available_energy(w) + scale;
  w->guard_armed = true;
}


/* SPDX-License-Identifier: MIT */
/* What a world can simulate: the checks of values and the limits of a settings (particle.c, spring.c, world.c). Private; not installed. */
#ifndef MSS_LIMITS_H
#define MSS_LIMITS_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"
#include "scene.h"

/* validation helpers */
bool mss__finite(double v);
/* min and max without libm's NaN rules, so they inline (and vectorise) */
static inline double mss__dmin(double a, double b) { return b < a ? b : a; }
static inline double mss__dmax(double a, double b) { return b > a ? b : a; }
static inline int32_t mss__imin(int32_t a, int32_t b) { return b < a ? b : a; }
static inline int32_t mss__imax(int32_t a, int32_t b) { return b > a ? b : a; }

/* A usable mass: finite, > 0, and with a finite inverse (no subnormals). */
bool mss__mass_ok(double m);
mss_result mss__check_walls(const mss_walls* walls);

/* What a world of settings d can simulate, beyond each value's own range:
 * the one rule of add_particle(s), add_spring(s), set_spring, set_def, the
 * scene reader and the step's state check (docs/physics.md, 1.8).
 *  - a particle's weight m g is finite (each of m |g_x|, m |g_y|);
 *  - with walls, a particle's contact lines leave room: 2 (r + eps) is less
 *    than the box's width and its height;
 *  - with walls, a spring's energy is bounded: k (D + l)^2 is finite, D the
 *    box's diagonal (1/2 k (L - l)^2 <= 1/2 k (D + l)^2 for L <= D).
 * Then, with walls, the energy is finite while the velocities are; the
 * step reports a state whose kinetic or gravity energy overflows as UNSTABLE. */
typedef struct mss__limits {
  double gmax;  /* max(|g_x|, |g_y|) */
  double room;  /* the box's smaller side less 2 eps; INFINITY without walls */
  double diag;  /* the box's diagonal; INFINITY without walls (no spring bound) */
} mss__limits;

static inline mss__limits mss__limits_of(const mss_world_def* d) {
  mss__limits l;
  const double gx = d->gravity[0] < 0.0 ? -d->gravity[0] : d->gravity[0];
  const double gy = d->gravity[1] < 0.0 ? -d->gravity[1] : d->gravity[1];
  const double wx = d->walls.xmax - d->walls.xmin, wy = d->walls.ymax - d->walls.ymin;
  l.gmax = gx > gy ? gx : gy;
  l.room = d->has_walls ? (wx < wy ? wx : wy) - 2.0 * d->contact_epsilon : INFINITY;
  l.diag = d->has_walls ? sqrt(wx * wx + wy * wy) : INFINITY;
  return l;
}
/* DBL_MAX, spelled so that this header needs no float.h */
#define MSS__DBL_MAX 1.7976931348623157e308
static inline bool mss__weight_ok(const mss__limits* l, double m) { return m * l->gmax <= MSS__DBL_MAX; }
static inline bool mss__radius_fits(const mss__limits* l, double r) { return 2.0 * r < l->room; }
static inline bool mss__spring_fits(const mss__limits* l, double k, double rest) {
  return l->diag == INFINITY || k * ((l->diag + rest) * (l->diag + rest)) <= MSS__DBL_MAX;
}
/* The particle's values, as add_particle checks them in a world of settings
 * d: NOT_FINITE, BAD_MASS (also a weight that overflows), BAD_RADIUS (also
 * one that does not fit the walls); the thread's message names the particle
 * `index` and the value refused. */
mss_result mss__check_particle(const mss_world_def* d, const mss_particle_def* p, long index);
/* A spring definition against a scene (its particle count, positions and
 * K): its rest length and stiffness, or why it is invalid; duplicates are
 * not looked at. Used by add_spring, set_spring and the scene reader. */
mss_result mss__resolve_spring(const mss_scene* s, const mss_spring_def* d, long index, double* rest, double* k);
/* Its second half: the stiffness of spring `index` with rest length `rest`
 * (m; derived: K / rest, else `stiffness`), or why it is invalid
 * (ZERO_LENGTH, NOT_FINITE, BAD_VALUE, an energy that overflows the box). */
mss_result mss__resolve_stiffness(const mss_scene* s, bool derived, double stiffness, long index, double rest,
                                  double* k);
bool mss__index_ok(const mss_world* w, int32_t i);
bool mss__spring_index_ok(const mss_world* w, int32_t j);

#endif

/* Walls: the specification's contact rule, for the four walls of a box.
 * d = (x - p_wall) . n with n the inward normal; when d < r + eps the particle
 * is pushed along n to d = r + eps, and only when it moves into the wall
 * (v . n < 0) the normal velocity is reversed and scaled by the restitution;
 * the tangent part is kept. An impact no faster than what gravity alone gave
 * the particle toward that wall in this sub-step (g_n h) is a particle at
 * rest on the wall: its normal speed becomes 0 instead of bouncing by e g_n h
 * sub-step after sub-step, so a scene settles. The tangent part then loses
 * Coulomb friction: with the friction
 * coefficient mu > 0 the contact's normal impulse |dv_n| takes mu |dv_n| from
 * the tangent speed (down to 0, never past it). A particle resting on a wall
 * gets a normal impulse of g_n h per sub-step, so it slides against a
 * deceleration of mu g_n: Coulomb's law. Applied after every
 * sub-step, and a push-out puts the particle at r + eps from the wall however
 * far past it the step took it, so no particle ends a sub-step outside the
 * box. */
#include <math.h>
#include "world_internal.h"

/* One axis: coordinate q, velocity u, the box [lo, hi] shrunk by r + eps;
 * rest_lo / rest_hi: the speed gravity gave toward each wall this sub-step
 * (an impact no faster is a rest). Returns the normal velocity change
 * |dv_n| of the contact (0 for none). */
static double mss__wall_axis(double* q, double* u, double lo, double hi, double e, double rest_lo, double rest_hi) {
  const double before = *u;
  if (*q < lo) {
    *q = lo;
    if (*u < 0.0) *u = -*u <= rest_lo ? 0.0 : -e * *u;
  }
  if (*q > hi) {
    *q = hi;
    if (*u > 0.0) *u = *u <= rest_hi ? 0.0 : -e * *u;
  }
  return fabs(*u - before);
}

/* Coulomb friction on the tangent speed t from a normal impulse dv_n. */
static void mss__wall_friction(double* t, double mu, double dvn) {
  const double take = mu * dvn;
  if (take <= 0.0) return;
  *t = fabs(*t) <= take ? 0.0 : (*t > 0.0 ? *t - take : *t + take);
}

bool mss__walls_untouched(const mss_world* w, double lox, double loy, double hix, double hiy) {
  return !w->s.def.has_walls || (lox >= 0.0 && loy >= 0.0 && hix >= 0.0 && hiy >= 0.0);
}

void mss__walls_push_out(const mss_world* w, double* x, double* v, double h) {
  const int32_t n = w->s.n_particles;
  const mss_walls b = w->s.def.walls;
  const double e = w->s.def.restitution, eps = w->s.def.contact_epsilon, mu = w->s.def.friction;
  /* the speed gravity gives toward each wall in h, with a hair of room for
   * the rounding of h f / m */
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1], room = 1.0 + 1e-9;
  const double rest_xmin = room * h * (gx < 0.0 ? -gx : 0.0), rest_xmax = room * h * (gx > 0.0 ? gx : 0.0);
  const double rest_ymin = room * h * (gy < 0.0 ? -gy : 0.0), rest_ymax = room * h * (gy > 0.0 ? gy : 0.0);
  const double* r = w->s.radius;
  const uint8_t* nailed = w->s.nailed;
  int32_t i;
  if (!w->s.def.has_walls) return;
  for (i = 0; i < n; i++) {
    const double gap = r[i] + eps;
    double dvx, dvy;
    if (nailed[i]) continue; /* a nail holds a particle wherever it is */
    dvx = mss__wall_axis(&x[2 * i], &v[2 * i], b.xmin + gap, b.xmax - gap, e, rest_xmin, rest_xmax);
    dvy = mss__wall_axis(&x[2 * i + 1], &v[2 * i + 1], b.ymin + gap, b.ymax - gap, e, rest_ymin, rest_ymax);
    if (mu > 0.0) {
      /* the floor and the ceiling brake the x speed, the side walls the y speed */
      mss__wall_friction(&v[2 * i], mu, dvy);
      mss__wall_friction(&v[2 * i + 1], mu, dvx);
    }
  }
}

void mss__walls_enforce(const mss_world* w, double* x, double* v, double h) {
  const int32_t n = w->s.n_particles;
  const double* r = w->s.radius;
  const mss_walls b = w->s.def.walls;
  const double eps = w->s.def.contact_epsilon;
  double lox = INFINITY, loy = INFINITY, hix = INFINITY, hiy = INFINITY;
  int32_t i;
  if (!w->s.def.has_walls) return;
  for (i = 0; i < n; i++) {
    const double gap = r[i] + eps;
    lox = mss__dmin(lox, x[2 * i] - (b.xmin + gap));
    loy = mss__dmin(loy, x[2 * i + 1] - (b.ymin + gap));
    hix = mss__dmin(hix, (b.xmax - gap) - x[2 * i]);
    hiy = mss__dmin(hiy, (b.ymax - gap) - x[2 * i + 1]);
  }
  if (!mss__walls_untouched(w, lox, loy, hix, hiy)) mss__walls_push_out(w, x, v, h);
}

bool mss_world_inside_walls(const mss_world* w) {
  int32_t i;
  if (!w) return false;
  if (!w->s.def.has_walls) return true;
  for (i = 0; i < w->s.n_particles; i++) {
    const double px = w->s.x[2 * i], py = w->s.x[2 * i + 1], r = w->s.radius[i];
    if (w->s.nailed[i]) continue;
    if (!(px - r >= w->s.def.walls.xmin && px + r <= w->s.def.walls.xmax && py - r >= w->s.def.walls.ymin &&
          py + r <= w->s.def.walls.ymax)) {
      return false;
    }
  }
  return true;
}

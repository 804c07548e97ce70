/* Walls: the specification's contact rule, for the four walls of a box.
 * d = (x - p_wall) . n with n the inward normal; when d < r + eps the particle
 * is pushed along n to d = r + eps, and only when it moves into the wall
 * (v . n < 0) the normal velocity is reversed and scaled by the restitution;
 * the tangent part is kept. Applied after every sub-step, and a push-out puts
 * the particle at r + eps from the wall however far past it the step took it,
 * so no particle ends a sub-step outside the box. */
#include <math.h>
#include "world_internal.h"

/* One axis: coordinate q, velocity u, the box [lo, hi] shrunk by r + eps. */
static void mss__wall_axis(double* q, double* u, double lo, double hi, double e) {
  if (*q < lo) {
    *q = lo;
    if (*u < 0.0) *u = -e * *u;
  }
  if (*q > hi) {
    *q = hi;
    if (*u > 0.0) *u = -e * *u;
  }
}

bool mss__walls_untouched(const mss_world* w, double lox, double loy, double hix, double hiy) {
  return !w->s.def.has_walls || (lox >= 0.0 && loy >= 0.0 && hix >= 0.0 && hiy >= 0.0);
}

void mss__walls_push_out(const mss_world* w, double* x, double* v) {
  const int32_t n = w->s.n_particles;
  const mss_walls b = w->s.def.walls;
  const double e = w->s.def.restitution, eps = w->s.def.contact_epsilon;
  const double* r = w->s.radius;
  const uint8_t* nailed = w->s.nailed;
  int32_t i;
  if (!w->s.def.has_walls) return;
  for (i = 0; i < n; i++) {
    const double gap = r[i] + eps;
    if (nailed[i]) continue; /* a nail holds a particle wherever it is */
    mss__wall_axis(&x[2 * i], &v[2 * i], b.xmin + gap, b.xmax - gap, e);
    mss__wall_axis(&x[2 * i + 1], &v[2 * i + 1], b.ymin + gap, b.ymax - gap, e);
  }
}

void mss__walls_enforce(const mss_world* w, double* x, double* v) {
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
  if (!mss__walls_untouched(w, lox, loy, hix, hiy)) mss__walls_push_out(w, x, v);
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

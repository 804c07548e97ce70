/* SPDX-License-Identifier: MIT */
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
#include <string.h>
#include "world_internal.h"

/* One axis: coordinate q, velocity u, the box [lo, hi] shrunk by r + eps;
 * rest_lo / rest_hi: the speed gravity gave toward each wall this sub-step
 * (an impact no faster is a rest); g_lo / g_hi: gravity toward each wall
 * when the speed at the crossing is wanted (else 0). A particle found d past
 * the line, moving in at u, crossed it at sqrt(u^2 - 2 g d): that is the
 * speed the restitution reverses, so the push back to the line gives no
 * energy (the push alone would add m g d each bounce, and an integrator
 * that flies a bounce exactly, as RK4 and Verlet do, would hop for ever).
 * Returns the normal velocity change |dv_n| of the contact (0 for none). */
static double mss__wall_axis(double* q, double* u, double lo, double hi, double e, double rest_lo, double rest_hi,
                             double g_lo, double g_hi) {
  const double before = *u;
  if (*q < lo) {
    if (*u < 0.0) {
      const double in2 = *u * *u - 2.0 * g_lo * (lo - *q);
      const double in = g_lo > 0.0 ? (in2 > 0.0 ? sqrt(in2) : 0.0) : -*u;
      *u = in <= rest_lo ? 0.0 : e * in;
    }
    *q = lo;
  }
  if (*q > hi) {
    if (*u > 0.0) {
      const double in2 = *u * *u - 2.0 * g_hi * (*q - hi);
      const double in = g_hi > 0.0 ? (in2 > 0.0 ? sqrt(in2) : 0.0) : *u;
      *u = in <= rest_hi ? 0.0 : -e * in;
    }
    *q = hi;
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

/* The clamp rule with restitution e. */
static void mss__push_out(const mss_world* w, double* x, double* v, double h, double e) {
  const int32_t n = w->s.n_particles;
  const mss_walls b = w->s.def.walls;
  const double eps = w->s.def.contact_epsilon, mu = w->s.def.friction;
  /* the speed gravity gives toward each wall in h, with a hair of room for
   * the rounding of h f / m */
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1], room = 1.0 + 1e-9;
  const double rest_xmin = room * h * (gx < 0.0 ? -gx : 0.0), rest_xmax = room * h * (gx > 0.0 ? gx : 0.0);
  const double rest_ymin = room * h * (gy < 0.0 ? -gy : 0.0), rest_ymax = room * h * (gy > 0.0 ? gy : 0.0);
  /* the speed at the crossing for every integrator but semi-implicit Euler,
   * whose flight falls short of the exact one and so settles under the
   * specification's rule as it is (its bits are the specification's) */
  const double cross = w->s.def.integrator == MSS_SEMI_IMPLICIT ? 0.0 : 1.0;
  const double* r = w->s.radius;
  const uint8_t* nailed = w->s.nailed;
  int32_t i;
  if (!w->s.def.has_walls) return;
  for (i = 0; i < n; i++) {
    const double gap = r[i] + eps;
    double dvx, dvy;
    if (nailed[i]) continue; /* a nail holds a particle wherever it is */
    dvx = mss__wall_axis(&x[2 * i], &v[2 * i], b.xmin + gap, b.xmax - gap, e, rest_xmin, rest_xmax,
                         cross * mss__dmax(-gx, 0.0), cross * mss__dmax(gx, 0.0));
    dvy = mss__wall_axis(&x[2 * i + 1], &v[2 * i + 1], b.ymin + gap, b.ymax - gap, e, rest_ymin, rest_ymax,
                         cross * mss__dmax(-gy, 0.0), cross * mss__dmax(gy, 0.0));
    if (mu > 0.0) {
      /* the floor and the ceiling brake the x speed, the side walls the y speed */
      mss__wall_friction(&v[2 * i], mu, dvy);
      mss__wall_friction(&v[2 * i + 1], mu, dvx);
    }
  }
}

void mss__walls_push_out(const mss_world* w, double* x, double* v, double h) {
  mss__push_out(w, x, v, h, w->s.def.restitution);
}

void mss__walls_hold(const mss_world* w, double* x, double* v, double h) { mss__push_out(w, x, v, h, 0.0); }

/* ---- exact contact (MSS_WALL_EXACT) ----------------------------------------
 *
 * Within a sub-step each coordinate of a particle is taken to move from its
 * start (q_s, v_s) at the sub-step's mean acceleration alpha, from the
 * velocity change (v - v_s) / (vscale h): q(t) = q_s + v_s t + alpha t^2 / 2
 * (for velocity Verlet and RK4 under constant acceleration this is their own
 * exact path, and q(h) their end position). A coordinate whose path stays
 * inside and whose integrator's end is inside is left as it is; one whose
 * path stays inside but whose end is not (the first-order integrators' end
 * differs from the path by O(h^2)) gets the clamp rule. The flight is followed through
 * every impact on the two walls of the axis: at each impact time the particle
 * is on the wall line, its normal speed is reversed and scaled by e, and it
 * flies on. A particle whose bounces would sum to rest within the sub-step
 * (they shrink by e each time, a geometric series) rests on the wall for the
 * rest of it. After MSS__EXACT_BOUNCES impacts the rest of the sub-step is
 * flown and the clamp rule applied: no particle ever ends outside. */
#define MSS__EXACT_BOUNCES 64

/* The first t in (0, T] where c + b t + a2 t^2 = 0 (c >= 0: the gap to a
 * wall line), or INFINITY. The stable form of the quadratic formula. */
static double mss__first_crossing(double c, double b, double a2, double T) {
  double t = INFINITY;
  if (a2 == 0.0) {
    if (b < 0.0) t = -c / b;
  } else {
    const double disc = b * b - 4.0 * a2 * c;
    if (disc >= 0.0) {
      const double sq = sqrt(disc);
      const double q = -0.5 * (b + (b >= 0.0 ? sq : -sq));
      const double r1 = q / a2, r2 = q != 0.0 ? c / q : INFINITY;
      if (r1 > 0.0) t = r1;
      if (r2 > 0.0 && r2 < t) t = r2;
    }
  }
  return t <= T ? t : INFINITY;
}

/* One axis of one particle: start q_s, initial slope u0, acceleration alpha,
 * over h, between the contact lines lo < hi. Writes the end position and
 * velocity of the flight into *q, *u; returns the sum of the impacts'
 * normal velocity changes (with the push that holds a resting particle), and
 * the time of the first impact in *first (-1 for none). */
static double mss__exact_axis(double* q, double* u, double qs, double u0, double alpha, double h, double lo, double hi,
                              double e, double* first) {
  double t = 0.0, p = qs < lo ? lo : (qs > hi ? hi : qs), s = u0, impulse = 0.0;
  int n;
  *first = -1.0;
  for (n = 0; n < MSS__EXACT_BOUNCES && t < h; n++) {
    const double rem = h - t;
    double tau, wall, s_in, s_out;
    int low;
    if (p <= lo && (s < 0.0 || (s == 0.0 && alpha < 0.0))) {
      tau = 0.0;
      low = 1;
    } else if (p >= hi && (s > 0.0 || (s == 0.0 && alpha > 0.0))) {
      tau = 0.0;
      low = 0;
    } else {
      const double tl = mss__first_crossing(p - lo, s, 0.5 * alpha, rem);
      const double th = mss__first_crossing(hi - p, -s, -0.5 * alpha, rem);
      if (tl == INFINITY && th == INFINITY) break;
      low = tl <= th;
      tau = low ? tl : th;
    }
    wall = low ? lo : hi;
    s_in = s + alpha * tau;
    t += tau;
    if (*first < 0.0) *first = t;
    p = wall;
    s_out = -e * s_in;
    impulse += fabs(s_out - s_in);
    s = s_out;
    {
      /* pressed on this wall (alpha toward it): the bounces take 2 |s| /
       * |alpha| each, shrinking by e, so they sum to rest within what is left
       * when 2 |s| / ((1 - e) |alpha|) <= h - t */
      const double toward = low ? -alpha : alpha;
      if (toward > 0.0 && (s == 0.0 || (e < 1.0 && 2.0 * fabs(s) <= (1.0 - e) * toward * (h - t)))) {
        impulse += fabs(s) + toward * (h - t);
        s = 0.0;
        t = h;
      }
    }
  }
  if (t < h) {
    const double rem = h - t;
    p += s * rem + 0.5 * alpha * rem * rem;
    s += alpha * rem;
    /* past the cap: the clamp rule keeps it inside */
    if (p < lo) {
      p = lo;
      if (s < 0.0) s = -e * s;
    } else if (p > hi) {
      p = hi;
      if (s > 0.0) s = -e * s;
    }
  }
  *q = p;
  *u = s;
  return impulse;
}

/* Coulomb friction from a normal impulse dvn at time `first` of the
 * sub-step on the tangent coordinate (position *q, velocity *u, start slope
 * u0, acceleration alpha): the tangent speed at that time loses mu dvn (to 0,
 * never past it), and the position the change over the rest of the sub-step,
 * kept between the contact lines. */
static void mss__exact_friction(double* q, double* u, double u0, double alpha, double h, double first, double mu,
                                double dvn, double lo, double hi) {
  double at, d;
  if (first < 0.0 || !(mu * dvn > 0.0)) return;
  at = u0 + alpha * first;
  d = at;
  mss__wall_friction(&d, mu, dvn);
  d -= at;
  *u += d;
  *q += d * (h - first);
  if (lo <= hi) *q = *q < lo ? lo : (*q > hi ? hi : *q);
}

static void mss__walls_exact(const mss_world* w, double* x, double* v, double h, double vscale) {
  const int32_t n = w->s.n_particles;
  const mss_walls b = w->s.def.walls;
  const double e = w->s.def.restitution, eps = w->s.def.contact_epsilon, mu = w->s.def.friction;
  const double* xs = w->wall_xs;
  const double* vs = w->wall_vs;
  const double* r = w->s.radius;
  const uint8_t* nailed = w->s.nailed;
  int32_t i;
  for (i = 0; i < n; i++) {
    const double gap = r[i] + eps;
    const double lo[2] = {b.xmin + gap, b.ymin + gap}, hi[2] = {b.xmax - gap, b.ymax - gap};
    double alpha[2], u0[2], q[2], u[2], dvn[2], first[2];
    int k, touched = 0, path_inside;
    if (nailed[i]) continue;
    for (k = 0; k < 2; k++) {
      const double qs = xs[2 * i + k], qe = x[2 * i + k];
      alpha[k] = (v[2 * i + k] - vs[2 * i + k]) / (vscale * h);
      u0[k] = vs[2 * i + k];
      dvn[k] = 0.0;
      first[k] = -1.0;
      q[k] = qe;
      u[k] = u0[k] + alpha[k] * h;
      {
        /* a path that stays strictly inside needs no flight */
        const double tl = qs > lo[k] ? mss__first_crossing(qs - lo[k], u0[k], 0.5 * alpha[k], h) : 0.0;
        const double th = qs < hi[k] ? mss__first_crossing(hi[k] - qs, -u0[k], -0.5 * alpha[k], h) : 0.0;
        if (tl == INFINITY && th == INFINITY && qe >= lo[k] && qe <= hi[k]) continue;
        path_inside = tl == INFINITY && th == INFINITY;
      }
      if (!(lo[k] < hi[k]) || path_inside) {
        /* the radius leaves no room on this axis, or only the end is out: the clamp rule */
        double qq = qe, uu = v[2 * i + k];
        dvn[k] = mss__wall_axis(&qq, &uu, lo[k], hi[k], e, 0.0, 0.0, 0.0, 0.0);
        if (qq != qe || uu != v[2 * i + k]) {
          x[2 * i + k] = qq;
          v[2 * i + k] = uu;
        }
        continue;
      }
      dvn[k] = mss__exact_axis(&q[k], &u[k], qs, u0[k], alpha[k], h, lo[k], hi[k], e, &first[k]);
      /* the integrator's velocity variable takes the flight's change */
      v[2 * i + k] += u[k] - (u0[k] + alpha[k] * h);
      x[2 * i + k] = q[k];
      touched = 1;
    }
    if (touched && mu > 0.0) {
      /* the floor and the ceiling brake the x speed, the side walls the y speed */
      mss__exact_friction(&x[2 * i], &v[2 * i], u0[0], alpha[0], h, first[1], mu, dvn[1], lo[0], hi[0]);
      mss__exact_friction(&x[2 * i + 1], &v[2 * i + 1], u0[1], alpha[1], h, first[0], mu, dvn[0], lo[1], hi[1]);
    }
  }
}

void mss__walls_contact(const mss_world* w, double* x, double* v, double h, double vscale) {
  if (!w->s.def.has_walls) return;
  if (w->s.def.wall_contact == MSS_WALL_EXACT) {
    mss__walls_exact(w, x, v, h, vscale);
  } else {
    mss__walls_push_out(w, x, v, h);
  }
}

void mss__walls_keep(mss_world* w) {
  const size_t bytes = 2 * (size_t)w->s.n_particles * sizeof(double);
  memcpy(w->wall_xs, w->s.x, bytes);
  memcpy(w->wall_vs, w->s.v, bytes);
}

void mss__walls_enforce(const mss_world* w, double* x, double* v, double h, double vscale) {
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
  if (w->s.def.wall_contact == MSS_WALL_EXACT) {
    /* a path may leave and come back within the sub-step: every particle is looked at */
    mss__walls_exact(w, x, v, h, vscale);
  } else if (!mss__walls_untouched(w, lox, loy, hix, hiy)) {
    mss__walls_push_out(w, x, v, h);
  }
}

void mss__walls_settle(const mss_world* w, const double* x, double* v, double h) {
  const int32_t n = w->s.n_particles;
  const mss_walls b = w->s.def.walls;
  const double eps = w->s.def.contact_epsilon, room = 1.0 + 1e-9;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  const double lo[2] = {b.xmin, b.ymin}, hi[2] = {b.xmax, b.ymax};
  const double rest_lo[2] = {room * h * mss__dmax(-gx, 0.0), room * h * mss__dmax(-gy, 0.0)};
  const double rest_hi[2] = {room * h * mss__dmax(gx, 0.0), room * h * mss__dmax(gy, 0.0)};
  int32_t i, k;
  if (!w->s.def.has_walls) return;
  for (i = 0; i < n; i++) {
    const double gap = w->s.radius[i] + eps;
    if (w->s.nailed[i]) continue;
    for (k = 0; k < 2; k++) {
      double* u = &v[2 * i + k];
      const double q = x[2 * i + k];
      if (q <= lo[k] + gap && *u < 0.0 && -*u <= rest_lo[k]) *u = 0.0;
      if (q >= hi[k] - gap && *u > 0.0 && *u <= rest_hi[k]) *u = 0.0;
    }
  }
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

/* SPDX-License-Identifier: MIT */
/* Static obstacles: their geometry (the signed distance every contact and
 * pick reads), their edits, and the collision groups. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

/* sin and cos of a, from + - * / alone, so every CPU and libm gives the
 * same bits (libm's may differ by an ulp between them): the angle reduced
 * to [-pi/4, pi/4] by a multiple q of pi/2 (pi/2 in two parts, exact for
 * |q| < 2^20), then the Taylor series to x^17 / x^16, below an ulp there. */
void mss__sincos(double a, double* s_out, double* c_out) {
  const double two_over_pi = 0.63661977236758134308, pio2_hi = 1.5707963267341256, pio2_lo = 6.077100506506192e-11;
  const double q = floor(a * two_over_pi + 0.5);
  const double x = (a - q * pio2_hi) - q * pio2_lo;
  const double x2 = x * x;
  double s = 1.0, c = 1.0, t;
  int k;
  long quadrant;
  /* nested: sin x = x (1 - x^2/(2 3) (1 - x^2/(4 5) (1 - ...))), and cos
   * x = 1 - x^2/(1 2) (1 - x^2/(3 4) (1 - ...)), from the innermost term */
  for (k = 17; k >= 3; k -= 2) s = 1.0 - x2 / (double)(k * (k - 1)) * s;
  s = x * s;
  for (k = 16; k >= 2; k -= 2) c = 1.0 - x2 / (double)(k * (k - 1)) * c;
  quadrant = (long)fmod(q, 4.0);
  if (quadrant < 0) quadrant += 4;
  switch (quadrant) {
    case 0: break;
    case 1: t = s; s = c; c = -t; break;
    case 2: s = -s; c = -c; break;
    default: t = s; s = -c; c = t; break;
  }
  *s_out = s;
  *c_out = c;
}

mss_result mss__check_obstacle(mss_obstacle_kind kind, const double* g, long index) {
  char a[32], b[32];
  int k;
  if ((int)kind < 0 || kind >= MSS_OBSTACLE_KIND_COUNT_) {
    return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "obstacle %ld: kind %d is not a segment (0), circle (1) or box (2)",
                       index, (int)kind);
  }
  for (k = 0; k < MSS_OBSTACLE_GEOMETRY; k++) {
    if (!mss__finite(g[k])) {
      return mss__refuse(NULL, MSS_ERR_NOT_FINITE, "obstacle %ld (a %s): geometry number %d is %s", index,
                         mss__obstacle_kind_names[kind], k, MSS__NUM(a, g[k]));
    }
  }
  switch (kind) {
    case MSS_OBSTACLE_SEGMENT:
      if (g[4] < 0.0) {
        return mss__refuse(NULL, MSS_ERR_BAD_RADIUS, "obstacle %ld (a segment): radius %s must be >= 0", index,
                           MSS__NUM(a, g[4]));
      }
      if (g[0] == g[2] && g[1] == g[3] && g[4] == 0.0) {
        return mss__refuse(NULL, MSS_ERR_BAD_VALUE,
                           "obstacle %ld (a segment): from (%s, %s) to itself with radius 0 has no extent; give it a "
                           "length or a radius > 0",
                           index, MSS__NUM(a, g[0]), MSS__NUM(b, g[1]));
      }
      break;
    case MSS_OBSTACLE_CIRCLE:
      if (!(g[2] > 0.0)) {
        return mss__refuse(NULL, MSS_ERR_BAD_RADIUS, "obstacle %ld (a circle): radius %s must be > 0", index,
                           MSS__NUM(a, g[2]));
      }
      break;
    default:
      if (!(g[2] > 0.0) || !(g[3] > 0.0)) {
        return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "obstacle %ld (a box): half sizes %s and %s must be > 0", index,
                           MSS__NUM(a, g[2]), MSS__NUM(b, g[3]));
      }
      if (fabs(g[4]) > 1e6) {
        return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "obstacle %ld (a box): angle %s rad: keep it within +-1e6", index,
                           MSS__NUM(a, g[4]));
      }
      break;
  }
  return MSS_OK;
}

/* (dx, dy) / its length, or (fx, fy) for a zero vector; its length in *len. */
static void mss__unit(double dx, double dy, double fx, double fy, double* len, double* nx, double* ny) {
  const double l = sqrt(dx * dx + dy * dy);
  *len = l;
  if (l > 0.0) {
    *nx = dx / l;
    *ny = dy / l;
  } else {
    *nx = fx;
    *ny = fy;
  }
}

double mss__obstacle_distance_sc(const mss_world* w, int32_t k, const double* sc, double px, double py, double* nx,
                                  double* ny) {
  const double* g = w->s.ogeom + (size_t)k * MSS_OBSTACLE_GEOMETRY;
  double d;
  switch ((mss_obstacle_kind)w->s.okind[k]) {
    case MSS_OBSTACLE_SEGMENT: {
      const double ex = g[2] - g[0], ey = g[3] - g[1], len2 = ex * ex + ey * ey;
      double t = len2 > 0.0 ? ((px - g[0]) * ex + (py - g[1]) * ey) / len2 : 0.0, el, fx, fy;
      t = mss__dmin(mss__dmax(t, 0.0), 1.0);
      /* on the line itself: the segment's left normal */
      mss__unit(-ey, ex, 0.0, 1.0, &el, &fx, &fy);
      mss__unit(px - (g[0] + t * ex), py - (g[1] + t * ey), fx, fy, &d, nx, ny);
      return d - g[4];
    }
    case MSS_OBSTACLE_CIRCLE:
      mss__unit(px - g[0], py - g[1], 0.0, 1.0, &d, nx, ny);
      return d - g[2];
    default: {
      /* in the box's frame: p' = R(-angle) (p - c) */
      double s, c, lx, ly, qx, qy, ox, oy, lnx, lny;
      if (sc) {
        s = sc[0];
        c = sc[1];
      } else {
        mss__sincos(g[4], &s, &c);
      }
      lx = c * (px - g[0]) + s * (py - g[1]);
      ly = -s * (px - g[0]) + c * (py - g[1]);
      qx = fabs(lx) - g[2];
      qy = fabs(ly) - g[3];
      if (qx > 0.0 || qy > 0.0) {
        ox = mss__dmax(qx, 0.0);
        oy = mss__dmax(qy, 0.0);
        mss__unit(lx < 0.0 ? -ox : ox, ly < 0.0 ? -oy : oy, 0.0, 1.0, &d, &lnx, &lny);
      } else if (qx > qy) {
        d = qx;
        lnx = lx < 0.0 ? -1.0 : 1.0;
        lny = 0.0;
      } else {
        d = qy;
        lnx = 0.0;
        lny = ly < 0.0 ? -1.0 : 1.0;
      }
      *nx = c * lnx - s * lny;
      *ny = s * lnx + c * lny;
      return d;
    }
  }
}

double mss__obstacle_distance(const mss_world* w, int32_t k, double px, double py, double* nx, double* ny) {
  return mss__obstacle_distance_sc(w, k, NULL, px, py, nx, ny);
}

/* ---- edits ------------------------------------------------------------------ */

static mss_result mss__check_editing(mss_world* w) {
  if (!w) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  return MSS_OK;
}

/* Stored as given (a circle's two unused numbers too: a scene file keeps them). */
static void mss__store_obstacle(mss_world* w, int32_t i, mss_obstacle_kind kind, const double* g) {
  w->s.okind[i] = (uint8_t)kind;
  memcpy(w->s.ogeom + (size_t)i * MSS_OBSTACLE_GEOMETRY, g, MSS_OBSTACLE_GEOMETRY * sizeof(double));
}

mss_result mss_world_add_obstacle(mss_world* w, mss_obstacle_kind kind, const double* geometry, int32_t* out_index) {
  mss_result r = mss__check_editing(w);
  if (r != MSS_OK) return r;
  if (!geometry) return mss__refuse(w, MSS_ERR_NULL, NULL);
  r = mss__check_obstacle(kind, geometry, (long)w->s.n_obstacles);
  if (r != MSS_OK) return mss__refused(w, r);
  if (w->s.n_obstacles >= w->s.def.obstacle_capacity) {
    return mss__refuse_full(w, "obstacles", (long long)w->s.n_obstacles + 1, w->s.def.obstacle_capacity);
  }
  mss__history_begin_kind(w, MSS__EDIT_APPEND, 0);
  mss__store_obstacle(w, w->s.n_obstacles, kind, geometry);
  if (out_index) *out_index = w->s.n_obstacles;
  w->s.n_obstacles++;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_add_segment(mss_world* w, double x0, double y0, double x1, double y1, double radius,
                                 int32_t* out_index) {
  const double g[MSS_OBSTACLE_GEOMETRY] = {x0, y0, x1, y1, radius};
  return mss_world_add_obstacle(w, MSS_OBSTACLE_SEGMENT, g, out_index);
}

mss_result mss_world_add_circle(mss_world* w, double x, double y, double radius, int32_t* out_index) {
  const double g[MSS_OBSTACLE_GEOMETRY] = {x, y, radius, 0.0, 0.0};
  return mss_world_add_obstacle(w, MSS_OBSTACLE_CIRCLE, g, out_index);
}

mss_result mss_world_add_box(mss_world* w, double cx, double cy, double hw, double hh, double angle,
                             int32_t* out_index) {
  const double g[MSS_OBSTACLE_GEOMETRY] = {cx, cy, hw, hh, angle};
  return mss_world_add_obstacle(w, MSS_OBSTACLE_BOX, g, out_index);
}

mss_result mss_world_set_obstacle(mss_world* w, int32_t i, mss_obstacle_kind kind, const double* geometry) {
  mss_result r = mss__check_editing(w);
  if (r != MSS_OK) return r;
  if (!geometry) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (i < 0 || i >= w->s.n_obstacles) return mss__refuse_index(w, "obstacle", i, w->s.n_obstacles);
  r = mss__check_obstacle(kind, geometry, (long)i);
  if (r != MSS_OK) return mss__refused(w, r);
  mss__history_begin(w);
  mss__store_obstacle(w, i, kind, geometry);
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_remove_obstacle(mss_world* w, int32_t i) {
  mss_result r = mss__check_editing(w);
  if (r != MSS_OK) return r;
  if (i < 0 || i >= w->s.n_obstacles) return mss__refuse_index(w, "obstacle", i, w->s.n_obstacles);
  mss__history_begin(w);
  mss__scene_move_rows(&w->s, MSS__ROWS_OBSTACLES, i, i + 1, w->s.n_obstacles - 1 - i);
  w->s.n_obstacles--;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

int32_t mss_world_obstacle_count(const mss_world* w) { return w ? w->s.n_obstacles : 0; }
int32_t mss_world_obstacle_capacity(const mss_world* w) { return w ? w->s.def.obstacle_capacity : 0; }
const uint8_t* mss_world_obstacle_kinds(const mss_world* w) { return w ? w->s.okind : NULL; }
const double* mss_world_obstacle_geometry(const mss_world* w) { return w ? w->s.ogeom : NULL; }

mss_result mss_world_obstacle_distance(const mss_world* w, int32_t i, double x, double y, double* out_distance,
                                       double* out_normal) {
  double nx, ny, d;
  if (!w || !out_distance) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (i < 0 || i >= w->s.n_obstacles) return mss__refuse_index(NULL, "obstacle", i, w->s.n_obstacles);
  if (!mss__finite(x) || !mss__finite(y)) {
    char a[32], b[32];
    return mss__refuse(NULL, MSS_ERR_NOT_FINITE, "distance from (%s, %s)", MSS__NUM(a, x), MSS__NUM(b, y));
  }
  d = mss__obstacle_distance(w, i, x, y, &nx, &ny);
  *out_distance = d;
  if (out_normal) {
    out_normal[0] = nx;
    out_normal[1] = ny;
  }
  return MSS_OK;
}

mss_result mss_world_pick_obstacle(const mss_world* w, double x, double y, double radius, int32_t* out_index) {
  double best = INFINITY, nx, ny;
  int32_t k, found = -1;
  if (!w || !out_index) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (!mss__finite(x) || !mss__finite(y) || !mss__finite(radius) || radius < 0.0) {
    char a[32], b[32], c[32];
    return mss__refuse(NULL, mss__finite(x) && mss__finite(y) && mss__finite(radius) ? MSS_ERR_BAD_VALUE : MSS_ERR_NOT_FINITE,
                       "pick an obstacle at (%s, %s) within radius %s: finite numbers, radius >= 0", MSS__NUM(a, x),
                       MSS__NUM(b, y), MSS__NUM(c, radius));
  }
  for (k = 0; k < w->s.n_obstacles; k++) {
    const double d = mss__dmax(mss__obstacle_distance(w, k, x, y, &nx, &ny), 0.0);
    if (d <= radius && d < best) {
      best = d;
      found = k;
    }
  }
  *out_index = found;
  return MSS_OK;
}

int32_t* mss_world_groups(mss_world* w) { return w ? w->s.group : NULL; }
const int32_t* mss_world_groups_const(const mss_world* w) { return w ? w->s.group : NULL; }

mss_result mss_world_set_group(mss_world* w, int32_t i, int32_t group) {
  mss_result r = mss__check_editing(w);
  if (r != MSS_OK) return r;
  if (!mss__index_ok(w, i)) return mss__refuse_index(w, "particle", i, w->s.n_particles);
  if (w->s.group[i] == group) return MSS_OK;
  mss__history_begin_kind(w, MSS__EDIT_ROW, i);
  w->s.group[i] = group;
  mss__history_end(w);
  return MSS_OK;
}

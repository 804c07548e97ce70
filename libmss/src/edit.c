/* SPDX-License-Identifier: MIT */
/* Editing: picking, nails, the specification's drag, and a particle added
 * with springs to its neighbours. */
#include <math.h>
#include <stdlib.h>
#include "world_internal.h"

/* The squared distance from (x, y) to the segment from a to b (to the point
 * a when b is a). */
static double mss__segment_d2(const double* a, const double* b, double x, double y) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / len2 : 0.0;
  double dx, dy;
  t = mss__dmin(mss__dmax(t, 0.0), 1.0);
  dx = a[0] + t * ex - x;
  dy = a[1] + t * ey - y;
  return dx * dx + dy * dy;
}

/* Both picks: the particle (springs false) or spring nearest (x, y) within
 * the radius, strictly nearer to replace the best (a tie keeps the lower
 * index), never the drag anchor or the drag spring; -1 when none is. */
static mss_result mss__pick(const mss_world* w, bool springs, double x, double y, double radius, int32_t* out_index) {
  double best = INFINITY;
  int32_t k, count, skip, found = -1;
  if (!w || !out_index) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (!mss__finite(x) || !mss__finite(y) || !mss__finite(radius) || radius < 0.0) {
    char a[32], b[32], c[32];
    return mss__refuse(NULL, mss__finite(x) && mss__finite(y) && mss__finite(radius) ? MSS_ERR_BAD_VALUE : MSS_ERR_NOT_FINITE,
                       "pick at (%s, %s) within radius %s: finite numbers, radius >= 0", MSS__NUM(a, x),
                       MSS__NUM(b, y), MSS__NUM(c, radius));
  }
  count = springs ? w->s.n_springs : w->s.n_particles;
  skip = springs ? w->drag_spring : w->drag_anchor;
  for (k = 0; k < count; k++) {
    const double* a = w->s.x + 2 * (springs ? w->s.ends[2 * k] : k);
    const double* b = springs ? w->s.x + 2 * w->s.ends[2 * k + 1] : a;
    const double d2 = mss__segment_d2(a, b, x, y);
    if (k != skip && d2 <= radius * radius && d2 < best) {
      best = d2;
      found = k;
    }
  }
  *out_index = found;
  return MSS_OK;
}

mss_result mss_world_pick(const mss_world* w, double x, double y, double radius, int32_t* out_index) {
  return mss__pick(w, false, x, y, radius, out_index);
}

mss_result mss_world_pick_spring(const mss_world* w, double x, double y, double radius, int32_t* out_index) {
  return mss__pick(w, true, x, y, radius, out_index);
}

static mss_result mss__check_editable(mss_world* w, int32_t i) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!mss__index_ok(w, i)) return mss__refuse_index(w, "particle", i, w->s.n_particles);
  if (i == w->drag_anchor) return mss__refuse(w, MSS_ERR_DRAG_ANCHOR, "particle %ld is the drag anchor", (long)i);
  return MSS_OK;
}

/* A drag point that is not finite. */
static mss_result mss__refuse_point(mss_world* w, double x, double y) {
  char a[32], b[32];
  return mss__refuse(w, MSS_ERR_NOT_FINITE, "the drag point (%s, %s)", MSS__NUM(a, x), MSS__NUM(b, y));
}

static mss_result mss__set_nail(mss_world* w, int32_t i, bool toggle, bool value) {
  mss_result r = mss__check_editable(w, i);
  if (r != MSS_OK) return r;
  mss__history_begin_kind(w, MSS__EDIT_ROW, i);
  if (toggle) value = !w->s.nailed[i];
  w->s.nailed[i] = (uint8_t)value;
  w->inv_mass[i] = value ? 0.0 : 1.0 / w->s.mass[i];
  if (value) w->s.v[2 * i] = w->s.v[2 * i + 1] = 0.0;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_nail(mss_world* w, int32_t i) { return mss__set_nail(w, i, false, true); }
mss_result mss_world_unnail(mss_world* w, int32_t i) { return mss__set_nail(w, i, false, false); }
mss_result mss_world_toggle_nail(mss_world* w, int32_t i) { return mss__set_nail(w, i, true, false); }

mss_result mss_world_remove_all_nails(mss_world* w) {
  int32_t i;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  mss__history_begin(w); /* one edit, however many nails */
  for (i = 0; i < w->s.n_particles; i++) {
    if (i != w->drag_anchor && w->s.nailed[i]) mss__set_nail(w, i, false, false);
  }
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_begin_drag(mss_world* w, int32_t i, double x, double y) {
  int32_t a, s;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (!mss__index_ok(w, i)) return mss__refuse_index(w, "particle", i, w->s.n_particles);
  if (!mss__finite(x) || !mss__finite(y)) return mss__refuse_point(w, x, y);
  if (mss__pairs_reserve(&w->pairs, w->s.n_springs + 1) != MSS_OK) return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  /* the whole drag, begin to end, is one edit: recorded here, before the
   * anchor exists (edits during the drag are not recorded on their own) */
  mss__history_begin(w);
  /* the anchor and its spring use the slot kept free for them, so a full
   * world can be dragged too */
  a = w->s.n_particles;
  s = w->s.n_springs;
  w->s.x[2 * a] = x;
  w->s.x[2 * a + 1] = y;
  w->s.v[2 * a] = w->s.v[2 * a + 1] = 0.0;
  w->s.mass[a] = w->s.mass[i]; /* any positive mass: a nailed particle never moves */
  w->s.radius[a] = 0.0;
  w->s.nailed[a] = 1;
  w->inv_mass[a] = 0.0;
  w->s.n_particles++;
  /* rest length 0: the spring pulls the particle onto the cursor and stays
   * well-defined when the press is exactly on it (force k (anchor - p)) */
  w->s.ends[2 * s] = i;
  w->s.ends[2 * s + 1] = a;
  w->s.rest[s] = 0.0;
  w->s.k[s] = w->s.def.drag_stiffness;
  w->s.derived[s] = 0;
  mss__pairs_add(&w->pairs, i, a);
  mss__plan_changed(w);
  w->s.n_springs++;
  w->drag_target = i;
  w->drag_anchor = a;
  w->drag_spring = s;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_drag_to(mss_world* w, double x, double y) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target < 0) return mss__refuse(w, MSS_ERR_NO_DRAG, NULL);
  if (!mss__finite(x) || !mss__finite(y)) return mss__refuse_point(w, x, y);
  /* no level of the history is a delta from the scene during a drag (its
   * begin recorded the whole scene, or dropped them): a move needs no touch */
  w->s.x[2 * w->drag_anchor] = x;
  w->s.x[2 * w->drag_anchor + 1] = y;
  {
    /* the anchor moves, no spring's stiffness or rest length changes: the
     * plan's copies of them stay (a drag is many of these, one a frame) */
    const bool values = w->plan.values_valid;
    mss__guard_reset(w);
    w->plan.values_valid = values;
  }
  return MSS_OK;
}

mss_result mss_world_end_drag(mss_world* w) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target < 0) return mss__refuse(w, MSS_ERR_NO_DRAG, NULL);
  mss__pairs_remove(&w->pairs, w->drag_target, w->drag_anchor);
  mss__plan_changed(w);
  w->s.n_particles--;
  w->s.n_springs--;
  w->s.x[2 * w->s.n_particles] = w->s.x[2 * w->s.n_particles + 1] = 0.0;
  w->s.v[2 * w->s.n_particles] = w->s.v[2 * w->s.n_particles + 1] = 0.0;
  w->s.mass[w->s.n_particles] = 0.0;
  w->s.nailed[w->s.n_particles] = 0;
  w->s.ends[2 * w->s.n_springs] = w->s.ends[2 * w->s.n_springs + 1] = 0;
  w->s.rest[w->s.n_springs] = w->s.k[w->s.n_springs] = 0.0;
  w->drag_target = -1;
  w->drag_anchor = -1;
  w->drag_spring = -1;
  mss__guard_reset(w);
  return MSS_OK;
}

int32_t mss_world_drag_target(const mss_world* w) {
  return w ? w->drag_target : -1;
}

/* ---- a particle linked to its neighbours --------------------------------- */

mss_result mss_world_add_linked_particle(mss_world* w, const mss_particle_def* p, double radius, int32_t* out_index,
                                         int32_t* out_springs) {
  int32_t n, j, count = 0, *ends = NULL;
  double* rest = NULL;
  mss_result r;
  if (!w || !p) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (!mss__finite(radius) || radius < 0.0) {
    char a[32];
    return mss__refuse(w, mss__finite(radius) ? MSS_ERR_BAD_VALUE : MSS_ERR_NOT_FINITE,
                       "link radius %s m: finite and >= 0", MSS__NUM(a, radius));
  }
  n = w->s.n_particles;
  r = mss__check_particle(&w->s.def, p, (long)n);
  if (r != MSS_OK) return mss__refused(w, r);
  if (n >= w->s.def.particle_capacity) return mss__refuse_full(w, "particles", (long long)n + 1, w->s.def.particle_capacity);
  /* check every spring first (rest length the distance, k = K / l), so
   * nothing below can fail: all or none */
  for (j = 0; j < n; j++) {
    const double dx = p->x - w->s.x[2 * j], dy = p->y - w->s.x[2 * j + 1];
    double k = 0.0;
    if (!(sqrt(dx * dx + dy * dy) <= radius)) continue;
    r = mss__resolve_stiffness(&w->s, true, 0.0, (long)w->s.n_springs + count, sqrt(dx * dx + dy * dy), &k);
    if (r != MSS_OK) return mss__refused(w, r);
    count++;
  }
  if (count > w->s.def.spring_capacity - w->s.n_springs) {
    return mss__refuse_full(w, "springs", (long long)w->s.n_springs + count, w->s.def.spring_capacity);
  }
  if (count > 0) {
    ends = (int32_t*)mss__malloc(sizeof *ends * 2 * (size_t)count);
    rest = (double*)mss__malloc(sizeof *rest * (size_t)count);
  }
  if ((count > 0 && (!ends || !rest)) || mss__pairs_reserve(&w->pairs, w->s.n_springs + count) != MSS_OK) {
    mss__free(ends);
    mss__free(rest);
    return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  }
  for (j = 0, count = 0; j < n; j++) {
    const double dx = p->x - w->s.x[2 * j], dy = p->y - w->s.x[2 * j + 1];
    if (!(sqrt(dx * dx + dy * dy) <= radius)) continue;
    ends[2 * count] = j;
    ends[2 * count + 1] = n;
    rest[count++] = sqrt(dx * dx + dy * dy);
  }
  /* one edit, of appends only: the nested adds count once */
  mss__history_begin_kind(w, MSS__EDIT_APPEND, 0);
  r = mss_world_add_particle(w, p, out_index);
  if (r == MSS_OK) r = mss_world_add_springs(w, count, ends, rest, NULL, NULL);
  mss__history_end(w);
  mss__free(ends);
  mss__free(rest);
  if (r == MSS_OK && out_springs) *out_springs = count;
  return r;
}

/* Springs: adding and changing them, and derived stiffness k = K / l. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

mss_spring_def mss_default_spring_def(void) {
  mss_spring_def s;
  memset(&s, 0, sizeof s);
  s.a = -1;
  s.b = -1;
  s.rest_from_distance = 1;
  s.derived_stiffness = 1;
  return s;
}

double mss__distance(const mss_world* w, int32_t a, int32_t b) {
  double dx = w->x[2 * b] - w->x[2 * a];
  double dy = w->x[2 * b + 1] - w->x[2 * a + 1];
  return sqrt(dx * dx + dy * dy);
}

void mss__refresh_derived(mss_world* w) {
  int32_t j;
  for (j = 0; j < w->m; j++) {
    if (w->derived[j]) w->k[j] = w->def.stiffness / w->rest[j];
  }
}

/* Resolves a spring definition against the world: its rest length and
 * stiffness, or the reason it is invalid. Does not look at duplicates. */
static mss_result mss__resolve_spring(const mss_world* w, const mss_spring_def* s, double* rest, double* k) {
  if (!mss__index_ok(w, s->a) || !mss__index_ok(w, s->b)) return MSS_ERR_BAD_INDEX;
  if (s->a == s->b) return MSS_ERR_SELF_SPRING;
  if ((s->rest_from_distance != 0 && s->rest_from_distance != 1) ||
      (s->derived_stiffness != 0 && s->derived_stiffness != 1)) {
    return MSS_ERR_BAD_VALUE;
  }
  if (s->rest_from_distance) {
    *rest = mss__distance(w, s->a, s->b);
    if (!mss__finite(*rest)) return MSS_ERR_NOT_FINITE;
  } else {
    if (!mss__finite(s->rest_length)) return MSS_ERR_NOT_FINITE;
    if (s->rest_length < 0.0) return MSS_ERR_BAD_VALUE;
    *rest = s->rest_length;
  }
  if (s->derived_stiffness) {
    if (!(*rest > 0.0)) return MSS_ERR_ZERO_LENGTH;
    *k = w->def.stiffness / *rest;
    if (!mss__finite(*k)) return MSS_ERR_BAD_VALUE; /* K / l overflows */
  } else {
    if (!mss__finite(s->stiffness)) return MSS_ERR_NOT_FINITE;
    if (s->stiffness < 0.0) return MSS_ERR_BAD_VALUE;
    *k = s->stiffness;
  }
  return MSS_OK;
}

static void mss__store_spring(mss_world* w, int32_t j, int32_t a, int32_t b, double rest, double k, int derived) {
  w->ends[2 * j] = a;
  w->ends[2 * j + 1] = b;
  w->rest[j] = rest;
  w->k[j] = k;
  w->derived[j] = (uint8_t)derived;
  mss__pairs_add(&w->pairs, a, b);
}

mss_result mss_world_add_spring(mss_world* w, const mss_spring_def* s, int32_t* out_index) {
  double rest = 0.0, k = 0.0;
  mss_result r;
  if (!w || !s) return MSS_ERR_NULL;
  if (w->drag_target >= 0) return MSS_ERR_DRAG_ACTIVE;
  r = mss__resolve_spring(w, s, &rest, &k);
  if (r != MSS_OK) return r;
  if (mss__pairs_has(&w->pairs, s->a, s->b)) return MSS_ERR_DUPLICATE;
  if (w->m >= w->def.spring_capacity) return MSS_ERR_FULL;
  mss__history_begin(w);
  mss__store_spring(w, w->m, s->a, s->b, rest, k, s->derived_stiffness);
  if (out_index) *out_index = w->m;
  w->m++;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_add_springs(mss_world* w, int32_t n, const int32_t* ends, const double* rest_lengths,
                                 const double* stiffnesses, int32_t* out_first) {
  int32_t i;
  if (!w || (!ends && n > 0)) return MSS_ERR_NULL;
  if (w->drag_target >= 0) return MSS_ERR_DRAG_ACTIVE;
  if (n < 0) return MSS_ERR_BAD_VALUE;
  if (n > w->def.spring_capacity - w->m) return MSS_ERR_FULL;
  /* the batch is stored past the last spring as it is checked: the scene
   * (the first m springs) changes only when w->m moves at the end */
  mss__history_begin(w);
  for (i = 0; i < n; i++) {
    mss_spring_def s = mss_default_spring_def();
    double rest = 0.0, k = 0.0;
    mss_result r;
    s.a = ends[2 * i];
    s.b = ends[2 * i + 1];
    if (rest_lengths) {
      s.rest_from_distance = 0;
      s.rest_length = rest_lengths[i];
    }
    if (stiffnesses) {
      s.derived_stiffness = 0;
      s.stiffness = stiffnesses[i];
    }
    r = mss__resolve_spring(w, &s, &rest, &k);
    if (r == MSS_OK && mss__pairs_has(&w->pairs, s.a, s.b)) r = MSS_ERR_DUPLICATE;
    if (r != MSS_OK) {
      /* undo the batch so far: the world is as it was */
      int32_t j;
      for (j = 0; j < i; j++) mss__pairs_remove(&w->pairs, w->ends[2 * (w->m + j)], w->ends[2 * (w->m + j) + 1]);
      mss__history_end(w);
      return r;
    }
    mss__store_spring(w, w->m + i, s.a, s.b, rest, k, s.derived_stiffness);
  }
  if (out_first) *out_first = w->m;
  w->m += n;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_set_spring(mss_world* w, int32_t j, double rest_length, int derived, double stiffness) {
  mss_spring_def s = mss_default_spring_def();
  double rest = 0.0, k = 0.0;
  mss_result r;
  if (!w) return MSS_ERR_NULL;
  if (j < 0 || j >= w->m) return MSS_ERR_BAD_INDEX;
  if (j == w->drag_spring) return MSS_ERR_DRAG_ANCHOR;
  s.a = w->ends[2 * j];
  s.b = w->ends[2 * j + 1];
  s.rest_from_distance = 0;
  s.rest_length = rest_length;
  s.derived_stiffness = derived;
  s.stiffness = stiffness;
  r = mss__resolve_spring(w, &s, &rest, &k);
  if (r != MSS_OK) return r;
  mss__history_begin(w);
  w->rest[j] = rest;
  w->k[j] = k;
  w->derived[j] = (uint8_t)derived;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

const int32_t* mss_world_spring_ends(const mss_world* w) { return w ? w->ends : NULL; }
const double* mss_world_rest_lengths(const mss_world* w) { return w ? w->rest : NULL; }
const double* mss_world_stiffnesses(const mss_world* w) { return w ? w->k : NULL; }
const uint8_t* mss_world_derived(const mss_world* w) { return w ? w->derived : NULL; }

/* SPDX-License-Identifier: MIT */
/* Springs: adding and changing them, and derived stiffness k = K / l. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "world_internal.h"

mss_spring_def mss_default_spring_def(void) {
  mss_spring_def s;
  memset(&s, 0, sizeof s);
  s.a = -1;
  s.b = -1;
  s.rest_from_distance = true;
  s.derived_stiffness = true;
  return s;
}

double mss__distance(const mss_scene* s, int32_t a, int32_t b) {
  double dx = s->x[2 * b] - s->x[2 * a];
  double dy = s->x[2 * b + 1] - s->x[2 * a + 1];
  return sqrt(dx * dx + dy * dy);
}

bool mss__spring_index_ok(const mss_world* w, int32_t j) {
  return j >= 0 && j < w->s.n_springs;
}

void mss__refresh_derived(mss_world* w) {
  int32_t j;
  for (j = 0; j < w->s.n_springs; j++) {
    if (w->s.derived[j]) w->s.k[j] = w->s.def.stiffness / w->s.rest[j];
  }
}

mss_result mss__resolve_spring(const mss_scene* sc, const mss_spring_def* s, long index, double* rest, double* k) {
  char a[48];
  if (s->a < 0 || s->a >= sc->n_particles || s->b < 0 || s->b >= sc->n_particles) {
    snprintf(a, sizeof a, "spring %ld: end particle", index);
    return mss__refuse_index(NULL, a, s->a < 0 || s->a >= sc->n_particles ? s->a : s->b, sc->n_particles);
  }
  if (s->a == s->b) return mss__refuse(NULL, MSS_ERR_SELF_SPRING, "spring %ld joins particle %ld to itself", index, (long)s->a);
  if (s->rest_from_distance) {
    *rest = mss__distance(sc, s->a, s->b);
    if (!mss__finite(*rest)) {
      return mss__refuse(NULL, MSS_ERR_NOT_FINITE, "spring %ld: the distance of particles %ld and %ld is %s", index,
                         (long)s->a, (long)s->b, MSS__NUM(a, *rest));
    }
  } else {
    if (!mss__finite(s->rest_length) || s->rest_length < 0.0) {
      return mss__refuse(NULL, mss__finite(s->rest_length) ? MSS_ERR_BAD_VALUE : MSS_ERR_NOT_FINITE,
                         "spring %ld: rest length %s must be finite and >= 0", index, MSS__NUM(a, s->rest_length));
    }
    *rest = s->rest_length;
  }
  return mss__resolve_stiffness(sc, s->derived_stiffness, s->stiffness, index, *rest, k);
}

mss_result mss__resolve_stiffness(const mss_scene* sc, bool derived, double stiffness, long index, double rest,
                                  double* k) {
  char a[48], b[32];
  if (derived) {
    if (!(rest > 0.0)) {
      return mss__refuse(NULL, MSS_ERR_ZERO_LENGTH, "spring %ld: rest length %s", index, MSS__NUM(a, rest));
    }
    *k = sc->def.stiffness / rest;
    if (!mss__finite(*k)) { /* K / l overflows */
      return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "spring %ld: K / l = %s / %s overflows", index,
                         MSS__NUM(a, sc->def.stiffness), MSS__NUM(b, rest));
    }
  } else {
    if (!mss__finite(stiffness) || stiffness < 0.0) {
      return mss__refuse(NULL, mss__finite(stiffness) ? MSS_ERR_BAD_VALUE : MSS_ERR_NOT_FINITE,
                         "spring %ld: stiffness %s must be finite and >= 0", index, MSS__NUM(a, stiffness));
    }
    *k = stiffness;
  }
  {
    const mss__limits l = mss__limits_of(&sc->def);
    if (!mss__spring_fits(&l, *k, rest)) return mss__refuse_spring_energy(NULL, index, *k);
  }
  return MSS_OK;
}

/* A spring between two particles a spring already joins. */
static mss_result mss__refuse_duplicate(mss_world* w, long index, int32_t a, int32_t b) {
  return mss__refuse(w, MSS_ERR_DUPLICATE, "spring %ld: particles %ld and %ld are joined already", index, (long)a,
                     (long)b);
}

static void mss__store_spring(mss_world* w, int32_t j, int32_t a, int32_t b, double rest, double k, bool derived) {
  w->s.ends[2 * j] = a;
  w->s.ends[2 * j + 1] = b;
  w->s.rest[j] = rest;
  w->s.k[j] = k;
  w->s.derived[j] = (uint8_t)derived;
  mss__pairs_add(&w->pairs, a, b);
  mss__plan_changed(w);
}

mss_result mss_world_add_spring(mss_world* w, const mss_spring_def* s, int32_t* out_index) {
  double rest = 0.0, k = 0.0;
  mss_result r;
  if (!w || !s) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  r = mss__resolve_spring(&w->s, s, (long)w->s.n_springs, &rest, &k);
  if (r != MSS_OK) return mss__refused(w, r);
  if (mss__pairs_has(&w->pairs, s->a, s->b)) return mss__refuse_duplicate(w, (long)w->s.n_springs, s->a, s->b);
  if (w->s.n_springs >= w->s.def.spring_capacity) {
    return mss__refuse_full(w, "springs", (long long)w->s.n_springs + 1, w->s.def.spring_capacity);
  }
  if (mss__pairs_reserve(&w->pairs, w->s.n_springs + 1) != MSS_OK) return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  mss__history_begin_kind(w, MSS__EDIT_APPEND, 0);
  mss__store_spring(w, w->s.n_springs, s->a, s->b, rest, k, s->derived_stiffness);
  if (out_index) *out_index = w->s.n_springs;
  w->s.n_springs++;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_add_springs(mss_world* w, int32_t n, const int32_t* ends, const double* rest_lengths,
                                 const double* stiffnesses, int32_t* out_first) {
  int32_t i;
  if (!w || (!ends && n > 0)) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (n < 0) return mss__refuse_batch(w, "springs", n);
  if (n > w->s.def.spring_capacity - w->s.n_springs) {
    return mss__refuse_full(w, "springs", (long long)w->s.n_springs + n, w->s.def.spring_capacity);
  }
  if (mss__pairs_reserve(&w->pairs, w->s.n_springs + n) != MSS_OK) return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  /* the batch is stored past the last spring as it is checked: the scene
   * (the first m springs) changes only when w->s.n_springs moves at the end */
  mss__history_begin_kind(w, MSS__EDIT_APPEND, 0);
  for (i = 0; i < n; i++) {
    mss_spring_def s = mss_default_spring_def();
    double rest = 0.0, k = 0.0;
    mss_result r;
    s.a = ends[2 * i];
    s.b = ends[2 * i + 1];
    if (rest_lengths) {
      s.rest_from_distance = false;
      s.rest_length = rest_lengths[i];
    }
    if (stiffnesses) {
      s.derived_stiffness = false;
      s.stiffness = stiffnesses[i];
    }
    r = mss__resolve_spring(&w->s, &s, (long)w->s.n_springs + i, &rest, &k);
    if (r == MSS_OK && mss__pairs_has(&w->pairs, s.a, s.b)) {
      r = mss__refuse_duplicate(w, (long)w->s.n_springs + i, s.a, s.b);
    }
    if (r != MSS_OK) {
      /* undo the batch so far: the world is as it was */
      int32_t j;
      for (j = 0; j < i; j++) mss__pairs_remove(&w->pairs, w->s.ends[2 * (w->s.n_springs + j)], w->s.ends[2 * (w->s.n_springs + j) + 1]);
      mss__history_end(w);
      return mss__refused(w, r);
    }
    mss__store_spring(w, w->s.n_springs + i, s.a, s.b, rest, k, s.derived_stiffness);
  }
  if (out_first) *out_first = w->s.n_springs;
  w->s.n_springs += n;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

/* Spring j gets a new rest length and stiffness (derived or explicit). */
static mss_result mss__change_spring(mss_world* w, int32_t j, double rest_length, bool derived, double stiffness) {
  mss_spring_def s = mss_default_spring_def();
  double rest = 0.0, k = 0.0;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!mss__spring_index_ok(w, j)) return mss__refuse_index(w, "spring", j, w->s.n_springs);
  if (j == w->drag_spring) return mss__refuse(w, MSS_ERR_DRAG_ANCHOR, "spring %ld is the drag spring", (long)j);
  s.a = w->s.ends[2 * j];
  s.b = w->s.ends[2 * j + 1];
  s.rest_from_distance = false;
  s.rest_length = rest_length;
  s.derived_stiffness = derived;
  s.stiffness = stiffness;
  r = mss__resolve_spring(&w->s, &s, (long)j, &rest, &k);
  if (r != MSS_OK) return mss__refused(w, r);
  mss__history_begin(w);
  w->s.rest[j] = rest;
  w->s.k[j] = k;
  w->s.derived[j] = (uint8_t)derived;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_set_spring_stiffness(mss_world* w, int32_t j, double rest_length, double stiffness) {
  return mss__change_spring(w, j, rest_length, false, stiffness);
}

mss_result mss_world_set_spring_derived(mss_world* w, int32_t j, double rest_length) {
  return mss__change_spring(w, j, rest_length, true, 0.0);
}

mss_result mss_world_set_spring(mss_world* w, int32_t j, double rest_length, int derived, double stiffness) {
  if (derived != 0 && derived != 1) return mss__refuse(w, MSS_ERR_BAD_VALUE, "derived %d must be 0 or 1", derived);
  return mss__change_spring(w, j, rest_length, derived == 1, stiffness);
}

const int32_t* mss_world_spring_ends(const mss_world* w) { return w ? w->s.ends : NULL; }
const double* mss_world_rest_lengths(const mss_world* w) { return w ? w->s.rest : NULL; }
const double* mss_world_stiffnesses(const mss_world* w) { return w ? w->s.k : NULL; }
const uint8_t* mss_world_derived_flags(const mss_world* w) { return w ? w->s.derived : NULL; }
const uint8_t* mss_world_derived(const mss_world* w) { return mss_world_derived_flags(w); }

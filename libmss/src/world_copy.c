/* SPDX-License-Identifier: MIT */
/* A world's complete, independent copy (mss_world_copy), and the copy of
 * its scene alone (mss_world_copy_scene). */
#include <string.h>
#include "world_internal.h"

/* Everything a step reads or a hash covers, from src into w, a new world of
 * src's capacities; what follows from the scene (inverse masses, the pair
 * set, the force plan) is rebuilt from it. */
static void mss__copy_state(mss_world* w, const mss_world* src) {
  mss__scene_copy(&w->s, &src->s);
  mss__world_scene_changed(w);
  w->created = src->created;
  mss__scene_copy(&w->initial, &src->initial);
  w->has_initial = src->has_initial;
  w->backup_n = src->backup_n;
  if (src->backup_n > 0) {
    memcpy(w->bx, src->bx, 2 * (size_t)src->backup_n * sizeof(double));
    memcpy(w->bv, src->bv, 2 * (size_t)src->backup_n * sizeof(double));
  }
  w->drag_target = src->drag_target;
  w->drag_anchor = src->drag_anchor;
  w->drag_spring = src->drag_spring;
  w->solver = src->solver;
  /* the energy guard and the automatic step's reference, as they are: the
   * copy's next step decides as the original's would */
  w->guard_on = src->guard_on;
  w->guard_factor = src->guard_factor;
  w->walls_touched = src->walls_touched;
  w->guard_armed = src->guard_armed;
  w->guard_tripped = src->guard_tripped;
  w->guard_ref = src->guard_ref;
  w->guard_floor = src->guard_floor;
  w->auto_armed = src->auto_armed;
  w->auto_ref = src->auto_ref;
  w->auto_last = src->auto_last;
  /* the history's settings; its stacks start empty */
  w->history.max_levels = src->history.max_levels;
  w->history.max_bytes = src->history.max_bytes;
  w->history.recording = src->history.recording;
  /* the same job system; the user data is the maker's to set */
  w->tasks = src->tasks;
}

mss_result mss_world_copy(const mss_world* src, mss_world** out) {
  mss_world* w = NULL;
  mss_result r;
  if (out) *out = NULL;
  if (!src || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  /* the creation settings passed mss_world_create once, and hold the
   * capacities (no setter changes them) */
  r = mss_world_create(&src->created, &w);
  if (r != MSS_OK) return r;
  /* one size of scratch for every integrator that takes one */
  if (src->scratch) r = mss__ensure_scratch(w, MSS_IMPLICIT);
  if (r == MSS_OK) r = mss__pairs_reserve(&w->pairs, src->s.n_springs);
  if (r != MSS_OK) {
    mss_world_destroy(w);
    return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  }
  mss__copy_state(w, src);
  *out = w;
  return MSS_OK;
}

mss_result mss_world_copy_scene(const mss_world* src, mss_world** out) {
  mss_world* w = NULL;
  mss_world_def def;
  int32_t n, m;
  mss_result r;
  if (out) *out = NULL;
  if (!src || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  /* the drag anchor and its spring are the last ones: left out */
  n = src->s.n_particles - (src->drag_target >= 0);
  m = src->s.n_springs - (src->drag_target >= 0);
  def = src->s.def;
  def.particle_capacity = n > 0 ? n : 1;
  def.spring_capacity = m;
  def.obstacle_capacity = src->s.n_obstacles;
  r = mss_world_create(&def, &w);
  if (r != MSS_OK) return r;
  r = mss_world_set_history_limits(w, 0, 0);
  if (r == MSS_OK) r = mss__pairs_reserve(&w->pairs, m);
  if (r != MSS_OK) {
    mss_world_destroy(w);
    return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  }
  mss__scene_copy_prefix(&w->s, &src->s, n, m);
  w->s.def = def;
  mss__world_scene_changed(w);
  w->guard_on = src->guard_on;
  w->guard_factor = src->guard_factor;
  w->tasks = src->tasks;
  *out = w;
  return MSS_OK;
}

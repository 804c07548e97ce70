/* SPDX-License-Identifier: MIT */
/* Backup / restore of positions and velocities, and the initial scene. */
#include <string.h>
#include "world_internal.h"

mss_result mss_world_backup(mss_world* w) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  memcpy(w->bx, w->s.x, 2 * (size_t)w->s.n_particles * sizeof(double));
  memcpy(w->bv, w->s.v, 2 * (size_t)w->s.n_particles * sizeof(double));
  w->backup_n = w->s.n_particles;
  return MSS_OK;
}

mss_result mss_world_restore_backup(mss_world* w) {
  int32_t i, count;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (w->backup_n < 0) return mss__refuse(w, MSS_ERR_NO_BACKUP, NULL);
  /* particles added after the backup keep their state */
  count = w->backup_n < w->s.n_particles ? w->backup_n : w->s.n_particles;
  mss__history_begin(w);
  memcpy(w->s.x, w->bx, 2 * (size_t)count * sizeof(double));
  memcpy(w->s.v, w->bv, 2 * (size_t)count * sizeof(double));
  for (i = 0; i < count; i++) {
    if (w->s.nailed[i]) w->s.v[2 * i] = w->s.v[2 * i + 1] = 0.0;
  }
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_undo(mss_world* w) { return mss_world_restore_backup(w); }

bool mss_world_has_backup(const mss_world* w) {
  return w && w->backup_n >= 0;
}

mss_result mss_world_mark_initial(mss_world* w) {
  int dragging;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  /* the drag anchor and its spring are the last ones: leave them out */
  dragging = w->drag_target >= 0;
  mss__scene_copy_prefix(&w->initial, &w->s, w->s.n_particles - dragging, w->s.n_springs - dragging);
  w->has_initial = true;
  return MSS_OK;
}

mss_result mss_world_restore_initial(mss_world* w) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (w->has_initial) {
    const mss_result r = mss__world_prepare_scene(w, &w->initial);
    if (r != MSS_OK) return mss__refused(w, r);
  }
  mss__history_begin(w);
  if (!w->has_initial) {
    w->s.n_particles = 0;
    w->s.n_springs = 0;
    w->s.def = w->created;
    mss__world_scene_changed(w);
  } else {
    mss__world_set_scene(w, &w->initial);
  }
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_initialize(mss_world* w) { return mss_world_restore_initial(w); }

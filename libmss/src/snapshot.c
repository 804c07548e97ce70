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

mss_result mss_world_get_backup(const mss_world* w, int32_t* out_n, const double** out_x, const double** out_v) {
  if (!w || !out_n || !out_x || !out_v) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (w->backup_n < 0) return mss__refuse(NULL, MSS_ERR_NO_BACKUP, NULL);
  *out_n = w->backup_n;
  *out_x = w->bx;
  *out_v = w->bv;
  return MSS_OK;
}

mss_result mss_world_set_backup(mss_world* w, int32_t n, const double* x, const double* v) {
  int32_t i, k;
  if (!w || (n > 0 && (!x || !v))) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (n < 0 || n > w->s.def.particle_capacity) {
    return mss__refuse(w, MSS_ERR_BAD_VALUE, "a backup of %ld particles: must be 0 to the particle capacity %ld",
                       (long)n, (long)w->s.def.particle_capacity);
  }
  for (i = 0; i < n; i++) {
    for (k = 0; k < 2; k++) {
      const double* a = k == 0 ? x : v;
      if (!mss__finite(a[2 * i]) || !mss__finite(a[2 * i + 1])) {
        char p[32], q[32];
        return mss__refuse(w, MSS_ERR_NOT_FINITE, "the backup's particle %ld: its %s (%s, %s) is not finite", (long)i,
                           k == 0 ? "position" : "velocity", MSS__NUM(p, a[2 * i]), MSS__NUM(q, a[2 * i + 1]));
      }
    }
  }
  if (n > 0) {
    memcpy(w->bx, x, 2 * (size_t)n * sizeof(double));
    memcpy(w->bv, v, 2 * (size_t)n * sizeof(double));
  }
  w->backup_n = n;
  return MSS_OK;
}

bool mss_world_has_initial(const mss_world* w) {
  return w && w->has_initial;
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

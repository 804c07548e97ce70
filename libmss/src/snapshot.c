/* Backup / undo of positions and velocities, and the initial scene. */
#include <string.h>
#include "world_internal.h"

mss_result mss_world_backup(mss_world* w) {
  if (!w) return MSS_ERR_NULL;
  if (w->drag_target >= 0) return MSS_ERR_DRAG_ACTIVE;
  memcpy(w->bx, w->x, 2 * (size_t)w->n * sizeof(double));
  memcpy(w->bv, w->v, 2 * (size_t)w->n * sizeof(double));
  w->backup_n = w->n;
  return MSS_OK;
}

mss_result mss_world_undo(mss_world* w) {
  int32_t i, count;
  if (!w) return MSS_ERR_NULL;
  if (w->drag_target >= 0) return MSS_ERR_DRAG_ACTIVE;
  if (w->backup_n < 0) return MSS_ERR_NO_BACKUP;
  /* particles added after the backup keep their state */
  count = w->backup_n < w->n ? w->backup_n : w->n;
  mss__history_begin(w);
  memcpy(w->x, w->bx, 2 * (size_t)count * sizeof(double));
  memcpy(w->v, w->bv, 2 * (size_t)count * sizeof(double));
  for (i = 0; i < count; i++) {
    if (w->nailed[i]) w->v[2 * i] = w->v[2 * i + 1] = 0.0;
  }
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

int mss_world_has_backup(const mss_world* w) {
  return w && w->backup_n >= 0;
}

void mss__scene_save(const mss_world* w, mss_scene_copy* c, int32_t n, int32_t m) {
  c->n = n;
  c->m = m;
  c->def = w->def;
  memcpy(c->x, w->x, 2 * (size_t)n * sizeof(double));
  memcpy(c->v, w->v, 2 * (size_t)n * sizeof(double));
  memcpy(c->mass, w->mass, (size_t)n * sizeof(double));
  memcpy(c->radius, w->radius, (size_t)n * sizeof(double));
  memcpy(c->nailed, w->nailed, (size_t)n);
  memcpy(c->ends, w->ends, 2 * (size_t)m * sizeof(int32_t));
  memcpy(c->rest, w->rest, (size_t)m * sizeof(double));
  memcpy(c->k, w->k, (size_t)m * sizeof(double));
  memcpy(c->derived, w->derived, (size_t)m);
}

void mss__scene_load(mss_world* w, const mss_scene_copy* c) {
  int32_t i;
  w->n = c->n;
  w->m = c->m;
  w->def = c->def;
  memcpy(w->x, c->x, 2 * (size_t)c->n * sizeof(double));
  memcpy(w->v, c->v, 2 * (size_t)c->n * sizeof(double));
  memcpy(w->mass, c->mass, (size_t)c->n * sizeof(double));
  memcpy(w->radius, c->radius, (size_t)c->n * sizeof(double));
  memcpy(w->nailed, c->nailed, (size_t)c->n);
  memcpy(w->ends, c->ends, 2 * (size_t)c->m * sizeof(int32_t));
  memcpy(w->rest, c->rest, (size_t)c->m * sizeof(double));
  memcpy(w->k, c->k, (size_t)c->m * sizeof(double));
  memcpy(w->derived, c->derived, (size_t)c->m);
  for (i = 0; i < w->n; i++) w->inv_mass[i] = w->nailed[i] ? 0.0 : 1.0 / w->mass[i];
  mss__pairs_rebuild(&w->pairs, w->ends, w->m);
  mss__guard_reset(w);
}

mss_result mss_world_mark_initial(mss_world* w) {
  int dragging;
  if (!w) return MSS_ERR_NULL;
  /* the drag anchor and its spring are the last ones: leave them out */
  dragging = w->drag_target >= 0;
  mss__scene_save(w, &w->initial, w->n - dragging, w->m - dragging);
  w->has_initial = 1;
  return MSS_OK;
}

mss_result mss_world_initialize(mss_world* w) {
  if (!w) return MSS_ERR_NULL;
  if (w->drag_target >= 0) return MSS_ERR_DRAG_ACTIVE;
  mss__history_begin(w);
  if (!w->has_initial) {
    w->n = 0;
    w->m = 0;
    w->def = w->created;
    mss__pairs_rebuild(&w->pairs, w->ends, 0);
    mss__guard_reset(w);
  } else {
    /* the scratch for the saved integrator was allocated when it was selected */
    mss__scene_load(w, &w->initial);
  }
  mss__history_end(w);
  return MSS_OK;
}

/* SPDX-License-Identifier: MIT */
/* Edit history: undo / redo of edits by whole-scene snapshots.
 *
 * Why whole snapshots and not deltas: one restore path for every kind of
 * edit (batches, drags, initialize, a loaded file), bit-exact by
 * construction, and nothing to get wrong when edits nest. The cost is one
 * O(n + m) copy per edit, at user speed; memory is bounded by a level count
 * and a byte budget (mss.h). Stepping never touches the history, so the hot
 * loop pays nothing. */
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

struct mss__snap {
  size_t bytes;     /* what it holds: the header and the scene's block */
  mss_scene scene;  /* exactly as many rows as the scene uses */
};

/* Bytes of a snapshot of n particles and m springs, or 0 when it would not
 * even fit a size_t. */
static size_t mss__snap_size(int32_t n, int32_t m, int32_t o) {
  const size_t scene = mss__scene_bytes(n, m, o);
  return scene == 0 ? 0 : sizeof(mss__snap) + scene;
}

static size_t mss__index_bytes(int32_t levels) {
  return 2 * (size_t)levels * sizeof(mss__snap*);
}

static void mss__snap_free(mss__snap* s) {
  if (!s) return;
  mss__scene_free(&s->scene);
  mss__free(s);
}

/* The scene of w; NULL when out of memory. Never called during a drag:
 * begin skips those, undo and redo refuse them. */
static mss__snap* mss__snap_take(const mss_world* w) {
  mss__snap* s = mss__malloc(sizeof *s);
  if (!s) return NULL;
  if (mss__scene_alloc(&s->scene, w->s.n_particles, w->s.n_springs, w->s.n_obstacles) != MSS_OK) {
    mss__free(s);
    return NULL;
  }
  s->bytes = mss__snap_size(w->s.n_particles, w->s.n_springs, w->s.n_obstacles);
  mss__scene_copy(&s->scene, &w->s);
  return s;
}

/* ---- the two stacks -------------------------------------------------------- */

static void mss__drop_oldest_undo(mss_history* h) {
  h->bytes -= h->undo[0]->bytes;
  mss__snap_free(h->undo[0]);
  memmove(h->undo, h->undo + 1, (size_t)(h->undo_n - 1) * sizeof(mss__snap*));
  h->undo_n--;
}

/* The bottom of the redo stack is the scene furthest away from now. */
static void mss__drop_furthest_redo(mss_history* h) {
  h->bytes -= h->redo[0]->bytes;
  mss__snap_free(h->redo[0]);
  memmove(h->redo, h->redo + 1, (size_t)(h->redo_n - 1) * sizeof(mss__snap*));
  h->redo_n--;
}

static void mss__clear_redo(mss_history* h) {
  while (h->redo_n > 0) {
    h->redo_n--;
    h->bytes -= h->redo[h->redo_n]->bytes;
    mss__snap_free(h->redo[h->redo_n]);
  }
}

static void mss__clear_all(mss_history* h) {
  mss__clear_redo(h);
  while (h->undo_n > 0) {
    h->undo_n--;
    h->bytes -= h->undo[h->undo_n]->bytes;
    mss__snap_free(h->undo[h->undo_n]);
  }
}

/* Drops snapshots, oldest undo first, then the furthest redo, until the
 * history is within its bounds; `keep` (the one just pushed) stays. */
static void mss__enforce(mss_history* h, const mss__snap* keep) {
  while (h->undo_n + h->redo_n > h->max_levels || h->bytes > h->max_bytes) {
    if (h->undo_n > 0 && h->undo[0] != keep) {
      mss__drop_oldest_undo(h);
    } else if (h->redo_n > 0 && h->redo[0] != keep) {
      mss__drop_furthest_redo(h);
    } else {
      break;
    }
  }
}

/* The index arrays, allocated at the first record so that a world which is
 * never edited costs nothing. */
static bool mss__ensure_index(mss_history* h) {
  if (h->undo) return 1;
  h->undo = mss__calloc((size_t)h->max_levels, sizeof(mss__snap*));
  h->redo = mss__calloc((size_t)h->max_levels, sizeof(mss__snap*));
  if (!h->undo || !h->redo) {
    mss__free(h->undo);
    mss__free(h->redo);
    h->undo = h->redo = NULL;
    return 0;
  }
  h->bytes += mss__index_bytes(h->max_levels);
  return 1;
}

static void mss__free_index(mss_history* h) {
  mss__clear_all(h);
  if (h->undo) h->bytes -= mss__index_bytes(h->max_levels);
  mss__free(h->undo);
  mss__free(h->redo);
  h->undo = h->redo = NULL;
}

/* 1 when a snapshot of `bytes` can be held within the byte budget at all. */
static bool mss__fits(const mss_history* h, size_t bytes) {
  const size_t index = mss__index_bytes(h->max_levels);
  return bytes != 0 && h->max_bytes >= index && bytes <= h->max_bytes - index;
}

void mss__history_init(mss_world* w) {
  mss_history* h = &w->history;
  memset(h, 0, sizeof *h);
  h->max_levels = MSS_HISTORY_DEFAULT_LEVELS;
  h->max_bytes = MSS_HISTORY_DEFAULT_BYTES;
  h->recording = true;
}

void mss__history_free(mss_world* w) {
  mss_history* h = &w->history;
  mss__free_index(h);
  mss__snap_free(h->pending);
  h->pending = NULL;
}

void mss__history_begin(mss_world* w) {
  mss_history* h = &w->history;
  if (h->depth++ > 0) return;
  h->pending = NULL;
  h->pending_skipped = false;
  /* off, paused, or inside a drag (whose own edit covers what happens in it) */
  if (!h->recording || h->max_levels == 0 || w->drag_target >= 0) return;
  if (!mss__fits(h, mss__snap_size(w->s.n_particles, w->s.n_springs, w->s.n_obstacles)) || !mss__ensure_index(h) || !(h->pending = mss__snap_take(w))) {
    /* no snapshot: remember the hash, to tell at the end whether anything changed */
    h->pending_skipped = true;
    h->pending_hash = mss_world_hash(w);
  }
}

void mss__history_end(mss_world* w) {
  mss_history* h = &w->history;
  mss__snap* s;
  if (h->depth == 0 || --h->depth > 0) return;
  s = h->pending;
  h->pending = NULL;
  if (!s) {
    /* the scene before could not be kept: if the edit changed it, a redo
     * would now skip this edit; a refused or empty call keeps the redo steps */
    if (h->pending_skipped && mss_world_hash(w) != h->pending_hash) mss__clear_redo(h);
    h->pending_skipped = false;
    return;
  }
  if (mss__scene_equal(&s->scene, &w->s)) {
    mss__snap_free(s); /* nothing changed: nothing to undo, and the redo steps stay valid */
    return;
  }
  mss__clear_redo(h);
  if (h->undo_n == h->max_levels) mss__drop_oldest_undo(h);
  h->undo[h->undo_n++] = s;
  h->bytes += s->bytes;
  mss__enforce(h, s);
}

/* Moves one step: the top of `from` becomes the scene, the scene goes on top
 * of `to`. */
static mss_result mss__travel(mss_world* w, int undo) {
  mss_history* h;
  mss__snap** from;
  mss__snap** to;
  int32_t* from_n;
  int32_t* to_n;
  mss__snap* target;
  mss__snap* now;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  h = &w->history;
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  from = undo ? h->undo : h->redo;
  to = undo ? h->redo : h->undo;
  from_n = undo ? &h->undo_n : &h->redo_n;
  to_n = undo ? &h->redo_n : &h->undo_n;
  if (*from_n == 0) return mss__refuse(w, undo ? MSS_ERR_NO_UNDO : MSS_ERR_NO_REDO, NULL);
  target = from[*from_n - 1];
  r = mss__world_prepare_scene(w, &target->scene);
  if (r != MSS_OK) return mss__refused(w, r);
  /* the scene now must be kept for the way back, or it would be lost */
  if (!mss__fits(h, mss__snap_size(w->s.n_particles, w->s.n_springs, w->s.n_obstacles))) {
    return mss__refuse(w, MSS_ERR_HISTORY_BOUND, "the scene's snapshot takes %lu bytes, the bound is %lu",
                       (unsigned long)mss__snap_size(w->s.n_particles, w->s.n_springs, w->s.n_obstacles), (unsigned long)h->max_bytes);
  }
  now = mss__snap_take(w);
  if (!now) return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  mss__world_set_scene(w, &target->scene);
  (*from_n)--;
  h->bytes -= target->bytes;
  mss__snap_free(target);
  /* undo_n + redo_n is unchanged, so there is a free slot */
  to[(*to_n)++] = now;
  h->bytes += now->bytes;
  mss__enforce(h, now);
  return MSS_OK;
}

mss_result mss_world_undo_edit(mss_world* w) { return mss__travel(w, 1); }
mss_result mss_world_redo_edit(mss_world* w) { return mss__travel(w, 0); }

mss_result mss_world_set_history_limits(mss_world* w, int32_t max_levels, size_t max_bytes) {
  mss_history* h;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (max_levels < 0 || max_levels > MSS_HISTORY_MAX_LEVELS || max_bytes < mss__index_bytes(max_levels)) {
    return mss__refuse(w, MSS_ERR_BAD_VALUE, "max_levels %ld (0 to %d), max_bytes %lu (at least %lu for that index)",
                       (long)max_levels, MSS_HISTORY_MAX_LEVELS, (unsigned long)max_bytes,
                       (unsigned long)mss__index_bytes(max_levels < 0 ? 0 : max_levels));
  }
  h = &w->history;
  if (max_levels != h->max_levels && h->undo) {
    /* a new index: keep the newest undo steps and the nearest redo steps */
    mss__snap** undo = NULL;
    mss__snap** redo = NULL;
    if (max_levels > 0) {
      undo = mss__calloc((size_t)max_levels, sizeof(mss__snap*));
      redo = mss__calloc((size_t)max_levels, sizeof(mss__snap*));
      if (!undo || !redo) {
        mss__free(undo);
        mss__free(redo);
        return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
      }
    }
    while (h->undo_n + h->redo_n > max_levels) {
      if (h->undo_n > 0) {
        mss__drop_oldest_undo(h);
      } else {
        mss__drop_furthest_redo(h);
      }
    }
    if (max_levels > 0) {
      memcpy(undo, h->undo, (size_t)h->undo_n * sizeof(mss__snap*));
      memcpy(redo, h->redo, (size_t)h->redo_n * sizeof(mss__snap*));
    }
    h->bytes -= mss__index_bytes(h->max_levels);
    mss__free(h->undo);
    mss__free(h->redo);
    h->undo = undo;
    h->redo = redo;
    if (undo) h->bytes += mss__index_bytes(max_levels);
  }
  h->max_levels = max_levels;
  h->max_bytes = max_bytes;
  mss__enforce(h, NULL);
  return MSS_OK;
}

mss_result mss_world_set_history_recording(mss_world* w, bool on) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  w->history.recording = on;
  return MSS_OK;
}

mss_result mss_world_clear_history(mss_world* w) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  mss__clear_all(&w->history);
  return MSS_OK;
}

mss_result mss_world_history_info(const mss_world* w, mss_history_info* out) {
  const mss_history* h;
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  h = &w->history;
  memset(out, 0, sizeof *out);
  out->undo_levels = h->undo_n;
  out->redo_levels = h->redo_n;
  out->max_levels = h->max_levels;
  out->recording = h->recording;
  out->bytes = h->bytes;
  out->max_bytes = h->max_bytes;
  return MSS_OK;
}

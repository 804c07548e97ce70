/* SPDX-License-Identifier: MIT */
/* Edit history: undo / redo of edits, each level the smallest change that
 * brings the scene back.
 *
 * A level is one of:
 *  - FULL: a snapshot of the whole scene to go to (any edit; every undo or
 *    redo whose other side is not a delta);
 *  - CUT: the counts to cut the scene back to (the undo of an edit that only
 *    appended particles, springs or obstacles);
 *  - APPEND: the rows to append again (its redo);
 *  - ROW: one particle's row to put back (a nail), its own inverse;
 *  - SETTINGS: the settings to put back, with the derived stiffness that
 *    follows them (a setter), its own inverse.
 * A delta applies to the scene next to it: for the top of a stack, the
 * world's scene; below it, the scene the level above it gives. When the
 * world's scene is about to change outside an edit (a step, a drag's move,
 * an edit not recorded), mss__history_touch gives the top levels that are
 * deltas one snapshot of it, shared, to apply to instead: a run of edits
 * that only add, nail or set costs O(1) each (a setter also its O(m) check)
 * and one snapshot at the next step, where a snapshot per edit made building
 * a scene by single calls quadratic. Undo and redo stay exact inverses, bit
 * for bit, as with snapshots alone. Stepping never touches the history but
 * for that one flag, so the hot loop pays nothing. */
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

struct mss__snap {
  size_t bytes;     /* what it holds: the header and the scene's block */
  int32_t refs;     /* levels that use it as their base (a base only) */
  mss_scene scene;  /* exactly as many rows as it holds */
};

typedef enum { MSS__LEVEL_FULL, MSS__LEVEL_CUT, MSS__LEVEL_APPEND, MSS__LEVEL_ROW, MSS__LEVEL_SETTINGS } mss__level_kind;

struct mss__level {
  mss__level_kind kind;
  size_t bytes;          /* the level and its data; a base is counted once, apart */
  mss__snap* base;       /* the scene a delta applies to, when it is not the one next to it; NULL: that one */
  mss__snap* data;       /* FULL: the scene; APPEND: the rows to append; ROW: the row (one particle) */
  int32_t n, m, o;       /* CUT: the counts to cut to */
  int32_t row;           /* ROW: the particle */
  mss_world_def* def;    /* SETTINGS: the settings to set (its own allocation) */
};

/* Bytes of a snapshot of n particles, m springs and o obstacles, or 0 when
 * it would not even fit a size_t. */
static size_t mss__snap_size(int32_t n, int32_t m, int32_t o) {
  const size_t scene = mss__scene_bytes(n, m, o);
  return scene == 0 ? 0 : sizeof(mss__snap) + scene;
}

static size_t mss__world_snap_size(const mss_world* w) {
  return mss__snap_size(w->s.n_particles, w->s.n_springs, w->s.n_obstacles);
}

static size_t mss__index_bytes(int32_t levels) {
  return 2 * (size_t)levels * sizeof(mss__level*);
}

static void mss__snap_free(mss__snap* s) {
  if (!s) return;
  mss__scene_free(&s->scene);
  mss__free(s);
}

/* A snapshot with room for n particles, m springs and o obstacles, counts
 * 0; NULL when out of memory. */
static mss__snap* mss__snap_new(int32_t n, int32_t m, int32_t o) {
  mss__snap* s = mss__malloc(sizeof *s);
  if (!s) return NULL;
  if (mss__scene_alloc(&s->scene, n, m, o) != MSS_OK) {
    mss__free(s);
    return NULL;
  }
  s->bytes = mss__snap_size(n, m, o);
  s->refs = 0;
  return s;
}

/* The scene of w; NULL when out of memory. Never called during a drag:
 * begin skips those, undo and redo refuse them. */
static mss__snap* mss__snap_take(const mss_world* w) {
  mss__snap* s = mss__snap_new(w->s.n_particles, w->s.n_springs, w->s.n_obstacles);
  if (s) mss__scene_copy(&s->scene, &w->s);
  return s;
}

/* Particle i's row of w (its count 1); NULL when out of memory. */
static mss__snap* mss__row_take(const mss_world* w, int32_t i) {
  mss__snap* s = mss__snap_new(1, 0, 0);
  if (!s) return NULL;
  mss__scene_copy_rows(&s->scene, 0, &w->s, i, 1, MSS__ROWS_PARTICLES);
  s->scene.n_particles = 1;
  return s;
}

/* The rows of w past n particles, m springs and o obstacles; NULL when out
 * of memory. */
static mss__snap* mss__tail_take(const mss_world* w, int32_t n, int32_t m, int32_t o) {
  const int32_t dn = w->s.n_particles - n, dm = w->s.n_springs - m, dob = w->s.n_obstacles - o;
  mss__snap* s = mss__snap_new(dn, dm, dob);
  if (!s) return NULL;
  mss__scene_copy_rows(&s->scene, 0, &w->s, n, dn, MSS__ROWS_PARTICLES);
  mss__scene_copy_rows(&s->scene, 0, &w->s, m, dm, MSS__ROWS_SPRINGS);
  mss__scene_copy_rows(&s->scene, 0, &w->s, o, dob, MSS__ROWS_OBSTACLES);
  s->scene.n_particles = dn;
  s->scene.n_springs = dm;
  s->scene.n_obstacles = dob;
  return s;
}

/* The bytes of a level of `kind` without its data. */
static size_t mss__level_bytes(mss__level_kind kind) {
  return sizeof(mss__level) + (kind == MSS__LEVEL_SETTINGS ? sizeof(mss_world_def) : 0);
}

/* A level of `kind` holding `data` (NULL for none; a settings level gets
 * room for its settings); NULL when out of memory (data is then freed). */
static mss__level* mss__level_new(mss__level_kind kind, mss__snap* data) {
  mss__level* l = mss__calloc(1, sizeof *l);
  if (l && kind == MSS__LEVEL_SETTINGS && !(l->def = mss__malloc(sizeof *l->def))) {
    mss__free(l);
    l = NULL;
  }
  if (!l) {
    mss__snap_free(data);
    return NULL;
  }
  l->kind = kind;
  l->data = data;
  l->bytes = mss__level_bytes(kind) + (data ? data->bytes : 0);
  return l;
}

/* A delta that applies to the scene next to it, not to a snapshot of its own. */
static bool mss__level_is_live(const mss__level* l) {
  return l->kind != MSS__LEVEL_FULL && !l->base;
}

static void mss__base_release(mss_history* h, mss__snap* base) {
  if (base && --base->refs == 0) {
    h->bytes -= base->bytes;
    mss__snap_free(base);
  }
}

static void mss__level_free(mss_history* h, mss__level* l) {
  h->bytes -= l->bytes;
  mss__base_release(h, l->base);
  mss__snap_free(l->data);
  mss__free(l->def);
  mss__free(l);
}

/* ---- the two stacks -------------------------------------------------------- */

/* Level i of a stack, from its bottom. */
static mss__level** mss__at(const mss_history* h, const mss__stack* st, int32_t i) {
  return &st->slot[(st->start + i) % h->max_levels];
}

static mss__level* mss__top(const mss_history* h, const mss__stack* st) {
  return st->n > 0 ? *mss__at(h, st, st->n - 1) : NULL;
}

static mss__level* mss__bottom(const mss_history* h, const mss__stack* st) {
  return st->n > 0 ? *mss__at(h, st, 0) : NULL;
}

static void mss__push(mss_history* h, mss__stack* st, mss__level* l) {
  *mss__at(h, st, st->n) = l;
  st->n++;
  h->bytes += l->bytes;
}

/* Takes the top off (it is still counted: free it with mss__level_free). */
static mss__level* mss__pop(const mss_history* h, mss__stack* st) {
  mss__level* l = mss__top(h, st);
  st->n--;
  return l;
}

static void mss__update_live(mss_history* h) {
  const mss__level* u = mss__top(h, &h->undo);
  const mss__level* r = mss__top(h, &h->redo);
  h->live = (u && mss__level_is_live(u)) || (r && mss__level_is_live(r));
}

/* The bottom of a stack: the oldest undo, the redo furthest from now. No
 * level depends on it (each applies to the one above it). */
static void mss__drop_bottom(mss_history* h, mss__stack* st) {
  mss__level_free(h, mss__bottom(h, st));
  st->start = (st->start + 1) % h->max_levels;
  st->n--;
}

static void mss__clear_stack(mss_history* h, mss__stack* st) {
  while (st->n > 0) mss__level_free(h, mss__pop(h, st));
  st->start = 0;
}

static void mss__clear_redo(mss_history* h) {
  mss__clear_stack(h, &h->redo);
  mss__update_live(h);
}

static void mss__clear_all(mss_history* h) {
  mss__clear_stack(h, &h->redo);
  mss__clear_stack(h, &h->undo);
  h->live = false;
}

/* Drops levels, oldest undo first, then the furthest redo, until the
 * history is within its bounds; `keep` (the one just pushed, or the top
 * level that was just given its base) stays if it fits alone. A new level
 * was checked against the bound before it was made, but a delta given its
 * base by mss__history_touch can be over it with the base: it cannot be
 * kept without the scene it applies to, so then it goes too. */
static void mss__enforce(mss_history* h, const mss__level* keep) {
  while (h->undo.n + h->redo.n > h->max_levels || h->bytes > h->max_bytes) {
    if (h->undo.n > 0 && mss__bottom(h, &h->undo) != keep) {
      mss__drop_bottom(h, &h->undo);
    } else if (h->redo.n > 0 && mss__bottom(h, &h->redo) != keep) {
      mss__drop_bottom(h, &h->redo);
    } else {
      if (h->bytes > h->max_bytes) mss__clear_all(h);
      break;
    }
  }
  mss__update_live(h);
}

/* The index arrays, allocated at the first record so that a world which is
 * never edited costs nothing. */
static bool mss__ensure_index(mss_history* h) {
  if (h->undo.slot) return 1;
  h->undo.slot = mss__calloc((size_t)h->max_levels, sizeof(mss__level*));
  h->redo.slot = mss__calloc((size_t)h->max_levels, sizeof(mss__level*));
  if (!h->undo.slot || !h->redo.slot) {
    mss__free(h->undo.slot);
    mss__free(h->redo.slot);
    h->undo.slot = h->redo.slot = NULL;
    return 0;
  }
  h->bytes += mss__index_bytes(h->max_levels);
  return 1;
}

static void mss__free_index(mss_history* h) {
  mss__clear_all(h);
  if (h->undo.slot) h->bytes -= mss__index_bytes(h->max_levels);
  mss__free(h->undo.slot);
  mss__free(h->redo.slot);
  h->undo.slot = h->redo.slot = NULL;
}

/* 1 when `bytes` (a level or a snapshot) can be held within the byte budget at all. */
static bool mss__fits(const mss_history* h, size_t bytes) {
  const size_t index = mss__index_bytes(h->max_levels);
  return bytes != 0 && h->max_bytes >= index && bytes <= h->max_bytes - index;
}

/* Pushes l on top of the undo stack of a new edit (the redo steps are stale). */
static void mss__push_edit(mss_history* h, mss__level* l) {
  mss__clear_redo(h);
  if (h->undo.n == h->max_levels) mss__drop_bottom(h, &h->undo);
  mss__push(h, &h->undo, l);
  mss__enforce(h, l);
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

mss_result mss__history_touch(mss_world* w) {
  mss_history* h = &w->history;
  mss__level* u;
  mss__level* r;
  mss__snap* base = NULL;
  if (!h->live) return MSS_OK;
  u = mss__top(h, &h->undo);
  r = mss__top(h, &h->redo);
  if (u && !mss__level_is_live(u)) u = NULL;
  if (r && !mss__level_is_live(r)) r = NULL;
  if (mss__fits(h, mss__world_snap_size(w)) && !(base = mss__snap_take(w))) return MSS_ERR_NO_MEMORY;
  h->live = false;
  if (!base) {
    /* beyond the bound, the levels cannot be kept without the scene they
     * apply to: nothing below a top level is reachable without it either */
    if (u) mss__clear_stack(h, &h->undo);
    if (r) mss__clear_stack(h, &h->redo);
    return MSS_OK;
  }
  h->bytes += base->bytes;
  if (u) u->base = base, base->refs++;
  if (r) r->base = base, base->refs++;
  mss__enforce(h, u ? u : r);
  return MSS_OK;
}

/* An edit not recorded, or not kept, is a change outside the history: the
 * levels that are deltas from the scene get their snapshot, or when it
 * cannot be made (no memory), are dropped, since the edit goes on. */
static void mss__history_leave(mss_world* w) {
  if (mss__history_touch(w) != MSS_OK) mss__clear_all(&w->history);
}

/* The derived stiffness of every spring is k = K / l, bit for bit: what a
 * settings level rebuilds when it is applied. */
static bool mss__derived_consistent(const mss_world* w) {
  int32_t j;
  for (j = 0; j < w->s.n_springs; j++) {
    if (w->s.derived[j] && w->s.k[j] != w->s.def.stiffness / w->s.rest[j]) return false;
  }
  return true;
}

/* The bytes the level of an edit of `kind` will hold. */
static size_t mss__edit_bytes(const mss_world* w, mss__edit_kind kind) {
  switch (kind) {
    case MSS__EDIT_ANY: return mss__level_bytes(MSS__LEVEL_FULL) + mss__world_snap_size(w);
    case MSS__EDIT_ROW: return mss__level_bytes(MSS__LEVEL_ROW) + mss__snap_size(1, 0, 0);
    case MSS__EDIT_SETTINGS: return mss__level_bytes(MSS__LEVEL_SETTINGS);
    default: return mss__level_bytes(MSS__LEVEL_CUT);
  }
}

void mss__history_begin_kind(mss_world* w, mss__edit_kind kind, int32_t row) {
  mss_history* h = &w->history;
  if (h->depth++ > 0) return;
  mss__snap_free(h->pending);
  h->pending = NULL;
  h->pending_record = false;
  h->pending_skipped = false;
  /* off, paused, or inside a drag (whose own edit covers what happens in it):
   * the scene changes outside the history */
  if (!h->recording || h->max_levels == 0 || w->drag_target >= 0) {
    mss__history_leave(w);
    return;
  }
  /* a setter whose derived stiffness does not follow K (written through the
   * arrays) is recorded whole: rebuilding it would not give it back */
  if (kind == MSS__EDIT_SETTINGS && !mss__derived_consistent(w)) kind = MSS__EDIT_ANY;
  h->pending_kind = kind;
  if (!mss__ensure_index(h) || !mss__fits(h, mss__edit_bytes(w, kind))) {
    h->pending_kind = MSS__EDIT_ANY;
  } else if (kind == MSS__EDIT_APPEND) {
    h->pending_n = w->s.n_particles;
    h->pending_m = w->s.n_springs;
    h->pending_o = w->s.n_obstacles;
    h->pending_record = true;
    return;
  } else if (kind == MSS__EDIT_SETTINGS) {
    h->pending_def = w->s.def;
    h->pending_record = true;
    return;
  } else if (kind == MSS__EDIT_ROW) {
    h->pending_row = row;
    h->pending = mss__row_take(w, row);
  } else {
    h->pending = mss__snap_take(w);
  }
  if (h->pending) {
    h->pending_record = true;
    return;
  }
  /* no snapshot: remember the hash, to tell at the end whether anything
   * changed; the levels that are deltas from the scene get theirs now */
  mss__history_leave(w);
  h->pending_kind = MSS__EDIT_ANY;
  h->pending_skipped = true;
  h->pending_hash = mss_world_hash(w);
}

void mss__history_begin(mss_world* w) { mss__history_begin_kind(w, MSS__EDIT_ANY, 0); }

/* A cut level for a new edit: the oldest undo when the stack is full and it
 * is a cut of its own (it would be dropped for the new one anyway: a build by
 * single calls then allocates nothing per call), else a new one. */
static mss__level* mss__recycled_cut(mss_history* h) {
  mss__level* l = mss__bottom(h, &h->undo);
  if (h->undo.n < h->max_levels || l->kind != MSS__LEVEL_CUT || l->base) return mss__level_new(MSS__LEVEL_CUT, NULL);
  h->bytes -= l->bytes;
  h->undo.start = (h->undo.start + 1) % h->max_levels;
  h->undo.n--;
  memset(l, 0, sizeof *l);
  l->kind = MSS__LEVEL_CUT;
  l->bytes = mss__level_bytes(MSS__LEVEL_CUT);
  return l;
}

void mss__history_end(mss_world* w) {
  mss_history* h = &w->history;
  mss__snap* s;
  mss__level* l = NULL;
  if (h->depth == 0 || --h->depth > 0) return;
  s = h->pending;
  h->pending = NULL;
  if (h->pending_skipped) {
    /* the scene before could not be kept: if the edit changed it, a redo
     * would now skip this edit; a refused or empty call keeps the redo steps */
    if (mss_world_hash(w) != h->pending_hash) mss__clear_redo(h);
    h->pending_skipped = false;
    return;
  }
  if (!h->pending_record) return;
  h->pending_record = false;
  switch (h->pending_kind) {
    case MSS__EDIT_APPEND:
      if (w->s.n_particles == h->pending_n && w->s.n_springs == h->pending_m && w->s.n_obstacles == h->pending_o) return;
      l = mss__recycled_cut(h);
      if (l) l->n = h->pending_n, l->m = h->pending_m, l->o = h->pending_o;
      break;
    case MSS__EDIT_SETTINGS:
      if (mss__def_equal(&h->pending_def, &w->s.def)) return; /* then the derived k did not change either */
      l = mss__level_new(MSS__LEVEL_SETTINGS, NULL);
      if (l) *l->def = h->pending_def;
      break;
    case MSS__EDIT_ROW:
      if (mss__scene_rows_equal(&s->scene, 0, &w->s, h->pending_row, 1, MSS__ROWS_PARTICLES)) {
        mss__snap_free(s);
        return;
      }
      l = mss__level_new(MSS__LEVEL_ROW, s);
      if (l) l->row = h->pending_row;
      break;
    default:
      if (mss__scene_equal(&s->scene, &w->s)) {
        mss__snap_free(s); /* nothing changed: nothing to undo, and the redo steps stay valid */
        return;
      }
      l = mss__level_new(MSS__LEVEL_FULL, s);
      break;
  }
  if (!l) {
    /* no memory for the level: the edit is not recorded, and what it
     * replaced is gone, so nothing before it can be undone */
    mss__clear_all(h);
    return;
  }
  mss__push_edit(h, l);
}

/* ---- undo and redo --------------------------------------------------------- */

/* The kind of level that takes the scene `l` gives back to the world's
 * scene now: a delta when l is one from the world's scene (a settings level
 * only while the derived stiffness follows K, as that level rebuilds it),
 * else a snapshot of it. */
static mss__level_kind mss__inverse_kind(const mss_world* w, const mss__level* l) {
  if (!mss__level_is_live(l) || (l->kind == MSS__LEVEL_SETTINGS && !mss__derived_consistent(w))) {
    return MSS__LEVEL_FULL;
  }
  return l->kind == MSS__LEVEL_CUT ? MSS__LEVEL_APPEND : l->kind == MSS__LEVEL_APPEND ? MSS__LEVEL_CUT : l->kind;
}

/* A level of `kind` holding `data`, which a kind that needs it must have:
 * NULL when the data could not be allocated (mss__level_new alone would make
 * a level without it, and the travel back would read through NULL). */
static mss__level* mss__level_with(mss__level_kind kind, mss__snap* data) {
  return data ? mss__level_new(kind, data) : NULL;
}

/* That level, for the other stack; NULL when out of memory. */
static mss__level* mss__inverse(const mss_world* w, const mss__level* l) {
  mss__level* r;
  switch (mss__inverse_kind(w, l)) {
    case MSS__LEVEL_FULL:
      return mss__level_with(MSS__LEVEL_FULL, mss__snap_take(w));
    case MSS__LEVEL_APPEND:
      return mss__level_with(MSS__LEVEL_APPEND, mss__tail_take(w, l->n, l->m, l->o));
    case MSS__LEVEL_CUT:
      r = mss__level_new(MSS__LEVEL_CUT, NULL);
      if (r) r->n = w->s.n_particles, r->m = w->s.n_springs, r->o = w->s.n_obstacles;
      return r;
    case MSS__LEVEL_ROW:
      r = mss__level_with(MSS__LEVEL_ROW, mss__row_take(w, l->row));
      if (r) r->row = l->row;
      return r;
    default:
      r = mss__level_new(MSS__LEVEL_SETTINGS, NULL);
      if (r) *r->def = w->s.def;
      return r;
  }
}

/* The bytes mss__inverse will hold, to check against the bound before. */
static size_t mss__inverse_bytes(const mss_world* w, const mss__level* l) {
  switch (mss__inverse_kind(w, l)) {
    case MSS__LEVEL_FULL: return mss__level_bytes(MSS__LEVEL_FULL) + mss__world_snap_size(w);
    case MSS__LEVEL_APPEND:
      return mss__level_bytes(MSS__LEVEL_APPEND) +
             mss__snap_size(w->s.n_particles - l->n, w->s.n_springs - l->m, w->s.n_obstacles - l->o);
    case MSS__LEVEL_ROW: return mss__level_bytes(MSS__LEVEL_ROW) + mss__snap_size(1, 0, 0);
    default: return mss__level_bytes(MSS__LEVEL_SETTINGS);
  }
}

/* The world's scene becomes the one `l` gives. */
static void mss__apply(mss_world* w, const mss__level* l) {
  const mss_scene* d = l->data ? &l->data->scene : NULL;
  if (l->kind == MSS__LEVEL_FULL) {
    mss__world_set_scene(w, d);
    return;
  }
  if (l->base) {
    const int32_t pcap = w->s.def.particle_capacity, scap = w->s.def.spring_capacity;
    const int32_t ocap = w->s.def.obstacle_capacity;
    mss__scene_copy(&w->s, &l->base->scene);
    w->s.def.particle_capacity = pcap;
    w->s.def.spring_capacity = scap;
    w->s.def.obstacle_capacity = ocap;
  }
  switch (l->kind) {
    case MSS__LEVEL_CUT:
      w->s.n_particles = l->n;
      w->s.n_springs = l->m;
      w->s.n_obstacles = l->o;
      break;
    case MSS__LEVEL_APPEND:
      mss__scene_copy_rows(&w->s, w->s.n_particles, d, 0, d->n_particles, MSS__ROWS_PARTICLES);
      mss__scene_copy_rows(&w->s, w->s.n_springs, d, 0, d->n_springs, MSS__ROWS_SPRINGS);
      mss__scene_copy_rows(&w->s, w->s.n_obstacles, d, 0, d->n_obstacles, MSS__ROWS_OBSTACLES);
      w->s.n_particles += d->n_particles;
      w->s.n_springs += d->n_springs;
      w->s.n_obstacles += d->n_obstacles;
      break;
    case MSS__LEVEL_ROW:
      mss__scene_copy_rows(&w->s, l->row, d, 0, 1, MSS__ROWS_PARTICLES);
      break;
    default:
      w->s.def = *l->def; /* the same capacities: they are fixed */
      mss__refresh_derived(w);
      break;
  }
  mss__world_scene_changed(w);
}

/* What `l` gives, as far as mss__world_prepare_scene needs it: the
 * integrator and the spring count. */
static mss_scene mss__outline(const mss_world* w, const mss__level* l) {
  mss_scene t;
  const mss_scene* from = l->base ? &l->base->scene : &w->s;
  memset(&t, 0, sizeof t);
  if (l->kind == MSS__LEVEL_FULL) return l->data->scene;
  t.def = l->kind == MSS__LEVEL_SETTINGS ? *l->def : from->def;
  t.n_springs = l->kind == MSS__LEVEL_CUT      ? l->m
                : l->kind == MSS__LEVEL_APPEND ? from->n_springs + l->data->scene.n_springs
                                               : from->n_springs;
  return t;
}

/* Moves one step: the top of `from` gives the scene, its inverse goes on
 * top of `to`. */
static mss_result mss__travel(mss_world* w, int undo) {
  mss_history* h;
  mss__stack* from;
  mss__stack* to;
  mss__level* target;
  mss__level* back;
  mss_scene outline;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  h = &w->history;
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  from = undo ? &h->undo : &h->redo;
  to = undo ? &h->redo : &h->undo;
  if (from->n == 0) return mss__refuse(w, undo ? MSS_ERR_NO_UNDO : MSS_ERR_NO_REDO, NULL);
  target = mss__top(h, from);
  outline = mss__outline(w, target);
  r = mss__world_prepare_scene(w, &outline);
  if (r != MSS_OK) return mss__refused(w, r);
  /* the scene now must be kept for the way back, or it would be lost */
  if (!mss__fits(h, mss__inverse_bytes(w, target))) {
    return mss__refuse(w, MSS_ERR_HISTORY_BOUND, "the scene's snapshot takes %lu bytes, the bound is %lu",
                       (unsigned long)mss__inverse_bytes(w, target), (unsigned long)h->max_bytes);
  }
  back = mss__inverse(w, target);
  if (!back) return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  mss__apply(w, target);
  mss__level_free(h, mss__pop(h, from));
  /* undo.n + redo.n is unchanged, so there is a free slot */
  mss__push(h, to, back);
  mss__enforce(h, back);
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
  if (max_levels != h->max_levels && h->undo.slot) {
    /* a new index: keep the newest undo steps and the nearest redo steps */
    mss__level** undo = NULL;
    mss__level** redo = NULL;
    int32_t i;
    if (max_levels > 0) {
      undo = mss__calloc((size_t)max_levels, sizeof(mss__level*));
      redo = mss__calloc((size_t)max_levels, sizeof(mss__level*));
      if (!undo || !redo) {
        mss__free(undo);
        mss__free(redo);
        return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
      }
    }
    while (h->undo.n + h->redo.n > max_levels) mss__drop_bottom(h, h->undo.n > 0 ? &h->undo : &h->redo);
    for (i = 0; i < h->undo.n; i++) undo[i] = *mss__at(h, &h->undo, i);
    for (i = 0; i < h->redo.n; i++) redo[i] = *mss__at(h, &h->redo, i);
    h->bytes -= mss__index_bytes(h->max_levels);
    mss__free(h->undo.slot);
    mss__free(h->redo.slot);
    h->undo.slot = undo;
    h->redo.slot = redo;
    h->undo.start = h->redo.start = 0;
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
  out->undo_levels = h->undo.n;
  out->redo_levels = h->redo.n;
  out->max_levels = h->max_levels;
  out->recording = h->recording;
  out->bytes = h->bytes;
  out->max_bytes = h->max_bytes;
  return MSS_OK;
}

/* SPDX-License-Identifier: MIT */
/* The edit history (history.c). Private; not installed. */
#ifndef MSS_HISTORY_H
#define MSS_HISTORY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"
#include "scene.h"

/* What an edit changes, as its begin call says: the history records each
 * kind by the smallest level that brings the scene back (history.c). */
typedef enum mss__edit_kind {
  MSS__EDIT_ANY,      /* anything: a snapshot of the whole scene */
  MSS__EDIT_APPEND,   /* only appends particles, springs or obstacles: their counts */
  MSS__EDIT_ROW,      /* only changes one particle's row: that row */
  MSS__EDIT_SETTINGS  /* only the settings and the derived stiffness k = K / l that follows them */
} mss__edit_kind;

typedef struct mss__snap mss__snap;
typedef struct mss__level mss__level;

/* One stack of levels: a ring of max_levels slots, allocated at the first
 * record; its bottom (the oldest undo, the furthest redo) at `start`. */
typedef struct mss__stack {
  mss__level** slot;
  int32_t start, n;
} mss__stack;

/* The edit history (history.c): two bounded stacks of levels. */
typedef struct mss_history {
  mss__stack undo, redo; /* the top of each is the next undo / redo */
  int32_t max_levels;    /* 0: off */
  size_t max_bytes;
  size_t bytes;          /* levels, their snapshots and the two index arrays */
  bool recording;        /* false: edits are not recorded, the stacks are kept */
  bool live;             /* the top of a stack is a delta from the world's scene as it is now */
  int depth;             /* nesting of mss__history_begin (batches call other edits) */
  mss__edit_kind pending_kind; /* the outermost edit in progress */
  mss__snap* pending;    /* ANY: the scene before it; ROW: the row before it */
  int32_t pending_row;   /* ROW: the particle */
  int32_t pending_n, pending_m, pending_o; /* APPEND: the counts before it */
  mss_world_def pending_def; /* SETTINGS: the settings before it */
  bool pending_record;   /* the edit in progress will be recorded */
  bool pending_skipped;  /* an edit is in progress but too large to snapshot */
  uint64_t pending_hash; /* the world's hash when a skipped edit began */
} mss_history;


/* edit history: every edit calls begin (its kind, and for ROW the particle)
 * after its checks pass and before it changes anything, and end once it is
 * done (also on a later failure: end sees that nothing changed and records
 * nothing). Nested pairs count once, as the outermost's kind. An edit of a
 * kind other than ANY must change nothing else than its kind says.
 * touch: the world's scene is about to change outside an edit (a step, a
 * drag's move): the levels that are deltas from it get a snapshot of it to
 * apply to (or, when that snapshot is over the history's bound, are
 * dropped); NO_MEMORY when it could not be allocated, with nothing changed,
 * so the caller refuses. O(1) when there are none. */
void mss__history_init(mss_world* w);
void mss__history_free(mss_world* w);
void mss__history_begin(mss_world* w);
void mss__history_begin_kind(mss_world* w, mss__edit_kind kind, int32_t row);
void mss__history_end(mss_world* w);
mss_result mss__history_touch(mss_world* w);

#endif

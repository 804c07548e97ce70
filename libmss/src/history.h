/* SPDX-License-Identifier: MIT */
/* The edit history (history.c). Private; not installed. */
#ifndef MSS_HISTORY_H
#define MSS_HISTORY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"
#include "scene.h"

/* The edit history (history.c): whole-scene snapshots in two bounded stacks. */
typedef struct mss__snap mss__snap;
typedef struct mss_history {
  mss__snap** undo;      /* oldest first; max_levels slots, allocated at the first record */
  mss__snap** redo;      /* the next redo last */
  int32_t undo_n, redo_n;
  int32_t max_levels;    /* 0: off */
  size_t max_bytes;
  size_t bytes;          /* snapshots plus the two index arrays */
  bool recording;        /* false: edits are not recorded, the stacks are kept */
  int depth;             /* nesting of mss__history_begin (batches call other edits) */
  mss__snap* pending;    /* the scene before the outermost edit in progress */
  bool pending_skipped;  /* an edit is in progress but too large to snapshot */
  uint64_t pending_hash; /* the world's hash when a skipped edit began */
} mss_history;


/* edit history: every edit calls begin after its checks pass and before it
 * changes anything, and end once it is done (also on a later failure: end
 * sees that nothing changed and records nothing). Nested pairs count once. */
void mss__history_init(mss_world* w);
void mss__history_free(mss_world* w);
void mss__history_begin(mss_world* w);
void mss__history_end(mss_world* w);

#endif

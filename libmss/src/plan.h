/* SPDX-License-Identifier: MIT */
/* The plan of the force passes (plan.c). Private; not installed. */
#ifndef MSS_PLAN_H
#define MSS_PLAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"

/* The plan of the force passes (plan.c): the springs cut into parts (one
 * per thread) and blocks, the interior particles each block completes, and,
 * with several parts, where each spring's force goes. */
#define MSS__BLOCK 256
#define MSS__RUN 16    /* the shortest run written as contiguous rows (shorter ones cost more than they save) */
typedef struct mss__plan {
  bool valid;
  bool values_valid;            /* k and rest below are the world's (an edit clears it) */
  int32_t n, m, parts;          /* what it was built for */
  int32_t chunk;                /* particles whose springs are ordered together (plan.c) */
  int32_t part_j[MSS_THREADS_MAX + 1]; /* part r: plan springs [part_j[r], part_j[r + 1]) */
  /* the plan's order of the springs: perm[j] is the world's index of plan
   * spring j; its ends (lower first), stiffness and rest length */
  int32_t* perm;
  int32_t* ends;
  double* k;
  double* rest;
  /* block g's segments are [block_seg[g], block_seg[g + 1]); segment s
   * covers springs [seg_j[s], seg_j[s + 1]), a run when seg_run[s]: 2
   * when every spring of the run has the same stiffness and rest length
   * (bit for bit, set by mss__plan_refresh), which the run's loop then
   * holds in registers instead of reading them spring by spring, else 1 */
  int32_t* block_seg;
  int32_t* seg_j;
  uint8_t* seg_run;
  /* part r's blocks are [part_block[r], part_block[r + 1]); block g covers
   * springs [block_j[g], block_j[g + 1]) and then completes the particle
   * intervals [block_iv[g], block_iv[g + 1]), each [iv[2 k], iv[2 k + 1]) */
  int32_t part_block[MSS_THREADS_MAX + 1];
  int32_t* block_j;
  int32_t* block_iv;
  /* one part: block g of a sub-step may run once the sub-step before has
   * run its blocks [0, block_need[g]) (every end of its springs integrated;
   * step.c's waves) */
  int32_t* block_need;
  int32_t* iv;
  int32_t* first;               /* each particle's first and last spring (-1: none) */
  int32_t* last;
  int32_t* scratch;             /* 2 (particle_rows + 1) */
  /* several parts: the row each spring end's force goes to (the particle,
   * or a slot, row n + s), the slots of part r [part_slot[r],
   * part_slot[r + 1]), and the boundary particles, k-th with its slots
   * slots[slot_off[k] .. slot_off[k + 1]) in spring order */
  int32_t part_slot[MSS_THREADS_MAX + 1];
  int32_t n_slots, n_boundary;
  int32_t* targets;
  int32_t* slots;
  int32_t* slot_off;
  int32_t* boundary;
} mss__plan;


/* plan.c. The springs changed (added, removed, replaced): the plan is
 * rebuilt before the next step. update builds it for `parts` parts if
 * needed and returns the parts it has (1 when a plan of several cannot get
 * its memory, or with fewer springs than parts). alloc and free: its arrays
 * sized by the world's rows, at creation. */
void mss__plan_changed(mss_world* w);
int32_t mss__plan_update(mss_world* w, int32_t parts);
bool mss__plan_alloc(mss_world* w);
void mss__plan_free(mss_world* w);
/* The plan's stiffnesses and rest lengths of plan springs [j0, j1) copied
 * from the world's arrays; update does it for all after any edit
 * (mss__guard_reset, which every edit calls, marks them stale). */
void mss__plan_refresh(mss_world* w, int32_t j0, int32_t j1);

#endif

/* SPDX-License-Identifier: MIT */
/* The plan of the force passes: how a step's springs are cut into parts, one
 * per thread, and into blocks within each part, and where each spring's
 * force goes. Rebuilt, O(n + m), at the first step after the springs or the
 * thread count changed.
 *
 * The force on a particle is its external force, then the forces of its
 * springs added in the plan's order of the springs (forces.c), the same on
 * every path and every thread count. That order is the loop's layout, not
 * the user's: the springs are sorted by chunk (about n / 64 particles, set
 * by the particle count alone) of their lower end, then by their ends' index offset d = b - a, then by a
 * (each spring with a < b: flipping a spring's ends negates its force
 * exactly), so that the springs of a mesh built by loops come in runs, ends
 * a, a + 1, a + 2, ... against a + d, a + d + 1, ..., which the loop reads
 * and writes as contiguous rows (forces.c). The indices a user sees never
 * change: the plan keeps its own copy of the ends, and of the stiffness and
 * rest length, taken again from the world's arrays after every edit
 * (mss__plan_refresh). Part r takes the springs [part_j[r], part_j[r + 1]),
 * cut at chunk starts near an even split, and goes through them in blocks of
 * at most MSS__BLOCK (cut where they leave the runs no extra remainder,
 * mss__block_cut), scattering each spring's force into its two ends. A particle's
 * owner is the part of its first spring (part 0 for a particle without
 * springs); it is interior when all its springs are in that part, and then
 * its whole sum is formed by that one thread, in the plan's order, and the step
 * integrates it right after the block of its last spring, while its rows
 * are in the cache (the block's intervals).
 *
 * The other particles, boundary ones, have springs in later parts too. Those
 * later parts add such a force into a slot of its own, a row of the force
 * array after the particle rows, which starts at -0 (so the slot holds the
 * force exactly: -0 + F is F, -0 - F is -F); after all parts are done each
 * boundary particle adds its slots in the plan's order to what its owner
 * formed. As the owner's springs all come before the later parts' springs,
 * that is again the one sum in the plan's order: every cut, every thread count and the
 * one-thread step give the same bits. */
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

void mss__plan_changed(mss_world* w) { w->plan.valid = false; }

/* The last of the ranges [start[q], start[q + 1]), q in [lo, hi), starting
 * at or before spring j (start[lo] <= j < start[hi]): a binary search, which
 * skips over empty ranges. */
static int32_t mss__range_of(const int32_t* start, int32_t lo, int32_t hi, int32_t j) {
  while (hi - lo > 1) {
    const int32_t mid = lo + (hi - lo) / 2;
    if (start[mid] <= j) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

/* the part of plan spring j */
static int32_t mss__part_of(const mss__plan* pl, int32_t j) { return mss__range_of(pl->part_j, 0, pl->parts, j); }

/* The parts' first springs: cut at the chunk starts nearest to an even
 * split, so that only particles near a cut have springs in two parts (a
 * chunk's springs reach back from it by their offsets d alone). */
static void mss__plan_cuts(mss_world* w, int32_t parts) {
  mss__plan* pl = &w->plan;
  const int32_t m = w->s.n_springs;
  int32_t r, j = 0;
  pl->part_j[0] = 0;
  for (r = 1; r < parts; r++) {
    int32_t lo, hi, target, before, after;
    mss__part_range(m, r, parts, &target, &hi);
    /* the chunk starts around target: the one at or before it, the one after */
    lo = target;
    while (lo > 0 && pl->ends[2 * lo] / pl->chunk == pl->ends[2 * (lo - 1)] / pl->chunk) lo--;
    before = lo;
    hi = target;
    while (hi < m && (hi == 0 || pl->ends[2 * hi] / pl->chunk == pl->ends[2 * (hi - 1)] / pl->chunk)) hi++;
    after = hi;
    j = target - before <= after - target ? before : after;
    if (j < pl->part_j[r - 1]) j = pl->part_j[r - 1];
    pl->part_j[r] = j;
  }
  pl->part_j[parts] = m;
}

/* The slot rows of several parts: the targets of each spring's ends, the
 * boundary particles and their slots; false when memory runs out (the plan
 * then has one part). first[p] and last[p] are p's first and last spring
 * (-1: none). */
static bool mss__plan_slots(mss_world* w, int32_t parts, const int32_t* first) {
  mss__plan* pl = &w->plan;
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  const int32_t* ends = pl->ends;
  int32_t* count = pl->scratch + n; /* slots per particle, then their cursors */
  int32_t j, p, s, r = 0, hi = 0;
  size_t rows;
  double* force;
  /* made at the first plan of several parts; any that could not be made
   * is tried again at the next */
  if (!pl->targets) pl->targets = mss__malloc(2 * (size_t)w->s.spring_rows * sizeof(int32_t));
  if (!pl->slots) pl->slots = mss__malloc(2 * (size_t)w->s.spring_rows * sizeof(int32_t));
  if (!pl->slot_off) pl->slot_off = mss__malloc(((size_t)w->s.particle_rows + 1) * sizeof(int32_t));
  if (!pl->boundary) pl->boundary = mss__malloc((size_t)w->s.particle_rows * sizeof(int32_t));
  if (!pl->targets || !pl->slots || !pl->slot_off || !pl->boundary) return false;
  /* number the slots in spring order: each part's are consecutive */
  memset(count, 0, (size_t)n * sizeof(int32_t));
  s = 0;
  for (j = 0; j < m; j++) {
    int32_t e;
    while (j >= hi) {
      pl->part_slot[r] = s;
      hi = pl->part_j[r + 1];
      r++;
    }
    for (e = 0; e < 2; e++) {
      p = ends[2 * j + e];
      if (mss__part_of(pl, first[p]) == r - 1) {
        pl->targets[2 * j + e] = p;
      } else {
        pl->targets[2 * j + e] = n + s++;
        count[p]++;
      }
    }
  }
  for (; r <= parts; r++) pl->part_slot[r] = s;
  pl->n_slots = s;
  rows = (size_t)n + (size_t)s;
  if (rows > w->f_rows) {
    force = mss__realloc(w->f, 2 * rows * sizeof(double));
    if (!force) return false;
    w->f = force;
    w->f_rows = rows;
  }
  /* the boundary particles, each with its slots in spring order */
  pl->n_boundary = 0;
  pl->slot_off[0] = 0;
  for (p = 0; p < n; p++) {
    if (!count[p]) continue;
    pl->boundary[pl->n_boundary] = p;
    pl->slot_off[pl->n_boundary + 1] = pl->slot_off[pl->n_boundary] + count[p];
    count[p] = pl->slot_off[pl->n_boundary++]; /* the cursor of p's slots */
  }
  for (j = 0; j < m; j++) {
    int32_t e;
    for (e = 0; e < 2; e++) {
      const int32_t t = pl->targets[2 * j + e];
      if (t >= n) pl->slots[count[ends[2 * j + e]]++] = t;
    }
  }
  return true;
}

/* Spring j continues a run: both its ends one past the previous spring's. */
static bool mss__unit_step(const int32_t* e, int32_t j) {
  return e[2 * j] == e[2 * j - 2] + 1 && e[2 * j + 1] == e[2 * j - 1] + 1;
}

/* Where the block starting at spring j ends, near the cut c: at c, unless c
 * falls inside a run (springs with unit steps of both ends), which the
 * springs loop takes eight at a time from its first spring in the block.
 * Then at a multiple of eight from there, so that the cut leaves the run no
 * extra remainder; or, where that would leave the block too short a piece
 * of the run to be one (MSS__RUN), before the run. Either way the block
 * holds at least MSS__BLOCK - MSS__RUN springs. The blocks change no
 * sum, only when each particle's integration comes (this file's opening comment). */
static int32_t mss__block_cut(const int32_t* e, int32_t j, int32_t c) {
  int32_t start = c;
  if (!mss__unit_step(e, c)) return c;
  while (start > j && mss__unit_step(e, start)) start--;
  if (start == j) return j + (c - j) / 8 * 8;
  return c - start < MSS__RUN ? start : start + (c - start) / 8 * 8;
}

/* The blocks of each part and the intervals of interior particles each one
 * completes. */
static void mss__plan_blocks(mss_world* w, int32_t parts, const int32_t* first, const int32_t* last) {
  mss__plan* pl = &w->plan;
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  int32_t* order = pl->scratch + n; /* interior particles by the block that completes them */
  int32_t* at = pl->block_iv;       /* first the count per block, then the cursors */
  int32_t r, g = 0, p, k, blocks;
  for (r = 0; r < parts; r++) {
    const int32_t lo = pl->part_j[r], hi = pl->part_j[r + 1];
    int32_t j;
    pl->part_block[r] = g;
    j = lo;
    do { /* at least one block per part, so a part without springs still has one */
      pl->block_j[g++] = j;
      j = hi - j > MSS__BLOCK ? mss__block_cut(pl->ends, j, j + MSS__BLOCK) : hi;
    } while (j < hi);
  }
  pl->part_block[parts] = g;
  pl->block_j[g] = m;
  blocks = g;
  /* the completing block of each interior particle (-1: boundary), counted */
  memset(at, 0, ((size_t)blocks + 1) * sizeof(int32_t));
  for (p = 0; p < n; p++) {
    int32_t b = 0;
    if (last[p] >= 0) {
      const int32_t owner = mss__part_of(pl, first[p]);
      if (mss__part_of(pl, last[p]) != owner) {
        pl->scratch[p] = -1;
        continue;
      }
      b = mss__range_of(pl->block_j, pl->part_block[owner], pl->part_block[owner + 1], last[p]);
    }
    pl->scratch[p] = b;
    at[b + 1]++;
  }
  for (g = 0; g < blocks; g++) at[g + 1] += at[g];
  /* what each block needs of the sub-step before: the blocks completing the
   * ends of its springs (with one part every particle is interior) */
  for (g = 0; g < blocks; g++) {
    int32_t j, need = g + 1;
    for (j = pl->block_j[g]; j < pl->block_j[g + 1]; j++) {
      need = mss__imax(need, mss__imax(pl->scratch[pl->ends[2 * j]], pl->scratch[pl->ends[2 * j + 1]]) + 1);
    }
    pl->block_need[g] = need;
  }
  /* a stable counting sort, then each block's particles as runs of
   * consecutive indices */
  {
    int32_t* cursor = pl->iv; /* borrowed: the intervals are written after */
    memcpy(cursor, at, (size_t)blocks * sizeof(int32_t));
    for (p = 0; p < n; p++) {
      if (pl->scratch[p] >= 0) order[cursor[pl->scratch[p]]++] = p;
    }
  }
  k = 0;
  for (g = 0; g < blocks; g++) {
    const int32_t end = at[g + 1];
    int32_t i = at[g];
    at[g] = k;
    while (i < end) {
      const int32_t start = order[i];
      while (i + 1 < end && order[i + 1] == order[i] + 1) i++;
      pl->iv[2 * k] = start;
      pl->iv[2 * k + 1] = order[i] + 1;
      k++;
      i++;
    }
  }
  at[blocks] = k;
}

/* One pass of a stable counting sort of the springs in src by key (values
 * in [0, keys)) into dst; count has keys + 1 entries. */
static void mss__sort_pass(const mss_world* w, const int32_t* src, int32_t* dst, int32_t* count, int32_t keys,
                           int pass) {
  const int32_t m = w->s.n_springs;
  const int32_t* e = w->s.ends;
  int32_t j, key;
  memset(count, 0, ((size_t)keys + 1) * sizeof(int32_t));
  for (j = 0; j < m; j++) {
    const int32_t a = mss__imin(e[2 * src[j]], e[2 * src[j] + 1]), b = mss__imax(e[2 * src[j]], e[2 * src[j] + 1]);
    key = pass == 0 ? a : pass == 1 ? b - a : a / w->plan.chunk;
    count[key + 1]++;
  }
  for (key = 0; key < keys; key++) count[key + 1] += count[key];
  for (j = 0; j < m; j++) {
    const int32_t a = mss__imin(e[2 * src[j]], e[2 * src[j] + 1]), b = mss__imax(e[2 * src[j]], e[2 * src[j] + 1]);
    key = pass == 0 ? a : pass == 1 ? b - a : a / w->plan.chunk;
    dst[count[key]++] = src[j];
  }
}

/* The plan's order of the springs (perm: plan index -> world index) and its
 * ends, lower end first: a radix sort by a, then d, then chunk, so the order
 * is (chunk, d, a); two springs never share both, as a world has no
 * duplicate pairs. */
static void mss__plan_order(mss_world* w) {
  mss__plan* pl = &w->plan;
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  int32_t* tmp = pl->ends; /* 2 m: free until the ends are written */
  int32_t j;
  /* chunks of about n / 64 particles, a multiple of 256 in [256, 4096]: fine
   * enough to cut the springs near evenly for threads, long enough for runs;
   * the count of particles alone sets it, so the order (and every sum) is
   * the same whatever the thread count */
  pl->chunk = (n / 64 + 255) / 256 * 256;
  pl->chunk = pl->chunk < 256 ? 256 : pl->chunk > 4096 ? 4096 : pl->chunk;
  for (j = 0; j < m; j++) pl->perm[j] = j;
  mss__sort_pass(w, pl->perm, tmp, pl->scratch, n, 0);
  mss__sort_pass(w, tmp, pl->perm, pl->scratch, n, 1);
  mss__sort_pass(w, pl->perm, tmp, pl->scratch, n / pl->chunk + 1, 2);
  memcpy(pl->perm, tmp, (size_t)m * sizeof(int32_t));
  for (j = 0; j < m; j++) {
    const int32_t a = w->s.ends[2 * pl->perm[j]], b = w->s.ends[2 * pl->perm[j] + 1];
    pl->ends[2 * j] = mss__imin(a, b);
    pl->ends[2 * j + 1] = mss__imax(a, b);
  }
}

/* Each block's springs as segments: runs (at least MSS__RUN springs with
 * ends a + t and a + d + t, written straight into their rows) and the
 * springs between them. */
static void mss__plan_segments(mss_world* w) {
  mss__plan* pl = &w->plan;
  const int32_t* e = pl->ends;
  const int32_t* t = pl->parts > 1 ? pl->targets : NULL;
  int32_t g, s = 0;
  for (g = 0; g < pl->part_block[pl->parts]; g++) {
    const int32_t j1 = pl->block_j[g + 1];
    int32_t j = pl->block_j[g], single = -1;
    pl->block_seg[g] = s;
    while (j < j1) {
      int32_t r = j + 1;
      /* the run starting at j: unit steps of both ends, each end written
       * into its own row (not a slot) */
      if (!t || (t[2 * j] == e[2 * j] && t[2 * j + 1] == e[2 * j + 1])) {
        while (r < j1 && mss__unit_step(e, r) &&
               (!t || (t[2 * r] == e[2 * r] && t[2 * r + 1] == e[2 * r + 1]))) {
          r++;
        }
      }
      if (r - j >= MSS__RUN) {
        if (single >= 0) {
          pl->seg_j[s] = single;
          pl->seg_run[s++] = 0;
          single = -1;
        }
        pl->seg_j[s] = j;
        pl->seg_run[s++] = 1;
        j = r;
      } else {
        if (single < 0) single = j;
        j = r;
      }
    }
    if (single >= 0) {
      pl->seg_j[s] = single;
      pl->seg_run[s++] = 0;
    }
  }
  pl->block_seg[pl->part_block[pl->parts]] = s;
  pl->seg_j[s] = w->s.n_springs;
}

void mss__plan_refresh(mss_world* w, int32_t j0, int32_t j1) {
  mss__plan* pl = &w->plan;
  const double* k = w->s.k;
  const double* rest = w->s.rest;
  int32_t j, s;
  for (j = j0; j < j1; j++) {
    pl->k[j] = k[pl->perm[j]];
    pl->rest[j] = rest[pl->perm[j]];
  }
  /* the runs of one stiffness and one rest length (bits compared) */
  for (s = 0; s < pl->block_seg[pl->part_block[pl->parts]]; s++) {
    const int32_t a = pl->seg_j[s], b = pl->seg_j[s + 1];
    bool same = true;
    if (!pl->seg_run[s] || b <= j0 || a >= j1) continue;
    for (j = a + 1; j < b && same; j++) {
      same = !memcmp(&pl->k[j], &pl->k[a], sizeof(double)) && !memcmp(&pl->rest[j], &pl->rest[a], sizeof(double));
    }
    pl->seg_run[s] = same ? 2 : 1;
  }
}

int32_t mss__plan_update(mss_world* w, int32_t parts) {
  mss__plan* pl = &w->plan;
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  int32_t* first = pl->first;
  int32_t* last = pl->last;
  int32_t j, p;
  if (parts > 1 && m < parts) parts = 1;
  if (pl->valid && pl->n == n && pl->m == m && pl->parts == parts) {
    if (!pl->values_valid) {
      mss__plan_refresh(w, 0, m);
      pl->values_valid = true;
    }
    return parts;
  }
  if (!(pl->valid && pl->n == n && pl->m == m)) mss__plan_order(w); /* the order does not depend on parts */
  for (p = 0; p < n; p++) first[p] = last[p] = -1;
  for (j = m - 1; j >= 0; j--) {
    first[pl->ends[2 * j]] = first[pl->ends[2 * j + 1]] = j;
  }
  for (j = 0; j < m; j++) {
    last[pl->ends[2 * j]] = last[pl->ends[2 * j + 1]] = j;
  }
  /* a particle without springs: owned by part 0, done after its first block */
  pl->parts = parts;
  mss__plan_cuts(w, parts);
  if (parts > 1 && !mss__plan_slots(w, parts, first)) {
    parts = pl->parts = 1;
    mss__plan_cuts(w, 1);
  }
  if (parts == 1) {
    pl->n_slots = pl->n_boundary = 0;
    pl->part_slot[0] = pl->part_slot[1] = 0;
  }
  pl->parts = parts;
  mss__plan_blocks(w, parts, first, last);
  mss__plan_segments(w);
  mss__plan_refresh(w, 0, m);
  pl->values_valid = true;
  pl->valid = true;
  pl->n = n;
  pl->m = m;
  return parts;
}

void mss__plan_free(mss_world* w) {
  mss__plan* pl = &w->plan;
  mss__free(pl->block_j);
  mss__free(pl->block_iv);
  mss__free(pl->block_need);
  mss__free(pl->iv);
  mss__free(pl->first);
  mss__free(pl->last);
  mss__free(pl->scratch);
  mss__free(pl->targets);
  mss__free(pl->slots);
  mss__free(pl->slot_off);
  mss__free(pl->boundary);
  mss__free(pl->perm);
  mss__free(pl->ends);
  mss__free(pl->k);
  mss__free(pl->rest);
  mss__free(pl->seg_j);
  mss__free(pl->seg_run);
  mss__free(pl->block_seg);
  memset(pl, 0, sizeof *pl);
}

bool mss__plan_alloc(mss_world* w) {
  mss__plan* pl = &w->plan;
  const size_t rows_p = (size_t)w->s.particle_rows, rows_s = (size_t)w->s.spring_rows;
  /* a block but the last of its part holds at least MSS__BLOCK - MSS__RUN
   * springs (mss__block_cut) */
  const size_t blocks = rows_s / (MSS__BLOCK - MSS__RUN) + MSS_THREADS_MAX + 2;
  memset(pl, 0, sizeof *pl);
  pl->block_j = mss__malloc((blocks + 1) * sizeof(int32_t));
  pl->block_iv = mss__malloc((blocks + 1) * sizeof(int32_t));
  pl->block_need = mss__malloc((blocks + 1) * sizeof(int32_t));
  pl->iv = mss__malloc(2 * (rows_p + blocks) * sizeof(int32_t));
  pl->first = mss__malloc((rows_p + 1) * sizeof(int32_t));
  pl->last = mss__malloc((rows_p + 1) * sizeof(int32_t));
  pl->scratch = mss__malloc(2 * (rows_p + 1) * sizeof(int32_t));
  pl->perm = mss__malloc(rows_s * sizeof(int32_t));
  pl->ends = mss__malloc(2 * rows_s * sizeof(int32_t));
  pl->k = mss__malloc(rows_s * sizeof(double));
  pl->rest = mss__malloc(rows_s * sizeof(double));
  pl->seg_j = mss__malloc((rows_s + blocks + 1) * sizeof(int32_t));
  pl->seg_run = mss__malloc(rows_s + blocks + 1);
  pl->block_seg = mss__malloc((blocks + 1) * sizeof(int32_t));
  return pl->block_j && pl->block_iv && pl->block_need && pl->iv && pl->first && pl->last && pl->scratch && pl->perm && pl->ends &&
         pl->k && pl->rest && pl->seg_j && pl->seg_run && pl->block_seg;
}

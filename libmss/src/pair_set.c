/* SPDX-License-Identifier: MIT */
/* An open-addressing hash set of unordered particle pairs, so that refusing
 * a duplicate spring costs O(1) even for a million springs. Its table grows
 * with the springs a world holds (reserve, before an edit changes anything)
 * and shrinks when a rebuild finds it far too large, so its memory and every
 * rebuild cost what the scene holds, not what the world could hold. */
#include <stdlib.h>
#include "world_internal.h"

static uint64_t mss__pair_key(int32_t a, int32_t b) {
  uint64_t lo = (uint64_t)(a < b ? a : b) + 1u;
  uint64_t hi = (uint64_t)(a < b ? b : a) + 1u;
  return lo << 32 | hi;
}

static size_t mss__pair_hash(uint64_t key) {
  /* splitmix64 finaliser: spreads neighbouring pairs over the table */
  key ^= key >> 30;
  key *= 0xbf58476d1ce4e5b9ull;
  key ^= key >> 27;
  key *= 0x94d049bb133111ebull;
  key ^= key >> 31;
  return (size_t)key;
}

/* Slots for `count` pairs at a load factor of at most 1/2. */
static size_t mss__pairs_size_for(int32_t count) {
  size_t size = 16;
  while (size < 2 * (size_t)count) size *= 2;
  return size;
}

mss_result mss__pairs_init(mss_pair_set* s, int32_t capacity) {
  (void)capacity; /* grown as springs come */
  s->keys = mss__calloc(16, sizeof(uint64_t));
  s->mask = 15;
  return s->keys ? MSS_OK : mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
}

static void mss__pairs_insert_key(mss_pair_set* s, uint64_t key);

/* A table of `size` slots holding the same pairs; NO_MEMORY leaves s as it was. */
static mss_result mss__pairs_resize(mss_pair_set* s, size_t size) {
  mss_pair_set grown;
  size_t i;
  grown.keys = mss__calloc(size, sizeof(uint64_t));
  if (!grown.keys) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  grown.mask = size - 1;
  for (i = 0; i <= s->mask; i++) {
    if (s->keys[i] != 0) mss__pairs_insert_key(&grown, s->keys[i]);
  }
  mss__free(s->keys);
  *s = grown;
  return MSS_OK;
}

mss_result mss__pairs_reserve(mss_pair_set* s, int32_t count) {
  const size_t size = mss__pairs_size_for(count);
  return size > s->mask + 1 ? mss__pairs_resize(s, size) : MSS_OK;
}

void mss__pairs_free(mss_pair_set* s) {
  mss__free(s->keys);
  s->keys = NULL;
}

static size_t mss__pairs_find(const mss_pair_set* s, uint64_t key) {
  size_t i = mss__pair_hash(key) & s->mask;
  while (s->keys[i] != 0 && s->keys[i] != key) i = (i + 1) & s->mask;
  return i;
}

bool mss__pairs_has(const mss_pair_set* s, int32_t a, int32_t b) {
  uint64_t key = mss__pair_key(a, b);
  return s->keys[mss__pairs_find(s, key)] == key;
}

static void mss__pairs_insert_key(mss_pair_set* s, uint64_t key) {
  size_t i = mss__pair_hash(key) & s->mask;
  while (s->keys[i] != 0 && s->keys[i] != key) i = (i + 1) & s->mask;
  s->keys[i] = key;
}

void mss__pairs_add(mss_pair_set* s, int32_t a, int32_t b) {
  mss__pairs_insert_key(s, mss__pair_key(a, b));
}

void mss__pairs_remove(mss_pair_set* s, int32_t a, int32_t b) {
  uint64_t key = mss__pair_key(a, b);
  size_t i = mss__pairs_find(s, key);
  size_t j = i;
  if (s->keys[i] != key) return;
  /* backward-shift deletion: no tombstones, so the table never fills up with
   * them however many drags come and go */
  s->keys[i] = 0;
  for (;;) {
    size_t home;
    j = (j + 1) & s->mask;
    if (s->keys[j] == 0) break;
    home = mss__pair_hash(s->keys[j]) & s->mask;
    /* leave keys[j] where it is if its home lies cyclically in (i, j] */
    if (i <= j ? (i < home && home <= j) : (i < home || home <= j)) continue;
    s->keys[i] = s->keys[j];
    s->keys[j] = 0;
    i = j;
  }
}

void mss__pairs_rebuild(mss_pair_set* s, const int32_t* ends, int32_t m) {
  const size_t want = mss__pairs_size_for(m);
  int32_t j;
  size_t i;
  if (s->mask + 1 > 8 * want) {
    /* far too large for what is left: a smaller table, when one can be had */
    uint64_t* smaller = mss__calloc(want, sizeof(uint64_t));
    if (smaller) {
      mss__free(s->keys);
      s->keys = smaller;
      s->mask = want - 1;
    }
  }
  for (i = 0; i <= s->mask; i++) s->keys[i] = 0;
  for (j = 0; j < m; j++) mss__pairs_add(s, ends[2 * j], ends[2 * j + 1]);
}

/* A fixed-size open-addressing hash set of unordered particle pairs, so that
 * refusing a duplicate spring costs O(1) even for a million springs. */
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

mss_result mss__pairs_init(mss_pair_set* s, int32_t capacity) {
  size_t size = 16;
  /* load factor at most 1/2 */
  while (size < 2 * (size_t)capacity) size *= 2;
  s->keys = calloc(size, sizeof(uint64_t));
  s->mask = size - 1;
  return s->keys ? MSS_OK : MSS_ERR_NO_MEMORY;
}

void mss__pairs_free(mss_pair_set* s) {
  free(s->keys);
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

void mss__pairs_add(mss_pair_set* s, int32_t a, int32_t b) {
  uint64_t key = mss__pair_key(a, b);
  size_t i = mss__pair_hash(key) & s->mask;
  while (s->keys[i] != 0 && s->keys[i] != key) i = (i + 1) & s->mask;
  s->keys[i] = key;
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
  int32_t j;
  size_t i;
  for (i = 0; i <= s->mask; i++) s->keys[i] = 0;
  for (j = 0; j < m; j++) mss__pairs_add(s, ends[2 * j], ends[2 * j + 1]);
}

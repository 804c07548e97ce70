/* SPDX-License-Identifier: MIT */
/* The allocator (alloc.h, mss_set_allocator in mss.h). Each block starts
 * with a header that names the functions that made it and its size: a free
 * goes to the allocator of its block (a hook set while worlds exist frees
 * their older blocks with the C library's free, not with the new hook), and
 * the hook's free is told the size, as arena and pool allocators want. With
 * no hook the C library's calloc keeps its zero pages lazy: a world of a
 * large capacity commits only the rows it uses. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "errors.h"
#include "alloc.h"

typedef struct mss__block {
  size_t size;        /* bytes asked for, after the header */
  mss_alloc_fn alloc; /* NULL: the C library's */
  mss_free_fn free;
  void* user;
} mss__block;

/* The header's room: a multiple of 16, so a block keeps the alignment of
 * the allocator's memory (malloc's: 16 on 64-bit systems). */
#define MSS__HEAD 32
typedef char mss__block_fits[sizeof(mss__block) <= MSS__HEAD ? 1 : -1];

static struct {
  mss_alloc_fn alloc;
  mss_free_fn free;
  void* user;
} mss__current = {NULL, NULL, NULL};

mss_result mss_set_allocator(mss_alloc_fn alloc, mss_free_fn free_fn, void* user) {
  if (!alloc != !free_fn) {
    return mss__refuse(NULL, MSS_ERR_NULL, "mss_set_allocator: %s is NULL and %s is not: give both or neither",
                       !alloc ? "alloc" : "free", !alloc ? "free" : "alloc");
  }
  mss__current.alloc = alloc;
  mss__current.free = free_fn;
  mss__current.user = alloc ? user : NULL;
  return MSS_OK;
}

static void* mss__body(mss__block* b) { return (char*)b + MSS__HEAD; }
static mss__block* mss__head(void* p) { return (mss__block*)(void*)((char*)p - MSS__HEAD); }

/* A block of `size` bytes from the current allocator, zeroed when `zero`. */
static void* mss__get(size_t size, int zero) {
  mss__block* b;
  if (size > SIZE_MAX - MSS__HEAD) return NULL;
  if (mss__current.alloc) {
    b = mss__current.alloc(size + MSS__HEAD, mss__current.user);
    if (!b) return NULL;
    if (zero) memset(mss__body(b), 0, size);
  } else {
    b = zero ? calloc(1, size + MSS__HEAD) : malloc(size + MSS__HEAD);
    if (!b) return NULL;
  }
  b->size = size;
  b->alloc = mss__current.alloc;
  b->free = mss__current.free;
  b->user = mss__current.user;
  return mss__body(b);
}

void* mss__malloc(size_t size) { return mss__get(size, 0); }

void* mss__calloc(size_t count, size_t size) {
  if (size && count > SIZE_MAX / size) return NULL;
  return mss__get(count * size, 1);
}

void mss__free(void* p) {
  mss__block* b;
  if (!p) return;
  b = mss__head(p);
  if (b->free) {
    b->free(b, b->size + MSS__HEAD, b->user);
  } else {
    free(b);
  }
}

void* mss__realloc(void* p, size_t size) {
  mss__block* b;
  void* q;
  if (!p) return mss__malloc(size);
  b = mss__head(p);
  if (!b->alloc && !mss__current.alloc) {
    /* the C library's block, and its allocator still the current one */
    mss__block* grown;
    if (size > SIZE_MAX - MSS__HEAD) return NULL;
    grown = realloc(b, size + MSS__HEAD);
    if (!grown) return NULL;
    grown->size = size;
    return mss__body(grown);
  }
  /* a hook has no realloc: a new block, the bytes both hold, the old freed */
  q = mss__malloc(size);
  if (!q) return NULL;
  memcpy(q, p, b->size < size ? b->size : size);
  mss__free(p);
  return q;
}

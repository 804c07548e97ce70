/* SPDX-License-Identifier: MIT */
/* Every allocation of the library (alloc.c): the C library's or the one of
 * mss_set_allocator. Private, not installed. */
#ifndef MSS_ALLOC_H
#define MSS_ALLOC_H

#include <stddef.h>

/* As malloc, calloc, realloc and free; each block remembers the allocator
 * that made it, so mss__free and mss__realloc hand it back to that one even
 * after mss_set_allocator changed the current one. mss__calloc checks
 * count * size for overflow; a size of 0 gives a block of 0 bytes (not
 * NULL). mss__free(NULL) does nothing. */
void* mss__malloc(size_t size);
void* mss__calloc(size_t count, size_t size);
void* mss__realloc(void* p, size_t size);
void mss__free(void* p);

#endif

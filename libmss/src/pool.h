/* SPDX-License-Identifier: MIT */
/* A world's worker threads (pool.c). Private, not installed. */
#ifndef MSS_POOL_H
#define MSS_POOL_H

#include <stdbool.h>
#include <stdint.h>
#include "mss/mss.h"

typedef struct mss__pool mss__pool;

/* One part of a run: part in [0, parts); part 0 runs on the caller. */
typedef void (*mss__task)(void* context, int32_t part, int32_t parts);

/* `threads` parts per run (threads - 1 workers); NULL for fewer than 2 or
 * when a thread cannot be made. */
mss__pool* mss__pool_create(int32_t threads);
void mss__pool_destroy(mss__pool* p);
int32_t mss__pool_threads(const mss__pool* p);
/* false for NULL and in a process forked after the pool was made */
bool mss__pool_usable(const mss__pool* p);
/* Runs task(context, part, parts) for every part and returns when all are
 * done; with an unusable pool, the whole task as one part here. */
void mss__pool_run(mss__pool* p, mss__task task, void* context);

/* The cores online, at least 1, at most MSS_THREADS_MAX. */
int32_t mss__cores(void);

#endif

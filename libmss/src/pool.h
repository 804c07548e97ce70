/* SPDX-License-Identifier: MIT */
/* A world's worker threads, or the game's job system (pool.c). Private, not installed. */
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

/* A game's job system (mss_world_def.enqueue_task, mss_rollout_def's):
 * enqueue NULL for none. */
typedef struct mss__tasks {
  mss_enqueue_task_fn enqueue;
  mss_finish_task_fn finish;
  void* context;
} mss__tasks;

/* NULL when one of the two is NULL and the other not (`who`: the message's
 * prefix, "" or "mss_rollout: "). */
mss_result mss__tasks_check(mss_enqueue_task_fn enqueue, mss_finish_task_fn finish, const char* who);
/* Runs task(context, part, parts) for every part in [0, parts) on the job
 * system t (t->enqueue not NULL), under the caller's floating-point modes
 * whichever thread runs a part, and returns when all are done. */
void mss__tasks_run(const mss__tasks* t, int32_t parts, mss__task task, void* context);

/* The cores online, at least 1, at most MSS_THREADS_MAX. */
int32_t mss__cores(void);

#endif

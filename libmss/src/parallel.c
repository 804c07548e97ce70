/* SPDX-License-Identifier: MIT */
/* The threads of a step: how many a step uses and who runs them (the
 * library's pool or the game's job system, pool.c), and the force
 * evaluation on them by the plan (plan.c), which gives the same sums on any
 * count, so the thread count never changes a result. */
#include "world_internal.h"

void mss__part_range(int32_t count, int32_t part, int32_t parts, int32_t* lo, int32_t* hi) {
  *lo = (int32_t)((int64_t)count * part / parts);
  *hi = (int32_t)((int64_t)count * (part + 1) / parts);
}

/* The cores online, asked once per process (a system call each time
 * otherwise, at every step of a world with threads 0). */
static int32_t mss__cores_once(void) {
#if defined(__GNUC__)
  static int32_t cores = 0;
  int32_t n = __atomic_load_n(&cores, __ATOMIC_RELAXED);
  if (n == 0) {
    n = mss__cores();
    __atomic_store_n(&cores, n, __ATOMIC_RELAXED);
  }
  return n;
#else
  return mss__cores();
#endif
}

void mss__threads_prepare(mss_world* w) {
  int32_t want = w->s.def.threads == 0 ? mss__cores_once() : w->s.def.threads;
  if (w->s.n_springs < MSS_PARALLEL_MIN_SPRINGS || w->one_thread) want = 1;
  if (w->tasks.enqueue) {
    /* the game's job system runs the parts: no threads of the library's */
    w->step_threads = want;
  } else {
    if (want > 1 && (!mss__pool_usable(w->pool) || mss__pool_threads(w->pool) != want)) {
      mss__pool_destroy(w->pool);
      w->pool = mss__pool_create(want); /* NULL when threads cannot be made: one thread, the same bits */
    }
    w->step_threads = want > 1 && mss__pool_usable(w->pool) ? mss__pool_threads(w->pool) : 1;
  }
  /* the plan may have fewer parts (memory, or fewer springs than threads) */
  w->step_threads = mss__plan_update(w, w->step_threads);
}

void mss__threads_run(mss_world* w, mss__task task, void* context) {
  if (w->step_threads > 1 && w->tasks.enqueue) {
    mss__tasks_run(&w->tasks, w->step_threads, task, context);
  } else if (w->step_threads > 1) {
    mss__pool_run(w->pool, task, context);
  } else {
    task(context, 0, 1);
  }
}

void mss__threads_free(mss_world* w) {
  mss__pool_destroy(w->pool);
  w->pool = NULL;
}

typedef struct mss__force_job {
  mss_world* w;
  const double* x;
  const double* v;
  double* f;
} mss__force_job;

static void mss__external_part(void* context, int32_t part, int32_t parts) {
  const mss__force_job* job = context;
  int32_t i0, i1;
  mss__part_range(job->w->s.n_particles, part, parts, &i0, &i1);
  mss__external_forces(job->w, job->v, job->f, i0, i1);
}

static void mss__spring_part(void* context, int32_t part, int32_t parts) {
  const mss__force_job* job = context;
  (void)parts;
  mss__forces_part(job->w, job->x, job->v, job->f, part);
}

void mss__external_forces_threads(mss_world* w, const double* v, double* f) {
  mss__force_job job;
  job.w = w;
  job.x = NULL;
  job.v = v;
  job.f = f;
  mss__threads_run(w, mss__external_part, &job);
}

void mss__forces(mss_world* w, const double* x, const double* v, double* f) {
  mss__force_job job;
  int32_t k;
  if (w->step_threads <= 1) {
    mss__forces_one_thread(w, x, v, f);
    return;
  }
  job.w = w;
  job.x = x;
  job.v = v;
  job.f = f;
  mss__threads_run(w, mss__external_part, &job);
  mss__threads_run(w, mss__spring_part, &job);
  for (k = 0; k < w->plan.n_boundary; k++) mss__forces_boundary(w, f, k);
}

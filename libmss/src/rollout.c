/* SPDX-License-Identifier: MIT */
/* Rollouts (mss_rollout): many worlds stepped at once, each whole on one
 * thread, their states recorded into the caller's arrays. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#include <time.h>
#define MSS__HAVE_CLOCK 1
#else
#define MSS__HAVE_CLOCK 0
#endif

#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

mss_rollout_def mss_default_rollout_def(void) {
  mss_rollout_def d;
  memset(&d, 0, sizeof d);
  d.frames = 0;
  d.every = 1;
  d.dt = MSS_FRAME_DT_DEFAULT;
  d.threads = 0;
  return d;
}

int32_t mss_rollout_records(int32_t frames, int32_t every) {
  if (frames < 0 || every < 1) return 0;
  return frames / every + 1;
}

/* Relaxed atomics where the compiler has them; elsewhere the worlds are
 * dealt out in turn (part p takes p, p + parts, ...) and a stop is seen at
 * the next world. */
#if defined(__GNUC__)
#define MSS__LOAD(p) __atomic_load_n((p), __ATOMIC_RELAXED)
#define MSS__STORE(p, v) __atomic_store_n((p), (v), __ATOMIC_RELAXED)
#define MSS__ADD(p, v) __atomic_add_fetch((p), (v), __ATOMIC_RELAXED)
#define MSS__HAVE_ATOMICS 1
#else
#define MSS__LOAD(p) (*(p))
#define MSS__STORE(p, v) (*(p) = (v))
#define MSS__ADD(p, v) (*(p) += (v))
#define MSS__HAVE_ATOMICS 0
#endif

/* One part's own: its count of frames stepped (the monitor reads it), and
 * for part 0 when it reads the clock next; alone on its cache line. */
typedef struct mss__rollout_count {
  int64_t frames;
  double last_clock; /* s: when part 0 last read the clock */
  int32_t stride;    /* part 0 reads the clock every `stride` frames (adapted: about every millisecond) */
  int32_t countdown;
  char pad[64 - sizeof(int64_t) - sizeof(double) - 2 * sizeof(int32_t)];
} mss__rollout_count;
typedef char mss__rollout_count_is_a_line[sizeof(mss__rollout_count) == 64 ? 1 : -1];

typedef struct mss__rollout_job {
  mss_world* const* worlds;
  int32_t count;
  const mss_rollout_def* def;
  int32_t records;
  mss__rollout_count* done; /* one per part */
  int32_t parts;
  bool handed_out;  /* the game's job system runs the parts: part 0 may run first, alone */
  double last_monitor; /* s, on the calling thread's clock */
  int32_t next;     /* atomic: the next world to take */
  int32_t running;  /* atomic: parts still stepping */
  /* read at every frame by every part: on a cache line no frame writes */
  char pad[64];
  int32_t stop;     /* atomic: the monitor said stop */
  char pad_after[64 - sizeof(int32_t)];
} mss__rollout_job;

static double mss__seconds(void) {
#if MSS__HAVE_CLOCK
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
#else
  return 0.0;
#endif
}

/* Part 0 (the calling thread) asks the monitor when its time has come. */
static void mss__rollout_monitor(mss__rollout_job* job, bool force) {
  const mss_rollout_def* d = job->def;
  int64_t done = 0;
  int32_t p;
  double now;
  if (!d->monitor) return;
  now = mss__seconds();
  if (!force && MSS__HAVE_CLOCK && now - job->last_monitor < 1e-3 * MSS_ROLLOUT_MONITOR_MS) return;
  job->last_monitor = now;
  for (p = 0; p < job->parts; p++) done += MSS__LOAD(&job->done[p].frames);
  if (d->monitor(d->monitor_user, done, (int64_t)job->count * d->frames)) MSS__STORE(&job->stop, 1);
}

/* Part 0, every `stride` frames: the monitor when its time has come, and a
 * stride that keeps the clock's reads about a millisecond apart (a frame of
 * a small world takes a fraction of a microsecond; of a large one, more
 * than the monitor's interval). */
static void mss__rollout_tick(mss__rollout_job* job) {
  mss__rollout_count* own = &job->done[0];
  const double now = mss__seconds();
  const double gap = now - own->last_clock;
  own->last_clock = now;
  if (gap < 0.5e-3 && own->stride < (1 << 20)) {
    own->stride *= 2;
  } else if (gap > 2e-3 && own->stride > 1) {
    own->stride /= 2;
  }
  own->countdown = own->stride;
  mss__rollout_monitor(job, false);
}

/* Record r of world b: its state now, or NaN (and substeps -1) when `valid`
 * is false (the records after a world stopped). */
static void mss__rollout_keep(const mss__rollout_job* job, const mss_world* w, int32_t b, int32_t r, bool valid,
                              int32_t substeps) {
  const mss_rollout_def* d = job->def;
  const size_t at = (size_t)b * (size_t)job->records + (size_t)r;
  const int32_t n = valid ? w->s.n_particles : 0;
  const size_t row = 2 * (size_t)d->stride;
  size_t i;
  if (d->record & MSS_RECORD_POSITIONS) {
    double* out = d->positions + at * row;
    memcpy(out, w->s.x, 2 * (size_t)n * sizeof(double));
    for (i = 2 * (size_t)n; i < row; i++) out[i] = NAN;
  }
  if (d->record & MSS_RECORD_VELOCITIES) {
    double* out = d->velocities + at * row;
    memcpy(out, w->s.v, 2 * (size_t)n * sizeof(double));
    for (i = 2 * (size_t)n; i < row; i++) out[i] = NAN;
  }
  if (d->record & MSS_RECORD_ENERGY) {
    double* out = d->energy + 4 * at;
    mss_energy e;
    if (valid) {
      mss_world_energy(w, &e);
      out[0] = e.kinetic;
      out[1] = e.gravity;
      out[2] = e.spring;
      out[3] = e.total;
    } else {
      out[0] = out[1] = out[2] = out[3] = NAN;
    }
  }
  if (d->record & MSS_RECORD_SUBSTEPS) d->substeps[at] = valid ? substeps : -1;
}

/* World b, whole: record 0, its frames, a record every `every`. */
static void mss__rollout_world(mss__rollout_job* job, int32_t b, int32_t part) {
  const mss_rollout_def* d = job->def;
  mss_world* w = job->worlds[b];
  mss_result r = MSS_OK;
  int32_t f, rec;
  const bool one_thread = w->one_thread;
  unsigned caller;
  w->one_thread = job->parts > 1;
  mss__rollout_keep(job, w, b, 0, true, 0);
  /* the step's floating-point modes once for the world's frames, not at
   * each step (setting them costs as much as a tiny world's sub-step): the
   * steps inside find them set, as the automatic step's do (fp_depth). The
   * records and the monitor, read and called as after a step of one's own,
   * run under the caller's modes. */
  caller = mss__step_modes_enter(w);
  for (f = 1; f <= d->frames; f++) {
    int32_t used = 0;
    if (MSS__LOAD(&job->stop)) {
      r = mss__refuse(w, MSS_ERR_INTERRUPTED, "the rollout was stopped by its monitor after %ld of %ld frames",
                      (long)(f - 1), (long)d->frames);
      break;
    }
    r = mss_world_step_frame(w, d->dts ? d->dts[b] : d->dt, &used);
    if (r != MSS_OK) break;
    /* from the second frame on the state is the last step's: no check */
    w->state_trusted = true;
    /* one writer per count: a plain store the monitor reads */
    MSS__STORE(&job->done[part].frames, job->done[part].frames + 1);
    if (f % d->every == 0) {
      mss__fp_modes_restore(caller);
      mss__rollout_keep(job, w, b, f / d->every, true, used);
      mss__fp_modes_restore(w->fp_step);
    }
    if (part == 0 && --job->done[0].countdown <= 0) {
      mss__fp_modes_restore(caller);
      mss__rollout_tick(job);
      mss__fp_modes_restore(w->fp_step);
    }
  }
  mss__step_modes_leave(w, caller);
  w->one_thread = one_thread;
  w->state_trusted = false;
  d->status[b] = r;
  if (d->frames_done) d->frames_done[b] = f - 1;
  /* the records the world did not reach */
  for (rec = (f - 1) / d->every + 1; rec < job->records; rec++) mss__rollout_keep(job, w, b, rec, false, 0);
}

static void mss__rollout_part(void* context, int32_t part, int32_t parts) {
  mss__rollout_job* job = context;
#if MSS__HAVE_ATOMICS
  int32_t b;
  (void)parts;
  while ((b = __atomic_fetch_add(&job->next, 1, __ATOMIC_RELAXED)) < job->count) mss__rollout_world(job, b, part);
#else
  int32_t b;
  for (b = part; b < job->count; b += parts) mss__rollout_world(job, b, part);
#endif
  MSS__ADD(&job->running, -1);
  if (part == 0 && !job->handed_out) {
    /* the calling thread keeps asking the monitor until the others end */
    while (MSS__LOAD(&job->running) > 0) {
#if MSS__HAVE_CLOCK
      struct timespec pause;
      pause.tv_sec = 0;
      pause.tv_nsec = 5000000L;
      nanosleep(&pause, NULL);
#endif
      mss__rollout_monitor(job, false);
    }
  }
}

static int mss__pointer_order(const void* a, const void* b) {
  const uintptr_t x = (uintptr_t)*(mss_world* const*)a, y = (uintptr_t)*(mss_world* const*)b;
  return x < y ? -1 : x > y;
}

/* The arguments, checked before anything is written. */
static mss_result mss__rollout_check(mss_world* const* worlds, int32_t count, const mss_rollout_def* d) {
  static const struct {
    uint32_t bit;
    const char* name;
  } arrays[] = {{MSS_RECORD_POSITIONS, "positions"},
                {MSS_RECORD_VELOCITIES, "velocities"},
                {MSS_RECORD_ENERGY, "energy"},
                {MSS_RECORD_SUBSTEPS, "substeps"}};
  const void* given[4];
  mss_world** sorted;
  int32_t b, a;
  if (!worlds || !d) return mss__refuse(NULL, MSS_ERR_NULL, "mss_rollout: %s is NULL", !worlds ? "worlds" : "def");
  if (!d->status) return mss__refuse(NULL, MSS_ERR_NULL, "mss_rollout: the status array is NULL");
  if (mss__tasks_check(d->enqueue_task, d->finish_task, "mss_rollout: ") != MSS_OK) return MSS_ERR_NULL;
  if (count < 1) return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "rollout count %ld: it needs at least one world", (long)count);
  if (d->frames < 0) return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "rollout frames %ld: must be >= 0", (long)d->frames);
  if (d->every < 1) return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "rollout every %ld: must be >= 1", (long)d->every);
  if (d->threads < 0 || d->threads > MSS_THREADS_MAX) {
    return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "rollout threads %ld: must be from 0 to %d", (long)d->threads,
                       MSS_THREADS_MAX);
  }
  if (!d->dts && (!mss__finite(d->dt) || !(d->dt > 0.0))) {
    char num[32];
    return mss__refuse(NULL, MSS_ERR_BAD_STEP, "rollout dt %s: must be finite and > 0", mss__num(num, sizeof num, d->dt));
  }
  if (d->record & ~(uint32_t)(MSS_RECORD_POSITIONS | MSS_RECORD_VELOCITIES | MSS_RECORD_ENERGY | MSS_RECORD_SUBSTEPS)) {
    return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "rollout record 0x%lx: unknown bits", (unsigned long)d->record);
  }
  given[0] = d->positions;
  given[1] = d->velocities;
  given[2] = d->energy;
  given[3] = d->substeps;
  for (a = 0; a < 4; a++) {
    if ((d->record & arrays[a].bit) && !given[a]) {
      return mss__refuse(NULL, MSS_ERR_NULL, "mss_rollout: %s are recorded but their array is NULL", arrays[a].name);
    }
  }
  for (b = 0; b < count; b++) {
    if (!worlds[b]) return mss__refuse(NULL, MSS_ERR_NULL, "mss_rollout: world %ld is NULL", (long)b);
    if (d->dts && (!mss__finite(d->dts[b]) || !(d->dts[b] > 0.0))) {
      char num[32];
      return mss__refuse(NULL, MSS_ERR_BAD_STEP, "rollout dt %s of world %ld: must be finite and > 0",
                         mss__num(num, sizeof num, d->dts[b]), (long)b);
    }
    if ((d->record & (MSS_RECORD_POSITIONS | MSS_RECORD_VELOCITIES)) && worlds[b]->s.n_particles > d->stride) {
      return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "rollout stride %ld: world %ld has %ld particles", (long)d->stride,
                         (long)b, (long)worlds[b]->s.n_particles);
    }
  }
  /* the same world twice would be stepped by two threads at once */
  sorted = mss__malloc((size_t)count * sizeof *sorted);
  if (!sorted) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, "mss_rollout: the check of %ld worlds", (long)count);
  memcpy(sorted, worlds, (size_t)count * sizeof *sorted);
  qsort(sorted, (size_t)count, sizeof *sorted, mss__pointer_order);
  for (b = 1; b < count; b++) {
    if (sorted[b] == sorted[b - 1]) {
      int32_t first = -1, second = -1, k;
      for (k = 0; k < count && second < 0; k++) {
        if (worlds[k] != sorted[b]) continue;
        if (first < 0) {
          first = k;
        } else {
          second = k;
        }
      }
      mss__free(sorted);
      return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "rollout worlds %ld and %ld are the same world", (long)first,
                         (long)second);
    }
  }
  mss__free(sorted);
  return MSS_OK;
}

mss_result mss_rollout(mss_world* const* worlds, int32_t count, const mss_rollout_def* def) {
  mss__rollout_job job;
  mss__pool* pool = NULL;
  void* counts;
  int32_t parts, b;
  mss_result r = mss__rollout_check(worlds, count, def);
  if (r != MSS_OK) return r;
  parts = def->threads == 0 ? mss__cores() : def->threads;
  if (parts > count) parts = count;
  if (parts > 1 && !def->enqueue_task) {
    pool = mss__pool_create(parts);
    if (!mss__pool_usable(pool)) { /* no threads: all on this one, the same bits */
      mss__pool_destroy(pool);
      pool = NULL;
      parts = 1;
    }
  }
  memset(&job, 0, sizeof job);
  job.worlds = worlds;
  job.count = count;
  job.def = def;
  job.records = mss_rollout_records(def->frames, def->every);
  job.parts = parts;
  job.handed_out = parts > 1 && def->enqueue_task;
  job.running = parts;
  job.last_monitor = mss__seconds();
  /* one cache line each, aligned to one */
  counts = mss__calloc((size_t)parts + 1, sizeof *job.done);
  if (!counts) {
    mss__pool_destroy(pool);
    return mss__refuse(NULL, MSS_ERR_NO_MEMORY, "mss_rollout: the counts of %ld threads", (long)parts);
  }
  job.done = (mss__rollout_count*)((uintptr_t)((char*)counts + 63) & ~(uintptr_t)63);
  job.done[0].last_clock = job.last_monitor;
  job.done[0].stride = job.done[0].countdown = 1;
  if (job.handed_out) {
    mss__tasks t;
    t.enqueue = def->enqueue_task;
    t.finish = def->finish_task;
    t.context = def->user_task_context;
    mss__tasks_run(&t, parts, mss__rollout_part, &job);
  } else if (pool) {
    mss__pool_run(pool, mss__rollout_part, &job);
  } else {
    mss__rollout_part(&job, 0, 1);
  }
  mss__rollout_monitor(&job, true);
  mss__pool_destroy(pool);
  mss__free(counts);
  for (b = 0; b < count; b++) {
    if (def->status[b] != MSS_OK) {
      return mss__refuse(NULL, def->status[b], "rollout world %ld of %ld: %s", (long)b, (long)count,
                         mss_world_last_error(worlds[b]));
    }
  }
  return MSS_OK;
}

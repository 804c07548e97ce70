/* SPDX-License-Identifier: MIT */
/* mss_rollout: every world's records are those of stepping it alone, bit for
 * bit, on any thread count; a world that fails stops alone; bad arguments
 * change nothing; the monitor stops it. */
#include <stdlib.h>
#include <string.h>

#include "support.h"

#define WORLDS 9
#define FRAMES 40
#define EVERY 3

/* World k of the test batch, made the same way each time it is asked for:
 * the default scene with its own stiffness, damping and sub-step settings
 * (k = 4 steps automatically, k = 7 is a 70 x 70 cloth with more springs than
 * MSS_PARALLEL_MIN_SPRINGS and threads 2 of its own). */
static mss_world* batch_world(int k) {
  mss_world* w;
  if (k == 7) {
    const int side = 70;
    mss_world_def def = mss_default_world_def();
    int i, j;
    def.particle_capacity = side * side;
    def.spring_capacity = 4 * side * side;
    def.threads = 2;
    def.substeps = 2;
    def.point_damping = 0.01;
    if (mss_world_create(&def, &w) != MSS_OK) return NULL;
    mss_world_set_history_limits(w, 0, 0);
    for (i = 0; i < side; i++) {
      for (j = 0; j < side; j++) {
        mss_particle_def p = mss_default_particle_def();
        p.x = -0.7 + 1.4 * j / (side - 1);
        p.y = 0.8 - 1.4 * i / (side - 1);
        p.nailed = i == 0 && (j == 0 || j == side - 1);
        if (mss_world_add_particle(w, &p, NULL) != MSS_OK) return NULL;
      }
    }
    for (i = 0; i < side; i++) {
      for (j = 0; j < side; j++) {
        mss_spring_def s = mss_default_spring_def();
        s.a = i * side + j;
        if (j + 1 < side) {
          s.b = s.a + 1;
          if (mss_world_add_spring(w, &s, NULL) != MSS_OK) return NULL;
        }
        if (i + 1 < side) {
          s.b = s.a + side;
          if (mss_world_add_spring(w, &s, NULL) != MSS_OK) return NULL;
        }
      }
    }
    return w;
  }
  w = mss_test_default_scene();
  if (!w) return NULL;
  mss_world_set_stiffness(w, 0.5 + 0.25 * k);
  mss_world_set_point_damping(w, 0.001 * (k % 3));
  mss_world_set_substeps(w, 1 + k % 4);
  if (k == 4) mss_world_set_auto_substeps(w, true);
  if (k == 5) mss_world_set_integrator(w, MSS_RK4);
  if (k == 6) mss_world_set_integrator(w, MSS_IMPLICIT);
  mss_world_positions(w)[2 * 2] += 0.05 * k; /* a different start each */
  return w;
}

typedef struct records {
  int32_t stride, n_records;
  double *x, *v, *e;
  int32_t* used;
  mss_result status[WORLDS];
  int32_t done[WORLDS];
} records;

static void records_alloc(records* r, int32_t stride, int32_t n_records) {
  r->stride = stride;
  r->n_records = n_records;
  r->x = malloc(sizeof(double) * 2 * (size_t)(WORLDS * n_records * stride));
  r->v = malloc(sizeof(double) * 2 * (size_t)(WORLDS * n_records * stride));
  r->e = malloc(sizeof(double) * 4 * (size_t)(WORLDS * n_records));
  r->used = malloc(sizeof(int32_t) * (size_t)(WORLDS * n_records));
  assert_non_null(r->x);
  assert_non_null(r->v);
  assert_non_null(r->e);
  assert_non_null(r->used);
}

static void records_free(records* r) {
  free(r->x);
  free(r->v);
  free(r->e);
  free(r->used);
}

static mss_rollout_def rollout_def(records* r, int32_t threads) {
  mss_rollout_def d = mss_default_rollout_def();
  d.frames = FRAMES;
  d.every = EVERY;
  d.threads = threads;
  d.stride = r->stride;
  d.record = MSS_RECORD_POSITIONS | MSS_RECORD_VELOCITIES | MSS_RECORD_ENERGY | MSS_RECORD_SUBSTEPS;
  d.positions = r->x;
  d.velocities = r->v;
  d.energy = r->e;
  d.substeps = r->used;
  d.status = r->status;
  d.frames_done = r->done;
  return d;
}

/* The reference: world k stepped alone with mss_world_step_frame, its
 * records written where the rollout writes world k's. */
static void step_alone(int k, records* r) {
  mss_world* w = batch_world(k);
  int32_t f, i, n;
  assert_non_null(w);
  n = mss_world_particle_count(w);
  for (f = 0; f <= FRAMES; f++) {
    int32_t used = 0;
    if (f > 0) MSS_ASSERT_OK(mss_world_step_frame(w, MSS_FRAME_DT_DEFAULT, &used));
    if (f % EVERY == 0) {
      const size_t at = (size_t)k * (size_t)r->n_records + (size_t)(f / EVERY);
      mss_energy e;
      for (i = 0; i < 2 * r->stride; i++) {
        r->x[at * 2 * (size_t)r->stride + (size_t)i] = i < 2 * n ? mss_world_positions_const(w)[i] : NAN;
        r->v[at * 2 * (size_t)r->stride + (size_t)i] = i < 2 * n ? mss_world_velocities_const(w)[i] : NAN;
      }
      MSS_ASSERT_OK(mss_world_energy(w, &e));
      r->e[4 * at] = e.kinetic;
      r->e[4 * at + 1] = e.gravity;
      r->e[4 * at + 2] = e.spring;
      r->e[4 * at + 3] = e.total;
      r->used[at] = f == 0 ? 0 : used;
    }
  }
  mss_world_destroy(w);
}

static void assert_same_records(const records* a, const records* b) {
  const size_t pairs = 2 * (size_t)(WORLDS * a->n_records * a->stride);
  assert_memory_equal(a->x, b->x, pairs * sizeof(double)); /* NaN padding has the same bits too */
  assert_memory_equal(a->v, b->v, pairs * sizeof(double));
  assert_memory_equal(a->e, b->e, 4 * (size_t)(WORLDS * a->n_records) * sizeof(double));
  assert_memory_equal(a->used, b->used, (size_t)(WORLDS * a->n_records) * sizeof(int32_t));
}

/* Expected: the rollout's records of all nine worlds (default scenes with
 * four integrators, fixed and automatic sub-steps, and a cloth with threads of
 * its own) equal, bit for bit, those of stepping each alone with
 * mss_world_step_frame, on 1, 2, 3 and all cores; every status OK with all
 * frames done. */
static void each_world_is_bit_for_bit_the_world_stepped_alone(void** state) {
  static const int32_t thread_counts[] = {1, 2, 3, 0};
  records alone, got;
  int32_t stride = 0, t, k;
  mss_world* worlds[WORLDS];
  (void)state;
  for (k = 0; k < WORLDS; k++) {
    worlds[k] = batch_world(k);
    assert_non_null(worlds[k]);
    if (mss_world_particle_count(worlds[k]) > stride) stride = mss_world_particle_count(worlds[k]);
    mss_world_destroy(worlds[k]);
  }
  records_alloc(&alone, stride, mss_rollout_records(FRAMES, EVERY));
  records_alloc(&got, stride, mss_rollout_records(FRAMES, EVERY));
  assert_int_equal(alone.n_records, FRAMES / EVERY + 1);
  for (k = 0; k < WORLDS; k++) step_alone(k, &alone);
  for (t = 0; t < 4; t++) {
    mss_rollout_def d = rollout_def(&got, thread_counts[t]);
    for (k = 0; k < WORLDS; k++) worlds[k] = batch_world(k);
    MSS_ASSERT_OK(mss_rollout(worlds, WORLDS, &d));
    for (k = 0; k < WORLDS; k++) {
      assert_int_equal(got.status[k], MSS_OK);
      assert_int_equal(got.done[k], FRAMES);
      mss_world_destroy(worlds[k]);
    }
    assert_same_records(&alone, &got);
  }
  records_free(&alone);
  records_free(&got);
}

/* World 1 holds a NaN velocity (BAD_STATE at its first frame), world 2 a
 * stiffness that explicit Euler cannot hold with no sub-steps (UNSTABLE,
 * from the energy guard, within the run). Expected: those two stop with
 * those statuses, their messages in their own last errors, record 0 kept
 * and every record after the stop NaN (substeps -1); the other worlds'
 * records equal stepping them alone; the call returns world 1's status and
 * names it. */
static void a_failing_world_stops_alone(void** state) {
  records alone, got;
  mss_world* worlds[WORLDS];
  mss_rollout_def d;
  int32_t k, rec;
  (void)state;
  records_alloc(&alone, 70 * 70, mss_rollout_records(FRAMES, EVERY));
  records_alloc(&got, 70 * 70, mss_rollout_records(FRAMES, EVERY));
  for (k = 0; k < WORLDS; k++) step_alone(k, &alone);
  for (k = 0; k < WORLDS; k++) worlds[k] = batch_world(k);
  mss_world_velocities(worlds[1])[3] = NAN;
  MSS_ASSERT_OK(mss_world_set_integrator(worlds[2], MSS_EULER));
  MSS_ASSERT_OK(mss_world_set_substeps(worlds[2], 1));
  MSS_ASSERT_OK(mss_world_set_stiffness(worlds[2], 2000.0));
  d = rollout_def(&got, 2);
  assert_int_equal(mss_rollout(worlds, WORLDS, &d), MSS_ERR_BAD_STATE);
  assert_non_null(strstr(mss_last_error(), "rollout world 1 of 9"));
  assert_int_equal(got.status[1], MSS_ERR_BAD_STATE);
  assert_int_equal(got.done[1], 0);
  assert_non_null(strstr(mss_world_last_error(worlds[1]), "velocit"));
  assert_int_equal(got.status[2], MSS_ERR_UNSTABLE);
  assert_true(got.done[2] < FRAMES);
  for (k = 1; k <= 2; k++) {
    const size_t first = (size_t)k * (size_t)got.n_records;
    for (rec = got.done[k] / EVERY + 1; rec < got.n_records; rec++) {
      assert_true(isnan(got.x[(first + (size_t)rec) * 2 * (size_t)got.stride]));
      assert_true(isnan(got.e[4 * (first + (size_t)rec) + 3]));
      assert_int_equal(got.used[first + (size_t)rec], -1);
    }
    /* record 0 is the start as given (world 1's NaN velocity too) */
    assert_memory_equal(&got.x[first * 2 * (size_t)got.stride], &alone.x[first * 2 * (size_t)got.stride],
                        2 * sizeof(double));
  }
  for (k = 0; k < WORLDS; k++) {
    const size_t first = (size_t)k * (size_t)got.n_records;
    const size_t doubles = 2 * (size_t)got.n_records * (size_t)got.stride;
    if (k != 1 && k != 2) {
      assert_int_equal(got.status[k], MSS_OK);
      assert_memory_equal(&got.x[first * 2 * (size_t)got.stride], &alone.x[first * 2 * (size_t)got.stride],
                          doubles * sizeof(double));
    }
    mss_world_destroy(worlds[k]);
  }
  records_free(&alone);
  records_free(&got);
}

/* Each bad argument is refused with its code and a message naming the
 * value, before anything is stepped: the worlds' hashes unchanged and the
 * status array as it was. */
static void bad_arguments_change_nothing(void** state) {
  mss_world *w[3], *keep[3];
  records r;
  mss_rollout_def d;
  uint64_t hash[3];
  int32_t k;
  (void)state;
  records_alloc(&r, 5, mss_rollout_records(FRAMES, EVERY));
  for (k = 0; k < 3; k++) {
    w[k] = keep[k] = mss_test_default_scene();
    hash[k] = mss_world_hash(w[k]);
    r.status[k] = (mss_result)-99;
  }
#define REFUSED(code, count, text, change)                                                          \
  do {                                                                                             \
    d = rollout_def(&r, 2);                                                                        \
    change;                                                                                        \
    assert_int_equal(mss_rollout(w, (count), &d), (code));                                         \
    if (!strstr(mss_last_error(), (text))) fail_msg("message \"%s\" lacks \"%s\"", mss_last_error(), (text)); \
    for (k = 0; k < 3; k++) {                                                                      \
      assert_true(mss_world_hash(keep[k]) == hash[k]);                                             \
      assert_true(r.status[k] == (mss_result)-99);                                                 \
    }                                                                                              \
  } while (0)
  REFUSED(MSS_ERR_BAD_VALUE, 0, "count 0", (void)0);
  REFUSED(MSS_ERR_BAD_VALUE, 3, "frames -1", d.frames = -1);
  REFUSED(MSS_ERR_BAD_VALUE, 3, "every 0", d.every = 0);
  REFUSED(MSS_ERR_BAD_VALUE, 3, "threads 257", d.threads = MSS_THREADS_MAX + 1);
  REFUSED(MSS_ERR_BAD_STEP, 3, "dt nan", d.dt = NAN);
  REFUSED(MSS_ERR_BAD_STEP, 3, "dt -0.1", d.dt = -0.1);
  REFUSED(MSS_ERR_BAD_VALUE, 3, "stride 4: world 0 has 5 particles", d.stride = 4);
  REFUSED(MSS_ERR_NULL, 3, "velocities are recorded but their array is NULL", d.velocities = NULL);
  REFUSED(MSS_ERR_NULL, 3, "status array is NULL", d.status = NULL);
  REFUSED(MSS_ERR_BAD_VALUE, 3, "unknown bits", d.record |= 64u);
  w[2] = w[0];
  REFUSED(MSS_ERR_BAD_VALUE, 3, "worlds 0 and 2 are the same world", (void)0);
  w[2] = NULL;
  REFUSED(MSS_ERR_NULL, 3, "world 2 is NULL", (void)0);
#undef REFUSED
  assert_int_equal(mss_rollout(NULL, 1, &d), MSS_ERR_NULL);
  assert_int_equal(mss_rollout(w, 1, NULL), MSS_ERR_NULL);
  for (k = 0; k < 3; k++) mss_world_destroy(keep[k]);
  records_free(&r);
}

typedef struct watch {
  int calls;
  int64_t last_done, total;
  bool monotonic;
} watch;

static bool stop_at_first_call(void* user, int64_t done, int64_t total) {
  watch* m = user;
  m->monotonic = m->monotonic && done >= m->last_done && done <= total;
  m->last_done = done;
  m->total = total;
  return ++m->calls >= 1;
}

/* A monitor that says stop at its first call (after about
 * MSS_ROLLOUT_MONITOR_MS of a rollout far longer): expected every world
 * INTERRUPTED short of its frames, its message saying so, its records past
 * frames_done NaN, and the monitor's counts within [0, total]. */
static void the_monitor_stops_every_world(void** state) {
  enum { N = 2, LONG_FRAMES = 2000000 };
  mss_world* w[N];
  mss_result status[N];
  int32_t done[N];
  double* x = malloc(sizeof(double) * 2 * 5 * N * (LONG_FRAMES / 100000 + 1));
  watch m = {0, 0, 0, true};
  mss_rollout_def d = mss_default_rollout_def();
  int32_t k, rec;
  (void)state;
  assert_non_null(x);
  for (k = 0; k < N; k++) {
    w[k] = mss_test_default_scene();
    MSS_ASSERT_OK(mss_world_set_point_damping(w[k], 0.01)); /* at rest long before the end */
  }
  d.frames = LONG_FRAMES;
  d.every = 100000;
  d.threads = N;
  d.stride = 5;
  d.record = MSS_RECORD_POSITIONS;
  d.positions = x;
  d.status = status;
  d.frames_done = done;
  d.monitor = stop_at_first_call;
  d.monitor_user = &m;
  assert_int_equal(mss_rollout(w, N, &d), MSS_ERR_INTERRUPTED);
  assert_true(m.calls >= 1);
  assert_true(m.monotonic);
  assert_true(m.total == (int64_t)N * LONG_FRAMES);
  for (k = 0; k < N; k++) {
    assert_int_equal(status[k], MSS_ERR_INTERRUPTED);
    assert_true(done[k] < LONG_FRAMES);
    assert_non_null(strstr(mss_world_last_error(w[k]), "stopped by its monitor"));
    for (rec = done[k] / d.every + 1; rec <= LONG_FRAMES / d.every; rec++) {
      assert_true(isnan(x[((size_t)k * (LONG_FRAMES / d.every + 1) + (size_t)rec) * 10]));
    }
    mss_world_destroy(w[k]);
  }
  free(x);
}

/* Three copies of the default scene with frame lengths 1/120, 1/60 and
 * 1/30 s in dts: expected each world's last record equal, bit for bit, to
 * the same world stepped alone with its own dt; and a dts entry of 0 refused
 * naming the world. */
static void each_world_may_have_its_frame_length(void** state) {
  const double dts[3] = {1.0 / 120.0, 1.0 / 60.0, 1.0 / 30.0};
  double x[3 * 2 * 5 * 2];
  mss_result status[3];
  mss_world* w[3];
  mss_rollout_def d = mss_default_rollout_def();
  int32_t k, f;
  (void)state;
  for (k = 0; k < 3; k++) w[k] = mss_test_default_scene();
  d.frames = 30;
  d.every = 30;
  d.threads = 2;
  d.stride = 5;
  d.record = MSS_RECORD_POSITIONS;
  d.positions = x;
  d.status = status;
  d.dts = dts;
  MSS_ASSERT_OK(mss_rollout(w, 3, &d));
  for (k = 0; k < 3; k++) {
    mss_world* alone = mss_test_default_scene();
    for (f = 0; f < 30; f++) MSS_ASSERT_OK(mss_world_step_frame(alone, dts[k], NULL));
    assert_memory_equal(&x[(2 * k + 1) * 10], mss_world_positions_const(alone), 10 * sizeof(double));
    mss_world_destroy(alone);
  }
  {
    const double bad[3] = {0.01, 0.0, 0.01};
    d.dts = bad;
    assert_int_equal(mss_rollout(w, 3, &d), MSS_ERR_BAD_STEP);
    assert_non_null(strstr(mss_last_error(), "rollout dt 0 of world 1"));
  }
  for (k = 0; k < 3; k++) mss_world_destroy(w[k]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(each_world_is_bit_for_bit_the_world_stepped_alone),
    cmocka_unit_test(a_failing_world_stops_alone),
    cmocka_unit_test(bad_arguments_change_nothing),
    cmocka_unit_test(the_monitor_stops_every_world),
    cmocka_unit_test(each_world_may_have_its_frame_length),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* const means const: every function that takes a const mss_world* may run on
 * several threads at once over one world. Four threads call each of them
 * repeatedly on a 20,000-spring chain (compressed in places, so the stable
 * step has work to do) and compare every result with the value one thread
 * got before they started: any shared scratch shows up as a different
 * result, and under ThreadSanitizer (./run.sh test builds this test with
 * -fsanitize=thread too) as a reported race. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "support.h"

#define CHAIN 20001
#define THREADS 4
#define ROUNDS 40

typedef struct expected {
  double max_dt, omega;
  mss_energy energy;
  uint64_t hash;
  size_t text_len;
  int32_t picked;
  bool inside;
  mss_world_def def;
} expected;

typedef struct job {
  const mss_world* w;
  const expected* e;
  char* text;          /* each thread's own buffer */
  int mismatches;
} job;

static void observe(const mss_world* w, expected* e, char* text) {
  memset(e, 0, sizeof *e);
  e->max_dt = mss_world_max_stable_dt(w);
  e->omega = mss_world_omega_max(w);
  mss_world_energy(w, &e->energy);
  e->hash = mss_world_hash(w);
  mss_world_save_text(w, text, text ? (size_t)8 << 20 : 0, &e->text_len);
  mss_world_pick(w, 3.0, 0.0, 0.5, &e->picked);
  e->inside = mss_world_inside_walls(w);
  mss_world_get_def(w, &e->def);
}

static void* worker(void* arg) {
  job* j = arg;
  int r;
  for (r = 0; r < ROUNDS; r++) {
    expected got;
    observe(j->w, &got, j->text);
    if (memcmp(&got.max_dt, &j->e->max_dt, sizeof got.max_dt) || memcmp(&got.omega, &j->e->omega, sizeof got.omega) ||
        memcmp(&got.energy, &j->e->energy, sizeof got.energy) || got.hash != j->e->hash ||
        got.text_len != j->e->text_len || got.picked != j->e->picked || got.inside != j->e->inside ||
        memcmp(&got.def, &j->e->def, sizeof got.def)) {
      j->mismatches++;
    }
  }
  return NULL;
}

static void const_functions_agree_across_threads(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  double* xy = malloc(2 * sizeof(double) * CHAIN);
  int32_t* ends = malloc(2 * sizeof(int32_t) * (CHAIN - 1));
  double* rest = malloc(sizeof(double) * (CHAIN - 1));
  char* texts[THREADS];
  pthread_t t[THREADS];
  job jobs[THREADS];
  expected e;
  int32_t i;
  (void)state;
  assert_non_null(xy);
  d.particle_capacity = CHAIN;
  d.spring_capacity = CHAIN;
  d.has_walls = false;
  d.spring_damping = 0.01;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  for (i = 0; i < CHAIN; i++) {
    xy[2 * i] = 0.01 * i;
    xy[2 * i + 1] = 0.0;
  }
  for (i = 0; i + 1 < CHAIN; i++) {
    ends[2 * i] = i;
    ends[2 * i + 1] = i + 1;
    rest[i] = i % 7 == 0 ? 0.05 : 0.01; /* every seventh spring at a fifth of its rest length */
  }
  MSS_ASSERT_OK(mss_world_add_particles(w, CHAIN, xy, NULL, NULL, NULL, NULL, NULL));
  MSS_ASSERT_OK(mss_world_add_springs(w, CHAIN - 1, ends, rest, NULL, NULL));
  MSS_ASSERT_OK(mss_world_nail(w, 0));
  texts[0] = malloc((size_t)8 << 20);
  observe(w, &e, texts[0]);
  assert_true(e.max_dt > 0.0 && e.max_dt < INFINITY);
  for (i = 0; i < THREADS; i++) {
    if (i > 0) texts[i] = malloc((size_t)8 << 20);
    jobs[i].w = w;
    jobs[i].e = &e;
    jobs[i].text = texts[i];
    jobs[i].mismatches = 0;
    assert_int_equal(pthread_create(&t[i], NULL, worker, &jobs[i]), 0);
  }
  for (i = 0; i < THREADS; i++) {
    assert_int_equal(pthread_join(t[i], NULL), 0);
    assert_int_equal(jobs[i].mismatches, 0);
    free(texts[i]);
  }
  mss_world_destroy(w);
  free(xy);
  free(ends);
  free(rest);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(const_functions_agree_across_threads),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

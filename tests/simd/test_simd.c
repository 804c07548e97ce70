/* The force is one sum formed four ways, which must agree bit for bit: the
 * one-thread scatter and the two passes of the threaded step (springs into
 * half-edges, then each particle's gathered in spring order), each with the
 * SIMD loops (two springs per SSE2 register on x86-64) and with the scalar
 * ones. Checked on random spring networks, with and without damping and
 * point damping, with odd and even spring counts (the last odd spring goes
 * through the scalar remainder), with coincident ends, and with the passes
 * cut into 1 to 5 parts as threads cut them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "../../libmss/src/world_internal.h"

void mss__forces_one_thread_scalar(const mss_world* w, const double* x, const double* v, double* f);
void mss__spring_pass_scalar(const mss_world* w, const double* x, const double* v, double* he, int32_t j0, int32_t j1);
void mss__gather_forces_scalar(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1);

static unsigned next(unsigned* s) {
  *s = *s * 1664525u + 1013904223u;
  return *s >> 8;
}

static void simd_and_scalar_forces_are_bit_identical(void** state) {
  unsigned seed = 7u;
  int trial;
  (void)state;
  for (trial = 0; trial < 400; trial++) {
    mss_world_def d = mss_default_world_def();
    mss_world* w = NULL;
    const int32_t n = 2 + (int32_t)(next(&seed) % 60);
    const int32_t m = 1 + (int32_t)(next(&seed) % 150);
    double f1[2 * 64], f2[2 * 64], f3[2 * 64], f4[2 * 64];
    int32_t parts, part;
    int32_t i;
    d.particle_capacity = 64;
    d.spring_capacity = 256;
    d.spring_damping = trial % 2 ? 0.0 : 0.03;
    d.point_damping = trial % 3 ? 0.0 : 0.01;
    assert_int_equal(mss_world_create(&d, &w), MSS_OK);
    for (i = 0; i < n; i++) {
      mss_particle_def p = mss_default_particle_def();
      p.x = (next(&seed) % 1000) / 500.0 - 1.0;
      p.y = i % 7 == 0 ? 0.25 : (next(&seed) % 1000) / 500.0 - 1.0; /* some coincide */
      if (i % 7 == 0) p.x = 0.25;
      p.vx = (next(&seed) % 1000) / 100.0 - 5.0;
      p.vy = (next(&seed) % 1000) / 100.0 - 5.0;
      mss_world_add_particle(w, &p, NULL);
    }
    for (i = 0; i < m; i++) {
      mss_spring_def s = mss_default_spring_def();
      s.a = (int32_t)(next(&seed) % (unsigned)n);
      s.b = (int32_t)(next(&seed) % (unsigned)n);
      s.rest_from_distance = 0;
      s.rest_length = (next(&seed) % 100) / 100.0;
      s.derived_stiffness = 0;
      s.stiffness = (next(&seed) % 1000) / 10.0;
      mss_world_add_spring(w, &s, NULL); /* self and duplicate picks are refused */
    }
    /* even trials on SSE2 pairs, odd ones with AVX2 quads where the CPU has them */
    mss__set_simd_level(trial % 2 ? 0 : 1);
    mss__forces_one_thread(w, w->s.x, w->s.v, f1);
    mss__forces_one_thread_scalar(w, w->s.x, w->s.v, f2);
    assert_memory_equal(f1, f2, 2 * (size_t)n * sizeof(double));
    mss__topology_update(w);
    parts = 1 + trial % 5;
    for (part = 0; part < parts; part++) {
      int32_t lo, hi;
      mss__part_range(w->s.n_springs, part, parts, &lo, &hi);
      mss__spring_pass(w, w->s.x, w->s.v, w->he, lo, hi);
    }
    for (part = 0; part < parts; part++) {
      int32_t lo, hi;
      mss__part_range(w->s.n_particles, parts - 1 - part, parts, &lo, &hi);
      mss__gather_forces(w, w->s.v, f3, lo, hi);
    }
    assert_memory_equal(f1, f3, 2 * (size_t)n * sizeof(double));
    mss__spring_pass_scalar(w, w->s.x, w->s.v, w->he, 0, w->s.n_springs);
    mss__gather_forces_scalar(w, w->s.v, f4, 0, w->s.n_particles);
    assert_memory_equal(f1, f4, 2 * (size_t)n * sizeof(double));
    mss__set_simd_level(0);
    mss_world_destroy(w);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(simd_and_scalar_forces_are_bit_identical),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

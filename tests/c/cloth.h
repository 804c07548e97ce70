/* SPDX-License-Identifier: MIT */
/* The cloth the thread tests (test_threads.c) and the whole-step SIMD test
 * (tests/simd/step_hash.c) step: 64 x 64 particles, row-major, springs to
 * the right and down (8064, over MSS_PARALLEL_MIN_SPRINGS, so several
 * threads are used), K = 5, point and spring damping, the top-left particle
 * nailed, sheared a little and hung in a box whose walls it hits. contact:
 * the wall rule (clamp, the default, or exact). The energy guard is off: at
 * 3 sub-steps of a 60 Hz frame the cloth is past the explicit integrators'
 * stable step (its energy grows), which these tests of bits want, and the
 * guard (on by default) would stop it. NULL if a call fails. */
#ifndef MSS_TEST_CLOTH_H
#define MSS_TEST_CLOTH_H

#include <stdint.h>
#include "mss/mss.h"

#define MSS_TEST_CLOTH 64

/* The cloth from the settings of d (its embedding fields: a job system, the
 * user data), the fields below replaced. Not thread safe (static arrays). */
static mss_world* mss_test_cloth_from(mss_world_def d, mss_integrator integrator, int32_t threads,
                                      mss_wall_contact contact) {
  enum { N = MSS_TEST_CLOTH };
  static double xy[2 * N * N];
  static int32_t ends[2 * 2 * N * (N - 1)];
  mss_world* w = NULL;
  int32_t i, j, s = 0;
  d.particle_capacity = N * N;
  d.spring_capacity = 2 * N * (N - 1);
  d.integrator = integrator;
  d.threads = threads;
  d.wall_contact = contact;
  d.point_damping = 0.001;
  d.spring_damping = 0.002;
  d.stiffness = 5.0;
  d.walls.xmin = -0.05;
  d.walls.xmax = 1.5;
  d.walls.ymin = -0.8;
  d.walls.ymax = 0.5;
  if (mss_world_create(&d, &w) != MSS_OK) return NULL;
  for (i = 0; i < N; i++) {
    for (j = 0; j < N; j++) {
      xy[2 * (i * N + j)] = 0.015 * j + 0.001 * i;
      xy[2 * (i * N + j) + 1] = 0.4 - 0.015 * i;
      if (j + 1 < N) {
        ends[2 * s] = i * N + j;
        ends[2 * s++ + 1] = i * N + j + 1;
      }
      if (i + 1 < N) {
        ends[2 * s] = i * N + j;
        ends[2 * s++ + 1] = (i + 1) * N + j;
      }
    }
  }
  if (mss_world_add_particles(w, N * N, xy, NULL, NULL, NULL, NULL, NULL) != MSS_OK ||
      mss_world_add_springs(w, s, ends, NULL, NULL, NULL) != MSS_OK || mss_world_nail(w, 0) != MSS_OK ||
      mss_world_set_energy_guard(w, false, MSS_ENERGY_GUARD_DEFAULT_FACTOR) != MSS_OK) {
    mss_world_destroy(w);
    return NULL;
  }
  return w;
}

static mss_world* mss_test_cloth(mss_integrator integrator, int32_t threads, mss_wall_contact contact) {
  return mss_test_cloth_from(mss_default_world_def(), integrator, threads, contact);
}

#endif

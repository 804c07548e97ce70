/* SPDX-License-Identifier: MIT */
/* The thread tests' cloth (cloth.h), falling through a field of 60
 * obstacles of every kind (circles, capsules, thin segments, boxes turned by
 * 0 to 1.5 rad) set on a 10 x 6 lattice below it, so that each particle is
 * near a few of them and far from most: the scene of the obstacles' broad
 * phase test (test_contacts.c). Self-contact stays off: the cloth's own
 * pairs are not what it tests, and a cloth that folds onto itself costs the
 * square of its heap. NULL if a call fails. */
#ifndef MSS_TEST_OBSTACLE_FIELD_H
#define MSS_TEST_OBSTACLE_FIELD_H

#include "cloth.h"

static mss_world* mss_test_obstacle_field(mss_integrator integrator) {
  mss_world* w = mss_test_cloth(integrator, 1, MSS_WALL_CLAMP);
  int32_t i, j;
  if (!w) return NULL;
  for (i = 0; i < 6; i++) {
    for (j = 0; j < 10; j++) {
      const double x = 0.05 + 0.15 * j + 0.03 * (i % 2), y = -0.75 + 0.12 * i;
      mss_result r;
      switch ((i * 10 + j) % 4) {
        case 0: r = mss_world_add_circle(w, x, y, 0.02 + 0.005 * (j % 3), NULL); break;
        case 1: r = mss_world_add_segment(w, x - 0.04, y - 0.01 * (j % 3), x + 0.04, y + 0.01, 0.01, NULL); break;
        case 2: r = mss_world_add_segment(w, x - 0.03, y + 0.02, x + 0.03, y - 0.02, 0.0, NULL); break;
        default: r = mss_world_add_box(w, x, y, 0.03, 0.015, 0.1 * (i * 10 + j) / 4.0, NULL); break;
      }
      if (r != MSS_OK) return NULL;
    }
  }
  return w;
}

#endif

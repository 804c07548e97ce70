/* SPDX-License-Identifier: MIT */
/* scene: builders for the viewer's scenes (public libmss API only).
 *
 * The default chain is libmss's mss_world_add_default_chain(), chosen so the specification's story holds with the
 * course's values (m = 0.01 kg, K changed in [0.1, 10], k = K / l, h = 1/60/N):
 *  - 4 free particles 0.15 m apart, held out horizontally from a nailed one,
 *    so released they both swing (pendulum) and bounce (along the springs);
 *  - K = 1: k = 6.7 N/m, the Gershgorin bound omega_max = 2 sqrt(k / m) =
 *    52 rad/s gives omega_max h = 0.86 < 2 at one sub-step: stable;
 *  - K = 10: k = 67 N/m, omega_max = 163 rad/s, omega_max h = 2.7 > 2 at one
 *    sub-step (unstable; the chain's exact top mode, 153 rad/s, gives 2.6),
 *    0.30 at the report's 9 sub-steps: stable again;
 *  - short enough (0.6 m plus its stretch) to swing clear of the floor, and
 *    short enough that spring damping 0.01 calms the stretching within
 *    seconds: the slowest stretching mode of a longer chain is barely damped
 *    (its rate c_s lambda_min / 2m falls with the number of particles). */
#include "scene.h"

#include <string.h>

static const char* const scene_names[SCENE_COUNT_] = {"chain", "cloth100", "empty"};

int scene_from_name(const char* name) {
  int i;
  for (i = 0; i < SCENE_COUNT_; ++i) {
    if (strcmp(name, scene_names[i]) == 0) return i;
  }
  return -1;
}

const char* scene_name(scene_kind kind) {
  return (kind >= 0 && kind < SCENE_COUNT_) ? scene_names[kind] : "unknown";
}

/* The cloth: 100 x 100 particles 0.015 m apart (1.485 m wide, fits the
 * default 4:3 box), structural springs only, the top row nailed. With
 * 0.001 kg particles and K = 10 (k = 667 N/m) the top springs stretch about
 * 10% under the 99 particles below them; omega_max = 2300 rad/s, so the
 * automatic sub-steps pick about 20 per frame. */
#define CLOTH_N 100
#define CLOTH_SPACING 0.015

void scene_settings(scene_kind kind, mss_world_def* def) {
  if (kind == SCENE_CLOTH100) {
    /* headroom for a few particles and springs added by hand */
    def->particle_capacity = CLOTH_N * CLOTH_N + 256;
    def->spring_capacity = 2 * CLOTH_N * (CLOTH_N - 1) + 1024;
    def->stiffness = SCENE_CLOTH_K;
    def->auto_substeps = true; /* the cloth needs more than one */
  }
}

static mss_result build_chain(mss_world* w) {
  /* one definition for C, Python and the viewer: the library's */
  return mss_world_add_default_chain(w, NULL);
}

static mss_result build_cloth(mss_world* w) {
  /* static: 20000 doubles and 40000 indices are too big for a comfortable stack */
  static double xy[2 * CLOTH_N * CLOTH_N];
  static uint8_t nailed[CLOTH_N * CLOTH_N];
  static double radius[CLOTH_N * CLOTH_N];
  static double mass[CLOTH_N * CLOTH_N];
  static int32_t ends[2 * 2 * CLOTH_N * (CLOTH_N - 1)];
  const double x0 = -0.5 * CLOTH_SPACING * (CLOTH_N - 1);
  const double y0 = 0.9;
  int32_t first = 0;
  int32_t ns = 0;
  int r_, c_;
  mss_result r;
  for (r_ = 0; r_ < CLOTH_N; ++r_) {
    for (c_ = 0; c_ < CLOTH_N; ++c_) {
      int i = r_ * CLOTH_N + c_;
      xy[2 * i] = x0 + CLOTH_SPACING * c_;
      xy[2 * i + 1] = y0 - CLOTH_SPACING * r_;
      nailed[i] = (uint8_t)(r_ == 0); /* the top row holds the cloth up */
      radius[i] = 0.25 * CLOTH_SPACING; /* the default 0.02 m would overlap its neighbours */
      mass[i] = SCENE_CLOTH_MASS;
    }
  }
  r = mss_world_add_particles(w, CLOTH_N * CLOTH_N, xy, NULL, mass, radius, nailed, &first);
  if (r != MSS_OK) return r;
  for (r_ = 0; r_ < CLOTH_N; ++r_) {
    for (c_ = 0; c_ < CLOTH_N; ++c_) {
      int32_t i = first + r_ * CLOTH_N + c_;
      if (c_ + 1 < CLOTH_N) {
        ends[2 * ns] = i;
        ends[2 * ns + 1] = i + 1;
        ++ns;
      }
      if (r_ + 1 < CLOTH_N) {
        ends[2 * ns] = i;
        ends[2 * ns + 1] = i + CLOTH_N;
        ++ns;
      }
    }
  }
  return mss_world_add_springs(w, ns, ends, NULL, NULL, NULL);
}

mss_result scene_build(scene_kind kind, mss_world* w) {
  switch (kind) {
    case SCENE_CHAIN: return build_chain(w);
    case SCENE_CLOTH100: return build_cloth(w);
    case SCENE_EMPTY: return MSS_OK;
    default: return MSS_ERR_BAD_VALUE;
  }
}

/* SPDX-License-Identifier: MIT */
/* Embedding libmss: the specification's default scene, a short chain held
 * out from a nail, stepped for 10 s at 60 Hz. Prints the positions, the energy and
 * whether every step stayed stable; exits non-zero when one did not. */
#include <stdio.h>
#include <mss/mss.h>

int main(void) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  mss_energy e;
  int32_t i;
  int frame, unstable = 0;
  mss_result r;

  def.walls.xmin = -4.0 / 3.0; /* a 4:3 window: x in [-aspect, aspect] */
  def.walls.xmax = 4.0 / 3.0;
  def.point_damping = 0.01;    /* the course's damping, so the chain settles */
  r = mss_world_create(&def, &w);
  if (r != MSS_OK) {
    fprintf(stderr, "mss_world_create: %s\n", mss_result_string(r));
    return 1;
  }
  r = mss_world_add_default_chain(w, NULL); /* a nail and 4 particles held out: it swings down */
  if (r != MSS_OK) {
    fprintf(stderr, "mss_world_add_default_chain: %s\n", mss_result_string(r));
    return 1;
  }
  for (frame = 0; frame < 600; frame++) {
    r = mss_world_step(w, 1.0 / 60.0, 1);
    if (r != MSS_OK) {
      fprintf(stderr, "frame %d: %s\n", frame, mss_result_string(r));
      unstable = 1;
      break;
    }
  }
  mss_world_energy(w, &e);
  printf("libmss %s: default scene after %d frames (10 s at 60 Hz, 1 sub-step, point damping 0.01)\n",
         mss_version_string(), frame);
  for (i = 0; i < mss_world_particle_count(w); i++) {
    const double* x = mss_world_positions(w);
    printf("  particle %d: (% .6f, % .6f)%s\n", (int)i, x[2 * i], x[2 * i + 1], mss_world_nailed(w)[i] ? " nailed" : "");
  }
  printf("energy: kinetic %.6g J, gravity %.6g J, spring %.6g J, total %.6g J\n", e.kinetic, e.gravity, e.spring,
         e.total);
  printf("max stable sub-step %.6g s (used %.6g s): %s\n", mss_world_max_stable_dt(w), 1.0 / 60.0,
         unstable ? "UNSTABLE" : "stable");
  mss_world_destroy(w);
  return unstable;
}

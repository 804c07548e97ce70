/* SPDX-License-Identifier: MIT */
/* Steps one scene with every integrator and prints the state hash after
 * each: the test cloth (tests/c/cloth.h), which hits its walls, with point
 * and spring damping, under both wall rules, on one thread and on two.
 * Each scene runs on every kernel target this build has and this CPU runs
 * (libmss/src/kernels.h: the scalar one, SSE2, AVX2, AVX-512 or NEON, and
 * the emulated 4- and 8-lane vectors); the program exits 1 where a target's
 * hash differs from the scalar target's, and prints one line per scene, the
 * same for every target; then the same cloth with contacts (collisions on,
 * radii below half its spacing, a circle and a turned box under it) with
 * every integrator. tests/simd/CMakeLists.txt runs it against the
 * library and against mss_nosimd (the scalar kernels only), and
 * tests/cross/run.sh compares its lines on x86-64 and on arm64 (qemu): the
 * same lines, the same bits on every CPU. */
#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <mss/mss.h>
#include "../c/cloth.h"
#include "../../libmss/src/kernels.h"

/* contacts: 0, the cloth as it is; 1, with self-contact and two obstacles,
 * at 12 sub-steps a frame, where the cloth stays within every integrator's
 * stable step (at 3 the explicit ones blow it up, and the walls then stack
 * its particles on one another, which the contacts pay for pair by pair),
 * and fewer frames (the contacts' passes are the slow part under qemu) */
static uint64_t run(int integ, int threads, int exact, int contacts, mss_result* r) {
  mss_world* w = mss_test_cloth((mss_integrator)integ, threads, exact ? MSS_WALL_EXACT : MSS_WALL_CLAMP);
  uint64_t h;
  int f, i;
  *r = MSS_ERR_NO_MEMORY;
  if (!w) return 0;
  *r = MSS_OK;
  if (contacts) {
    double* radius = mss_world_radii(w);
    for (i = 0; i < mss_world_particle_count(w); i++) radius[i] = 0.006;
    *r = mss_world_set_collisions(w, true);
    if (*r == MSS_OK) *r = mss_world_add_circle(w, 0.5, -0.1, 0.15, NULL);
    if (*r == MSS_OK) *r = mss_world_add_box(w, 1.0, -0.5, 0.3, 0.05, 0.4, NULL);
  }
  for (f = 0; f < (contacts ? 10 : 30) && *r == MSS_OK; f++) *r = mss_world_step(w, 1.0 / 60.0, contacts ? 12 : 3);
  h = mss_world_hash(w);
  mss_world_destroy(w);
  return h;
}

int main(void) {
  int integ, threads, exact, contacts, target, status = 0;
  for (contacts = 0; contacts <= 1; contacts++) {
    for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
      for (threads = 1; threads <= 2 - contacts; threads++) {
        for (exact = 0; exact <= 1 - contacts; exact++) {
          mss_result r0, r;
          uint64_t h0, h;
          mss__kernels_select(MSS__TARGET_SCALAR);
          h0 = run(integ, threads, exact, contacts, &r0);
          for (target = MSS__TARGET_SCALAR + 1; target < MSS__TARGET_COUNT; target++) {
            if (!mss__kernels_select(target)) continue;
            h = run(integ, threads, exact, contacts, &r);
            if (h != h0 || r != r0) {
              fprintf(stderr, "%s threads %d %s%s: target %s gives %s %016" PRIx64 ", scalar %s %016" PRIx64 "\n",
                      mss_integrator_name((mss_integrator)integ), threads, exact ? "exact" : "clamp",
                      contacts ? " contacts" : "", mss__target_name(target), mss_result_string(r), h,
                      mss_result_string(r0), h0);
              status = 1;
            }
          }
          printf("%s threads %d %s%s: %s %016" PRIx64 "\n", mss_integrator_name((mss_integrator)integ), threads,
                 exact ? "exact" : "clamp", contacts ? " contacts" : "", mss_result_string(r0), h0);
        }
      }
    }
  }
  mss__kernels_select(MSS__TARGET_CPU);
  return status;
}

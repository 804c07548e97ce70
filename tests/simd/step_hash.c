/* SPDX-License-Identifier: MIT */
/* Steps one scene with every integrator and prints the state hash after
 * each: the test cloth (tests/c/cloth.h), which hits its walls, with point
 * and spring damping, under both wall rules, on one thread and on two.
 * Each scene runs on every kernel target this build has and this CPU runs
 * (libmss/src/kernels.h: the scalar one, SSE2, AVX2, AVX-512 or NEON, and
 * the emulated 4- and 8-lane vectors); the program exits 1 where a target's
 * hash differs from the scalar target's, and prints one line per scene, the
 * same for every target. tests/simd/CMakeLists.txt runs it against the
 * library and against mss_nosimd (the scalar kernels only), and
 * tests/cross/run.sh compares its lines on x86-64 and on arm64 (qemu): the
 * same lines, the same bits on every CPU. */
#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <mss/mss.h>
#include "../c/cloth.h"
#include "../../libmss/src/kernels.h"

static uint64_t run(int integ, int threads, int exact, mss_result* r) {
  mss_world* w = mss_test_cloth((mss_integrator)integ, threads, exact ? MSS_WALL_EXACT : MSS_WALL_CLAMP);
  uint64_t h;
  int f;
  *r = MSS_ERR_NO_MEMORY;
  if (!w) return 0;
  *r = MSS_OK;
  for (f = 0; f < 30 && *r == MSS_OK; f++) *r = mss_world_step(w, 1.0 / 60.0, 3);
  h = mss_world_hash(w);
  mss_world_destroy(w);
  return h;
}

int main(void) {
  int integ, threads, exact, target, status = 0;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    for (threads = 1; threads <= 2; threads++) {
      for (exact = 0; exact <= 1; exact++) {
        mss_result r0, r;
        uint64_t h0, h;
        mss__kernels_select(MSS__TARGET_SCALAR);
        h0 = run(integ, threads, exact, &r0);
        for (target = MSS__TARGET_SCALAR + 1; target < MSS__TARGET_COUNT; target++) {
          if (!mss__kernels_select(target)) continue;
          h = run(integ, threads, exact, &r);
          if (h != h0 || r != r0) {
            fprintf(stderr, "%s threads %d %s: target %s gives %s %016" PRIx64 ", scalar %s %016" PRIx64 "\n",
                    mss_integrator_name((mss_integrator)integ), threads, exact ? "exact" : "clamp",
                    mss__target_name(target), mss_result_string(r), h, mss_result_string(r0), h0);
            status = 1;
          }
        }
        printf("%s threads %d %s: %s %016" PRIx64 "\n", mss_integrator_name((mss_integrator)integ), threads,
               exact ? "exact" : "clamp", mss_result_string(r0), h0);
      }
    }
  }
  mss__kernels_select(MSS__TARGET_CPU);
  return status;
}

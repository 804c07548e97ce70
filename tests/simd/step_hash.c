/* Steps one scene with every integrator and prints the state hash after
 * each: the test cloth (tests/c/cloth.h), which hits its walls, with point
 * and spring damping, under both wall rules, on one thread and on two.
 * Built twice (tests/simd/CMakeLists.txt): against the library and against
 * a copy compiled with MSS_NO_SIMD (scalar loops only, no clones), so a test
 * can check that the SIMD paths of the whole step (force loops,
 * integration, state check) give the scalar bits. Each scene runs with
 * the widest loops the CPU has and again capped at AVX2 and at SSE2, so a
 * CPU with AVX-512 tests the narrower paths too (the scalar build prints
 * the same for every cap). */
#include <inttypes.h>
#include <stdio.h>
#include <mss/mss.h>
#include "../c/cloth.h"

/* the library's test cap on its SIMD level (libmss/src/forces.c): 0 the
 * CPU's, 2 AVX2 at most, 1 SSE2 */
void mss__set_simd_level(int level);

int main(void) {
  static const int caps[3] = {0, 2, 1};
  int integ, threads, exact, f, cap;
  for (cap = 0; cap < 3; cap++) {
    mss__set_simd_level(caps[cap]);
    for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
      for (threads = 1; threads <= 2; threads++) {
        for (exact = 0; exact <= 1; exact++) {
          mss_world* w = mss_test_cloth((mss_integrator)integ, threads, exact ? MSS_WALL_EXACT : MSS_WALL_CLAMP);
          mss_result r = MSS_OK;
          if (!w) return 1;
          for (f = 0; f < 30 && r == MSS_OK; f++) r = mss_world_step(w, 1.0 / 60.0, 3);
          printf("cap %d, %s threads %d %s: %s %016" PRIx64 "\n", caps[cap], mss_integrator_name((mss_integrator)integ),
                 threads, exact ? "exact" : "clamp", mss_result_string(r), mss_world_hash(w));
          mss_world_destroy(w);
        }
      }
    }
  }
  return 0;
}

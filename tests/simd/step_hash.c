/* Steps one scene with every integrator and prints the state hash after
 * each: a cloth that hits its walls, with point and spring damping, on one
 * thread and on two. Built twice (tests/simd/CMakeLists.txt): against the
 * library and against a copy compiled with MSS_NO_SIMD (scalar loops only,
 * no clones), so a test can check that the SIMD paths of the whole step
 * (force loops, integration, state check) give the scalar bits. */
#include <inttypes.h>
#include <stdio.h>
#include <mss/mss.h>

#define N 72 /* 2 N (N - 1) springs: above MSS_PARALLEL_MIN_SPRINGS, so two threads are used */

static mss_world* cloth(mss_integrator integrator, int32_t threads, int walls_exact) {
  static double xy[2 * N * N];
  static int32_t ends[2 * 2 * N * (N - 1)];
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  int32_t i, j, s = 0;
  d.particle_capacity = N * N;
  d.spring_capacity = 2 * N * (N - 1);
  d.integrator = integrator;
  d.threads = threads;
  d.point_damping = 0.001;
  d.spring_damping = 0.002;
  d.stiffness = 5.0;
  d.wall_contact = walls_exact ? MSS_WALL_EXACT : MSS_WALL_CLAMP;
  d.walls.xmin = -0.05;
  d.walls.xmax = 1.5;
  d.walls.ymin = -0.8;
  d.walls.ymax = 0.5;
  if (mss_world_create(&d, &w) != MSS_OK) return NULL;
  for (i = 0; i < N; i++) {
    for (j = 0; j < N; j++) {
      xy[2 * (i * N + j)] = 0.013 * j + 0.001 * i;
      xy[2 * (i * N + j) + 1] = 0.4 - 0.013 * i;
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
      mss_world_add_springs(w, s, ends, NULL, NULL, NULL) != MSS_OK || mss_world_nail(w, 0) != MSS_OK) {
    mss_world_destroy(w);
    return NULL;
  }
  return w;
}

int main(void) {
  int integ, threads, exact, f;
  for (integ = 0; integ < MSS_INTEGRATOR_COUNT_; integ++) {
    for (threads = 1; threads <= 2; threads++) {
      for (exact = 0; exact <= 1; exact++) {
        mss_world* w = cloth((mss_integrator)integ, threads, exact);
        mss_result r = MSS_OK;
        if (!w) return 1;
        for (f = 0; f < 30 && r == MSS_OK; f++) r = mss_world_step(w, 1.0 / 60.0, 3);
        printf("%s threads %d %s: %s %016" PRIx64 "\n", mss_integrator_name((mss_integrator)integ), threads,
               exact ? "exact" : "clamp", mss_result_string(r), mss_world_hash(w));
        mss_world_destroy(w);
      }
    }
  }
  return 0;
}

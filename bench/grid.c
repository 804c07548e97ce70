/* SPDX-License-Identifier: MIT */
/* Throughput of the step on the benchmark grid scene, the scene of
 * docs/benchmarks.md. Its definition is libmss.benchmark_grid
 * (bindings/libmss/_scenes.py, where every parameter is named once); grid()
 * below builds the same world in C, and tests/bench/test_bench_scene.py checks
 * that the two are equal bit for bit (--write-scene against Python's
 * scene_text()). In short: an n x n grid, spacing 1, structural springs only
 * (2 n (n - 1)), each 5 Hz with damping ratio 0.1 for particle mass 0.19635
 * (k = m_eff (2 pi 5)^2, m_eff = m / 2), gravity -10, the two top corners
 * nailed, 60 Hz frames with 4 sub-steps, semi-implicit Euler. Prints ns per
 * spring per sub-step and us per frame: the minimum and the median of `runs`
 * runs, and the spread (max/min). Each run builds a fresh world, steps one
 * untimed frame (it warms the caches and records the initial scene), then
 * times `frames` frames.
 *
 *   mss-bench-grid [n ...] [--runs R] [--frames F] [--substeps S]
 *                  [--integrator euler|semi_implicit|verlet|implicit|rk4]
 *                  [--threads T] [--no-damping] [--walls] [--keep-subnormals]
 *                  [--no-energy-guard] [--position] [--json] [--write-scene FILE]
 *   --keep-subnormals  the setting flush_subnormals off (IEEE subnormals)
 *   --no-energy-guard  the energy guard off (on by default: its cost is
 *               one energy pass per frame, docs/benchmarks.md section 2)
 *   --position  prints the bottom-left particle after the run (1 + F frames),
 *               for checking that a peer computes the same physics
 *   --json      one JSON object per size instead of the table (bench/run.py
 *               reads it): every run's time, that position, and the hash
 *               of the whole final state (mss_world_hash, which leaves out
 *               the thread count) of each run
 *   --write-scene FILE  saves the scene of the one size given (with the
 *               damping, walls and integrator options) as a scene file
 *               (docs/scene-format.md) and exits without timing anything
 * Walls (--walls) make a box the grid never touches (x in [-1, n], y in
 * [-3 n, 1]), so they cost their check and nothing else. */
#define _DEFAULT_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <mss/mss.h>

#define GRID_MASS 0.19635
#define GRID_HZ 5.0
#define GRID_ZETA 0.1

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static mss_world* grid(int n, int damping, int walls, int flush, mss_integrator integrator, int threads) {
  const double m_eff = GRID_MASS / 2.0, omega = 2.0 * M_PI * GRID_HZ;
  const double k = m_eff * omega * omega, c = GRID_ZETA * 2.0 * sqrt(k * m_eff);
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  int32_t nsp = 2 * n * (n - 1), i, j, s = 0;
  double* xy = malloc(2 * sizeof(double) * (size_t)n * n);
  double* mass = malloc(sizeof(double) * (size_t)n * n);
  uint8_t* nailed = calloc((size_t)n * n, 1);
  int32_t* ends = malloc(2 * sizeof(int32_t) * (size_t)(nsp > 0 ? nsp : 1));
  double* ks = malloc(sizeof(double) * (size_t)(nsp > 0 ? nsp : 1));
  def.particle_capacity = n * n;
  def.spring_capacity = nsp > 0 ? nsp : 1;
  def.gravity[1] = -10.0;
  def.has_walls = walls;
  def.flush_subnormals = flush;
  if (walls) { /* without walls the world keeps the default box, as Python's walls=None */
    def.walls.xmin = -1.0;
    def.walls.xmax = n;
    def.walls.ymin = -3.0 * n;
    def.walls.ymax = 1.0;
  }
  def.spring_damping = damping ? c : 0.0;
  def.restitution = 0.5;
  def.integrator = integrator;
  def.threads = threads;
  if (!xy || !mass || !nailed || !ends || !ks || mss_world_create(&def, &w) != MSS_OK) return NULL;
  /* row-major, top row first; springs in the same order so both ends of
   * neighbouring springs sit close in memory */
  for (i = 0; i < n; i++) {
    for (j = 0; j < n; j++) {
      xy[2 * (i * n + j)] = j;
      xy[2 * (i * n + j) + 1] = -i;
      mass[i * n + j] = GRID_MASS;
    }
  }
  nailed[0] = 1;
  nailed[n - 1] = 1;
  for (i = 0; i < n; i++) {
    for (j = 0; j < n; j++) {
      if (j + 1 < n) {
        ends[2 * s] = i * n + j;
        ends[2 * s + 1] = i * n + j + 1;
        ks[s++] = k;
      }
      if (i + 1 < n) {
        ends[2 * s] = i * n + j;
        ends[2 * s + 1] = (i + 1) * n + j;
        ks[s++] = k;
      }
    }
  }
  if (mss_world_add_particles(w, n * n, xy, NULL, mass, NULL, nailed, NULL) != MSS_OK ||
      (nsp > 0 && mss_world_add_springs(w, nsp, ends, NULL, ks, NULL) != MSS_OK)) {
    mss_world_destroy(w);
    w = NULL;
  }
  free(xy);
  free(mass);
  free(nailed);
  free(ends);
  free(ks);
  return w;
}

static int cmp_double(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int main(int argc, char** argv) {
  int sizes[16], nsizes = 0, runs = 7, frames = 0, substeps = 4, damping = 1, walls = 0, flush = 1, guard = MSS_ENERGY_GUARD_DEFAULT_ON, position = 0, json = 0;
  int a, si, threads = 1;
  const char* integrator_name = "semi_implicit";
  const char* scene_path = NULL;
  mss_integrator integrator = MSS_SEMI_IMPLICIT;
  for (a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--runs") && a + 1 < argc) runs = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--frames") && a + 1 < argc) frames = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--substeps") && a + 1 < argc) substeps = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--integrator") && a + 1 < argc) {
      integrator_name = argv[++a];
      if (mss_integrator_from_name(integrator_name, &integrator) != MSS_OK) {
        fprintf(stderr, "unknown integrator %s\n", integrator_name);
        return 2;
      }
    } else if (!strcmp(argv[a], "--threads") && a + 1 < argc) threads = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--no-damping")) damping = 0;
    else if (!strcmp(argv[a], "--walls")) walls = 1;
    else if (!strcmp(argv[a], "--keep-subnormals")) flush = 0;
    else if (!strcmp(argv[a], "--no-energy-guard")) guard = 0;
    else if (!strcmp(argv[a], "--position")) position = 1;
    else if (!strcmp(argv[a], "--json")) json = 1;
    else if (!strcmp(argv[a], "--write-scene") && a + 1 < argc) scene_path = argv[++a];
    else if (argv[a][0] != '-' && atoi(argv[a]) >= 2 && nsizes < 16) sizes[nsizes++] = atoi(argv[a]);
    else {
      fprintf(stderr, "usage: %s [n ...] [--runs R] [--frames F] [--substeps S] [--integrator NAME] "
                      "[--threads T] [--no-damping] [--walls] [--keep-subnormals] [--no-energy-guard] [--position] [--json] [--write-scene FILE]\n", argv[0]);
      return 2;
    }
  }
  if (scene_path) {
    char err[512];
    mss_world* w;
    if (nsizes != 1) {
      fprintf(stderr, "--write-scene needs exactly one size n\n");
      return 2;
    }
    w = grid(sizes[0], damping, walls, flush, integrator, threads);
    if (!w) {
      fprintf(stderr, "grid %d: could not build the scene\n", sizes[0]);
      return 1;
    }
    if (mss_world_save(w, scene_path, err, sizeof err) != MSS_OK) {
      fprintf(stderr, "%s\n", err);
      mss_world_destroy(w);
      return 1;
    }
    mss_world_destroy(w);
    return 0;
  }
  if (nsizes == 0) {
    sizes[nsizes++] = 10;
    sizes[nsizes++] = 100;
  }
  if (runs < 1) runs = 1;
  if (substeps < 1) substeps = 1;
  if (!json) {
    printf("| grid | springs | frames | ns/spring-substep min | median | spread max/min | us/frame min |\n");
    printf("|---|---|---|---|---|---|---|\n");
  }
  for (si = 0; si < nsizes; si++) {
    const int n = sizes[si];
    const int f = frames > 0 ? frames : (n <= 10 ? 20000 : n <= 100 ? 200 : n <= 316 ? 20 : 3);
    const double springs = 2.0 * n * (n - 1), per = 1e9 / (springs * substeps * f);
    double* t = malloc(sizeof(double) * (size_t)runs);
    double* sorted = malloc(sizeof(double) * (size_t)runs);
    double px = 0.0, py = 0.0;
    uint64_t* hash = malloc(sizeof(uint64_t) * (size_t)runs);
    int r, fr;
    if (!t || !sorted || !hash) {
      fprintf(stderr, "grid %d: out of memory for %d runs\n", n, runs);
      return 1;
    }
    for (r = 0; r < runs; r++) {
      mss_world* w = grid(n, damping, walls, flush, integrator, threads);
      double t0;
      if (w && mss_world_set_energy_guard(w, guard, MSS_ENERGY_GUARD_DEFAULT_FACTOR) != MSS_OK) {
        mss_world_destroy(w);
        w = NULL;
      }
      if (!w) {
        fprintf(stderr, "grid %d: could not build the scene\n", n);
        return 1;
      }
      mss_world_step(w, 1.0 / 60.0, substeps); /* warm the caches and the initial-scene copy */
      t0 = now();
      for (fr = 0; fr < f; fr++) {
        if (mss_world_step(w, 1.0 / 60.0, substeps) != MSS_OK) {
          fprintf(stderr, "grid %d: step failed\n", n);
          return 1;
        }
      }
      t[r] = now() - t0;
      px = mss_world_positions(w)[2 * (n - 1) * n];
      py = mss_world_positions(w)[2 * (n - 1) * n + 1];
      hash[r] = mss_world_hash(w);
      mss_world_destroy(w);
    }
    memcpy(sorted, t, sizeof(double) * (size_t)runs);
    qsort(sorted, (size_t)runs, sizeof(double), cmp_double);
    if (json) {
      printf("{\"n\": %d, \"particles\": %d, \"springs\": %.0f, \"frames\": %d, \"substeps\": %d, "
             "\"integrator\": \"%s\", \"damping\": %d, \"walls\": %d, \"threads\": %d, \"seconds\": [",
             n, n * n, springs, f, substeps, integrator_name, damping, walls, threads);
      for (r = 0; r < runs; r++) printf("%s%.9g", r ? ", " : "", t[r]);
      printf("], \"position\": [%.17g, %.17g], \"hashes\": [", px, py);
      for (r = 0; r < runs; r++) printf("%s\"%016llx\"", r ? ", " : "", (unsigned long long)hash[r]);
      printf("]}\n");
    } else {
      printf("| %dx%d | %.0f | %d | %.2f | %.2f | %.2f | %.2f |\n", n, n, springs, f, sorted[0] * per,
             sorted[runs / 2] * per, sorted[runs - 1] / sorted[0], 1e6 * sorted[0] / f);
      if (position) printf("position of particle %d after %d+1 frames: %.9f %.9f\n", (n - 1) * n, f, px, py);
    }
    fflush(stdout);
    free(t);
    free(sorted);
    free(hash);
  }
  return 0;
}

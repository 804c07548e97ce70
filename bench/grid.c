/* Throughput of the step on the benchmark grid scene (shared design notes):
 * an n x n grid, spacing 1, structural springs only (2 n (n - 1)), each 5 Hz
 * with damping ratio 0.1 for particle mass 0.19635 (k = m_eff (2 pi 5)^2,
 * m_eff = m / 2), gravity -10, the two top corners nailed, 60 Hz frames with 4
 * sub-steps, semi-implicit Euler. Prints ns per spring per sub-step and us per
 * frame: the minimum and the median of `runs` runs, and the spread (max/min).
 *
 *   mss-bench-grid [n ...] [--runs R] [--frames F] [--no-damping] [--walls]
 *   mss-bench-grid --position  prints the bottom-left particle after the run,
 *                              for checking that a peer computes the same physics */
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

static mss_world* grid(int n, int damping, int walls) {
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
  def.spring_capacity = nsp;
  def.gravity[1] = -10.0;
  def.has_walls = walls;
  def.walls.xmin = -1.0;
  def.walls.xmax = n;
  def.walls.ymin = -3.0 * n;
  def.walls.ymax = 1.0;
  def.spring_damping = damping ? c : 0.0;
  def.restitution = 0.5;
  if (mss_world_create(&def, &w) != MSS_OK) return NULL;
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
  mss_world_add_particles(w, n * n, xy, NULL, mass, NULL, nailed, NULL);
  mss_world_add_springs(w, nsp, ends, NULL, ks, NULL);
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
  int sizes[16], nsizes = 0, runs = 7, frames = 0, damping = 1, walls = 0, position = 0, a, si;
  for (a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--runs") && a + 1 < argc) runs = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--frames") && a + 1 < argc) frames = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--no-damping")) damping = 0;
    else if (!strcmp(argv[a], "--walls")) walls = 1;
    else if (!strcmp(argv[a], "--position")) position = 1;
    else if (nsizes < 16) sizes[nsizes++] = atoi(argv[a]);
  }
  if (nsizes == 0) {
    sizes[nsizes++] = 10;
    sizes[nsizes++] = 100;
  }
  if (runs < 1) runs = 1;
  printf("| grid | springs | frames | ns/spring-substep min | median | spread max/min | us/frame min |\n");
  printf("|---|---|---|---|---|---|---|\n");
  for (si = 0; si < nsizes; si++) {
    const int n = sizes[si];
    const int f = frames > 0 ? frames : (n <= 10 ? 20000 : n <= 100 ? 200 : n <= 316 ? 20 : 3);
    double* t = malloc(sizeof(double) * (size_t)runs);
    double px = 0.0, py = 0.0;
    int r, fr;
    for (r = 0; r < runs; r++) {
      mss_world* w = grid(n, damping, walls);
      double t0;
      mss_world_step(w, 1.0 / 60.0, 4); /* warm the caches and the initial-scene copy */
      t0 = now();
      for (fr = 0; fr < f; fr++) {
        if (mss_world_step(w, 1.0 / 60.0, 4) != MSS_OK) {
          fprintf(stderr, "grid %d: step failed\n", n);
          return 1;
        }
      }
      t[r] = now() - t0;
      px = mss_world_positions(w)[2 * (n - 1) * n];
      py = mss_world_positions(w)[2 * (n - 1) * n + 1];
      mss_world_destroy(w);
    }
    qsort(t, (size_t)runs, sizeof(double), cmp_double);
    {
      const double springs = 2.0 * n * (n - 1), per = 1e9 / (springs * 4.0 * f);
      printf("| %dx%d | %.0f | %d | %.2f | %.2f | %.2f | %.2f |\n", n, n, springs, f, t[0] * per,
             t[runs / 2] * per, t[runs - 1] / t[0], 1e6 * t[0] / f);
    }
    if (position) printf("position of particle %d after %d+1 frames: %.9f %.9f\n", (n - 1) * n, f, px, py);
    free(t);
  }
  return 0;
}

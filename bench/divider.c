/* SPDX-License-Identifier: MIT */
/* The spring loop's own floor: every spring of every sub-step needs one
 * float64 square root and one division, len = sqrt(dx^2 + dy^2) and
 * 1 / len (libmss/src/forces.c), both correctly rounded, which is what
 * gives every path of the loop the same bits. This program times that pair
 * alone, on the register width of the library's widest spring loop on this
 * CPU (8 lanes with AVX-512, 4 with AVX2, 2 with SSE2 or NEON), over an array that
 * stays in the L1 cache, and prints ns per pair: a time no sub-step can beat
 * per spring, however its other work is arranged. No libmss in it.
 *
 *   mss-bench-divider [--runs R] [--json]
 *   each run times enough passes for about 20 ms and reports its best
 *   pass's time per pair. */
#define _DEFAULT_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define DIV_X86 1
#elif defined(__GNUC__) && defined(__aarch64__)
#include <arm_neon.h>
#define DIV_NEON 1
#endif

#define DIV_N 2048 /* doubles per array: 16 KB each, in L1 */

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

#if defined(DIV_X86)
/* y = 1 / sqrt(x), eight, four or two lanes at a time; the lanes are
 * independent, so the pass measures the unit's throughput, not a latency */
__attribute__((target("avx512f"))) static void pass8(const double* x, double* y) {
  const __m512d one = _mm512_set1_pd(1.0);
  int i;
  for (i = 0; i < DIV_N; i += 8) _mm512_storeu_pd(y + i, _mm512_div_pd(one, _mm512_sqrt_pd(_mm512_loadu_pd(x + i))));
}
__attribute__((target("avx2"))) static void pass4(const double* x, double* y) {
  const __m256d one = _mm256_set1_pd(1.0);
  int i;
  for (i = 0; i < DIV_N; i += 4) _mm256_storeu_pd(y + i, _mm256_div_pd(one, _mm256_sqrt_pd(_mm256_loadu_pd(x + i))));
}
static void pass2(const double* x, double* y) {
  const __m128d one = _mm_set1_pd(1.0);
  int i;
  for (i = 0; i < DIV_N; i += 2) _mm_storeu_pd(y + i, _mm_div_pd(one, _mm_sqrt_pd(_mm_loadu_pd(x + i))));
}
#elif defined(DIV_NEON)
static void pass2(const double* x, double* y) {
  const float64x2_t one = vdupq_n_f64(1.0);
  int i;
  for (i = 0; i < DIV_N; i += 2) vst1q_f64(y + i, vdivq_f64(one, vsqrtq_f64(vld1q_f64(x + i))));
}
#else
static void pass1(const double* x, double* y) {
  int i;
  for (i = 0; i < DIV_N; i++) y[i] = 1.0 / __builtin_sqrt(x[i]);
}
#endif

int main(int argc, char** argv) {
  static double x[DIV_N], y[DIV_N];
  void (*pass)(const double*, double*);
  int runs = 5, json = 0, lanes, r, i;
  double* best;
  double check = 0.0;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--runs") && i + 1 < argc) runs = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--json")) json = 1;
    else {
      fprintf(stderr, "usage: %s [--runs R] [--json]\n", argv[0]);
      return 2;
    }
  }
  if (runs < 1) runs = 1;
  best = malloc(sizeof(double) * (size_t)runs);
  if (!best) return 1;
#if defined(DIV_X86)
  if (__builtin_cpu_supports("avx512f")) {
    pass = pass8;
    lanes = 8;
  } else if (__builtin_cpu_supports("avx2")) {
    pass = pass4;
    lanes = 4;
  } else {
    pass = pass2;
    lanes = 2;
  }
#elif defined(DIV_NEON)
  pass = pass2;
  lanes = 2;
#else
  pass = pass1;
  lanes = 1;
#endif
  /* squared lengths of about a grid's springs: normal numbers near 1 */
  for (i = 0; i < DIV_N; i++) x[i] = 0.9 + 0.2 * (double)(i % 97) / 97.0;
  pass(x, y);
  for (r = 0; r < runs; r++) {
    const double start = now();
    best[r] = 1e30;
    while (now() - start < 0.02) {
      const double t0 = now();
      double t;
      pass(x, y);
      t = now() - t0;
      if (t < best[r]) best[r] = t;
      check += y[(int)(1e6 * t) % DIV_N];
    }
    best[r] /= DIV_N;
  }
  if (json) {
    printf("{\"lanes\": %d, \"pairs_per_pass\": %d, \"seconds_per_pair\": [", lanes, DIV_N);
    for (r = 0; r < runs; r++) printf("%s%.6g", r ? ", " : "", best[r]);
    printf("], \"check\": %.6g}\n", check);
  } else {
    double m = best[0];
    for (r = 1; r < runs; r++)
      if (best[r] < m) m = best[r];
    printf("square root and division, %d lanes: best %.3f ns per pair (check %.3g)\n", lanes, 1e9 * m, check);
  }
  free(best);
  return 0;
}

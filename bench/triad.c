/* SPDX-License-Identifier: MIT */
/* The machine's own limit: a STREAM-like triad a[i] = b[i] + s c[i] on three
 * float64 arrays, single-threaded. Bandwidth counts 24 bytes per element
 * (two reads and a write, STREAM's convention: the write-allocate read is not
 * counted). bench/run.py sizes the arrays so that the three together hold as
 * many bytes as a grid scene's step must move, and turns the bandwidth into
 * the time that scene's sub-step cannot beat.
 *
 *   mss-bench-triad [--doubles N] [--runs R] [--reps P] [--json]
 *   N doubles per array (default 5000000: 120 MB in all); each run times P
 *   batches (default: enough for about 0.1 s) of enough passes to take about
 *   20 us (one pass of a large array), and reports the best batch's time per
 *   pass. */
#define _DEFAULT_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void triad(double* restrict a, const double* restrict b, const double* restrict c, double s, long n) {
  long i;
  for (i = 0; i < n; i++) a[i] = b[i] + s * c[i];
}

int main(int argc, char** argv) {
  long n = 5000000, i;
  int runs = 5, reps = 0, json = 0, r, p, inner, q;
  double *a, *b, *c, check = 0.0, s = 1.0000001;
  double* best;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--doubles") && i + 1 < argc) n = atol(argv[++i]);
    else if (!strcmp(argv[i], "--runs") && i + 1 < argc) runs = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--json")) json = 1;
    else {
      fprintf(stderr, "usage: %s [--doubles N] [--runs R] [--reps P] [--json]\n", argv[0]);
      return 2;
    }
  }
  if (n < 1) n = 1;
  if (runs < 1) runs = 1;
  inner = (int)(20000 / n) + 1; /* passes per timed batch */
  if (reps < 1) {
    reps = (int)(1.0e8 / (24.0 * (double)n * inner) * 5.0); /* ~0.1 s at ~12 GB/s */
    if (reps < 3) reps = 3;
    if (reps > 100000) reps = 100000;
  }
  a = malloc(sizeof(double) * (size_t)n);
  b = malloc(sizeof(double) * (size_t)n);
  c = malloc(sizeof(double) * (size_t)n);
  best = malloc(sizeof(double) * (size_t)runs);
  if (!a || !b || !c || !best) return 1;
  for (i = 0; i < n; i++) { /* first touch: the pages exist before timing */
    a[i] = 0.0;
    b[i] = 1.0 + 1e-9 * (double)i;
    c[i] = 0.5;
  }
  triad(a, b, c, s, n);
  for (r = 0; r < runs; r++) {
    best[r] = 1e30;
    for (p = 0; p < reps; p++) {
      const double t0 = now();
      double t;
      for (q = 0; q < inner; q++) {
        triad(a, b, c, s, n);
        /* feed the result back so no pass can be skipped */
        {
          double* tmp = b;
          b = a;
          a = tmp;
          s = -s;
        }
      }
      t = (now() - t0) / inner;
      if (t < best[r]) best[r] = t;
      check += b[(p * 7919L) % n];
    }
  }
  if (json) {
    printf("{\"doubles\": %ld, \"bytes_per_pass\": %.0f, \"reps\": %d, \"passes_per_rep\": %d, \"seconds\": [", n,
           24.0 * (double)n, reps, inner);
    for (r = 0; r < runs; r++) printf("%s%.9g", r ? ", " : "", best[r]);
    printf("], \"check\": %.6g}\n", check);
  } else {
    double m = best[0];
    for (r = 1; r < runs; r++)
      if (best[r] < m) m = best[r];
    printf("triad, %ld doubles per array (%.1f MB in all): best %.3f ms, %.2f GB/s (check %.3g)\n", n,
           24e-6 * (double)n, 1e3 * m, 24.0 * (double)n / m * 1e-9, check);
  }
  free(a);
  free(b);
  free(c);
  free(best);
  return 0;
}

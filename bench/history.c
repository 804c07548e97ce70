/* SPDX-License-Identifier: MIT */
/* What the edit history costs a program that builds a scene by single
 * calls: a SIDE x SIDE cloth (SIDE^2 particles, 2 SIDE (SIDE - 1) springs,
 * one mss_world_add_particle or mss_world_add_spring call each), built with
 * the history off (mss_world_set_history_limits(w, 0, 0)) and on (the
 * defaults), the two interleaved run by run; then one step, where the
 * history takes its one snapshot for the deltas of the build.
 *
 *   mss-bench-history SIDE [--runs R] [--json]
 *   Prints, per variant, the build's seconds (every run), the history's
 *   bytes after the build and after the first step, and the process's peak
 *   resident memory (VmHWM, kB) at the end. */
#define _DEFAULT_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "mss/mss.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void check(mss_result r, const char* what) {
  if (r != MSS_OK) {
    fprintf(stderr, "mss-bench-history: %s: %s\n", what, mss_last_error());
    exit(1);
  }
}

/* Builds the cloth in a new world; returns the build's seconds and the
 * history's bytes after it and after one step. */
static double build(int side, int history, size_t* bytes_built, size_t* bytes_stepped) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  mss_history_info info;
  const double spacing = 1.9 / side;
  double t0, t1;
  int i, j;
  def.particle_capacity = side * side;
  def.spring_capacity = 2 * side * side;
  check(mss_world_create(&def, &w), "create");
  if (!history) check(mss_world_set_history_limits(w, 0, 0), "history off");
  t0 = now();
  for (i = 0; i < side; i++) {
    for (j = 0; j < side; j++) {
      mss_particle_def p = mss_default_particle_def();
      mss_spring_def s = mss_default_spring_def();
      p.x = -0.95 + spacing * j;
      p.y = -0.95 + spacing * i;
      p.radius = 0.0;
      check(mss_world_add_particle(w, &p, NULL), "add_particle");
      s.b = i * side + j;
      if (j > 0) {
        s.a = s.b - 1;
        check(mss_world_add_spring(w, &s, NULL), "add_spring");
      }
      if (i > 0) {
        s.a = s.b - side;
        check(mss_world_add_spring(w, &s, NULL), "add_spring");
      }
    }
  }
  t1 = now();
  check(mss_world_history_info(w, &info), "history_info");
  *bytes_built = info.bytes;
  check(mss_world_step(w, 1.0 / 60.0, 1), "step");
  check(mss_world_history_info(w, &info), "history_info");
  *bytes_stepped = info.bytes;
  mss_world_destroy(w);
  return t1 - t0;
}

static long peak_kb(void) {
  char line[256];
  long kb = -1;
  FILE* f = fopen("/proc/self/status", "r");
  if (!f) return -1;
  while (fgets(line, sizeof line, f)) {
    if (!strncmp(line, "VmHWM:", 6)) kb = atol(line + 6);
  }
  fclose(f);
  return kb;
}

int main(int argc, char** argv) {
  int side = 0, runs = 3, json = 0, i, r, v;
  double* sec[2];
  size_t built[2] = {0, 0}, stepped[2] = {0, 0};
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--runs") && i + 1 < argc) runs = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--json")) json = 1;
    else if (side == 0 && atoi(argv[i]) > 1) side = atoi(argv[i]);
    else {
      fprintf(stderr, "usage: %s SIDE [--runs R] [--json]\n", argv[0]);
      return 2;
    }
  }
  if (side < 2 || runs < 1) {
    fprintf(stderr, "usage: %s SIDE [--runs R] [--json] (SIDE at least 2)\n", argv[0]);
    return 2;
  }
  sec[0] = malloc(sizeof(double) * (size_t)runs);
  sec[1] = malloc(sizeof(double) * (size_t)runs);
  if (!sec[0] || !sec[1]) return 1;
  for (r = 0; r < runs; r++) {
    for (v = 0; v < 2; v++) sec[v][r] = build(side, v, &built[v], &stepped[v]);
  }
  if (json) {
    printf("{\"side\": %d, \"particles\": %d, \"springs\": %d, \"peak_kb\": %ld", side, side * side,
           2 * side * (side - 1), peak_kb());
    for (v = 0; v < 2; v++) {
      printf(", \"%s\": {\"seconds\": [", v ? "on" : "off");
      for (r = 0; r < runs; r++) printf("%s%.6g", r ? ", " : "", sec[v][r]);
      printf("], \"bytes_built\": %lu, \"bytes_stepped\": %lu}", (unsigned long)built[v], (unsigned long)stepped[v]);
    }
    printf("}\n");
  } else {
    printf("%d x %d cloth by single calls (%d runs)\n", side, side, runs);
    for (v = 0; v < 2; v++) {
      printf("  history %-3s:", v ? "on" : "off");
      for (r = 0; r < runs; r++) printf(" %.4f", sec[v][r]);
      printf(" s; history bytes %lu after the build, %lu after a step\n", (unsigned long)built[v],
             (unsigned long)stepped[v]);
    }
  }
  free(sec[0]);
  free(sec[1]);
  return 0;
}

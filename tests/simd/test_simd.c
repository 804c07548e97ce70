/* SPDX-License-Identifier: MIT */
/* The force is one sum, the external force and then each spring's force in
 * spring order, formed several ways that must agree bit for bit:
 *  - the one-thread scatter with the kernels of every target this build
 *    has and this CPU runs (libmss/src/kernels.h: SSE2, AVX2, AVX-512 or
 *    NEON, and the emulated 4- and 8-lane vectors on any CPU) and with the
 *    scalar target's;
 *  - the plan of several threads (plan.c): the springs cut into 1 to 5
 *    parts, each scattered on its own (here one after the other, in reverse
 *    order, as threads may finish), then the boundary particles' slots.
 * Checked on random spring networks, with and without spring damping and
 * point damping, with odd and even spring counts (remainders go through the
 * narrower loops), and with coincident ends. The plan itself is checked
 * too: every particle is integrated once, by the part that formed its whole
 * sum, after the block of its last spring. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "../../libmss/src/world_internal.h"

#include "../../libmss/src/kernels.h"

/* The targets other than scalar that this build has and this CPU runs; a
 * trial uses the trial-th of them (select_trial). */
static int targets[MSS__TARGET_COUNT], n_targets = 0;

static void select_trial(int trial) {
  if (!n_targets) {
    int t;
    for (t = MSS__TARGET_SCALAR + 1; t < MSS__TARGET_COUNT; t++) {
      if (mss__kernels_select(t)) targets[n_targets++] = t;
    }
    assert_true(n_targets >= 2); /* the emulated ones at least */
  }
  assert_true(mss__kernels_select(targets[trial % n_targets]));
}

/* The force by its definition, written out here: m g - c_p v, then each
 * plan spring in the plan's order, s = k (L - l) / L [+ c_s (dv . d) / L / L]
 * (0 at L = 0), s d added at end a and subtracted at end b. */
static void reference_forces(const mss_world* w, const double* x, const double* v, double* f) {
  const mss__plan* pl = &w->plan;
  const double cs = w->s.def.spring_damping;
  int32_t j;
  mss__external_forces(w, v, f, 0, w->s.n_particles);
  for (j = 0; j < w->s.n_springs; j++) {
    const int32_t a = pl->ends[2 * j], b = pl->ends[2 * j + 1];
    const double dx = x[2 * b] - x[2 * a], dy = x[2 * b + 1] - x[2 * a + 1];
    const double len = sqrt(dx * dx + dy * dy);
    const double inv = len > 0.0 ? 1.0 / len : 0.0;
    double s = pl->k[j] * (len - pl->rest[j]) * inv;
    if (cs > 0.0) s += cs * ((v[2 * b] - v[2 * a]) * dx + (v[2 * b + 1] - v[2 * a + 1]) * dy) * inv * inv;
    f[2 * a] += s * dx;
    f[2 * a + 1] += s * dy;
    f[2 * b] -= s * dx;
    f[2 * b + 1] -= s * dy;
  }
}

/* The one-thread force on the scalar target's kernels (checked against the
 * definition), then back to the trial's target. */
static void scalar_forces(const mss_world* w, const double* x, const double* v, double* f, int trial) {
  double* ref = malloc(2 * (size_t)w->s.n_particles * sizeof(double) + 1);
  assert_non_null(ref);
  assert_true(mss__kernels_select(MSS__TARGET_SCALAR));
  mss__forces_one_thread(w, x, v, f);
  reference_forces(w, x, v, ref);
  assert_memory_equal(ref, f, 2 * (size_t)w->s.n_particles * sizeof(double));
  free(ref);
  select_trial(trial);
}

static unsigned next(unsigned* s) {
  *s = *s * 1664525u + 1013904223u;
  return *s >> 8;
}

/* A random network: n particles (every seventh at one point), m springs
 * asked for (self and duplicate picks are refused); `clustered` 1 picks most
 * springs between near indices, as meshes do, so parts have interiors; 2
 * makes a grid of rows of 5 to 20 (horizontal springs with d = 1, vertical
 * ones with d = the row), in a random one of two spring orders and with
 * some springs left out, so the plan finds runs of both kinds. */
static mss_world* network(unsigned* seed, int trial, int32_t n, int32_t m, int clustered) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  int32_t i;
  d.particle_capacity = 512;
  d.spring_capacity = 2048;
  d.spring_damping = trial % 2 ? 0.0 : 0.03;
  d.point_damping = trial % 3 ? 0.0 : 0.01;
  assert_int_equal(mss_world_create(&d, &w), MSS_OK);
  for (i = 0; i < n; i++) {
    mss_particle_def p = mss_default_particle_def();
    p.x = (next(seed) % 1000) / 500.0 - 1.0;
    p.y = i % 7 == 0 ? 0.25 : (next(seed) % 1000) / 500.0 - 1.0; /* some coincide */
    if (i % 7 == 0) p.x = 0.25;
    p.vx = (next(seed) % 1000) / 100.0 - 5.0;
    p.vy = (next(seed) % 1000) / 100.0 - 5.0;
    mss_world_add_particle(w, &p, NULL);
  }
  for (i = 0; i < m; i++) {
    mss_spring_def s = mss_default_spring_def();
    if (clustered == 2) {
      const int32_t row = 5 + trial % 16, q = i / 2;
      /* springs per particle (right, down), or the reverse orientation */
      s.a = q % n;
      s.b = i % 2 ? s.a + row : (s.a % row + 1 < row ? s.a + 1 : n);
      if (trial % 4 == 1) {
        const int32_t t = s.a;
        s.a = s.b;
        s.b = t;
      }
      if (s.a >= n || s.b >= n || next(seed) % 50 == 0) continue;
    } else {
      s.a = (int32_t)(next(seed) % (unsigned)n);
      s.b = clustered && i % 8 ? (s.a + 1 + (int32_t)(next(seed) % 5)) % n : (int32_t)(next(seed) % (unsigned)n);
    }
    s.rest_from_distance = 0;
    s.rest_length = (next(seed) % 100) / 100.0;
    s.derived_stiffness = 0;
    s.stiffness = (next(seed) % 1000) / 10.0;
    mss_world_add_spring(w, &s, NULL);
  }
  return w;
}

/* The plan for `parts` parts, with its copies of the springs' values (as the
 * state check of a step makes them); returns the parts it has. */
static int32_t plan(mss_world* w, int32_t parts) {
  const int32_t got = mss__plan_update(w, parts);
  mss__plan_refresh(w, 0, w->s.n_springs);
  return got;
}

static void simd_and_scalar_forces_are_bit_identical(void** state) {
  unsigned seed = 7u;
  int trial;
  (void)state;
  for (trial = 0; trial < 400; trial++) {
    const int32_t n = 2 + (int32_t)(next(&seed) % 60);
    mss_world* w = network(&seed, trial, n, 1 + (int32_t)(next(&seed) % 150), trial % 2 ? 2 : 0);
    double f1[2 * 64], f2[2 * 64];
    select_trial(trial);
    plan(w, 1);
    mss__forces_one_thread(w, w->s.x, w->s.v, f1);
    scalar_forces(w, w->s.x, w->s.v, f2, trial);
    assert_memory_equal(f1, f2, 2 * (size_t)n * sizeof(double));
    mss__kernels_select(MSS__TARGET_CPU);
    mss_world_destroy(w);
  }
}

/* The plan's sums for `parts` parts, into w->f, on the trial's target or
 * the scalar one. */
static void plan_forces(mss_world* w, int32_t parts, int scalar, int trial) {
  int32_t r, k;
  assert_int_equal(plan(w, parts), w->s.n_springs < parts ? 1 : parts);
  if (scalar) assert_true(mss__kernels_select(MSS__TARGET_SCALAR));
  mss__external_forces(w, w->s.v, w->f, 0, w->s.n_particles);
  for (r = w->plan.parts - 1; r >= 0; r--) mss__forces_part(w, w->s.x, w->s.v, w->f, r);
  for (k = 0; k < w->plan.n_boundary; k++) mss__forces_boundary(w, w->f, k);
  select_trial(trial);
}

/* A run whose springs all have one stiffness and one rest length, bit for
 * bit, has the run's loop hold the two in registers (plan.c's refresh marks
 * it, seg_run 2); one spring that differs in either keeps the run reading
 * them spring by spring. Grids of one stiffness and rest length, then one
 * spring's stiffness changed, then another's rest length (each followed by
 * the refresh a step makes), on every SIMD level. Expected: the scalar
 * loops' forces, bit for bit; and uniform runs planned, and fewer of them
 * after each change. */
static int32_t uniform_runs(const mss__plan* pl) {
  int32_t s, count = 0;
  for (s = 0; s < pl->block_seg[pl->part_block[pl->parts]]; s++) count += pl->seg_run[s] == 2;
  return count;
}

static void runs_of_one_stiffness_and_rest_length_give_the_scatter_bits(void** state) {
  unsigned seed = 5u;
  int trial;
  (void)state;
  for (trial = 0; trial < 120; trial++) {
    const int32_t n = 100 + (int32_t)(next(&seed) % 400);
    mss_world* w = network(&seed, trial, n, 2 * n, 2);
    const int32_t m = w->s.n_springs;
    double f1[2 * 512];
    int32_t j, change, before;
    for (j = 0; j < m; j++) {
      w->s.k[j] = 40.0;
      w->s.rest[j] = 0.3;
    }
    select_trial(trial);
    plan(w, 1);
    before = uniform_runs(&w->plan);
    assert_true(before > 0);
    for (change = 0; change < 3; change++) {
      if (change > 0) {
        /* the middle spring of a random uniform run, to the next double */
        const mss__plan* pl = &w->plan;
        int32_t s = -1, pick = (int32_t)(next(&seed) % (unsigned)before);
        while (pick >= 0) pick -= pl->seg_run[++s] == 2;
        j = pl->perm[(pl->seg_j[s] + pl->seg_j[s + 1]) / 2];
        if (change == 1) w->s.k[j] = 40.000000000000007;
        if (change == 2) w->s.rest[j] = 0.30000000000000004;
      }
      plan(w, 1);
      assert_int_equal(uniform_runs(&w->plan), change ? before - 1 : before);
      before = uniform_runs(&w->plan);
      if (!before) break;
      mss__forces_one_thread(w, w->s.x, w->s.v, w->f);
      scalar_forces(w, w->s.x, w->s.v, f1, trial);
      assert_memory_equal(f1, w->f, 2 * (size_t)n * sizeof(double));
    }
    mss__kernels_select(MSS__TARGET_CPU);
    mss_world_destroy(w);
  }
}

static long runs_seen = 0, cuts_in_runs = 0;

/* Spring j's ends both one past spring j - 1's: j continues a run. */
static int continues_run(const mss__plan* pl, int32_t j) {
  return pl->ends[2 * j] == pl->ends[2 * j - 2] + 1 && pl->ends[2 * j + 1] == pl->ends[2 * j - 1] + 1;
}

/* Every particle once: in an interval of a block of its owner's part at or
 * after its last spring, or in the boundary list (with a spring outside the
 * owner's part). Each block at most MSS__BLOCK springs and, but the last of
 * its part, at least MSS__BLOCK - MSS__RUN; a cut inside a run at a multiple
 * of eight springs from the run's first spring in the block, so the block
 * leaves the loop of eight no remainder there (plan.c, mss__block_cut). */
static void check_plan(const mss_world* w) {
  const mss__plan* pl = &w->plan;
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  int seen[512] = {0};
  int32_t r, g, k, i, j;

  for (r = 0; r < pl->parts; r++) {
    const int32_t lo = pl->part_j[r];
    assert_int_equal(pl->block_j[pl->part_block[r]], lo);
    for (g = pl->part_block[r]; g < pl->part_block[r + 1]; g++) {
      const int32_t cut = pl->block_j[g + 1];
      assert_true(cut - pl->block_j[g] <= MSS__BLOCK);
      if (g + 1 < pl->part_block[r + 1]) {
        assert_true(cut - pl->block_j[g] >= MSS__BLOCK - MSS__RUN);
        if (continues_run(pl, cut)) {
          int32_t start = cut - 1;
          while (start > pl->block_j[g] && continues_run(pl, start)) start--;
          assert_int_equal((cut - start) % 8, 0);
          cuts_in_runs++;
        }
      }
      for (k = pl->block_iv[g]; k < pl->block_iv[g + 1]; k++) {
        for (i = pl->iv[2 * k]; i < pl->iv[2 * k + 1]; i++) {
          seen[i]++;
          for (j = 0; j < m; j++) {
            if (pl->ends[2 * j] == i || pl->ends[2 * j + 1] == i) {
              assert_true(j >= lo && j < pl->block_j[g + 1]); /* in this part, done by this block */
            }
          }
        }
      }
    }
  }
  for (k = 0; k < pl->n_boundary; k++) seen[pl->boundary[k]]++;
  /* each run: at least MSS__RUN springs, both ends stepping by one, every
   * end written into its own row */
  for (k = 0; k < pl->block_seg[pl->part_block[pl->parts]]; k++) {
    if (!pl->seg_run[k]) continue;
    runs_seen++;
    assert_true(pl->seg_j[k + 1] - pl->seg_j[k] >= MSS__RUN);
    for (j = pl->seg_j[k]; j < pl->seg_j[k + 1]; j++) {
      if (j > pl->seg_j[k]) assert_true(continues_run(pl, j));
      if (pl->parts > 1) {
        assert_int_equal(pl->targets[2 * j], pl->ends[2 * j]);
        assert_int_equal(pl->targets[2 * j + 1], pl->ends[2 * j + 1]);
      }
    }
  }
  for (i = 0; i < n; i++) assert_int_equal(seen[i], 1);
}

static void every_cut_of_the_plan_gives_the_one_thread_sum(void** state) {
  unsigned seed = 11u;
  int trial;
  (void)state;
  for (trial = 0; trial < 300; trial++) {
    /* up to 500 particles and 2000 springs: several blocks per part */
    const int32_t n = 2 + (int32_t)(next(&seed) % 498);
    const int32_t m = 1 + (int32_t)(next(&seed) % 2000);
    mss_world* w = network(&seed, trial, n, m, trial % 3);
    double f1[2 * 512];
    int32_t parts;
    select_trial(trial);
    plan(w, 1);
    mss__forces_one_thread(w, w->s.x, w->s.v, f1);
    for (parts = 1; parts <= 5; parts++) {
      plan_forces(w, parts, 0, trial);
      assert_memory_equal(f1, w->f, 2 * (size_t)n * sizeof(double));
      check_plan(w);
      plan_forces(w, parts, 1, trial);
      assert_memory_equal(f1, w->f, 2 * (size_t)n * sizeof(double));
    }
    mss__kernels_select(MSS__TARGET_CPU);
    mss_world_destroy(w);
  }
  assert_true(runs_seen > 100); /* the grids' runs were planned and checked */
  assert_true(cuts_in_runs > 100); /* and blocks cut inside them */
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(simd_and_scalar_forces_are_bit_identical),
    cmocka_unit_test(every_cut_of_the_plan_gives_the_one_thread_sum),
    cmocka_unit_test(runs_of_one_stiffness_and_rest_length_give_the_scatter_bits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

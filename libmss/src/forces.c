/* SPDX-License-Identifier: MIT */
/* Forces: gravity, point damping, Hooke springs and damped springs. The hot
 * loop of the library. The force on particle i is its external force
 * m_i g - c_p v_i, then the force of each of its springs added in spring
 * order: the spring loop scatters each spring's force into both ends
 * (f[a] += s d, f[b] -= s d), or, for a part of several threads, into the
 * rows the plan gives (plan.c), where the same sums in the same order come
 * out. Each term is chosen once per call, never per spring: a scene without
 * damping runs a loop without damping in it. */
#include <math.h>
#include <string.h>
#include "kernels.h"
#include "world_internal.h"

/* ---- the spring loop ------------------------------------------------------- */

/* The springs' kernels (kernels.c) take groups of the target's width; the
 * narrower targets' take what each width leaves (kernels.h). */
static mss__spring_args mss__spring_args_of(const mss_world* w, const double* x, const double* v, double* f,
                                            const int32_t* to) {
  mss__spring_args a;
  a.x = x;
  a.v = v;
  a.out = f;
  a.ends = w->plan.ends;
  a.to = to ? to : w->plan.ends;
  a.k = w->plan.k;
  a.rest = w->plan.rest;
  a.cs = w->s.def.spring_damping;
  return a;
}

void mss__spring_segments(const mss_world* w, const double* x, const double* v, double* f, const int32_t* targets,
                          int32_t s0, int32_t s1) {
  const mss__plan* pl = &w->plan;
  const mss__kernels* wide = mss__kernels_now();
  const mss__spring_args a = mss__spring_args_of(w, x, v, f, targets);
  const mss__spring_args ends = mss__spring_args_of(w, x, v, f, NULL);
  const bool damped = a.cs > 0.0;
  int32_t s;
  for (s = s0; s < s1; s++) {
    const int32_t j1 = pl->seg_j[s + 1];
    /* a run's rows are its ends on any number of threads (plan.c); its last
     * springs, and the other segments' springs, go through the gather loops
     * of the narrower targets for what each width leaves */
    const mss__spring_args* to = pl->seg_run[s] ? &ends : &a;
    const mss__kernels* k = wide;
    int32_t j = pl->seg_j[s];
    if (pl->seg_run[s]) j = wide->run[damped][pl->seg_run[s] == 2](&ends, j, j1);
    for (; k && j < j1; k = mss__kernels_narrower(k)) {
      if (j1 - j >= k->lanes) j = k->gather[damped][to == &a && targets != NULL](to, j, j1);
    }
  }
}

/* ---- the external forces --------------------------------------------------- */

MSS__CLONES void mss__external_forces(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1) {
  const mss__external ext = mss__external_of(w);
  const double* mass = w->s.mass;
  int32_t i;
  if (ext.damped) {
    for (i = i0; i < i1; i++) {
      f[2 * i] = mass[i] * ext.gx - ext.cp * v[2 * i];
      f[2 * i + 1] = mass[i] * ext.gy - ext.cp * v[2 * i + 1];
    }
  } else {
    for (i = i0; i < i1; i++) {
      f[2 * i] = mass[i] * ext.gx;
      f[2 * i + 1] = mass[i] * ext.gy;
    }
  }
}

/* ---- the parts of several threads ------------------------------------------- */

void mss__slots_clear(const mss_world* w, double* f, int32_t part) {
  const mss__plan* pl = &w->plan;
  int32_t s;
  /* -0, so each slot holds its force exactly */
  for (s = pl->part_slot[part]; s < pl->part_slot[part + 1]; s++) {
    f[2 * ((size_t)w->s.n_particles + s)] = -0.0;
    f[2 * ((size_t)w->s.n_particles + s) + 1] = -0.0;
  }
}

void mss__forces_part(const mss_world* w, const double* x, const double* v, double* f, int32_t part) {
  const mss__plan* pl = &w->plan;
  mss__slots_clear(w, f, part);
  mss__spring_segments(w, x, v, f, pl->parts > 1 ? pl->targets : NULL, pl->block_seg[pl->part_block[part]],
                       pl->block_seg[pl->part_block[part + 1]]);
}

void mss__forces_boundary(const mss_world* w, double* f, int32_t k) {
  const mss__plan* pl = &w->plan;
  const int32_t p = pl->boundary[k];
  double fx = f[2 * p], fy = f[2 * p + 1];
  int32_t s;
  for (s = pl->slot_off[k]; s < pl->slot_off[k + 1]; s++) {
    fx += f[2 * pl->slots[s]];
    fy += f[2 * pl->slots[s] + 1];
  }
  f[2 * p] = fx;
  f[2 * p + 1] = fy;
}

void mss__forces_one_thread(const mss_world* w, const double* x, const double* v, double* f) {
  mss__external_forces(w, v, f, 0, w->s.n_particles);
  mss__spring_segments(w, x, v, f, NULL, 0, w->plan.block_seg[w->plan.part_block[w->plan.parts]]);
}

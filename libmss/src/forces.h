/* SPDX-License-Identifier: MIT */
/* The force passes (forces.c) and the threads of a step (parallel.c); included by world_internal.h after the world's layout, which mss__external_of reads. Private; not installed. */
#ifndef MSS_FORCES_H
#define MSS_FORCES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"
#include "pool.h"

/* forces: f = gravity + point damping + springs (+ spring damping), for
 * state (x, v), on the step's threads by the plan (parallel.c); f is w->f,
 * which has the rows of the plan's slots. */
void mss__forces(mss_world* w, const double* x, const double* v, double* f);
/* The one-thread force: external forces, then every spring scattered in order. */
void mss__forces_one_thread(const mss_world* w, const double* x, const double* v, double* f);
/* The external forces alone of particles [i0, i1): m g - c_p v. */
void mss__external_forces(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1);

/* parallel.c: the threads of a step. prepare sets w->step_threads for this
 * step (making the pool the first time) and the plan for them; run runs
 * task on them; range is part `part` of `parts` of [0, count). */
void mss__threads_prepare(mss_world* w);
/* The external forces of every particle into f, on the step's threads. */
void mss__external_forces_threads(mss_world* w, const double* v, double* f);
void mss__threads_run(mss_world* w, mss__task task, void* context);
void mss__part_range(int32_t count, int32_t part, int32_t parts, int32_t* lo, int32_t* hi);
void mss__threads_free(mss_world* w);

/* Plan segments [s0, s1): the runs on the kernels' run loop, the other
 * springs by the gather loop (with targets); on the kernels of the CPU's
 * widest target (kernels.h), the narrower targets' taking the remainders. */
void mss__spring_segments(const mss_world* w, const double* x, const double* v, double* f, const int32_t* targets,
                          int32_t s0, int32_t s1);
/* Part `part` of the plan's force pass: its slots set to -0, its springs
 * scattered into f (external forces already there); then, when every part
 * is done, boundary particle k adds its slots (mss__forces_boundary). */
void mss__forces_part(const mss_world* w, const double* x, const double* v, double* f, int32_t part);
void mss__slots_clear(const mss_world* w, double* f, int32_t part);
void mss__forces_boundary(const mss_world* w, double* f, int32_t k);

/* The particle pass's external force, chosen once per pass: with point
 * damping m g - c_p v, else m g (a world without gravity gets +0 exactly). */
typedef struct mss__external {
  double gx, gy, cp;
  bool damped;
} mss__external;

static inline mss__external mss__external_of(const mss_world* w) {
  mss__external e;
  const double* g = w->s.def.gravity;
  const bool none = g[0] == 0.0 && g[1] == 0.0;
  e.cp = w->s.def.point_damping;
  e.damped = e.cp > 0.0;
  e.gx = !e.damped && none ? 0.0 : g[0];
  e.gy = !e.damped && none ? 0.0 : g[1];
  return e;
}

#endif

/* SPDX-License-Identifier: MIT */
/* The step's modules (step.c, the driver and the automatic step;
 * state_check.c; guard.c; semi_implicit.c; integrators.c): what each gives
 * the others. Private; not installed. */
#ifndef MSS_STEP_H
#define MSS_STEP_H

#include "kernels.h"
#include "world_internal.h"

/* The particles' arrays and settings, as the kernels take them (kernels.h);
 * the limits (gmax, room) only where the check asks for them. */
static inline mss__particle_args mss__particle_args_of(mss_world* w, double h, bool limits) {
  mss__particle_args a;
  const mss__external ext = mss__external_of(w);
  a.kernels = mss__kernels_now();
  a.x = w->s.x;
  a.v = w->s.v;
  a.f = w->f;
  a.mass = w->s.mass;
  a.radius = w->s.radius;
  a.nailed = w->s.nailed;
  a.inv_mass = w->inv_mass;
  a.x0 = w->x0;
  a.v0 = w->v0;
  a.gx = ext.gx;
  a.gy = ext.gy;
  a.cp = ext.cp;
  a.gmax = a.room = 0.0;
  if (limits) {
    const mss__limits lim = mss__limits_of(&w->s.def);
    a.gmax = lim.gmax;
    a.room = lim.room;
  }
  a.h = h;
  a.eps = w->s.def.contact_epsilon;
  a.grav[0] = w->s.def.gravity[0];
  a.grav[1] = w->s.def.gravity[1];
  a.walls = w->s.def.walls;
  return a;
}

/* state_check.c. The check of every value a user can write through the
 * state arrays, on the step's threads (mss__threads_prepare first):
 * BAD_STATE leaves the state untouched; with keep, the state is kept in x0,
 * v0 for a step that has to be undone and the external forces are written
 * into f. *moving_nail: some nailed particle has a velocity to be zeroed. */
mss_result mss__check_state(mss_world* w, bool keep, bool* moving_nail);
/* Every position and velocity finite, and each particle's kinetic and
 * gravity energies too. */
bool mss__state_finite(mss_world* w);
/* A nailed particle has no velocity, whatever was written into it. */
void mss__still_nails(mss_world* w);
/* 0 for a particle that passes mss__state_finite, NaN for one that does not. */
static inline double mss__finite_probe(double px, double py, double vx, double vy, double m, double gx, double gy) {
  return px * 0.0 + py * 0.0 + vx * 0.0 + vy * 0.0 + (m * (vx * vx + vy * vy)) * 0.0 + (m * (gx * px + gy * py)) * 0.0;
}

/* guard.c: the energy the scene holds above the lowest gravity potential it
 * can reach (the floor), the floor and the scale of the scene now, and the
 * energy guard's reference taken. */
double mss__available_energy_above(const mss_world* w, double floor);
double mss__available_energy(const mss_world* w);
void mss__energy_floor(const mss_world* w, double* floor_out, double* scale_out);
void mss__guard_arm(mss_world* w);

/* semi_implicit.c: a step's sub-steps of semi-implicit Euler, in waves on
 * one thread (false: a wave found the wall rule due, the step not done;
 * *asked, the last sub-step before which the interrupt callback was asked)
 * or one sub-step on the step's threads (last: the step's last, which takes
 * the finite probe). */
typedef struct mss__semi_implicit_job {
  mss_world* w;
  double h;
  bool primed; /* f holds the external forces at the current velocities */
  bool probe;  /* this sub-step takes the finite probe (the step's last) */
  bool probed; /* the state is the probed one: finite says whether it passed */
  bool touched; /* the wall rule ran in some sub-step */
  bool finite;
  mss__clearance part[MSS_THREADS_MAX];
  uint64_t bad[MSS_THREADS_MAX];
} mss__semi_implicit_job;
bool mss__semi_implicit_waves(mss_world* w, double h, int32_t substeps, mss__semi_implicit_job* job,
                              int32_t* s_out, int32_t* asked);
void mss__substep_semi_implicit(mss_world* w, double h, mss__semi_implicit_job* job, bool last);

/* integrators.c: one sub-step of explicit Euler, velocity Verlet (of the
 * kind the damping asks, mss__verlet_kind; zero: the zero velocity of the
 * point-damped kind) and RK4. */
enum { MSS__VERLET_PLAIN, MSS__VERLET_POINT, MSS__VERLET_SPRING };
int mss__verlet_kind(const mss_world* w);
void mss__substep_euler(mss_world* w, double h);
void mss__substep_verlet(mss_world* w, double h, int kind, const double* zero);
void mss__substep_rk4(mss_world* w, double h);

#endif

/* SPDX-License-Identifier: MIT */
/* Stepping: the driver of a step (the check, the integrator's sub-steps, the
 * restore of the state before a step that went unstable) and the automatic
 * step. The modules it drives are in step.h. */
#include <math.h>
#include <string.h>
#include "step.h"

/* The verdict on a step whose sub-steps [0, done) of `substeps` ran:
 * INTERRUPTED (stopped early in a finite state), UNSTABLE (a non-finite
 * state, or the energy guard's runaway), NOT_CONVERGED (an implicit solve),
 * each but the first with the state from before the step put back (and no
 * initial scene recorded by a failed first step). probe: the last
 * sub-step's finite probe, 1 passed, 0 failed, -1 not taken (a pass of its
 * own then). */
static mss_result mss__step_verdict(mss_world* w, double dt, int32_t substeps, int32_t done, int probe,
                                    bool was_initial) {
  const size_t bytes = 2 * (size_t)w->s.n_particles * sizeof(double);
  mss_result r = MSS_OK;
  double ratio = -1.0; /* the guard's: available energy over its reference; -1 for a non-finite state */
  w->guard_tripped = false;
  if (done < substeps && mss__state_finite(w)) return mss__refuse_interrupted(w, dt, done, substeps);
  if (!(probe >= 0 ? probe == 1 : mss__state_finite(w))) r = MSS_ERR_UNSTABLE;
  if (r == MSS_OK && !w->solver.converged) r = MSS_ERR_NOT_CONVERGED;
  if (r == MSS_OK && w->guard_on) {
    const double available = mss__available_energy(w);
    if (available > w->guard_factor * w->guard_ref + 1e-300) {
      ratio = w->guard_ref > 0.0 ? available / w->guard_ref : INFINITY;
      w->guard_tripped = true;
      r = MSS_ERR_UNSTABLE;
    }
  }
  if (r != MSS_OK) {
    memcpy(w->s.x, w->x0, bytes);
    memcpy(w->s.v, w->v0, bytes);
    w->has_initial = was_initial; /* a failed first step records nothing */
    return r == MSS_ERR_UNSTABLE ? mss__refuse_unstable(w, dt, substeps, ratio) : mss__refuse_step(w, r, dt, substeps);
  }
  return r;
}

/* mss_world_step once its arguments passed, under the step's
 * floating-point modes (fp_modes.c) */
static mss_result mss__step_run(mss_world* w, double dt, int32_t substeps, double h) {
  const size_t bytes = 2 * (size_t)w->s.n_particles * sizeof(double);
  int32_t s;
  bool was_initial, exact, contacts, moving_nail = false;
  int32_t asked = 0; /* the callback already asked before sub-steps [1, asked] (a wave's trial) */
  bool probed = false, finite = false; /* the last sub-step's finite probe, where it took one */
  mss_result r;
  if (w->state_trusted) {
    /* a rollout's next frame: it keeps the threads and the plan of its first
     * (nothing was edited since), and the state the last step left passes
     * the check (its values finite, its nails still, nothing written since);
     * only its copy for an undo is needed, and the external forces are
     * computed by the sub-step (the same bits as the check's) */
    memcpy(w->x0, w->s.x, bytes);
    memcpy(w->v0, w->s.v, bytes);
  } else {
    mss__threads_prepare(w);
    r = mss__check_state(w, true, &moving_nail);
    if (r != MSS_OK) return r;
  }
  /* the contacts' memory before anything changes: a step refused for it
   * leaves the world as it was (not its initial scene recorded) */
  contacts = mss__contacts_active(w);
  if (contacts) {
    r = mss__contacts_prepare(w);
    if (r != MSS_OK) return r;
  }
  was_initial = w->has_initial;
  if (!w->has_initial) {
    r = mss_world_mark_initial(w);
    if (r != MSS_OK) return r;
  }
  if (w->guard_on && !w->guard_armed) mss__guard_arm(w);
  if (moving_nail) mss__still_nails(w);

  memset(&w->solver, 0, sizeof w->solver);
  w->solver.converged = true;
  if (!contacts) memset(&w->contacts, 0, sizeof w->contacts);
  /* the exact wall contact and the contacts' sweep need each sub-step's start */
  exact = contacts || (w->s.def.has_walls && w->s.def.wall_contact == MSS_WALL_EXACT);
#define MSS__SUBSTEPS(call)                                                    \
  for (s = 0; s < substeps && (s <= asked || !mss__interrupted(w, s)); s++) { \
    if (exact) mss__walls_keep(w);                                             \
    call;                                                                      \
  }
  switch (w->s.def.integrator) {
    case MSS_EULER:
      MSS__SUBSTEPS(mss__substep_euler(w, h))
      break;
    case MSS_SEMI_IMPLICIT: {
      mss__semi_implicit_job job;
      job.w = w;
      job.primed = !moving_nail && !w->state_trusted; /* the check's external forces, unless a velocity was zeroed since */
      job.probed = false;
      job.finite = false;
      /* In waves on one thread: without walls always; with walls of the
       * clamp rule, after a step that did not run the rule, as a trial: a
       * wave that finds the rule due (some particle reaching a wall) has
       * the step start over from the kept copy, sub-step by sub-step, and
       * so does the next step. The callback asked between waves of the
       * trial said go on, with the state of those sub-steps; the start over
       * does not ask it again there. Either way the bits are those of
       * sub-step by sub-step. One sub-step is no wave: it goes sub-step by
       * sub-step at once (a wave of one sweeps the state as often, and its
       * trial would start over at every frame that meets a wall). */
      const bool waves = substeps > 1 && w->plan.parts == 1 && !contacts &&
                         (!w->s.def.has_walls || (w->s.def.wall_contact == MSS_WALL_CLAMP && !w->walls_touched));
      bool waved = false;
      job.touched = false;
      if (waves) {
        waved = mss__semi_implicit_waves(w, h, substeps, &job, &s, &asked);
        if (!waved) {
          /* the trial found the rule due: the state after the check again */
          memcpy(w->s.x, w->x0, bytes);
          memcpy(w->s.v, w->v0, bytes);
          if (moving_nail) mss__still_nails(w);
          job.primed = false;
        }
      }
      if (!waved) MSS__SUBSTEPS(mss__substep_semi_implicit(w, h, &job, s + 1 == substeps))
      w->walls_touched = job.touched;
      probed = job.probed;
      finite = job.finite;
      break;
    }
    case MSS_VERLET: {
      const int kind = mss__verlet_kind(w);
      /* a zero velocity for the point-damped force f(x, 0): the scratch's
       * second row, which no step writes while Verlet runs */
      double* zero = w->scratch + 2 * (size_t)w->s.particle_rows;
      if (kind == MSS__VERLET_POINT) {
        memset(zero, 0, 2 * (size_t)w->s.n_particles * sizeof(double));
        mss__forces(w, w->s.x, zero, w->f);
      } else if (kind == MSS__VERLET_PLAIN) {
        mss__forces(w, w->s.x, w->s.v, w->f);
      }
      MSS__SUBSTEPS(mss__substep_verlet(w, h, kind, zero))
      break;
    }
    case MSS_IMPLICIT:
      MSS__SUBSTEPS(mss__implicit_substep(w, h))
      break;
    case MSS_RK4:
      MSS__SUBSTEPS(mss__substep_rk4(w, h))
      break;
    default:
      return mss__refuse(w, MSS_ERR_BAD_INTEGRATOR, "integrator %d", (int)w->s.def.integrator);
  }
#undef MSS__SUBSTEPS
  return mss__step_verdict(w, dt, substeps, s, probed ? (finite ? 1 : 0) : -1, was_initial);
}

mss_result mss_world_step(mss_world* w, double dt, int32_t substeps) {
  double h;
  unsigned modes;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!mss__finite(dt) || !(dt > 0.0) || substeps < 1 || substeps > MSS_MAX_SUBSTEPS) {
    return mss__refuse_step(w, MSS_ERR_BAD_STEP, dt, substeps);
  }
  /* the motion is not an edit: deltas from the scene before it keep a copy */
  if (mss__history_touch(w) != MSS_OK) return mss__refuse(w, MSS_ERR_NO_MEMORY, "the edit history's snapshot of the scene");
  modes = mss__step_modes_enter(w);
  h = dt / substeps; /* in the step's modes too: the same h whatever the caller's rounding */
  r = h > 0.0 ? mss__step_run(w, dt, substeps, h) : mss__refuse_step(w, MSS_ERR_BAD_STEP, dt, substeps);
  mss__step_modes_leave(w, modes);
  return r;
}

/* The automatic step's check of a frame. The energy the scene holds above
 * its floor cannot rise within a frame (gravity is in it, damping and walls
 * take from it; only a drag feeds it), so a rise is the integrator heating
 * the scene: a frame the estimate let through too coarse (springs
 * compressed within it, a wall). Two rules, by what the scene can do:
 *  - damped (c_p or c_s > 0) and not dragged, it must lose energy: a frame
 *    may raise it by no more than rounding, MSS__AUTO_ROUNDING of its size
 *    (the value before plus the reference);
 *  - undamped, a stable explicit step still swings its energy by O(h) about
 *    the start within a period, so a frame may raise it by
 *    MSS__AUTO_GROWTH of the larger of its value before and the reference
 *    (its value after the last edit, plus the work gravity does over the
 *    scene's size), and never above MSS__AUTO_CEILING times the reference.
 * Else it is taken back and run with twice the sub-steps, up to the cap,
 * past which the step is UNSTABLE. */
#define MSS__AUTO_GROWTH 0.05
#define MSS__AUTO_CEILING 2.0
#define MSS__AUTO_ROUNDING 1e-12

/* The frame's energy change is one the rules above keep. */
static bool mss__auto_keeps(const mss_world* w, double before, double after) {
  if (w->auto_last.held_to_loss) return after <= before + MSS__AUTO_ROUNDING * (fabs(before) + w->auto_ref);
  return after <= before + MSS__AUTO_GROWTH * mss__dmax(fabs(before), w->auto_ref) &&
         after <= MSS__AUTO_CEILING * w->auto_ref;
}

/* mss_world_step_auto once its arguments passed, under the step's
 * floating-point modes (fp_modes.c) */
static mss_result mss__step_auto_run(mss_world* w, double dt, double safety, int32_t max_substeps,
                                     int32_t* out_substeps) {
  const size_t bytes = 2 * (size_t)w->s.n_particles * sizeof(double);
  double hmax, need, floor = 0.0, scale = 0.0, before;
  int32_t n;
  if (!w->state_trusted) {
    mss__threads_prepare(w);
    if (mss__check_state(w, false, NULL) != MSS_OK) return mss__refused(w, MSS_ERR_BAD_STATE);
  }
  /* the stable limit, and the contacts' bound on a sub-step's displacement */
  hmax = safety * mss__dmin(mss__max_stable_dt(w, w->f), mss__contacts_max_dt(w));
  if (!(hmax > 0.0)) return mss__refuse_auto(w, MSS_ERR_SUBSTEP_CAP, dt, safety, max_substeps, hmax);
  need = ceil(dt / hmax);
  if (need > (double)max_substeps) return mss__refuse_auto(w, MSS_ERR_SUBSTEP_CAP, dt, safety, max_substeps, hmax);
  n = need < 1.0 ? 1 : (int32_t)need;
  /* ceil() of a rounded quotient can land one short: make sure h <= hmax */
  while (n < max_substeps && dt / n > hmax) n++;
  if (dt / n > hmax) return mss__refuse_auto(w, MSS_ERR_SUBSTEP_CAP, dt, safety, max_substeps, hmax);
  mss__energy_floor(w, &floor, &scale);
  before = mss__available_energy_above(w, floor);
  if (!w->auto_armed) {
    w->auto_ref = before + scale;
    w->auto_armed = true;
  }
  w->auto_last.estimated = n;
  w->auto_last.held_to_loss =
      (w->s.def.point_damping > 0.0 || w->s.def.spring_damping > 0.0) && w->drag_target < 0;
  w->auto_last.retries = 0;
  w->auto_last.reestimates = 0;
  w->auto_last.substeps = 0;
  for (;;) {
    const bool was_initial = w->has_initial;
    const mss_result r = mss_world_step(w, dt, n);
    double after;
    if (r == MSS_ERR_UNSTABLE && w->guard_tripped && n < max_substeps) {
      /* the energy guard stopped the trial (the state before it put back):
       * it heated the scene, so it runs finer, as below */
      n = n > max_substeps / 2 ? max_substeps : 2 * n;
      w->auto_last.retries++;
      continue;
    }
    if (r != MSS_OK) return r;
    after = mss__available_energy_above(w, floor);
    w->auto_last.energy_ratio = before > 0.0 ? after / before : 1.0;
    if (mss__auto_keeps(w, before, after)) {
      /* the estimate again, at the state the frame reached: springs
       * compressed within it may need a finer step than its start did */
      const double hend = safety * mss__dmin(mss__max_stable_dt(w, w->f), mss__contacts_max_dt(w));
      if (n >= max_substeps || !(hend > 0.0) || dt / n <= hend) break;
      memcpy(w->s.x, w->x0, bytes);
      memcpy(w->s.v, w->v0, bytes);
      w->has_initial = was_initial;
      need = ceil(dt / hend);
      n = need >= (double)max_substeps ? max_substeps : (int32_t)need > n ? (int32_t)need : n + 1;
      w->auto_last.reestimates++;
      continue;
    }
    /* the frame heated the scene: take it back and run it finer */
    memcpy(w->s.x, w->x0, bytes);
    memcpy(w->s.v, w->v0, bytes);
    w->has_initial = was_initial;
    if (n >= max_substeps) return mss__refuse_step(w, MSS_ERR_UNSTABLE, dt, n);
    n = n > max_substeps / 2 ? max_substeps : 2 * n;
    w->auto_last.retries++;
  }
  w->auto_last.substeps = n;
  if (out_substeps) *out_substeps = n;
  return MSS_OK;
}

mss_result mss_world_step_auto(mss_world* w, double dt, double safety, int32_t max_substeps, int32_t* out_substeps) {
  unsigned modes;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!mss__finite(dt) || !(dt > 0.0)) return mss__refuse_auto(w, MSS_ERR_BAD_STEP, dt, safety, max_substeps, 0.0);
  if (!mss__finite(safety)) return mss__refuse_auto(w, MSS_ERR_NOT_FINITE, dt, safety, max_substeps, 0.0);
  if (!(safety > 0.0) || safety > 1.0 || max_substeps < 1 || max_substeps > MSS_MAX_SUBSTEPS) {
    return mss__refuse_auto(w, MSS_ERR_BAD_VALUE, dt, safety, max_substeps, 0.0);
  }
  if (mss__history_touch(w) != MSS_OK) return mss__refuse(w, MSS_ERR_NO_MEMORY, "the edit history's snapshot of the scene");
  modes = mss__step_modes_enter(w);
  r = mss__step_auto_run(w, dt, safety, max_substeps, out_substeps);
  mss__step_modes_leave(w, modes);
  return r;
}

mss_result mss_world_step_frame(mss_world* w, double dt, int32_t* out_substeps) {
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->s.def.auto_substeps) {
    return mss_world_step_auto(w, dt, MSS_AUTO_SAFETY_DEFAULT, MSS_AUTO_MAX_SUBSTEPS_DEFAULT, out_substeps);
  }
  r = mss_world_step(w, dt, w->s.def.substeps);
  if (r == MSS_OK && out_substeps) *out_substeps = w->s.def.substeps;
  return r;
}

mss_result mss_world_auto_info(const mss_world* w, mss_auto_info* out) {
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = w->auto_last;
  return MSS_OK;
}

mss_result mss_world_solver_info(const mss_world* w, mss_solver_info* out) {
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = w->solver;
  return MSS_OK;
}

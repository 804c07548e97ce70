/* SPDX-License-Identifier: MIT */
/* Private layout of a world, shared by the libmss sources; each module's
 * own declarations are in its header, all included here. Not installed. */
#ifndef MSS_WORLD_INTERNAL_H
#define MSS_WORLD_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "contacts.h"
#include "errors.h"
#include "fp_modes.h"
#include "alloc.h"
#include "history.h"
#include "limits.h"
#include "mss/mss.h"
#include "plan.h"
#include "pool.h"
#include "scene.h"

struct mss_world {
  mss_scene s;             /* particles, springs and the current settings; one
                              row more than asked of each, for the drag anchor */
  mss_world_def created;   /* settings at creation, for restore_initial() with no initial scene */
  double* inv_mass;        /* particle_rows; 0 for nailed: refreshed by the state check of every step */
  mss_pair_set pairs;

  /* scratch, all 2 particle_rows: forces, the state before a step, and extra
   * buffers for the higher integrators (allocated when one is first selected) */
  double* f;
  double* x0;
  double* v0;
  double* scratch;       /* MSS__SCRATCH_VECTORS * 2 particle_rows + MSS__SCRATCH_SPRING_ARRAYS spring_rows doubles, or NULL */
  double* wall_xs;       /* the sub-step's start, for the exact wall contact (walls.c) */
  double* wall_vs;
  double* stability_rows; /* 2 particle_rows: mss_world_max_stable_dt's and mss_world_omega_max's row sums
                             (stability.c), taken by one reader at a time through stability_busy */
  int stability_busy;     /* atomic: a reader holds stability_rows */

  /* the plan of the force passes (plan.c) */
  mss__plan plan;
  size_t f_rows;         /* rows of f: particle_rows, more when a plan of several parts needs slots */

  /* the implicit solves of the last step (implicit.c) */
  mss_solver_info solver;

  /* threads (parallel.c): the game's job system (mss_world_def.enqueue_task;
   * enqueue NULL: none), or the pool, made at the first step that uses it */
  mss__tasks tasks;
  mss__pool* pool;
  int32_t step_threads;  /* parts of the current step's passes: 1, or the pool's */
  bool one_thread;       /* a rollout steps it on one of its threads (rollout.c): no pool of its own */
  bool state_trusted;    /* a rollout between two of its frames (rollout.c): the state is what the last
                            step left, which passed every check, and no one else has touched it */

  /* contacts (contacts.c): the broad phase's hashed grid, made for the
   * particle capacity at the first step that needs it; the last sub-step's
   * counts; the contact list, when asked for */
  int32_t* grid_start;   /* grid_slots + 1 */
  int32_t* grid_order;   /* particle_rows: the particles' places in the solve order, slot by slot, rising */
  int32_t* grid_slot;    /* particle_rows: each particle's slot */
  int32_t* grid_rank;    /* particle_rows: the solve order */
  int32_t* pair_list;    /* 2 pair_cap: the pairs the first pass found near enough, for the later ones */
  int32_t pair_cap;
  int32_t pair_n;
  bool pair_overflow;    /* the list ran out of room this sub-step: the later passes use the grid */
  int32_t grid_slots;    /* a power of two, 0 before the first */
  double* contact_v;     /* 2 particle_rows: the velocities as the contacts of a sub-step began */
  mss__obstacle_grid ogrid; /* the obstacles' broad phase (obstacle_grid.c), made at the first step with one */
  mss_contact_info contacts;
  int32_t log_cap;
  int32_t log_n;
  int64_t log_total;
  int32_t* log_pairs;
  double* log_impulse;

  /* drag */
  int32_t drag_target;   /* -1: none */
  int32_t drag_anchor;
  int32_t drag_spring;

  /* backup (positions and velocities only) */
  int32_t backup_n;      /* -1: none */
  double* bx;
  double* bv;

  /* initial scene */
  bool has_initial;
  mss_scene initial;

  /* energy guard */
  bool guard_on;
  double guard_factor;
  bool walls_touched;  /* the last step ran the wall rule: the next goes sub-step by sub-step (step.c) */
  bool guard_armed;    /* false: the next step takes a new reference */
  bool guard_tripped;  /* the last step's UNSTABLE was the guard's (a finite state) */
  double guard_ref;    /* available energy at the reference */
  double guard_floor;  /* lowest gravity potential of the reference */
  bool auto_armed;     /* the automatic step's own reference (step.c), re-taken after edits too */
  double auto_ref;
  mss_auto_info auto_last; /* the last automatic step (mss_world_auto_info) */

  /* edit history (history.c) */
  mss_history history;

  /* mss_world_set_interrupt: asked every interrupt_every sub-steps */
  mss_interrupt_fn interrupt_fn;
  void* interrupt_user;
  int32_t interrupt_every;
  /* the floating-point modes of the caller of the step under way and the
   * step's own (fp_modes.c), and how many step calls are under way (the
   * automatic step calls step) */
  unsigned fp_caller;
  unsigned fp_step;
  int32_t fp_depth;

  /* mss_world_user_data: the game's, never read here */
  void* user_data;

  /* the message of the last call on this world that failed (errors.c) */
  char last_error[MSS_ERROR_MESSAGE_MAX];
};

/* A step's floating-point modes (fp_modes.h) around a step call, the
 * caller's kept for the interrupt callback. Inside another (the automatic
 * step's steps, a rollout's frames) the modes are the step's already (the
 * callbacks put them back), so nothing is read or set: a tiny world's step
 * is short enough for the reads of the control register to show. */
static inline unsigned mss__step_modes_enter(mss_world* w) {
  unsigned caller;
  if (w->fp_depth > 0) {
    w->fp_depth++;
    return w->fp_step;
  }
  caller = mss__fp_modes_set(w->s.def.flush_subnormals);
  w->fp_depth = 1;
  w->fp_caller = caller;
  w->fp_step = mss__fp_modes_get();
  return caller;
}
static inline void mss__step_modes_leave(mss_world* w, unsigned caller) {
  if (--w->fp_depth > 0) return;
  mss__fp_modes_restore(caller);
}

/* The sub-step loops of step.c: true when the interrupt callback, asked
 * before sub-step s whenever s is a positive multiple of interrupt_every,
 * says stop. The callback is the caller's code: it runs under the caller's
 * floating-point modes. */
static inline bool mss__interrupted(const mss_world* w, int32_t s) {
  bool stop;
  if (!w->interrupt_fn || s <= 0 || s % w->interrupt_every != 0) return false;
  mss__fp_modes_restore(w->fp_caller);
  stop = w->interrupt_fn(w->interrupt_user) != 0;
  mss__fp_modes_restore(w->fp_step);
  return stop;
}

/* Any edit changes the energy the sources can give: the guard re-arms. */
void mss__guard_reset(mss_world* w);

/* The particle loops in clones for AVX-512 and AVX2 as well as plain
 * x86-64, the one this CPU runs chosen when the library loads (GCC on
 * Linux; clang 14 drops the clones of functions other files call). The
 * compiler vectorises them wider; no clone fuses multiplies and adds or
 * reorders a sum (ISO C mode: no contraction, no fast math), so every clone
 * computes the same bits. */
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(MSS_NO_SIMD) && !defined(__SANITIZE_THREAD__)
/* (not under ThreadSanitizer: it instruments the clones' resolver, which runs before its runtime) */
#define MSS__CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define MSS__CLONES
#endif


/* The largest stable sub-step, with `rows` (2 n doubles) as working memory. */
double mss__max_stable_dt(const mss_world* w, double* rows);

/* one implicit-Euler sub-step */
void mss__implicit_substep(mss_world* w, double h);

/* scratch for the higher integrators: vectors of 2 particle_rows (RK4 takes
 * 4, implicit Euler 10) and arrays of spring_rows (implicit Euler's 6) */
#define MSS__SCRATCH_VECTORS 10
#define MSS__SCRATCH_SPRING_ARRAYS 6
mss_result mss__ensure_scratch(mss_world* w, mss_integrator integrator);


#include "forces.h"
#include "walls.h"

#endif

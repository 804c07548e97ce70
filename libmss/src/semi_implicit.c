/* SPDX-License-Identifier: MIT */
/* Semi-implicit Euler: the integration of each block's completed particles
 * behind its springs, on the step's threads, and the waves of sub-steps on
 * one thread. */
#include <math.h>
#include "step.h"

/* Semi-implicit Euler for particles [i0, i1), whose forces in f are
 * complete. The loop also writes each particle's external force at its new
 * velocity into f (mss__external_forces, the same expressions), the first
 * half of the next sub-step's force, so that sub-step needs no pass of its
 * own for it. With walls it also tracks each particle's clearance to them
 * (the minima go into c): the wall rule runs only when some particle
 * reaches one, so walls nobody touches cost little. Given bad (the step's
 * last sub-step), it also takes each particle's finite probe of the new
 * state (mss__finite_probe), a 1 in *bad for one that fails. The kernel of
 * the CPU's target takes the particles a group at a time, the narrower
 * targets' what each width leaves; all do the same operations. a: the world's arrays and
 * settings for the sub-step h (mss__particle_args_of), taken once a pass. */
static inline void mss__semi_implicit_range(const mss__particle_args* a, int32_t i0, int32_t i1, bool walls,
                                            mss__clearance* c, uint64_t* bad) {
  const bool damped = a->cp > 0.0;
  uint64_t failed = 0;
  const mss__kernels* k;
  int32_t i = i0;
  for (k = a->kernels; k && i < i1; k = mss__kernels_narrower(k)) {
    if (i1 - i >= k->lanes) i = k->integrate[walls][bad != NULL][damped](a, i, i1, c, &failed);
  }
  if (bad) *bad |= failed;
}


/* One part of the plan's sub-step (one thread's): its springs in blocks
 * (of at most MSS__BLOCK springs), each followed by the integration of the interior particles
 * it completed, while their rows are in the cache. Each particle's force is
 * the one-pass scatter's sum, so neither the blocks nor the parts change a
 * bit (plan.c). */
static inline void mss__semi_implicit_block(mss_world* w, const mss__particle_args* a, int32_t g, bool walls,
                                            mss__clearance* c, uint64_t* probe) {
  const mss__plan* pl = &w->plan;
  int32_t k;
  mss__spring_segments(w, w->s.x, w->s.v, w->f, pl->parts > 1 ? pl->targets : NULL, pl->block_seg[g],
                       pl->block_seg[g + 1]);
  for (k = pl->block_iv[g]; k < pl->block_iv[g + 1]; k++) {
    if (walls) {
      mss__semi_implicit_range(a, pl->iv[2 * k], pl->iv[2 * k + 1], true, c, probe);
    } else {
      mss__semi_implicit_range(a, pl->iv[2 * k], pl->iv[2 * k + 1], false, c, probe);
    }
  }
}

static void mss__semi_implicit_part(void* context, int32_t part, int32_t parts) {
  mss__semi_implicit_job* job = context;
  mss_world* w = job->w;
  const mss__plan* pl = &w->plan;
  const bool walls = w->s.def.has_walls;
  const mss__particle_args a = mss__particle_args_of(w, job->h, false);
  mss__clearance c;
  uint64_t bad = 0;
  int32_t g;
  (void)parts;
  c.lox = c.loy = c.hix = c.hiy = INFINITY;
  mss__slots_clear(w, w->f, part);
  for (g = pl->part_block[part]; g < pl->part_block[part + 1]; g++) {
    mss__semi_implicit_block(w, &a, g, walls, &c, job->probe ? &bad : NULL);
  }
  job->part[part] = c;
  job->bad[part] = bad;
}

/* A wave: count sub-steps of semi-implicit Euler (at most MSS__WAVE) in one
 * sweep over the blocks of a plan of one part, without the wall rule (which,
 * where some particle reaches a wall, runs over the whole state after a
 * sub-step): with walls, the clearances of its sub-steps are taken, and the
 * wave returns false where they say the rule would have run after one (the
 * caller then starts the step over, sub-step by sub-step). Sub-step q + 1
 * runs block g as soon as sub-step q has run the blocks that complete the
 * ends of its springs (block_need[g]), so each block's springs and particles
 * serve all the wave's sub-steps while they are in the cache, instead of one
 * sub-step per sweep over the whole state. Every block of every sub-step
 * reads and writes what it reads and writes sub-step by sub-step, so not a
 * bit changes: a spring reads its ends before their integration in its own
 * sub-step and after it in the sub-step before, and one sub-step at a time
 * sums into each particle's force. Sub-step q runs a block at most once per
 * round, so it stays at about its need behind sub-step q - 1 and the wave's
 * rows stay few. With last set, the last sub-step takes the finite probe
 * (*bad). On an AVX-512 machine (by hand) four sub-steps in flight gave
 * 1000 x 1000 3.3 to 3.6 ns per spring-substep (5.3 with one), eight 3.5:
 * the rows in flight outgrow the cache. */
#define MSS__WAVE MSS_WAVE_SUBSTEPS
static bool mss__semi_implicit_wave(mss_world* w, double h, int32_t count, bool last, uint64_t* bad) {
  const mss__plan* pl = &w->plan;
  const int32_t blocks = pl->part_block[1];
  const bool walls = w->s.def.has_walls;
  const mss__particle_args a = mss__particle_args_of(w, h, false);
  int32_t done[MSS__WAVE] = {0};
  mss__clearance c; /* the clearances of every sub-step of the wave */
  int32_t q;
  c.lox = c.loy = c.hix = c.hiy = INFINITY;
  while (done[count - 1] < blocks) {
    for (q = 0; q < count; q++) {
      const int32_t g = done[q];
      if (g < blocks && (q == 0 || pl->block_need[g] <= done[q - 1])) {
        mss__semi_implicit_block(w, &a, g, walls, &c, last && q == count - 1 ? bad : NULL);
        done[q]++;
      }
    }
  }
  return mss__walls_untouched(w, c.lox, c.loy, c.hix, c.hiy);
}

/* The sub-steps of semi-implicit Euler on one thread in waves (without
 * walls; with walls while no particle reaches one: see below); false when
 * a wave found the wall rule due, with the step not done. *asked: the last
 * sub-step before which the interrupt callback was asked (and said go on),
 * 0 for none, so that a step started over does not ask it twice. */
bool mss__semi_implicit_waves(mss_world* w, double h, int32_t substeps, mss__semi_implicit_job* job,
                                     int32_t* s_out, int32_t* asked) {
  /* waves of up to MSS__WAVE sub-steps, each ending where the interrupt
   * callback is asked */
  const int32_t every = w->interrupt_fn ? w->interrupt_every : substeps;
  uint64_t bad = 0;
  int32_t s;
  if (!job->primed) mss__external_forces_threads(w, w->s.v, w->f);
  for (s = 0; s < substeps && !mss__interrupted(w, s);) {
    const int32_t count = mss__imin(mss__imin(substeps - s, MSS__WAVE), every - s % every);
    if (w->interrupt_fn && s > 0 && s % every == 0) *asked = s;
    if (!mss__semi_implicit_wave(w, h, count, s + count == substeps, &bad)) return false;
    s += count;
  }
  job->primed = true;
  job->probed = s == substeps;
  job->finite = bad == 0;
  *s_out = s;
  return true;
}

static void mss__clearance_merge(mss__clearance* c, const mss__clearance* part) {
  /* min is exact: the same clearances whatever the cut */
  c->lox = mss__dmin(c->lox, part->lox);
  c->loy = mss__dmin(c->loy, part->loy);
  c->hix = mss__dmin(c->hix, part->hix);
  c->hiy = mss__dmin(c->hiy, part->hiy);
}

/* One sub-step; last: the step's last, which takes the finite probe of the
 * state it leaves (job->probed and job->finite), unless the wall rule then
 * changes that state. */
void mss__substep_semi_implicit(mss_world* w, double h, mss__semi_implicit_job* job, bool last) {
  const mss__plan* pl = &w->plan;
  const bool walls = w->s.def.has_walls;
  const mss__particle_args a = mss__particle_args_of(w, h, false);
  mss__clearance c;
  uint64_t bad = 0;
  int32_t p, k;
  if (!job->primed) mss__external_forces_threads(w, w->s.v, w->f);
  job->h = h;
  job->probe = last;
  mss__threads_run(w, mss__semi_implicit_part, job);
  c = job->part[0];
  for (p = 1; p < w->step_threads; p++) mss__clearance_merge(&c, &job->part[p]);
  for (p = 0; p < w->step_threads; p++) bad |= job->bad[p];
  /* the boundary particles, once every part is done */
  for (k = 0; k < pl->n_boundary; k++) {
    const int32_t i = pl->boundary[k];
    mss__forces_boundary(w, w->f, k);
    mss__semi_implicit_range(&a, i, i + 1, walls, &c, last ? &bad : NULL);
  }
  job->primed = true;
  job->probed = last;
  job->finite = bad == 0;
  if (walls && (w->s.def.wall_contact == MSS_WALL_EXACT || !mss__walls_untouched(w, c.lox, c.loy, c.hix, c.hiy))) {
    mss__walls_contact(w, w->s.x, w->s.v, h, 1.0);
    job->touched = true;
    job->probed = false; /* the rule moved particles after the probe */
    /* the rule changed velocities: a point-damped external force is stale */
    if (w->s.def.point_damping > 0.0) job->primed = false;
  }
  if (mss__contacts_active(w) && mss__contacts_enforce(w, w->s.x, w->s.v, w->wall_xs, h)) {
    job->probed = false;
    if (w->s.def.point_damping > 0.0) job->primed = false;
  }
}


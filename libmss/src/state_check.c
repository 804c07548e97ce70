/* SPDX-License-Identifier: MIT */
/* The state check of a step: every value a user can write through the
 * state arrays, on the step's threads (the kernels of kernels.c), and the
 * finite probe of a step's end state. */
#include <string.h>
#include "step.h"

/* The check of every value a user can write through the state arrays, for
 * particles [i0, i1): it refreshes the inverse masses (0 for nailed
 * particles, which is what keeps them still in every integrator without a
 * branch) and, when keep is set, keeps the state in x0 / v0 for a step that
 * has to be undone and writes the external forces into f (the first half of
 * the first sub-step's force). One pass with no early exit, so the compiler
 * can vectorise it; the state itself is only read (x0, v0, f and the inverse
 * masses are scratch). */
/* The copy goes in streaming stores (past the cache: it is read back only
 * after a failed step) for a world of more than MSS__COPY_CACHED particles;
 * a smaller one's copy, 32 bytes a particle, at most 512 KiB, is stored
 * through the cache, which is faster while the whole state is in it. On an
 * AVX-512 machine (by hand) the check took 8% of a 100 x 100 step
 * through the cache against 13% in streaming stores, and 7% against 9% at
 * 128 x 128; at 180 x 180 and above the streaming stores were faster. */
#define MSS__COPY_CACHED 16384
typedef struct mss__check_job {
  mss_world* w;
  bool keep;
  uint64_t bad[MSS_THREADS_MAX];
  uint64_t moving_nail[MSS_THREADS_MAX]; /* a nailed particle with a velocity other than +0 */
} mss__check_job;

/* The check of particles [i0, i1) on the kernels of the CPU's target, the
 * narrower targets' taking what each width leaves: damped is ext.damped, stream the
 * copy past the cache. */
static void mss__check_range(mss__check_job* job, int32_t part, int32_t i0, int32_t i1, bool keep, bool damped,
                             bool stream) {
  const mss__particle_args a = mss__particle_args_of(job->w, 0.0, true);
  uint64_t bad = 0, moving = 0;
  const mss__kernels* k;
  int32_t i = i0;
  for (k = a.kernels; k && i < i1; k = mss__kernels_narrower(k)) {
    if (i1 - i >= k->lanes) i = k->check[keep][damped][stream](&a, i, i1, &bad, &moving);
  }
  job->bad[part] = bad;
  job->moving_nail[part] = moving;
}

static void mss__check_part(void* context, int32_t part, int32_t parts) {
  mss__check_job* job = context;
  int32_t i0, i1;
  mss__part_range(job->w->s.n_particles, part, parts, &i0, &i1);
  mss__check_range(job, part, i0, i1, job->keep, job->keep && mss__external_of(job->w).damped,
                   job->keep && job->w->s.n_particles > MSS__COPY_CACHED);
}

/* The check on the step's threads (mss__threads_prepare first): BAD_STATE
 * leaves the state untouched. *moving_nail: some nailed particle has a
 * velocity to be zeroed. */
mss_result mss__check_state(mss_world* w, bool keep, bool* moving_nail) {
  mss__check_job job;
  uint64_t bad = 0, moving = 0;
  int32_t p;
  job.w = w;
  job.keep = keep;
  mss__threads_run(w, mss__check_part, &job);
  for (p = 0; p < w->step_threads; p++) {
    bad |= job.bad[p];
    moving |= job.moving_nail[p];
  }
  if (bad) return mss__refuse_bad_state(w, w);
  if (moving_nail) *moving_nail = moving != 0;
  return MSS_OK;
}

/* Every position and velocity finite, and so are each particle's kinetic
 * and gravity energies, m |v|^2 and m g . x: a state of infinite energy is
 * no state to step on. (With walls the springs' energy is then finite too:
 * mss__spring_fits bounds it; without walls a spring's energy is not looked
 * at.) */
typedef struct mss__finite_job {
  const mss_world* w;
  uint64_t bad[MSS_THREADS_MAX];
} mss__finite_job;

MSS__CLONES static void mss__finite_part(void* context, int32_t part, int32_t parts) {
  mss__finite_job* job = context;
  const mss_world* w = job->w;
  const double* restrict x = w->s.x;
  const double* restrict v = w->s.v;
  const double* restrict mass = w->s.mass;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  uint64_t bad = 0;
  int32_t i, i0, i1;
  mss__part_range(w->s.n_particles, part, parts, &i0, &i1);
  for (i = i0; i < i1; i++) {
    bad |= (uint64_t)(mss__finite_probe(x[2 * i], x[2 * i + 1], v[2 * i], v[2 * i + 1], mass[i], gx, gy) != 0.0);
  }
  job->bad[part] = bad;
}

bool mss__state_finite(mss_world* w) {
  mss__finite_job job;
  uint64_t bad = 0;
  int32_t p;
  job.w = w;
  mss__threads_run(w, mss__finite_part, &job);
  for (p = 0; p < w->step_threads; p++) bad |= job.bad[p];
  return bad == 0;
}

/* A nailed particle has no velocity, whatever was written into it. */
void mss__still_nails(mss_world* w) {
  double* restrict v = w->s.v;
  const uint8_t* restrict nailed = w->s.nailed;
  int32_t i;
  for (i = 0; i < w->s.n_particles; i++) {
    v[2 * i] = nailed[i] ? 0.0 : v[2 * i];
    v[2 * i + 1] = nailed[i] ? 0.0 : v[2 * i + 1];
  }
}


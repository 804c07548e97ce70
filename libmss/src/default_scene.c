/* SPDX-License-Identifier: MIT */
/* The specification's default scene, defined once for C, Python and the
 * viewer: a short chain held out horizontally from a nail. Why these numbers
 * (course values m = 0.01 kg, r = 0.02 m, k = K / l, h = 1/60/N):
 *  - 4 free particles 0.15 m apart from a nail at (-0.3, 0.6): released, the
 *    chain both swings (pendulum) and bounces (along its springs);
 *  - K = 1: k = 6.7 N/m, omega_max h = 0.86 < 2 at one sub-step (stable);
 *    K = 10: omega_max h = 2.7 > 2 at one sub-step (unstable), 0.30 at the
 *    report's 9 (stable again);
 *  - short enough to swing clear of the floor, and for spring damping 0.01 to
 *    calm the stretching within seconds (the slowest stretching mode of a
 *    longer chain is barely damped). */
#include "world_internal.h"

mss_result mss_world_add_default_chain(mss_world* w, int32_t* out_first) {
  double xy[2 * (MSS_DEFAULT_CHAIN_FREE + 1)];
  uint8_t nailed[MSS_DEFAULT_CHAIN_FREE + 1];
  int32_t ends[2 * MSS_DEFAULT_CHAIN_FREE];
  int32_t first = 0, i;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (w->s.n_particles + MSS_DEFAULT_CHAIN_FREE + 1 > w->s.def.particle_capacity ||
      w->s.n_springs + MSS_DEFAULT_CHAIN_FREE > w->s.def.spring_capacity) {
    return mss__refuse(w, MSS_ERR_FULL, "the default chain needs room for %d particles and %d springs: %ld and %ld are free",
                       MSS_DEFAULT_CHAIN_FREE + 1, MSS_DEFAULT_CHAIN_FREE,
                       (long)(w->s.def.particle_capacity - w->s.n_particles), (long)(w->s.def.spring_capacity - w->s.n_springs));
  }
  /* the springs cannot fail after the particles are in: check them first */
  if (!mss__finite(w->s.def.stiffness / MSS_DEFAULT_CHAIN_SPACING)) {
    char k[32];
    return mss__refuse(w, MSS_ERR_BAD_VALUE, "the default chain's K / l = %s / %g overflows", MSS__NUM(k, w->s.def.stiffness),
                       MSS_DEFAULT_CHAIN_SPACING);
  }
  if (mss__pairs_reserve(&w->pairs, w->s.n_springs + MSS_DEFAULT_CHAIN_FREE) != MSS_OK) return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  for (i = 0; i <= MSS_DEFAULT_CHAIN_FREE; i++) {
    xy[2 * i] = MSS_DEFAULT_CHAIN_NAIL_X + MSS_DEFAULT_CHAIN_SPACING * i;
    xy[2 * i + 1] = MSS_DEFAULT_CHAIN_NAIL_Y;
    nailed[i] = (uint8_t)(i == 0);
  }
  /* one edit in the history, not two */
  mss__history_begin(w);
  /* NULL mass and radius: the particle defaults, 0.01 kg and 0.02 m */
  r = mss_world_add_particles(w, MSS_DEFAULT_CHAIN_FREE + 1, xy, NULL, NULL, NULL, nailed, &first);
  if (r != MSS_OK) {
    mss__history_end(w);
    return r;
  }
  for (i = 0; i < MSS_DEFAULT_CHAIN_FREE; i++) {
    ends[2 * i] = first + i;
    ends[2 * i + 1] = first + i + 1;
  }
  /* NULL rest lengths and stiffnesses: rest = current distance, k = K / l */
  r = mss_world_add_springs(w, MSS_DEFAULT_CHAIN_FREE, ends, NULL, NULL, NULL);
  mss__history_end(w);
  if (r != MSS_OK) return r; /* cannot happen: capacity, indices and K / l were checked */
  if (out_first) *out_first = first;
  return MSS_OK;
}

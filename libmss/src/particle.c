/* SPDX-License-Identifier: MIT */
/* Particles: adding them, and the flat state arrays. */
#include <string.h>
#include "world_internal.h"

mss_particle_def mss_default_particle_def(void) {
  mss_particle_def p;
  memset(&p, 0, sizeof p);
  p.mass = 0.01;
  p.radius = 0.02;
  return p;
}

mss_result mss__check_particle(const mss_world_def* def, const mss_particle_def* p, long index) {
  const mss__limits l = mss__limits_of(def);
  char a[32], b[32], c[32], d[32];
  if (!mss__finite(p->x) || !mss__finite(p->y) || !mss__finite(p->vx) || !mss__finite(p->vy)) {
    return mss__refuse(NULL, MSS_ERR_NOT_FINITE, "particle %ld: position (%s, %s), velocity (%s, %s)", index,
                       MSS__NUM(a, p->x), MSS__NUM(b, p->y), MSS__NUM(c, p->vx), MSS__NUM(d, p->vy));
  }
  if (!mss__mass_ok(p->mass)) return mss__refuse(NULL, MSS_ERR_BAD_MASS, "particle %ld: mass %s", index, MSS__NUM(a, p->mass));
  if (!mss__finite(p->radius) || p->radius < 0.0) {
    return mss__refuse(NULL, MSS_ERR_BAD_RADIUS, "particle %ld: radius %s", index, MSS__NUM(a, p->radius));
  }
  if (!mss__weight_ok(&l, p->mass)) {
    return mss__refuse(NULL, MSS_ERR_BAD_MASS, "particle %ld: mass %s: its weight m g overflows at gravity %s", index,
                       MSS__NUM(a, p->mass), MSS__NUM(b, l.gmax));
  }
  if (!mss__radius_fits(&l, p->radius)) {
    return mss__refuse(NULL, MSS_ERR_BAD_RADIUS,
                       "particle %ld: radius %s: 2 (r + contact_epsilon) must be below the box's smaller side %s", index,
                       MSS__NUM(a, p->radius), MSS__NUM(b, l.room + 2.0 * def->contact_epsilon));
  }
  return MSS_OK;
}

bool mss__index_ok(const mss_world* w, int32_t i) {
  return i >= 0 && i < w->s.n_particles;
}

static void mss__store_particle(mss_world* w, int32_t i, const mss_particle_def* p) {
  w->s.x[2 * i] = p->x;
  w->s.x[2 * i + 1] = p->y;
  /* a nailed particle has no velocity */
  w->s.v[2 * i] = p->nailed ? 0.0 : p->vx;
  w->s.v[2 * i + 1] = p->nailed ? 0.0 : p->vy;
  w->s.mass[i] = p->mass;
  w->s.radius[i] = p->radius;
  w->s.nailed[i] = (uint8_t)p->nailed;
  w->s.group[i] = p->group;
  w->inv_mass[i] = p->nailed ? 0.0 : 1.0 / p->mass;
}

mss_result mss_world_add_particle(mss_world* w, const mss_particle_def* p, int32_t* out_index) {
  mss_result r;
  if (!w || !p) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  r = mss__check_particle(&w->s.def, p, (long)w->s.n_particles);
  if (r != MSS_OK) return mss__refused(w, r);
  if (w->s.n_particles >= w->s.def.particle_capacity) {
    return mss__refuse_full(w, "particles", (long long)w->s.n_particles + 1, w->s.def.particle_capacity);
  }
  mss__history_begin_kind(w, MSS__EDIT_APPEND, 0);
  mss__store_particle(w, w->s.n_particles, p);
  if (out_index) *out_index = w->s.n_particles;
  w->s.n_particles++;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

/* The i-th particle of a batch, missing arrays taken from the defaults. */
static mss_particle_def mss__batch_particle(int32_t i, const double* xy, const double* vxy, const double* mass,
                                            const double* radius, const uint8_t* nailed) {
  mss_particle_def p = mss_default_particle_def();
  p.x = xy[2 * i];
  p.y = xy[2 * i + 1];
  if (vxy) {
    p.vx = vxy[2 * i];
    p.vy = vxy[2 * i + 1];
  }
  if (mass) p.mass = mass[i];
  if (radius) p.radius = radius[i];
  if (nailed) p.nailed = nailed[i] != 0;
  return p;
}

mss_result mss_world_add_particles(mss_world* w, int32_t n, const double* xy, const double* vxy,
                                   const double* mass, const double* radius, const uint8_t* nailed,
                                   int32_t* out_first) {
  int32_t i;
  if (!w || (!xy && n > 0)) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (n < 0) return mss__refuse_batch(w, "particles", n);
  if (n > w->s.def.particle_capacity - w->s.n_particles) {
    return mss__refuse_full(w, "particles", (long long)w->s.n_particles + n, w->s.def.particle_capacity);
  }
  /* check everything first: all or none */
  for (i = 0; i < n; i++) {
    mss_particle_def p = mss__batch_particle(i, xy, vxy, mass, radius, nailed);
    mss_result r = mss__check_particle(&w->s.def, &p, (long)w->s.n_particles + i);
    if (r != MSS_OK) return mss__refused(w, r);
    if (nailed && nailed[i] > 1) { /* a flag array holds 0 or 1 */
      return mss__refuse(w, MSS_ERR_BAD_VALUE, "particle %ld: nailed flag %u must be 0 or 1", (long)w->s.n_particles + i,
                         (unsigned)nailed[i]);
    }
  }
  mss__history_begin_kind(w, MSS__EDIT_APPEND, 0);
  for (i = 0; i < n; i++) {
    mss_particle_def p = mss__batch_particle(i, xy, vxy, mass, radius, nailed);
    mss__store_particle(w, w->s.n_particles + i, &p);
  }
  if (out_first) *out_first = w->s.n_particles;
  w->s.n_particles += n;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

double* mss_world_positions(mss_world* w) { return w ? w->s.x : NULL; }
double* mss_world_velocities(mss_world* w) { return w ? w->s.v : NULL; }
double* mss_world_masses(mss_world* w) { return w ? w->s.mass : NULL; }
double* mss_world_radii(mss_world* w) { return w ? w->s.radius : NULL; }
uint8_t* mss_world_nailed(mss_world* w) { return w ? w->s.nailed : NULL; }
const double* mss_world_positions_const(const mss_world* w) { return w ? w->s.x : NULL; }
const double* mss_world_velocities_const(const mss_world* w) { return w ? w->s.v : NULL; }
const double* mss_world_masses_const(const mss_world* w) { return w ? w->s.mass : NULL; }
const double* mss_world_radii_const(const mss_world* w) { return w ? w->s.radius : NULL; }
const uint8_t* mss_world_nailed_const(const mss_world* w) { return w ? w->s.nailed : NULL; }

mss_result mss__refuse_bad_state(const mss_world* w, mss_world* target) {
  int32_t i;
  for (i = 0; i < w->s.n_particles; i++) {
    mss_particle_def p = mss_default_particle_def();
    p.x = w->s.x[2 * i];
    p.y = w->s.x[2 * i + 1];
    p.vx = w->s.v[2 * i];
    p.vy = w->s.v[2 * i + 1];
    p.mass = w->s.mass[i];
    p.radius = w->s.radius[i];
    if (mss__check_particle(&w->s.def, &p, (long)i) != MSS_OK) {
      return mss__refuse(target, MSS_ERR_BAD_STATE, "%s, written through a state array", mss__last_detail());
    }
    if (w->s.nailed[i] > 1) {
      return mss__refuse(target, MSS_ERR_BAD_STATE, "particle %ld: nailed flag %u, written through a state array",
                         (long)i, (unsigned)w->s.nailed[i]);
    }
  }
  return mss__refuse(target, MSS_ERR_BAD_STATE, NULL);
}

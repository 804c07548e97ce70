/* SPDX-License-Identifier: MIT */
/* Observing a world: energies and a hash of the whole state. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

mss_result mss_world_energy(const mss_world* w, mss_energy* out) {
  double kin = 0.0, grav = 0.0, spr = 0.0;
  int32_t i, j;
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  for (i = 0; i < w->s.n_particles; i++) {
    const double vx = w->s.v[2 * i], vy = w->s.v[2 * i + 1];
    if (w->s.nailed[i]) continue;
    kin += 0.5 * w->s.mass[i] * (vx * vx + vy * vy);
    grav -= w->s.mass[i] * (w->s.def.gravity[0] * w->s.x[2 * i] + w->s.def.gravity[1] * w->s.x[2 * i + 1]);
  }
  for (j = 0; j < w->s.n_springs; j++) {
    const double stretch = mss__distance(&w->s, w->s.ends[2 * j], w->s.ends[2 * j + 1]) - w->s.rest[j];
    spr += 0.5 * w->s.k[j] * stretch * stretch;
  }
  out->kinetic = kin;
  out->gravity = grav;
  out->spring = spr;
  out->total = kin + grav + spr;
  return MSS_OK;
}

void mss__fnv_bytes(mss__fnv* s, const void* data, size_t size) {
  const unsigned char* p = data;
  size_t i;
  for (i = 0; i < size; i++) {
    s->h ^= p[i];
    s->h *= 0x100000001b3ull;
  }
}

void mss__fnv_double(mss__fnv* s, double v) { mss__fnv_bytes(s, &v, sizeof v); }
void mss__fnv_int(mss__fnv* s, int64_t v) { mss__fnv_bytes(s, &v, sizeof v); }

uint64_t mss_world_hash(const mss_world* w) {
  mss__fnv s;
  s.h = 0xcbf29ce484222325ull;
  if (!w) return s.h;
  mss__scene_hash(&s, &w->s);
  mss__fnv_int(&s, w->drag_target);
  mss__fnv_int(&s, w->backup_n);
  if (w->backup_n > 0) {
    mss__fnv_bytes(&s, w->bx, 2 * (size_t)w->backup_n * sizeof(double));
    mss__fnv_bytes(&s, w->bv, 2 * (size_t)w->backup_n * sizeof(double));
  }
  mss__fnv_int(&s, w->has_initial);
  mss__fnv_int(&s, w->guard_on);
  mss__fnv_double(&s, w->guard_factor);
  return s.h;
}

/* Observing a world: energies and a hash of the whole state. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

mss_result mss_world_energy(const mss_world* w, mss_energy* out) {
  double kin = 0.0, grav = 0.0, spr = 0.0;
  int32_t i, j;
  if (!w || !out) return MSS_ERR_NULL;
  for (i = 0; i < w->n; i++) {
    const double vx = w->v[2 * i], vy = w->v[2 * i + 1];
    if (w->nailed[i]) continue;
    kin += 0.5 * w->mass[i] * (vx * vx + vy * vy);
    grav -= w->mass[i] * (w->def.gravity[0] * w->x[2 * i] + w->def.gravity[1] * w->x[2 * i + 1]);
  }
  for (j = 0; j < w->m; j++) {
    const double stretch = mss__distance(w, w->ends[2 * j], w->ends[2 * j + 1]) - w->rest[j];
    spr += 0.5 * w->k[j] * stretch * stretch;
  }
  out->kinetic = kin;
  out->gravity = grav;
  out->spring = spr;
  out->total = kin + grav + spr;
  return MSS_OK;
}

typedef struct mss__fnv {
  uint64_t h;
} mss__fnv;

static void mss__fnv_bytes(mss__fnv* s, const void* data, size_t size) {
  const unsigned char* p = data;
  size_t i;
  for (i = 0; i < size; i++) {
    s->h ^= p[i];
    s->h *= 0x100000001b3ull;
  }
}

static void mss__fnv_double(mss__fnv* s, double v) { mss__fnv_bytes(s, &v, sizeof v); }
static void mss__fnv_int(mss__fnv* s, int64_t v) { mss__fnv_bytes(s, &v, sizeof v); }

/* Field by field, so struct padding never enters the hash. */
static void mss__fnv_def(mss__fnv* s, const mss_world_def* d) {
  mss__fnv_int(s, d->particle_capacity);
  mss__fnv_int(s, d->spring_capacity);
  mss__fnv_double(s, d->gravity[0]);
  mss__fnv_double(s, d->gravity[1]);
  mss__fnv_int(s, d->has_walls);
  mss__fnv_double(s, d->walls.xmin);
  mss__fnv_double(s, d->walls.ymin);
  mss__fnv_double(s, d->walls.xmax);
  mss__fnv_double(s, d->walls.ymax);
  mss__fnv_double(s, d->restitution);
  mss__fnv_double(s, d->contact_epsilon);
  mss__fnv_int(s, d->integrator);
  mss__fnv_double(s, d->point_damping);
  mss__fnv_double(s, d->spring_damping);
  mss__fnv_double(s, d->stiffness);
  mss__fnv_double(s, d->drag_stiffness);
}

uint64_t mss_world_hash(const mss_world* w) {
  mss__fnv s;
  s.h = 0xcbf29ce484222325ull;
  if (!w) return s.h;
  mss__fnv_int(&s, w->n);
  mss__fnv_int(&s, w->m);
  mss__fnv_bytes(&s, w->x, 2 * (size_t)w->n * sizeof(double));
  mss__fnv_bytes(&s, w->v, 2 * (size_t)w->n * sizeof(double));
  mss__fnv_bytes(&s, w->mass, (size_t)w->n * sizeof(double));
  mss__fnv_bytes(&s, w->radius, (size_t)w->n * sizeof(double));
  mss__fnv_bytes(&s, w->nailed, (size_t)w->n);
  mss__fnv_bytes(&s, w->ends, 2 * (size_t)w->m * sizeof(int32_t));
  mss__fnv_bytes(&s, w->rest, (size_t)w->m * sizeof(double));
  mss__fnv_bytes(&s, w->k, (size_t)w->m * sizeof(double));
  mss__fnv_bytes(&s, w->derived, (size_t)w->m);
  mss__fnv_def(&s, &w->def);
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

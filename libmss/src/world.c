/* World: creation from a definition, destruction, settings and their checks. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

/* Largest capacity accepted: indices are int32 and 2 * capacity must fit too. */
#define MSS_MAX_CAPACITY (INT32_MAX / 4)

mss_world_def mss_default_world_def(void) {
  mss_world_def d;
  memset(&d, 0, sizeof d);
  d.particle_capacity = 1024;
  d.spring_capacity = 4096;
  d.gravity[0] = 0.0;
  d.gravity[1] = -9.8;
  d.has_walls = 1;
  d.walls.xmin = -1.0;
  d.walls.ymin = -1.0;
  d.walls.xmax = 1.0;
  d.walls.ymax = 1.0;
  d.restitution = 0.75;
  d.contact_epsilon = 1e-6;
  d.integrator = MSS_SEMI_IMPLICIT;
  d.point_damping = 0.0;
  d.spring_damping = 0.0;
  d.stiffness = 1.0;
  d.drag_stiffness = 1.0;
  return d;
}

int mss__finite(double v) {
  return isfinite(v) != 0;
}

int mss__mass_ok(double m) {
  return m > 0.0 && mss__finite(m) && mss__finite(1.0 / m);
}

mss_result mss__check_walls(const mss_walls* walls) {
  if (!mss__finite(walls->xmin) || !mss__finite(walls->ymin) || !mss__finite(walls->xmax) ||
      !mss__finite(walls->ymax) || !(walls->xmin < walls->xmax) || !(walls->ymin < walls->ymax)) {
    return MSS_ERR_BAD_WALLS;
  }
  return MSS_OK;
}

/* With no walls the box is only kept for when walls come back; one that is
 * not a box is replaced by the default one, so every world holds a valid box
 * (and a scene file can give it back). */
static mss_world_def mss__normalized(const mss_world_def* d) {
  mss_world_def out = *d;
  if (!out.has_walls && mss__check_walls(&out.walls) != MSS_OK) out.walls = mss_default_world_def().walls;
  return out;
}

mss_result mss__check_def(const mss_world_def* d) {
  if (d->particle_capacity < 1 || d->particle_capacity > MSS_MAX_CAPACITY || d->spring_capacity < 0 ||
      d->spring_capacity > MSS_MAX_CAPACITY) {
    return MSS_ERR_BAD_VALUE;
  }
  if (!mss__finite(d->gravity[0]) || !mss__finite(d->gravity[1]) || !mss__finite(d->restitution) ||
      !mss__finite(d->contact_epsilon) || !mss__finite(d->point_damping) || !mss__finite(d->spring_damping) ||
      !mss__finite(d->stiffness) || !mss__finite(d->drag_stiffness)) {
    return MSS_ERR_NOT_FINITE;
  }
  if (d->has_walls != 0 && d->has_walls != 1) return MSS_ERR_BAD_VALUE;
  if (d->has_walls) {
    mss_result r = mss__check_walls(&d->walls);
    if (r != MSS_OK) return r;
  }
  if ((int)d->integrator < 0 || (int)d->integrator >= (int)MSS_INTEGRATOR_COUNT_) return MSS_ERR_BAD_INTEGRATOR;
  if (d->restitution < 0.0 || d->restitution > 1.0 || d->contact_epsilon < 0.0 || d->point_damping < 0.0 ||
      d->spring_damping < 0.0 || d->stiffness <= 0.0 || d->drag_stiffness <= 0.0) {
    return MSS_ERR_BAD_VALUE;
  }
  return MSS_OK;
}

static void* mss__alloc(size_t count, size_t size, int* failed) {
  void* p = calloc(count ? count : 1, size);
  if (!p) *failed = 1;
  return p;
}

mss_result mss__scene_alloc(mss_scene_copy* c, int32_t pcap, int32_t scap) {
  int failed = 0;
  memset(c, 0, sizeof *c);
  c->x = mss__alloc(2 * (size_t)pcap, sizeof(double), &failed);
  c->v = mss__alloc(2 * (size_t)pcap, sizeof(double), &failed);
  c->mass = mss__alloc((size_t)pcap, sizeof(double), &failed);
  c->radius = mss__alloc((size_t)pcap, sizeof(double), &failed);
  c->nailed = mss__alloc((size_t)pcap, 1, &failed);
  c->ends = mss__alloc(2 * (size_t)scap, sizeof(int32_t), &failed);
  c->rest = mss__alloc((size_t)scap, sizeof(double), &failed);
  c->k = mss__alloc((size_t)scap, sizeof(double), &failed);
  c->derived = mss__alloc((size_t)scap, 1, &failed);
  if (failed) {
    mss__scene_free(c);
    return MSS_ERR_NO_MEMORY;
  }
  return MSS_OK;
}

void mss__scene_free(mss_scene_copy* c) {
  free(c->x);
  free(c->v);
  free(c->mass);
  free(c->radius);
  free(c->nailed);
  free(c->ends);
  free(c->rest);
  free(c->k);
  free(c->derived);
  memset(c, 0, sizeof *c);
}

mss_result mss_world_create(const mss_world_def* def, mss_world** out) {
  mss_world* w;
  mss_result r;
  int failed = 0;
  size_t p2;
  if (!def || !out) return MSS_ERR_NULL;
  r = mss__check_def(def);
  if (r != MSS_OK) return r;
  w = calloc(1, sizeof *w);
  if (!w) return MSS_ERR_NO_MEMORY;
  mss__history_init(w);
  w->def = mss__normalized(def);
  w->created = w->def;
  w->pcap = def->particle_capacity + 1;
  w->scap = def->spring_capacity + 1;
  p2 = 2 * (size_t)w->pcap;
  w->x = mss__alloc(p2, sizeof(double), &failed);
  w->v = mss__alloc(p2, sizeof(double), &failed);
  w->mass = mss__alloc((size_t)w->pcap, sizeof(double), &failed);
  w->radius = mss__alloc((size_t)w->pcap, sizeof(double), &failed);
  w->nailed = mss__alloc((size_t)w->pcap, 1, &failed);
  w->inv_mass = mss__alloc((size_t)w->pcap, sizeof(double), &failed);
  w->ends = mss__alloc(2 * (size_t)w->scap, sizeof(int32_t), &failed);
  w->rest = mss__alloc((size_t)w->scap, sizeof(double), &failed);
  w->k = mss__alloc((size_t)w->scap, sizeof(double), &failed);
  w->derived = mss__alloc((size_t)w->scap, 1, &failed);
  w->f = mss__alloc(p2, sizeof(double), &failed);
  w->x0 = mss__alloc(p2, sizeof(double), &failed);
  w->v0 = mss__alloc(p2, sizeof(double), &failed);
  w->bx = mss__alloc(p2, sizeof(double), &failed);
  w->bv = mss__alloc(p2, sizeof(double), &failed);
  if (failed || mss__pairs_init(&w->pairs, w->scap) != MSS_OK ||
      mss__scene_alloc(&w->initial, w->pcap, w->scap) != MSS_OK ||
      mss__ensure_scratch(w, def->integrator) != MSS_OK) {
    mss_world_destroy(w);
    return MSS_ERR_NO_MEMORY;
  }
  w->drag_target = -1;
  w->drag_anchor = -1;
  w->drag_spring = -1;
  w->backup_n = -1;
  w->guard_factor = 10.0;
  *out = w;
  return MSS_OK;
}

void mss_world_destroy(mss_world* w) {
  if (!w) return;
  free(w->x);
  free(w->v);
  free(w->mass);
  free(w->radius);
  free(w->nailed);
  free(w->inv_mass);
  free(w->ends);
  free(w->rest);
  free(w->k);
  free(w->derived);
  free(w->f);
  free(w->x0);
  free(w->v0);
  free(w->scratch);
  free(w->bx);
  free(w->bv);
  mss__pairs_free(&w->pairs);
  mss__scene_free(&w->initial);
  mss__history_free(w);
  free(w);
}

mss_result mss__ensure_scratch(mss_world* w, mss_integrator integrator) {
  if ((integrator == MSS_IMPLICIT || integrator == MSS_RK4) && !w->scratch) {
    /* eight state-sized vectors and four per-spring arrays */
    w->scratch = calloc(8 * 2 * (size_t)w->pcap + 4 * (size_t)w->scap, sizeof(double));
    if (!w->scratch) return MSS_ERR_NO_MEMORY;
  }
  return MSS_OK;
}

mss_result mss_world_get_def(const mss_world* w, mss_world_def* out) {
  if (!w || !out) return MSS_ERR_NULL;
  *out = w->def;
  return MSS_OK;
}

int32_t mss_world_particle_count(const mss_world* w) { return w ? w->n : 0; }
int32_t mss_world_spring_count(const mss_world* w) { return w ? w->m : 0; }
int32_t mss_world_particle_capacity(const mss_world* w) { return w ? w->def.particle_capacity : 0; }
int32_t mss_world_spring_capacity(const mss_world* w) { return w ? w->def.spring_capacity : 0; }

/* Every setter checks a candidate copy of the settings with the same rule as
 * creation, so the two can never disagree. */
static mss_result mss__apply_def(mss_world* w, const mss_world_def* d) {
  mss_result r = mss__check_def(d);
  if (r != MSS_OK) return r;
  mss__history_begin(w);
  w->def = mss__normalized(d);
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

void mss__guard_reset(mss_world* w) {
  w->guard_armed = 0;
}

mss_result mss_world_set_stiffness(mss_world* w, double K) {
  mss_world_def d;
  mss_result r;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.stiffness = K;
  r = mss__check_def(&d);
  if (r != MSS_OK) return r;
  {
    /* a huge K over a short rest length would give k = inf (found by tests/fuzz/fuzz_api) */
    int32_t j;
    for (j = 0; j < w->m; j++) {
      if (w->derived[j] && !mss__finite(K / w->rest[j])) return MSS_ERR_BAD_VALUE;
    }
  }
  mss__history_begin(w); /* one edit: K and the derived k = K / l */
  r = mss__apply_def(w, &d);
  if (r == MSS_OK) mss__refresh_derived(w);
  mss__history_end(w);
  return r;
}

mss_result mss_world_set_point_damping(mss_world* w, double c_p) {
  mss_world_def d;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.point_damping = c_p;
  return mss__apply_def(w, &d);
}

mss_result mss_world_set_spring_damping(mss_world* w, double c_s) {
  mss_world_def d;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.spring_damping = c_s;
  return mss__apply_def(w, &d);
}

mss_result mss_world_set_gravity(mss_world* w, double gx, double gy) {
  mss_world_def d;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.gravity[0] = gx;
  d.gravity[1] = gy;
  return mss__apply_def(w, &d);
}

mss_result mss_world_set_integrator(mss_world* w, mss_integrator integrator) {
  mss_world_def d;
  mss_result r;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.integrator = integrator;
  r = mss__check_def(&d);
  if (r != MSS_OK) return r;
  r = mss__ensure_scratch(w, integrator);
  if (r != MSS_OK) return r;
  mss__history_begin(w);
  w->def = d;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_set_walls(mss_world* w, const mss_walls* walls) {
  mss_world_def d;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.has_walls = walls != NULL;
  if (walls) d.walls = *walls;
  return mss__apply_def(w, &d);
}

mss_result mss_world_set_restitution(mss_world* w, double e) {
  mss_world_def d;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.restitution = e;
  return mss__apply_def(w, &d);
}

mss_result mss_world_set_contact_epsilon(mss_world* w, double eps) {
  mss_world_def d;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.contact_epsilon = eps;
  return mss__apply_def(w, &d);
}

mss_result mss_world_set_drag_stiffness(mss_world* w, double k) {
  mss_world_def d;
  mss_result r;
  if (!w) return MSS_ERR_NULL;
  d = w->def;
  d.drag_stiffness = k;
  r = mss__apply_def(w, &d);
  if (r == MSS_OK && w->drag_spring >= 0) w->k[w->drag_spring] = k;
  return r;
}

mss_result mss_world_set_energy_guard(mss_world* w, int on, double factor) {
  if (!w) return MSS_ERR_NULL;
  if (!mss__finite(factor)) return MSS_ERR_NOT_FINITE;
  if ((on != 0 && on != 1) || factor <= 1.0) return MSS_ERR_BAD_VALUE;
  w->guard_on = on;
  w->guard_factor = factor;
  mss__guard_reset(w);
  return MSS_OK;
}

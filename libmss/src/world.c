/* SPDX-License-Identifier: MIT */
/* World: creation from a definition, destruction, and the settings. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

bool mss__finite(double v) {
  return isfinite(v) != 0;
}

bool mss__mass_ok(double m) {
  return m > 0.0 && mss__finite(m) && mss__finite(1.0 / m);
}

mss_result mss__check_walls(const mss_walls* walls) {
  if (!mss__finite(walls->xmin) || !mss__finite(walls->ymin) || !mss__finite(walls->xmax) ||
      !mss__finite(walls->ymax) || !(walls->xmin < walls->xmax) || !(walls->ymin < walls->ymax)) {
    return MSS_ERR_BAD_WALLS; /* a test, not a refusal: mss__normalized asks it */
  }
  return MSS_OK;
}

/* With no walls the box is only kept for when walls come back; one that is
 * not a box is replaced by the default one, so every world holds a valid box
 * (and a scene file can give it back). */
static mss_world_def mss__normalized(const mss_world_def* d) {
  mss_world_def out = *d;
  /* the embedding fields live in the world, never in its scene (its
   * history, its initial scene, its files) */
  out.enqueue_task = NULL;
  out.finish_task = NULL;
  out.user_task_context = NULL;
  out.user_data = NULL;
  if (!out.has_walls && mss__check_walls(&out.walls) != MSS_OK) out.walls = mss_default_world_def().walls;
  return out;
}

static void* mss__alloc(size_t count, size_t size, bool* failed) {
  void* p = mss__calloc(count ? count : 1, size);
  if (!p) *failed = true;
  return p;
}

mss_result mss_world_create(const mss_world_def* def, mss_world** out) {
  mss_world* w;
  mss_result r;
  bool failed = false;
  size_t p2;
  int32_t rows_p, rows_s;
  if (!def || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  r = mss_def_check(def, NULL, 0);
  if (r != MSS_OK) return r;
  r = mss__tasks_check(def->enqueue_task, def->finish_task, "");
  if (r != MSS_OK) return r;
  w = mss__calloc(1, sizeof *w);
  if (!w) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  mss__history_init(w);
  rows_p = def->particle_capacity + 1;
  rows_s = def->spring_capacity + 1;
  p2 = 2 * (size_t)rows_p;
  if (mss__scene_alloc(&w->s, rows_p, rows_s, def->obstacle_capacity) != MSS_OK) {
    mss_world_destroy(w);
    return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  }
  w->s.def = mss__normalized(def);
  w->created = w->s.def;
  w->tasks.enqueue = def->enqueue_task;
  w->tasks.finish = def->finish_task;
  w->tasks.context = def->enqueue_task ? def->user_task_context : NULL;
  w->user_data = def->user_data;
  w->inv_mass = mss__alloc((size_t)rows_p, sizeof(double), &failed);
  w->f = mss__alloc(p2, sizeof(double), &failed);
  w->x0 = mss__alloc(p2, sizeof(double), &failed);
  w->v0 = mss__alloc(p2, sizeof(double), &failed);
  w->wall_xs = mss__alloc(p2, sizeof(double), &failed);
  w->wall_vs = mss__alloc(p2, sizeof(double), &failed);
  w->bx = mss__alloc(p2, sizeof(double), &failed);
  w->bv = mss__alloc(p2, sizeof(double), &failed);
  w->stability_rows = mss__alloc(p2, sizeof(double), &failed);
  w->f_rows = (size_t)rows_p;
  if (failed || !mss__plan_alloc(w) || mss__pairs_init(&w->pairs, rows_s) != MSS_OK ||
      mss__scene_alloc(&w->initial, rows_p, rows_s, def->obstacle_capacity) != MSS_OK ||
      mss__ensure_scratch(w, def->integrator) != MSS_OK) {
    mss_world_destroy(w);
    return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  }
  w->drag_target = -1;
  w->drag_anchor = -1;
  w->drag_spring = -1;
  w->backup_n = -1;
  w->guard_on = MSS_ENERGY_GUARD_DEFAULT_ON;
  w->guard_factor = MSS_ENERGY_GUARD_DEFAULT_FACTOR;
  *out = w;
  return MSS_OK;
}

void mss_world_destroy(mss_world* w) {
  if (!w) return;
  mss__scene_free(&w->s);
  mss__free(w->inv_mass);
  mss__free(w->f);
  mss__free(w->x0);
  mss__free(w->v0);
  mss__free(w->wall_xs);
  mss__free(w->wall_vs);
  mss__free(w->scratch);
  mss__free(w->bx);
  mss__free(w->bv);
  mss__free(w->stability_rows);
  mss__plan_free(w);
  mss__threads_free(w);
  mss__pairs_free(&w->pairs);
  mss__scene_free(&w->initial);
  mss__history_free(w);
  mss__contacts_free(w);
  mss__free(w);
}

mss_result mss__ensure_scratch(mss_world* w, mss_integrator integrator) {
  if ((integrator == MSS_IMPLICIT || integrator == MSS_RK4 || integrator == MSS_VERLET) && !w->scratch) {
    /* eight state-sized vectors and four per-spring arrays */
    w->scratch = mss__calloc(MSS__SCRATCH_VECTORS * 2 * (size_t)w->s.particle_rows +
                            MSS__SCRATCH_SPRING_ARRAYS * (size_t)w->s.spring_rows,
                        sizeof(double));
    if (!w->scratch) return mss__refuse(w, MSS_ERR_NO_MEMORY, NULL);
  }
  return MSS_OK;
}

mss_result mss__world_prepare_scene(mss_world* w, const mss_scene* scene) {
  const mss_result r = mss__ensure_scratch(w, scene->def.integrator);
  return r != MSS_OK ? r : mss__pairs_reserve(&w->pairs, scene->n_springs);
}

void mss__world_scene_changed(mss_world* w) {
  int32_t i;
  for (i = 0; i < w->s.n_particles; i++) w->inv_mass[i] = w->s.nailed[i] ? 0.0 : 1.0 / w->s.mass[i];
  mss__pairs_rebuild(&w->pairs, w->s.ends, w->s.n_springs);
  mss__plan_changed(w);
  mss__guard_reset(w);
}

void mss__world_set_scene(mss_world* w, const mss_scene* scene) {
  const int32_t pcap = w->s.def.particle_capacity, scap = w->s.def.spring_capacity;
  const int32_t ocap = w->s.def.obstacle_capacity;
  mss__scene_copy(&w->s, scene);
  w->s.def.particle_capacity = pcap;
  w->s.def.spring_capacity = scap;
  w->s.def.obstacle_capacity = ocap;
  mss__world_scene_changed(w);
}

mss_result mss_world_get_def(const mss_world* w, mss_world_def* out) {
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = w->s.def;
  out->enqueue_task = w->tasks.enqueue;
  out->finish_task = w->tasks.finish;
  out->user_task_context = w->tasks.context;
  out->user_data = w->user_data;
  return MSS_OK;
}

void* mss_world_user_data(const mss_world* w) { return w ? w->user_data : NULL; }

mss_result mss_world_set_user_data(mss_world* w, void* user_data) {
  if (!w) return mss__refuse(NULL, MSS_ERR_NULL, "mss_world_set_user_data: the world is NULL");
  w->user_data = user_data;
  return MSS_OK;
}

int32_t mss_world_particle_count(const mss_world* w) { return w ? w->s.n_particles : 0; }
int32_t mss_world_spring_count(const mss_world* w) { return w ? w->s.n_springs : 0; }
int32_t mss_world_particle_capacity(const mss_world* w) { return w ? w->s.def.particle_capacity : 0; }
int32_t mss_world_spring_capacity(const mss_world* w) { return w ? w->s.def.spring_capacity : 0; }

void mss__guard_reset(mss_world* w) {
  w->guard_armed = false;
  w->auto_armed = false;
  /* every edit comes here: the plan's copies of the springs' stiffness and
   * rest length are taken again before the next step */
  w->plan.values_valid = false;
}

/* Every setter is this: a candidate copy of the settings, checked with the
 * same rule as creation, then applied with what follows from it (derived k,
 * the integrator's scratch, the drag spring) as one edit. */
mss_result mss_world_set_def(mss_world* w, const mss_world_def* def) {
  mss_result r;
  int32_t j;
  if (!w || !def) return mss__refuse(w, MSS_ERR_NULL, NULL);
  r = mss_def_check(def, NULL, 0);
  if (r != MSS_OK) return mss__refused(w, r);
  /* the obstacles' too: their rows were allocated at creation, so a larger
   * obstacle_capacity let adds write past them (and a settings level of the
   * history would put the old one back over more obstacles) */
  if (def->particle_capacity != w->s.def.particle_capacity || def->spring_capacity != w->s.def.spring_capacity ||
      def->obstacle_capacity != w->s.def.obstacle_capacity) {
    return mss__refuse(w, MSS_ERR_BAD_VALUE,
                       "capacities %ld, %ld and %ld (particles, springs, obstacles): they are fixed at creation, and "
                       "this world has %ld, %ld and %ld",
                       (long)def->particle_capacity, (long)def->spring_capacity, (long)def->obstacle_capacity,
                       (long)w->s.def.particle_capacity, (long)w->s.def.spring_capacity,
                       (long)w->s.def.obstacle_capacity);
  }
  {
    /* what the new settings can simulate of the scene (mss__limits_of):
     * a huge K over a short rest length would give k = inf (found by
     * tests/fuzz/fuzz_api); gravity against the masses, the walls and the
     * epsilon against the radii, the walls against the springs' energy */
    const mss__limits l = mss__limits_of(def);
    char a[32], b[32];
    int32_t i;
    for (i = 0; i < w->s.n_particles; i++) {
      if (!mss__weight_ok(&l, w->s.mass[i])) {
        return mss__refuse(w, MSS_ERR_BAD_VALUE, "gravity %s: the weight of particle %ld (mass %s) overflows",
                           MSS__NUM(a, l.gmax), (long)i, MSS__NUM(b, w->s.mass[i]));
      }
      if (!mss__radius_fits(&l, w->s.radius[i])) {
        /* named by the setting that changed: the epsilon (a value out of range), or else the walls */
        const bool eps = def->contact_epsilon != w->s.def.contact_epsilon;
        char e[48] = "walls";
        if (eps) snprintf(e, sizeof e, "contact_epsilon %s", MSS__NUM(a, def->contact_epsilon));
        return mss__refuse(w, eps ? MSS_ERR_BAD_VALUE : MSS_ERR_BAD_WALLS,
                           "%s: particle %ld's radius %s does not fit the walls (2 (r + contact_epsilon) must be "
                           "below %s)",
                           e, (long)i, MSS__NUM(a, w->s.radius[i]), MSS__NUM(b, l.room + 2.0 * def->contact_epsilon));
      }
    }
    for (j = 0; j < w->s.n_springs; j++) {
      const double k = j == w->drag_spring ? def->drag_stiffness
                       : w->s.derived[j]   ? def->stiffness / w->s.rest[j]
                                           : w->s.k[j];
      if (!mss__finite(k)) {
        return mss__refuse(w, MSS_ERR_BAD_VALUE, "stiffness %s over the rest length %s of spring %ld gives k = K / l = inf",
                           MSS__NUM(a, def->stiffness), MSS__NUM(b, w->s.rest[j]), (long)j);
      }
      if (!mss__spring_fits(&l, k, w->s.rest[j])) return mss__refuse_spring_energy(w, (long)j, k);
    }
  }
  r = mss__ensure_scratch(w, def->integrator);
  if (r != MSS_OK) return r;
  mss__history_begin_kind(w, MSS__EDIT_SETTINGS, 0);
  w->s.def = mss__normalized(def);
  mss__refresh_derived(w);
  if (w->drag_spring >= 0) w->s.k[w->drag_spring] = w->s.def.drag_stiffness;
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_set_setting(mss_world* w, int32_t id, const double* values) {
  mss_world_def d;
  char why[256];
  const mss_setting_info* row = mss_setting_at(id);
  mss_result r;
  if (!w || !values) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!row) return mss__refuse(w, MSS_ERR_BAD_VALUE, "setting id %ld: the table has %ld rows", (long)id,
                               (long)mss_setting_count());
  if (row->fixed) return mss__refuse(w, MSS_ERR_BAD_VALUE, "%s is fixed at creation", row->name);
  d = w->s.def;
  r = mss_def_set_setting(&d, id, values, why, sizeof why);
  if (r != MSS_OK) return mss__refuse_text(w, r, why, NULL, 0);
  return mss_world_set_def(w, &d);
}

/* The generated setters (mss.h): a row's value as the doubles
 * mss_world_set_setting reads. */
#define MSS__SETTER_VALUES_MSS_SETTING_INT32 const double v[1] = {(double)value}
#define MSS__SETTER_VALUES_MSS_SETTING_BOOL const double v[1] = {value ? 1.0 : 0.0}
#define MSS__SETTER_VALUES_MSS_SETTING_DOUBLE const double v[1] = {value}
#define MSS__SETTER_VALUES_MSS_SETTING_ENUM const double v[1] = {(double)value}
#define MSS__SETTER_VALUES_MSS_SETTING_VEC2 const double v[2] = {x, y}
#define MSS__SETTER_VALUES_MSS_SETTING_BOX                                              \
  double v[4];                                                                          \
  if (!value) return mss__refuse(w, MSS_ERR_NULL, NULL);                                \
  v[0] = value->xmin, v[1] = value->ymin, v[2] = value->xmax, v[3] = value->ymax
#define MSS__SETTER_DEFINE(name, kind, ctype, def, lo, hi, flags, unit, names, doc)             \
  MSS_SETTER_IF_##flags(mss_result mss_world_set_##name(mss_world* w, MSS_SETTER_ARGS_##kind(ctype)) { \
    MSS__SETTER_VALUES_##kind;                                                                   \
    return mss_world_set_setting(w, MSS_SETTING_ID_##name, v);                                   \
  })
MSS_SETTINGS_TABLE(MSS__SETTER_DEFINE)
#undef MSS__SETTER_DEFINE

mss_result mss_world_set_interrupt(mss_world* w, mss_interrupt_fn fn, void* user, int32_t every) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (fn && every < 1) return mss__refuse(w, MSS_ERR_BAD_VALUE, "interrupt every %ld sub-steps: must be >= 1", (long)every);
  w->interrupt_fn = fn;
  w->interrupt_user = fn ? user : NULL;
  w->interrupt_every = fn ? every : 0;
  return MSS_OK;
}

mss_result mss_world_set_energy_guard(mss_world* w, bool on, double factor) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!mss__finite(factor) || factor <= 1.0) {
    char f[32];
    return mss__refuse(w, mss__finite(factor) ? MSS_ERR_BAD_VALUE : MSS_ERR_NOT_FINITE,
                       "energy guard factor %s must be finite and > 1", MSS__NUM(f, factor));
  }
  w->guard_on = on;
  w->guard_factor = factor;
  mss__guard_reset(w);
  return MSS_OK;
}

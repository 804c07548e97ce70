/* SPDX-License-Identifier: MIT */
/* app: viewer state and commands (see app.h). */
#include "app.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static const char* const mode_names[MODE_COUNT_] = {"CREATE", "ATTACH", "NAIL", "DRAG", "DELETE", "OBSTACLE"};
const char* app_mode_name(app_mode mode) {
  return (mode >= 0 && mode < MODE_COUNT_) ? mode_names[mode] : "?";
}

void app_message(app* a, const char* fmt, ...) {
  va_list ap;
  int full;
  va_start(ap, fmt);
  full = vsnprintf(a->message, sizeof a->message, fmt, ap);
  va_end(ap);
  if (full >= (int)sizeof a->message) {
    /* cut: drop a UTF-8 character left incomplete at the end, so the message
     * (and the JSON dump that quotes it) stays valid UTF-8 */
    size_t len = strlen(a->message), lead = len;
    while (lead > 0 && ((unsigned char)a->message[lead - 1] & 0xC0) == 0x80) --lead;
    if (lead > 0 && (unsigned char)a->message[lead - 1] >= 0xC0) {
      const unsigned char c = (unsigned char)a->message[lead - 1];
      const size_t need = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
      if (len - (lead - 1) < need) a->message[lead - 1] = '\0';
    }
  }
}

mss_world_def app_def(const app* a) {
  mss_world_def d;
  if (mss_world_get_def(a->world, &d) != MSS_OK) d = mss_default_world_def();
  return d;
}

int app_substeps_set(const app* a) { return (int)app_def(a).substeps; }
int app_auto_substeps(const app* a) { return app_def(a).auto_substeps ? 1 : 0; }

int app_stiffness_in_key_range(double k) {
  return k >= APP_K_MIN_TENTHS / 10.0 && k <= APP_K_MAX_TENTHS / 10.0;
}

/* The nearest K the keys can reach, in tenths. */
static int clamp_k_tenths(long t) {
  return (int)(t < APP_K_MIN_TENTHS ? APP_K_MIN_TENTHS : t > APP_K_MAX_TENTHS ? APP_K_MAX_TENTHS : t);
}

/* The viewer's own changes (its walls following the window, the guard, the
 * state before a slider drag) are not the user's edits: they are applied
 * without being recorded, so one key is one step in the edit history. */
static mss_result unrecorded_def(app* a, const mss_world_def* d) {
  mss_result r;
  mss_world_set_history_recording(a->world, false);
  r = mss_world_set_def(a->world, d);
  mss_world_set_history_recording(a->world, true);
  return r;
}

static mss_result unrecorded_walls(app* a) {
  mss_world_def d = app_def(a);
  d.walls = view_walls(&a->view);
  return unrecorded_def(a, &d);
}

/* No particle picked: the attach mode starts over with its next click. */
static void clear_selection(app* a) {
  a->selection_count = 0;
  a->selection_done = 0;
}

/* Another state replaced the one whose step blew up: the HUD stops saying
 * UNSTABLE (other step errors stay until the next step). */
static void forget_unstable(app* a) {
  if (a->last_status == MSS_ERR_UNSTABLE) a->last_status = MSS_OK;
}

/* The switches' "on" values follow what the world holds (after an undo, a
 * redo or an open changed its settings), so P after an open switches that
 * scene's damping off and back on. */
static void switches_from_world(app* a) {
  const mss_world_def d = app_def(a);
  if (d.point_damping != 0.0) a->point_damping_on = d.point_damping;
  if (d.spring_damping != 0.0) a->spring_damping_on = d.spring_damping;
  if (d.gravity[0] != 0.0 || d.gravity[1] != 0.0) {
    a->gravity_on[0] = d.gravity[0];
    a->gravity_on[1] = d.gravity[1];
  }
  /* indices picked before may not exist any more */
  clear_selection(a);
  if (a->obstacle_selected >= mss_world_obstacle_count(a->world)) a->obstacle_selected = -1;
  forget_unstable(a);
}

/* The viewer's controls at start and after I: create mode, running, the
 * course's values for the switches and for new particles. */
static void reset_controls(app* a) {
  const mss_world_def d = mss_default_world_def();
  const mss_particle_def p = mss_default_particle_def();
  a->mode = MODE_CREATE;
  a->point_damping_on = APP_POINT_DAMPING;
  a->spring_damping_on = APP_SPRING_DAMPING;
  a->gravity_on[0] = d.gravity[0];
  a->gravity_on[1] = d.gravity[1];
  a->new_mass = p.mass;
  a->new_radius = p.radius;
  a->auto_attach = 0;
  a->link_radius = APP_LINK_RADIUS;
  a->new_shape = MSS_OBSTACLE_SEGMENT;
  a->drawing = 0;
  a->obstacle_selected = -1;
  a->obstacle_moving = 0;
  a->obstacle_edit_open = 0;
  a->paused = 0;
  a->step_once = 0;
  a->preview_open = 0;
  a->auto_capped = 0;
  clear_selection(a);
  a->last_status = MSS_OK;
  a->last_edit = MSS_OK;
}

static void set_scene_label(app* a, const char* label) {
  const size_t n = strlen(label), room = sizeof a->scene_label - 1;
  /* a long file name keeps its end, which tells it apart */
  if (n <= room) {
    memcpy(a->scene_label, label, n + 1);
  } else {
    memcpy(a->scene_label, "...", 3);
    memcpy(a->scene_label + 3, label + n - (room - 3), room - 3 + 1);
  }
}

mss_result app_init(app* a, scene_kind scene, int width, int height, int panel, double energy_guard) {
  mss_world_def def = mss_default_world_def();
  mss_result r;
  memset(a, 0, sizeof *a);
  a->scene = scene;
  set_scene_label(a, scene_name(scene));
  a->view = view_make(width, height);
  a->view.panel = a->show_panel = panel;
  a->energy_guard = energy_guard;
  reset_controls(a);
  scene_settings(scene, &def);
  def.walls = view_walls(&a->view);
  def.has_walls = 1;
  r = mss_world_create(&def, &a->world);
  if (r != MSS_OK) {
    app_message(a, "mss_world_create: %s", mss_result_string(r));
    return r;
  }
  mss_world_set_energy_guard(a->world, energy_guard > 1.0, energy_guard > 1.0 ? energy_guard : MSS_ENERGY_GUARD_DEFAULT_FACTOR);
  a->substeps_used = def.substeps;
  r = scene_build(scene, a->world);
  if (r == MSS_OK) r = mss_world_mark_initial(a->world);
  if (r != MSS_OK) {
    app_message(a, "building scene %s: %s", scene_name(scene), mss_result_string(r));
    return r;
  }
  /* the history starts with the opening scene */
  mss_world_clear_history(a->world);
  snprintf(a->scene_path, sizeof a->scene_path, "%s", APP_DEFAULT_SCENE_FILE);
  a->scenes.selected = -1;
  app_message(a, "scene %s: H for help", scene_name(scene));
  return MSS_OK;
}

void app_free(app* a) {
  browser_free(&a->scenes);
  mss_world_destroy(a->world);
  a->world = NULL;
}

double app_sim_time(const app* a) { return (double)a->sim_frames * APP_FRAME_DT; }

/* The sub-step h for n sub-steps per frame. */
static double substep_h(int n) { return APP_FRAME_DT / (double)(n > 0 ? n : 1); }

double app_substep_h(const app* a) { return substep_h(app_auto_substeps(a) ? a->substeps_used : app_substeps_set(a)); }

int app_stability_warning(const app* a) {
  /* automatic sub-steps re-check the bound every frame: only the cap can
   * leave a frame above it */
  if (app_auto_substeps(a)) return a->auto_capped;
  return app_substep_h(a) > mss_world_max_stable_dt(a->world);
}

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

float app_plot_last(const app* a, app_series s) {
  if (a->plot.count == 0) return 0.0f;
  return a->plot.v[s][(a->plot.next + APP_PLOT_SAMPLES - 1) % APP_PLOT_SAMPLES];
}

/* One sample of every series: O(n + m), like drawing the frame. */
static void plot_sample(app* a) {
  app_plot* p = &a->plot;
  mss_energy e;
  float v[SERIES_COUNT_];
  int s;
  if (mss_world_energy(a->world, &e) != MSS_OK) e.kinetic = e.spring = e.gravity = e.total = 0.0;
  v[SERIES_KINETIC] = (float)e.kinetic;
  v[SERIES_SPRING] = (float)e.spring;
  v[SERIES_GRAVITY] = (float)e.gravity;
  v[SERIES_TOTAL] = (float)e.total;
  v[SERIES_STEP_MS] = (float)a->step_ms;
  v[SERIES_FRAME_MS] = (float)a->frame_ms;
  v[SERIES_H] = (float)app_substep_h(a);
  v[SERIES_H_MAX] = (float)mss_world_max_stable_dt(a->world);
  for (s = 0; s < SERIES_COUNT_; ++s) p->v[s][p->next] = v[s];
  p->next = (p->next + 1) % APP_PLOT_SAMPLES;
  if (p->count < APP_PLOT_SAMPLES) p->count++;
}

static mss_result step_frame(app* a) {
  mss_result r;
  int32_t used = 0;
  if (!app_auto_substeps(a)) {
    r = mss_world_step_frame(a->world, APP_FRAME_DT, &used);
    if (r == MSS_OK) a->substeps_used = used;
    a->auto_capped = 0;
    return r;
  }
  /* the viewer's own cap: a frame must still draw at 60 Hz */
  r = mss_world_step_auto(a->world, APP_FRAME_DT, MSS_AUTO_SAFETY_DEFAULT, APP_AUTO_MAX_SUBSTEPS, &used);
  a->auto_capped = r == MSS_ERR_SUBSTEP_CAP;
  if (r == MSS_ERR_SUBSTEP_CAP) {
    /* no count within the cap is stable (e.g. undamped Euler): step at the
     * cap anyway so the scene keeps moving, and let the HUD warn */
    used = APP_AUTO_MAX_SUBSTEPS;
    r = mss_world_step(a->world, APP_FRAME_DT, used);
  }
  if (r == MSS_OK) a->substeps_used = used;
  return r;
}

void app_frame(app* a) {
  mss_result r;
  double t0;
  ++a->frame;
  if (a->paused && !a->step_once) return;
  a->step_once = 0;
  t0 = now_ms();
  r = step_frame(a);
  a->step_ms = now_ms() - t0;
  if (r != MSS_OK && r != a->last_status) {
    app_message(a, "step: %s", mss_world_last_error(a->world));
  } else if (r == MSS_OK && a->last_status == MSS_ERR_UNSTABLE) {
    app_message(a, "stable again");
  }
  a->last_status = r;
  if (r == MSS_OK) ++a->sim_frames;
  plot_sample(a);
}

/* ---- commands ------------------------------------------------------------ */

/* A drag is on: the world holds its temporary particle and spring. */
static int dragging(const app* a) { return mss_world_drag_target(a->world) >= 0; }

/* A drag holds a temporary particle and spring; commands that edit the scene
 * end it first, as releasing the button would. */
static void end_drag_if_any(app* a) {
  if (dragging(a)) mss_world_end_drag(a->world);
  /* an obstacle's move or a drawing: as if released where it is */
  app_commit_obstacle(a);
  a->obstacle_moving = 0;
  a->drawing = 0;
}

void app_set_mode(app* a, app_mode mode) {
  end_drag_if_any(a);
  a->mode = mode;
  clear_selection(a);
  a->obstacle_selected = -1;
  app_message(a, "mode %s", app_mode_name(mode));
}

/* What a settings edit changed, as "name value" for each row that differs. */
static void describe_change(app* a, const mss_world_def* before, const mss_world_def* after) {
  char text[APP_MESSAGE_LEN] = "";
  size_t used = 0;
  int32_t i, n = mss_setting_count();
  for (i = 0; i < n; ++i) {
    const mss_setting_info* s = mss_setting_at(i);
    double x[4], y[4];
    int k, differs = 0;
    mss_def_get_setting(before, i, x);
    mss_def_get_setting(after, i, y);
    for (k = 0; k < s->count; ++k) differs |= x[k] != y[k];
    if (!differs || used + 2 >= sizeof text) continue;
    used += (size_t)snprintf(text + used, sizeof text - used, "%s%s", used ? ", " : "", s->name);
    for (k = 0; k < s->count && used + 2 < sizeof text; ++k) {
      if (s->names) {
        used += (size_t)snprintf(text + used, sizeof text - used, " %s", mss_setting_value_name(s, (int32_t)y[k]));
      } else {
        used += (size_t)snprintf(text + used, sizeof text - used, " %.4g", y[k]);
      }
    }
  }
  app_message(a, "%s", used ? text : "no change");
}

/* One recorded edit of the settings, reported. */
void app_edit_def(app* a, const mss_world_def* d) {
  const mss_world_def before = app_def(a);
  app_commit_preview(a);
  a->last_edit = mss_world_set_def(a->world, d);
  if (a->last_edit == MSS_OK) {
    describe_change(a, &before, d);
  } else {
    app_message(a, "settings: %s", mss_world_last_error(a->world));
  }
}


void app_preview_def(app* a, const mss_world_def* d) {
  if (!a->preview_open) {
    a->preview_before = app_def(a);
    a->preview_open = 1;
  }
  a->last_edit = unrecorded_def(a, d);
  if (a->last_edit != MSS_OK) app_message(a, "settings: %s", mss_world_last_error(a->world));
}

void app_commit_preview(app* a) {
  mss_world_def now;
  if (!a->preview_open) return;
  a->preview_open = 0;
  now = app_def(a);
  /* the edit's snapshot is the scene before the drag, its value the last one */
  unrecorded_def(a, &a->preview_before);
  a->last_edit = mss_world_set_def(a->world, &now);
  if (a->last_edit == MSS_OK) describe_change(a, &a->preview_before, &now);
}

void app_toggle_point_damping(app* a) {
  mss_world_def d = app_def(a);
  d.point_damping = d.point_damping != 0.0 ? 0.0 : a->point_damping_on;
  app_edit_def(a, &d);
}

void app_toggle_spring_damping(app* a) {
  mss_world_def d = app_def(a);
  d.spring_damping = d.spring_damping != 0.0 ? 0.0 : a->spring_damping_on;
  app_edit_def(a, &d);
}

void app_change_stiffness(app* a, int delta_tenths) {
  mss_world_def d = app_def(a);
  const double before = d.stiffness;
  d.stiffness = clamp_k_tenths(lround(before * 10.0) + delta_tenths) / 10.0;
  app_edit_def(a, &d);
  if (a->last_edit == MSS_OK && !app_stiffness_in_key_range(before)) {
    /* a scene opened with K outside the keys' range comes into it */
    app_message(a, "K = %.1f N (was %.3g, outside the keys' range %g-%g)", d.stiffness, before,
                APP_K_MIN_TENTHS / 10.0, APP_K_MAX_TENTHS / 10.0);
  } else if (a->last_edit == MSS_OK) {
    app_message(a, "K = %.1f N", d.stiffness);
  }
}

void app_scale_stiffness(app* a, double factor) {
  mss_world_def d = app_def(a);
  const double k = d.stiffness * factor;
  d.stiffness = k < APP_K_SLIDER_MIN ? APP_K_SLIDER_MIN : k > APP_K_SLIDER_MAX ? APP_K_SLIDER_MAX : k;
  app_edit_def(a, &d);
  if (a->last_edit == MSS_OK) app_message(a, "K = %.4g N (Shift+Up / Shift+Down: x2 / /2, %g-%g)", d.stiffness,
                                          APP_K_SLIDER_MIN, APP_K_SLIDER_MAX);
}

void app_set_substeps(app* a, int n) {
  mss_world_def d = app_def(a);
  if (n < 1 || n > APP_AUTO_MAX_SUBSTEPS) return;
  d.substeps = n;
  d.auto_substeps = false;
  app_edit_def(a, &d);
  if (a->last_edit == MSS_OK) {
    a->substeps_used = n;
    app_message(a, "%d sub-step%s per frame, h = %.4g s", n, n == 1 ? "" : "s", substep_h(n));
  }
}

void app_toggle_auto_substeps(app* a) {
  mss_world_def d = app_def(a);
  d.auto_substeps = !d.auto_substeps;
  app_edit_def(a, &d);
  if (a->last_edit == MSS_OK) app_message(a, "automatic sub-steps %s", d.auto_substeps ? "on" : "off");
}

void app_set_integrator(app* a, mss_integrator integrator) {
  mss_world_def d = app_def(a);
  d.integrator = integrator;
  app_edit_def(a, &d);
  app_message(a, "integrator %s", mss_integrator_name(app_def(a).integrator));
}

void app_cycle_integrator(app* a) {
  app_set_integrator(a, (mss_integrator)((app_def(a).integrator + 1) % MSS_INTEGRATOR_COUNT_));
}

void app_toggle_gravity(app* a) {
  mss_world_def d = app_def(a);
  const int on = d.gravity[0] != 0.0 || d.gravity[1] != 0.0;
  d.gravity[0] = on ? 0.0 : a->gravity_on[0];
  d.gravity[1] = on ? 0.0 : a->gravity_on[1];
  app_edit_def(a, &d);
  if (a->last_edit == MSS_OK) app_message(a, "gravity %s", on ? "off" : "on");
}

void app_initialize(app* a) {
  end_drag_if_any(a);
  app_commit_preview(a);
  /* the initial scene brings its settings back (K, sub-steps, integrator ...) */
  a->last_edit = mss_world_restore_initial(a->world);
  reset_controls(a);
  switches_from_world(a);
  /* one edit for I: the walls of this window come with it */
  unrecorded_walls(a);
  a->view = view_make(a->view.width, a->view.height);
  a->view.panel = a->show_panel;
  a->sim_frames = 0;
  a->substeps_used = app_substeps_set(a);
  app_message(a, "initialized: the initial scene, its settings, create mode, the view");
}

void app_remove_nails(app* a) {
  a->last_edit = mss_world_remove_all_nails(a->world);
  app_message(a, "all nails removed");
}

void app_backup(app* a) {
  end_drag_if_any(a);
  a->last_edit = mss_world_backup(a->world);
  app_message(a, a->last_edit == MSS_OK ? "backup taken (positions and velocities)" : "backup: %s",
              mss_world_last_error(a->world));
}

void app_undo(app* a) {
  end_drag_if_any(a);
  a->last_edit = mss_world_restore_backup(a->world);
  if (a->last_edit == MSS_OK) {
    /* the restored state is the one we backed up, which stepped fine */
    forget_unstable(a);
    app_message(a, "undo: positions and velocities restored");
  } else {
    app_message(a, "undo: %s", mss_world_last_error(a->world));
  }
}

void app_toggle_pause(app* a) {
  a->paused = !a->paused;
  app_message(a, a->paused ? "paused (. steps one frame)" : "running");
}

void app_single_step(app* a) {
  a->paused = 1;
  a->step_once = 1;
}

void app_toggle_help(app* a) { a->show_help = !a->show_help; }

void app_toggle_panel(app* a) {
  a->show_panel = !a->show_panel;
  a->view.panel = a->show_panel;
  /* the scene's room changed: its walls follow, as after a resize */
  a->last_edit = unrecorded_walls(a);
  app_message(a, "panel %s", a->show_panel ? "shown (F1 hides it)" : "hidden (F1 shows it)");
}

void app_reset_view(app* a) {
  a->view.zoom = 1.0;
  a->view.cx = a->view.cy = 0.0;
  app_message(a, "view: zoom 1");
}

void app_zoom(app* a, double sx, double sy, double factor) {
  view_zoom_at(&a->view, sx, sy, factor);
  app_message(a, "view: zoom %.3g", a->view.zoom);
}

void app_zoom_centre(app* a, double factor) {
  const view_rect b = view_box(&a->view);
  app_zoom(a, b.x + 0.5 * b.w, b.y + 0.5 * b.h, factor);
}

void app_pan(app* a, double dx_px, double dy_px) { view_pan(&a->view, dx_px, dy_px); }

/* ---- scene files and the edit history ------------------------------------- */

static void set_scene_path(app* a, const char* path) {
  if (path && path != a->scene_path) snprintf(a->scene_path, sizeof a->scene_path, "%s", path);
}

/* Why a save or an open failed: libmss's words about the file, else the code's. */
static const char* file_error(const char* err, mss_result r) { return err[0] ? err : mss_result_string(r); }

int app_join_path(const char* dir, const char* name, char* buf, size_t size) {
  int used;
  if (name[0] == '/' || !dir || !dir[0]) {
    used = snprintf(buf, size, "%s", name);
  } else {
    const size_t n = strlen(dir);
    used = snprintf(buf, size, "%s%s%s", dir, dir[n - 1] == '/' ? "" : "/", name);
  }
  return used >= 0 && (size_t)used < size ? 0 : -1;
}

static int file_exists(const char* path) {
  struct stat st;
  return stat(path, &st) == 0;
}

void app_save(app* a, const char* path) {
  char err[APP_MESSAGE_LEN];
  set_scene_path(a, path);
  a->last_edit = mss_world_save(a->world, a->scene_path, err, sizeof err);
  if (a->last_edit == MSS_OK) {
    a->scene_file_given = 1;
    app_message(a, "saved %s", a->scene_path);
  } else {
    app_message(a, "save failed: %s", file_error(err, a->last_edit));
  }
}

int app_open(app* a, const char* path) {
  char err[APP_MESSAGE_LEN];
  end_drag_if_any(a);
  set_scene_path(a, path);
  a->last_edit = mss_world_load_into(a->world, a->scene_path, err, sizeof err);
  if (a->last_edit != MSS_OK) {
    /* the scene on screen is untouched */
    app_message(a, "open failed: %s", file_error(err, a->last_edit));
    return -1;
  }
  /* the walls follow the window, as always; the opened scene is what I brings back */
  unrecorded_walls(a);
  mss_world_mark_initial(a->world);
  switches_from_world(a);
  {
    /* the dump and the panel name the file now, not the scene it replaced */
    const char* base = strrchr(a->scene_path, '/');
    set_scene_label(a, base ? base + 1 : a->scene_path);
  }
  a->substeps_used = app_substeps_set(a);
  a->sim_frames = 0;
  a->scene_file_given = 1;
  app_message(a, "opened %s: %d particles, %d springs (Ctrl+Z undoes the open)", a->scene_path,
              (int)mss_world_particle_count(a->world), (int)mss_world_spring_count(a->world));
  return 0;
}

void app_save_key(app* a) {
  if (a->scene_file_given) {
    app_save(a, NULL);
    return;
  }
  if (!a->show_panel) app_toggle_panel(a); /* the name field is the panel's */
  if (!a->save_prompt) snprintf(a->save_name, sizeof a->save_name, "%s", APP_DEFAULT_SCENE_FILE);
  a->save_prompt = 1;
  a->save_focus = 1;
  a->save_confirm = 0;
  app_message(a, "save as: type a name in the panel, Enter saves, Esc cancels");
}

void app_save_as(app* a, const char* name) {
  char path[APP_PATH_LEN];
  if (!name[0]) {
    app_message(a, "save as: type a file name first (Esc cancels)");
    return;
  }
  if (app_join_path(a->out_dir, name, path, sizeof path) != 0) {
    app_message(a, "save as: the name is too long");
    return;
  }
  if (file_exists(path) && !(a->save_confirm && strcmp(name, a->save_name) == 0)) {
    snprintf(a->save_name, sizeof a->save_name, "%s", name);
    a->save_confirm = 1;
    a->save_focus = 1;
    app_message(a, "save as: %s exists: Enter again replaces it, Esc cancels", path);
    return;
  }
  app_save(a, path);
  if (a->last_edit == MSS_OK) {
    a->save_prompt = a->save_confirm = 0;
  } else {
    a->save_focus = 1; /* the field stays, with the reason in the message */
  }
}

void app_cancel_save(app* a) {
  a->save_prompt = a->save_confirm = a->save_focus = 0;
  app_message(a, "save cancelled: nothing written");
}

/* A built-in scene as one edit: built in a world of its own, then its text
 * loaded into this one (the window's walls, as every scene gets). */
static int open_builtin(app* a, scene_kind kind) {
  mss_world_def def = mss_default_world_def();
  mss_world* built = NULL;
  char err[APP_MESSAGE_LEN] = "";
  char* text = NULL;
  size_t len = 0;
  mss_result r;
  end_drag_if_any(a);
  scene_settings(kind, &def);
  def.walls = view_walls(&a->view);
  def.has_walls = 1;
  r = mss_world_create(&def, &built);
  if (r == MSS_OK) r = scene_build(kind, built);
  if (r == MSS_OK) {
    r = mss_world_save_text(built, NULL, 0, &len); /* the length: FULL, as buf is too small */
    if (r == MSS_ERR_FULL) r = MSS_OK;
  }
  if (r == MSS_OK && !(text = (char*)malloc(len + 1))) r = MSS_ERR_NO_MEMORY;
  if (r == MSS_OK) r = mss_world_save_text(built, text, len + 1, &len);
  if (r == MSS_OK) r = mss_world_load_text_into(a->world, text, len, err, sizeof err);
  free(text);
  mss_world_destroy(built);
  a->last_edit = r;
  if (r != MSS_OK) {
    if (r == MSS_ERR_FULL) {
      app_message(a, "scene %s does not fit this world's capacities (start with --scene %s): %s", scene_name(kind),
                  scene_name(kind), file_error(err, r));
    } else {
      app_message(a, "scene %s: %s", scene_name(kind), file_error(err, r));
    }
    return -1;
  }
  unrecorded_walls(a);
  mss_world_mark_initial(a->world);
  switches_from_world(a);
  a->scene = kind;
  set_scene_label(a, scene_name(kind));
  a->substeps_used = app_substeps_set(a);
  a->sim_frames = 0;
  a->scene_file_given = 0; /* Ctrl+S asks for a name again */
  app_message(a, "scene %s: %d particles, %d springs (Ctrl+Z undoes it)", scene_name(kind),
              (int)mss_world_particle_count(a->world), (int)mss_world_spring_count(a->world));
  return 0;
}

int app_open_entry(app* a, int k) {
  char path[APP_PATH_LEN];
  int rc;
  if (k < 0 || k >= browser_entries(&a->scenes)) return -1;
  if (k < SCENE_COUNT_) {
    rc = open_builtin(a, (scene_kind)k);
  } else {
    rc = app_join_path(a->scenes.dir, browser_label(&a->scenes, k), path, sizeof path) == 0 ? app_open(a, path) : -1;
  }
  if (rc == 0) a->scenes.selected = k;
  return rc;
}

void app_open_key(app* a) {
  if (a->scenes.selected >= 0) {
    app_open_entry(a, a->scenes.selected);
  } else {
    app_open(a, NULL);
  }
}

int app_screenshot_name(const app* a, char* buf, size_t size) {
  int n;
  for (n = 1; n <= APP_SCREENSHOT_MAX; ++n) {
    char name[32];
    snprintf(name, sizeof name, APP_SCREENSHOT_FORMAT, n);
    if (app_join_path(a->out_dir, name, buf, size) != 0) return -1;
    if (!file_exists(buf)) return 0;
  }
  return -1;
}

void app_request_screenshot(app* a) { a->screenshot_request++; }

void app_set_auto_attach(app* a, int on, double radius) {
  a->auto_attach = on != 0;
  if (radius > 0.0) a->link_radius = radius < APP_LINK_RADIUS_MAX ? radius : APP_LINK_RADIUS_MAX;
  app_message(a, "auto-attach %s (radius %.3g m)", a->auto_attach ? "on" : "off", a->link_radius);
}

static void travel(app* a, int undo) {
  const char* what = undo ? "undo edit" : "redo edit";
  mss_history_info h;
  end_drag_if_any(a);
  a->last_edit = undo ? mss_world_undo_edit(a->world) : mss_world_redo_edit(a->world);
  if (a->last_edit == MSS_OK) {
    /* a step recorded under another window size brings back its walls */
    unrecorded_walls(a);
    switches_from_world(a);
  }
  mss_world_history_info(a->world, &h);
  if (a->last_edit == MSS_OK) {
    app_message(a, "%s: %d more to undo, %d to redo", what, (int)h.undo_levels, (int)h.redo_levels);
  } else {
    app_message(a, "%s: %s", what, mss_world_last_error(a->world));
  }
}

void app_undo_edit(app* a) { travel(a, 1); }
void app_redo_edit(app* a) { travel(a, 0); }

/* ---- mouse --------------------------------------------------------------- */

/* The particle a click at (x, y) picks, or -1 after saying, for the command
 * `what`, that there is none. */
static int32_t pick(app* a, const char* what, double x, double y) {
  int32_t i = -1;
  if (mss_world_pick(a->world, x, y, MSS_PICK_RADIUS_DEFAULT, &i) != MSS_OK) i = -1;
  if (i < 0) {
    /* nothing was tried: the last edit's status is not this click's */
    a->last_edit = MSS_OK;
    app_message(a, "%s: no particle within %.2f m", what, MSS_PICK_RADIUS_DEFAULT);
  }
  return i;
}

static void attach_click(app* a, double x, double y) {
  int32_t i = pick(a, "attach", x, y);
  mss_spring_def s;
  if (i < 0) return;
  if (a->selection_done) clear_selection(a);
  if (a->selection_count == 0) {
    a->selection[0] = i;
    a->selection_count = 1;
    app_message(a, "attach: particle %d selected, pick a second one", (int)i);
    return;
  }
  if (i == a->selection[0]) {
    /* the specification: the second pick must differ from the first */
    a->last_edit = MSS_ERR_SELF_SPRING;
    app_message(a, "attach: same particle twice, no spring; pick a different one");
    return;
  }
  s = mss_default_spring_def();
  s.a = a->selection[0];
  s.b = i;
  a->selection[1] = i;
  a->selection_count = 2;
  a->selection_done = 1;
  a->last_edit = mss_world_add_spring(a->world, &s, NULL);
  if (a->last_edit == MSS_OK) {
    app_message(a, "attach: spring %d-%d", (int)s.a, (int)s.b);
  } else {
    app_message(a, "attach: %s", mss_world_last_error(a->world));
  }
}

/* The particle nearest (x, y) within the pick radius, or -1; *on_disc: the
 * cursor is on its disc (within APP_DELETE_SPRING_PX of it). */
static int32_t nearest_particle(const app* a, double x, double y, int* on_disc) {
  const double px = 1.0 / view_scale(&a->view); /* metres per pixel */
  const double* p = mss_world_positions_const(a->world);
  const double* radius = mss_world_radii_const(a->world);
  int32_t i = -1;
  *on_disc = 0;
  if (mss_world_pick(a->world, x, y, MSS_PICK_RADIUS_DEFAULT, &i) != MSS_OK || i < 0) return -1;
  *on_disc = hypot(p[2 * i] - x, p[2 * i + 1] - y) <= radius[i] + APP_DELETE_SPRING_PX * px;
  return i;
}

/* The obstacle within APP_OBSTACLE_PICK_PX of (x, y) (inside one counts), or -1. */
static int32_t obstacle_at(const app* a, double x, double y) {
  int32_t i = -1;
  if (mss_world_obstacle_count(a->world) == 0) return -1;
  if (mss_world_pick_obstacle(a->world, x, y, APP_OBSTACLE_PICK_PX / view_scale(&a->view), &i) != MSS_OK) return -1;
  return i;
}

/* The spring within APP_DELETE_SPRING_PX of (x, y), or -1. */
static int32_t spring_at(const app* a, double x, double y) {
  int32_t j = -1;
  if (mss_world_pick_spring(a->world, x, y, APP_DELETE_SPRING_PX / view_scale(&a->view), &j) != MSS_OK) return -1;
  return j;
}

int32_t app_hovered_obstacle(const app* a) {
  double x, y;
  int on_disc = 0;
  if (a->obstacle_moving) return a->obstacle_selected;
  if ((a->mode != MODE_DRAG && a->mode != MODE_DELETE) || mss_world_obstacle_count(a->world) == 0) return -1;
  view_screen_to_world(&a->view, (double)a->pointer_x, (double)a->pointer_y, &x, &y);
  /* what a click there would take first: a particle's disc (and, deleting, a spring) */
  if (nearest_particle(a, x, y, &on_disc) >= 0 && on_disc) return -1;
  if (a->mode == MODE_DELETE && spring_at(a, x, y) >= 0) return -1;
  return obstacle_at(a, x, y);
}

/* Delete: the particle under the cursor, else the spring within
 * APP_DELETE_SPRING_PX of it, else the obstacle within APP_OBSTACLE_PICK_PX,
 * else the particle within the pick radius. */
static void delete_click(app* a, double x, double y) {
  int on_disc = 0;
  int32_t i = nearest_particle(a, x, y, &on_disc), j = -1, o = -1;
  if (!(i >= 0 && on_disc)) j = spring_at(a, x, y);
  if (!(i >= 0 && on_disc) && j < 0) o = obstacle_at(a, x, y);
  if (o >= 0) {
    app_delete_obstacle(a, o);
  } else if (j >= 0) {
    const int32_t* ends = mss_world_spring_ends(a->world);
    const int32_t ea = ends[2 * j], eb = ends[2 * j + 1];
    a->last_edit = mss_world_remove_spring(a->world, j, NULL, 0);
    if (a->last_edit == MSS_OK) {
      app_message(a, "delete: spring %d (%d-%d); springs above it moved down one", (int)j, (int)ea, (int)eb);
    } else {
      app_message(a, "delete: %s", mss_world_last_error(a->world));
    }
  } else if (i >= 0) {
    const int32_t before = mss_world_spring_count(a->world);
    a->last_edit = mss_world_remove_particle(a->world, i, NULL, 0, NULL, 0);
    if (a->last_edit == MSS_OK) {
      app_message(a, "delete: particle %d and its %d spring(s); particles above it moved down one", (int)i,
                  (int)(before - mss_world_spring_count(a->world)));
    } else {
      app_message(a, "delete: %s", mss_world_last_error(a->world));
    }
  } else {
    a->last_edit = MSS_OK; /* nothing was tried */
    app_message(a, "delete: no particle within %.2f m and no spring under the cursor", MSS_PICK_RADIUS_DEFAULT);
  }
  clear_selection(a);
}

void app_mouse_press(app* a, double x, double y) {
  int32_t i;
  a->mouse_down = 1;
  /* a click of the particle modes lets the selected obstacle go (the panel
   * shows the new particles' tools again) */
  if (a->mode == MODE_CREATE || a->mode == MODE_ATTACH || a->mode == MODE_NAIL) a->obstacle_selected = -1;
  switch (a->mode) {
    case MODE_CREATE: {
      mss_particle_def p = mss_default_particle_def();
      p.x = x;
      p.y = y;
      p.mass = a->new_mass;
      p.radius = a->new_radius;
      if (a->auto_attach) {
        int32_t links = 0;
        a->last_edit = mss_world_add_linked_particle(a->world, &p, a->link_radius, &i, &links);
        if (a->last_edit == MSS_OK) {
          app_message(a, "create: particle %d at (%.3f, %.3f) with %d spring%s (one edit)", (int)i, x, y, (int)links,
                      links == 1 ? "" : "s");
        }
      } else {
        a->last_edit = mss_world_add_particle(a->world, &p, &i);
      }
      if (a->last_edit == MSS_OK) {
        if (!a->auto_attach) app_message(a, "create: particle %d at (%.3f, %.3f)", (int)i, x, y);
      } else {
        app_message(a, "create: %s", mss_world_last_error(a->world));
      }
      break;
    }
    case MODE_ATTACH: attach_click(a, x, y); break;
    case MODE_DELETE: delete_click(a, x, y); break;
    case MODE_NAIL:
      i = pick(a, "nail", x, y);
      if (i < 0) break;
      a->last_edit = mss_world_toggle_nail(a->world, i);
      app_message(a, "nail: particle %d %s", (int)i, mss_world_nailed(a->world)[i] ? "nailed" : "free");
      break;
    case MODE_DRAG: {
      int on_disc = 0;
      int32_t o;
      end_drag_if_any(a);
      i = nearest_particle(a, x, y, &on_disc);
      o = i >= 0 && on_disc ? -1 : obstacle_at(a, x, y);
      if (o >= 0) {
        /* an obstacle: moved with the pointer, one edit at the release */
        const double* g = mss_world_obstacle_geometry(a->world) + (size_t)o * MSS_OBSTACLE_GEOMETRY;
        a->obstacle_selected = o;
        a->obstacle_moving = 1;
        a->obstacle_grab[0] = x;
        a->obstacle_grab[1] = y;
        a->obstacle_edit_open = 1;
        a->obstacle_edit_index = o;
        memcpy(a->obstacle_before, g, sizeof a->obstacle_before);
        a->last_edit = MSS_OK;
        app_message(a, "drag: obstacle %d (%s)", (int)o,
                    app_obstacle_kind_name(mss_world_obstacle_kinds(a->world)[o]));
        break;
      }
      a->obstacle_selected = -1;
      i = pick(a, "drag", x, y);
      if (i < 0) break;
      a->last_edit = mss_world_begin_drag(a->world, i, x, y);
      app_message(a, "drag: particle %d", (int)i);
      break;
    }
    case MODE_OBSTACLE:
      end_drag_if_any(a);
      a->drawing = 1;
      a->draw_from[0] = a->draw_to[0] = x;
      a->draw_from[1] = a->draw_to[1] = y;
      a->last_edit = MSS_OK;
      app_message(a, "obstacle: drag to draw the %s", app_obstacle_kind_name(a->new_shape));
      break;
    default: break;
  }
}

/* The moved obstacle's geometry with the pointer at (x, y). */
static void move_obstacle_to(app* a, double x, double y) {
  double g[MSS_OBSTACLE_GEOMETRY];
  const double dx = x - a->obstacle_grab[0], dy = y - a->obstacle_grab[1];
  memcpy(g, a->obstacle_before, sizeof g);
  g[0] += dx;
  g[1] += dy;
  if (mss_world_obstacle_kinds(a->world)[a->obstacle_selected] == MSS_OBSTACLE_SEGMENT) {
    g[2] += dx;
    g[3] += dy;
  }
  app_preview_obstacle(a, a->obstacle_selected, g);
}

void app_mouse_move(app* a, double x, double y) {
  if (a->mode == MODE_DRAG && dragging(a)) {
    a->last_edit = mss_world_drag_to(a->world, x, y);
  }
  if (a->mode == MODE_DRAG && a->obstacle_moving) move_obstacle_to(a, x, y);
  if (a->mode == MODE_OBSTACLE && a->drawing) {
    a->draw_to[0] = x;
    a->draw_to[1] = y;
  }
}

void app_mouse_release(app* a, double x, double y) {
  a->mouse_down = 0;
  if (a->mode == MODE_DRAG && a->obstacle_moving) {
    move_obstacle_to(a, x, y);
    a->obstacle_moving = 0;
    app_commit_obstacle(a);
  }
  if (a->mode == MODE_OBSTACLE && a->drawing) {
    mss_obstacle_kind kind;
    double g[MSS_OBSTACLE_GEOMETRY];
    a->draw_to[0] = x;
    a->draw_to[1] = y;
    if (app_drawn_obstacle(a, &kind, g)) {
      a->drawing = 0;
      app_add_obstacle(a, kind, g);
    } else {
      a->drawing = 0;
      a->last_edit = MSS_OK; /* nothing was tried */
      app_message(a, "obstacle: too small, nothing drawn (drag at least %d px)", APP_OBSTACLE_MIN_PX);
    }
  }
  if (a->mode == MODE_DRAG && dragging(a)) {
    mss_world_drag_to(a->world, x, y);
    /* back to ready: the temporary particle, its nail and spring go away */
    a->last_edit = mss_world_end_drag(a->world);
    app_message(a, "drag: released (ready for another drag)");
  }
}

void app_resize(app* a, int width, int height) {
  mss_walls walls;
  if (width < VIEW_MIN_PX) width = VIEW_MIN_PX;
  if (height < VIEW_MIN_PX) height = VIEW_MIN_PX;
  a->view.width = width;
  a->view.height = height;
  /* the window's doing, not an edit of the user's */
  a->last_edit = unrecorded_walls(a);
  walls = view_walls(&a->view);
  app_message(a, "window %dx%d: walls x in [%.3f, %.3f]", width, height, walls.xmin, walls.xmax);
}

/* ---- contacts and obstacles ---------------------------------------------- */

static const char* const obstacle_kind_names[MSS_OBSTACLE_KIND_COUNT_] = {"segment", "circle", "box"};
const char* app_obstacle_kind_name(int kind) {
  return (kind >= 0 && kind < MSS_OBSTACLE_KIND_COUNT_) ? obstacle_kind_names[kind] : "?";
}

void app_set_collisions(app* a, int on) {
  mss_world_def d = app_def(a);
  d.collisions = on ? true : false;
  app_edit_def(a, &d);
  if (a->last_edit == MSS_OK)
    app_message(a, "collisions %s (particle pairs; obstacles always collide)", on ? "on" : "off");
}

void app_toggle_collisions(app* a) { app_set_collisions(a, !app_def(a).collisions); }

void app_set_obstacle_shape(app* a, mss_obstacle_kind kind) {
  if (kind < 0 || kind >= MSS_OBSTACLE_KIND_COUNT_) return;
  a->new_shape = kind;
  a->drawing = 0;
  app_message(a, "obstacle mode: drag to draw a %s (%s)", app_obstacle_kind_name(kind),
              kind == MSS_OBSTACLE_SEGMENT ? "end to end" : kind == MSS_OBSTACLE_CIRCLE ? "centre to rim" : "corner to corner");
}

void app_obstacle_mode(app* a) {
  if (a->mode == MODE_OBSTACLE) {
    app_set_obstacle_shape(a, (mss_obstacle_kind)((a->new_shape + 1) % MSS_OBSTACLE_KIND_COUNT_));
  } else {
    app_set_mode(a, MODE_OBSTACLE);
    app_set_obstacle_shape(a, a->new_shape);
  }
}

void app_add_obstacle(app* a, mss_obstacle_kind kind, const double* g) {
  int32_t i = -1;
  end_drag_if_any(a);
  a->last_edit = mss_world_add_obstacle(a->world, kind, g, &i);
  if (a->last_edit != MSS_OK) {
    app_message(a, "obstacle: %s", mss_world_last_error(a->world));
    return;
  }
  a->obstacle_selected = i;
  if (kind == MSS_OBSTACLE_SEGMENT) {
    app_message(a, "obstacle %d: segment (%.3f, %.3f)-(%.3f, %.3f), radius %.3g m", (int)i, g[0], g[1], g[2], g[3],
                g[4]);
  } else if (kind == MSS_OBSTACLE_CIRCLE) {
    app_message(a, "obstacle %d: circle at (%.3f, %.3f), radius %.3g m", (int)i, g[0], g[1], g[2]);
  } else {
    app_message(a, "obstacle %d: box at (%.3f, %.3f), %.3g x %.3g m, angle %.3g rad", (int)i, g[0], g[1], 2.0 * g[2],
                2.0 * g[3], g[4]);
  }
}

void app_delete_obstacle(app* a, int32_t i) {
  end_drag_if_any(a);
  a->last_edit = mss_world_remove_obstacle(a->world, i);
  if (a->last_edit != MSS_OK) {
    app_message(a, "delete obstacle: %s", mss_world_last_error(a->world));
    return;
  }
  if (a->obstacle_selected == i) {
    a->obstacle_selected = -1;
  } else if (a->obstacle_selected > i) {
    --a->obstacle_selected;
  }
  app_message(a, "delete: obstacle %d; obstacles above it moved down one", (int)i);
}

/* The viewer's change of obstacle i while a gesture lasts: not an edit. */
static mss_result unrecorded_obstacle(app* a, int32_t i, const double* g) {
  mss_result r;
  mss_world_set_history_recording(a->world, false);
  r = mss_world_set_obstacle(a->world, i, (mss_obstacle_kind)mss_world_obstacle_kinds(a->world)[i], g);
  mss_world_set_history_recording(a->world, true);
  return r;
}

void app_preview_obstacle(app* a, int32_t i, const double* g) {
  if (a->obstacle_edit_open && a->obstacle_edit_index != i) app_commit_obstacle(a);
  if (i < 0 || i >= mss_world_obstacle_count(a->world)) {
    a->last_edit = MSS_ERR_BAD_INDEX;
    app_message(a, "obstacle %d: no such obstacle", (int)i);
    return;
  }
  if (!a->obstacle_edit_open) {
    memcpy(a->obstacle_before, mss_world_obstacle_geometry(a->world) + (size_t)i * MSS_OBSTACLE_GEOMETRY,
           sizeof a->obstacle_before);
    a->obstacle_edit_open = 1;
    a->obstacle_edit_index = i;
  }
  a->last_edit = unrecorded_obstacle(a, i, g);
  if (a->last_edit != MSS_OK) app_message(a, "obstacle: %s", mss_world_last_error(a->world));
}

void app_commit_obstacle(app* a) {
  const int32_t i = a->obstacle_edit_index;
  double now[MSS_OBSTACLE_GEOMETRY];
  int k, differs = 0;
  if (!a->obstacle_edit_open) return;
  a->obstacle_edit_open = 0;
  if (i < 0 || i >= mss_world_obstacle_count(a->world)) return;
  memcpy(now, mss_world_obstacle_geometry(a->world) + (size_t)i * MSS_OBSTACLE_GEOMETRY, sizeof now);
  for (k = 0; k < MSS_OBSTACLE_GEOMETRY; ++k) differs |= now[k] != a->obstacle_before[k];
  if (!differs) return;
  /* the edit's snapshot is the scene before the gesture, its value the last one */
  unrecorded_obstacle(a, i, a->obstacle_before);
  a->last_edit = mss_world_set_obstacle(a->world, i, (mss_obstacle_kind)mss_world_obstacle_kinds(a->world)[i], now);
  if (a->last_edit == MSS_OK) {
    app_message(a, "obstacle %d (%s): now at (%.3f, %.3f)", (int)i,
                app_obstacle_kind_name(mss_world_obstacle_kinds(a->world)[i]), now[0], now[1]);
  } else {
    app_message(a, "obstacle: %s", mss_world_last_error(a->world));
  }
}

/* What a drag from p to q draws: a segment end to end (radius 0, a line), a
 * circle centre to rim, an axis-aligned box corner to corner; 0 when it is
 * shorter than APP_OBSTACLE_MIN_PX (a box: on either side). */
static int drawn_geometry(const app* a, mss_obstacle_kind kind, const double* p, const double* q, double* g) {
  const double least = APP_OBSTACLE_MIN_PX / view_scale(&a->view);
  const double dx = q[0] - p[0], dy = q[1] - p[1];
  int k;
  for (k = 0; k < MSS_OBSTACLE_GEOMETRY; ++k) g[k] = 0.0;
  if (kind == MSS_OBSTACLE_BOX) {
    if (fabs(dx) < least || fabs(dy) < least) return 0;
    g[0] = 0.5 * (p[0] + q[0]);
    g[1] = 0.5 * (p[1] + q[1]);
    g[2] = 0.5 * fabs(dx);
    g[3] = 0.5 * fabs(dy);
    return 1;
  }
  if (hypot(dx, dy) < least) return 0;
  g[0] = p[0];
  g[1] = p[1];
  if (kind == MSS_OBSTACLE_CIRCLE) {
    g[2] = hypot(dx, dy);
  } else {
    g[2] = q[0];
    g[3] = q[1];
  }
  return 1;
}

int app_drawn_obstacle(const app* a, mss_obstacle_kind* kind, double* g) {
  if (!a->drawing || a->mode != MODE_OBSTACLE) return 0;
  *kind = a->new_shape;
  return drawn_geometry(a, a->new_shape, a->draw_from, a->draw_to, g);
}

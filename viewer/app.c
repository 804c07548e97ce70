/* app: viewer state and commands (see app.h). */
#include "app.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char* const mode_names[MODE_COUNT_] = {"CREATE", "ATTACH", "NAIL", "DRAG"};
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

double app_stiffness(const app* a) { return (double)a->k_tenths / 10.0; }

double app_world_stiffness(const app* a) {
  mss_world_def d;
  return mss_world_get_def(a->world, &d) == MSS_OK ? d.stiffness : app_stiffness(a);
}

int app_stiffness_in_key_range(double k) {
  return k >= APP_K_MIN_TENTHS / 10.0 && k <= APP_K_MAX_TENTHS / 10.0;
}

/* The nearest K the keys can reach, in tenths. */
static int clamp_k_tenths(long t) {
  return (int)(t < APP_K_MIN_TENTHS ? APP_K_MIN_TENTHS : t > APP_K_MAX_TENTHS ? APP_K_MAX_TENTHS : t);
}

/* The world's walls are the window's box (view_walls). */
static mss_result walls_from_view(app* a) {
  const mss_walls walls = view_walls(&a->view);
  return mss_world_set_walls(a->world, &walls);
}

/* The on/off controls' values, into the world. */
static mss_result push_point_damping(app* a) {
  return mss_world_set_point_damping(a->world, a->point_damping ? APP_POINT_DAMPING : 0.0);
}

static mss_result push_spring_damping(app* a) {
  return mss_world_set_spring_damping(a->world, a->spring_damping ? APP_SPRING_DAMPING : 0.0);
}

/* G switches the library's gravity on and off */
static mss_result push_gravity(app* a) {
  const mss_world_def d = mss_default_world_def();
  return mss_world_set_gravity(a->world, a->gravity ? d.gravity[0] : 0.0, a->gravity ? d.gravity[1] : 0.0);
}

/* Pushes every viewer control into the world: used at start and after I,
 * since mss_world_restore_initial() brings back the parameters of the initial
 * scene, which may differ from the window's walls at that moment. */
static void apply_controls(app* a) {
  mss_world_set_stiffness(a->world, app_stiffness(a));
  push_point_damping(a);
  push_spring_damping(a);
  push_gravity(a);
  mss_world_set_integrator(a->world, a->integrator);
  walls_from_view(a);
  mss_world_set_energy_guard(a->world, a->energy_guard > 1.0,
                             a->energy_guard > 1.0 ? a->energy_guard : MSS_ENERGY_GUARD_DEFAULT_FACTOR);
}

/* The viewer's own changes (its walls following the window, the controls
 * after I or an open) are not the user's edits: they are applied without
 * being recorded, so one key is one step in the edit history. */
static mss_result unrecorded_walls(app* a) {
  mss_result r;
  mss_world_set_history_recording(a->world, false);
  r = walls_from_view(a);
  mss_world_set_history_recording(a->world, true);
  return r;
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

/* The HUD's controls from what the world holds (after an undo, a redo or an
 * open changed its parameters). */
static void controls_from_world(app* a) {
  mss_world_def d;
  if (mss_world_get_def(a->world, &d) != MSS_OK) return;
  a->k_tenths = clamp_k_tenths((long)(d.stiffness * 10.0 + 0.5));
  a->integrator = d.integrator;
  a->point_damping = d.point_damping != 0.0;
  a->spring_damping = d.spring_damping != 0.0;
  a->gravity = d.gravity[0] != 0.0 || d.gravity[1] != 0.0;
  /* indices picked before may not exist any more */
  clear_selection(a);
  forget_unstable(a);
}

static void reset_controls(app* a) {
  a->k_tenths = a->scene == SCENE_CLOTH100 ? SCENE_CLOTH_K_TENTHS
                                           : clamp_k_tenths(lround(10.0 * mss_default_world_def().stiffness));
  a->substeps = 1;
  a->auto_substeps = (a->scene == SCENE_CLOTH100); /* the cloth needs more than one */
  a->substeps_used = a->substeps;
  a->integrator = mss_default_world_def().integrator;
  a->point_damping = 0;
  a->spring_damping = 0;
  a->gravity = 1;
  a->paused = 0;
  a->step_once = 0;
  clear_selection(a);
  a->last_status = MSS_OK;
}

mss_result app_init(app* a, scene_kind scene, int width, int height, double energy_guard) {
  mss_world_def def = mss_default_world_def();
  mss_result r;
  memset(a, 0, sizeof *a);
  a->scene = scene;
  a->view.width = width;
  a->view.height = height;
  a->energy_guard = energy_guard;
  a->mode = MODE_CREATE;
  reset_controls(a);
  scene_capacity(scene, &def.particle_capacity, &def.spring_capacity);
  def.walls = view_walls(&a->view);
  def.has_walls = 1;
  r = mss_world_create(&def, &a->world);
  if (r != MSS_OK) {
    app_message(a, "mss_world_create: %s", mss_result_string(r));
    return r;
  }
  apply_controls(a);
  r = scene_build(scene, a->world);
  if (r == MSS_OK) r = mss_world_mark_initial(a->world);
  if (r != MSS_OK) {
    app_message(a, "building scene %s: %s", scene_name(scene), mss_result_string(r));
    return r;
  }
  /* the history starts with the opening scene */
  mss_world_clear_history(a->world);
  snprintf(a->scene_path, sizeof a->scene_path, "%s", APP_DEFAULT_SCENE_FILE);
  app_message(a, "scene %s: H for help", scene_name(scene));
  return MSS_OK;
}

void app_free(app* a) {
  mss_world_destroy(a->world);
  a->world = NULL;
}

double app_sim_time(const app* a) { return (double)a->sim_frames * APP_FRAME_DT; }

/* The sub-step h for n sub-steps per frame. */
static double substep_h(int n) { return APP_FRAME_DT / (double)(n > 0 ? n : 1); }

double app_substep_h(const app* a) { return substep_h(a->auto_substeps ? a->substeps_used : a->substeps); }

int app_stability_warning(const app* a) {
  /* automatic sub-steps re-check the bound every frame: only the cap can
   * leave a frame above it */
  if (a->auto_substeps) return a->auto_capped;
  return app_substep_h(a) > mss_world_max_stable_dt(a->world);
}

void app_frame(app* a) {
  mss_result r;
  ++a->frame;
  if (a->paused && !a->step_once) return;
  a->step_once = 0;
  if (a->auto_substeps) {
    int32_t used = 0;
    r = mss_world_step_auto(a->world, APP_FRAME_DT, MSS_AUTO_SAFETY_DEFAULT, APP_AUTO_MAX_SUBSTEPS, &used);
    if (r == MSS_ERR_SUBSTEP_CAP) {
      /* no count within the cap is stable (e.g. undamped Euler): step at the
       * cap anyway so the scene keeps moving, and let the HUD warn */
      used = APP_AUTO_MAX_SUBSTEPS;
      r = mss_world_step(a->world, APP_FRAME_DT, used);
      a->auto_capped = 1;
    } else {
      a->auto_capped = 0;
    }
    if (r == MSS_OK) a->substeps_used = used;
  } else {
    r = mss_world_step(a->world, APP_FRAME_DT, a->substeps);
    a->substeps_used = a->substeps;
  }
  if (r != MSS_OK && r != a->last_status) {
    app_message(a, "step: %s", mss_result_string(r));
  } else if (r == MSS_OK && a->last_status == MSS_ERR_UNSTABLE) {
    app_message(a, "stable again");
  }
  a->last_status = r;
  if (r == MSS_OK) ++a->sim_frames;
}

/* ---- commands ------------------------------------------------------------ */

/* A drag is on: the world holds its temporary particle and spring. */
static int dragging(const app* a) { return mss_world_drag_target(a->world) >= 0; }

/* A drag holds a temporary particle and spring; commands that edit the scene
 * end it first, as releasing the button would. */
static void end_drag_if_any(app* a) {
  if (dragging(a)) mss_world_end_drag(a->world);
}

void app_set_mode(app* a, app_mode mode) {
  end_drag_if_any(a);
  a->mode = mode;
  clear_selection(a);
  app_message(a, "mode %s", app_mode_name(mode));
}

void app_toggle_point_damping(app* a) {
  a->point_damping = !a->point_damping;
  a->last_edit = push_point_damping(a);
  if (a->point_damping) {
    app_message(a, "point damping on (%g N s/m)", APP_POINT_DAMPING);
  } else {
    app_message(a, "point damping off");
  }
}

void app_toggle_spring_damping(app* a) {
  a->spring_damping = !a->spring_damping;
  a->last_edit = push_spring_damping(a);
  if (a->spring_damping) {
    app_message(a, "spring damping on (%g N s/m)", APP_SPRING_DAMPING);
  } else {
    app_message(a, "spring damping off");
  }
}

void app_change_stiffness(app* a, int delta_tenths) {
  const double before = app_world_stiffness(a);
  a->k_tenths = clamp_k_tenths((long)a->k_tenths + delta_tenths);
  a->last_edit = mss_world_set_stiffness(a->world, app_stiffness(a));
  if (!app_stiffness_in_key_range(before)) {
    /* a scene opened with K outside the keys' range comes into it */
    app_message(a, "K = %.1f N (was %.3g, outside the keys' range %g-%g)", app_stiffness(a), before,
                APP_K_MIN_TENTHS / 10.0, APP_K_MAX_TENTHS / 10.0);
  } else {
    app_message(a, "K = %.1f N", app_stiffness(a));
  }
}

void app_set_substeps(app* a, int n) {
  if (n < 1 || n > 9) return;
  a->substeps = n;
  a->auto_substeps = 0;
  app_message(a, "%d sub-step%s per frame, h = %.4g s", n, n == 1 ? "" : "s", substep_h(n));
}

void app_toggle_auto_substeps(app* a) {
  a->auto_substeps = !a->auto_substeps;
  app_message(a, "automatic sub-steps %s", a->auto_substeps ? "on" : "off");
}

void app_set_integrator(app* a, mss_integrator integrator) {
  a->last_edit = mss_world_set_integrator(a->world, integrator);
  if (a->last_edit == MSS_OK) a->integrator = integrator;
  app_message(a, "integrator %s", mss_integrator_name(a->integrator));
}

void app_cycle_integrator(app* a) {
  app_set_integrator(a, (mss_integrator)((a->integrator + 1) % MSS_INTEGRATOR_COUNT_));
}

void app_toggle_gravity(app* a) {
  a->gravity = !a->gravity;
  a->last_edit = push_gravity(a);
  app_message(a, "gravity %s", a->gravity ? "on" : "off");
}

void app_initialize(app* a) {
  end_drag_if_any(a);
  a->last_edit = mss_world_restore_initial(a->world);
  reset_controls(a);
  /* one edit for I: the controls it resets come with it */
  mss_world_set_history_recording(a->world, false);
  apply_controls(a);
  mss_world_set_history_recording(a->world, true);
  a->sim_frames = 0;
  app_message(a, "initialized: scene and controls reset");
}

void app_remove_nails(app* a) {
  a->last_edit = mss_world_remove_all_nails(a->world);
  app_message(a, "all nails removed");
}

void app_backup(app* a) {
  end_drag_if_any(a);
  a->last_edit = mss_world_backup(a->world);
  app_message(a, a->last_edit == MSS_OK ? "backup taken (positions and velocities)" : "backup: %s",
              mss_result_string(a->last_edit));
}

void app_undo(app* a) {
  end_drag_if_any(a);
  a->last_edit = mss_world_restore_backup(a->world);
  if (a->last_edit == MSS_OK) {
    /* the restored state is the one we backed up, which stepped fine */
    forget_unstable(a);
    app_message(a, "undo: positions and velocities restored");
  } else {
    app_message(a, "undo: %s", mss_result_string(a->last_edit));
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

/* ---- scene files and the edit history ------------------------------------- */

static void set_scene_path(app* a, const char* path) {
  if (path && path != a->scene_path) snprintf(a->scene_path, sizeof a->scene_path, "%s", path);
}

/* Why a save or an open failed: libmss's words about the file, else the code's. */
static const char* file_error(const char* err, mss_result r) { return err[0] ? err : mss_result_string(r); }

void app_save(app* a, const char* path) {
  char err[APP_MESSAGE_LEN];
  set_scene_path(a, path);
  a->last_edit = mss_world_save(a->world, a->scene_path, err, sizeof err);
  if (a->last_edit == MSS_OK) {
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
  controls_from_world(a);
  a->sim_frames = 0;
  app_message(a, "opened %s: %d particles, %d springs (Ctrl+Z undoes the open)", a->scene_path,
              (int)mss_world_particle_count(a->world), (int)mss_world_spring_count(a->world));
  return 0;
}

static void travel(app* a, int undo) {
  const char* what = undo ? "undo edit" : "redo edit";
  mss_history_info h;
  end_drag_if_any(a);
  a->last_edit = undo ? mss_world_undo_edit(a->world) : mss_world_redo_edit(a->world);
  if (a->last_edit == MSS_OK) {
    /* a step recorded under another window size brings back its walls */
    unrecorded_walls(a);
    controls_from_world(a);
  }
  mss_world_history_info(a->world, &h);
  if (a->last_edit == MSS_OK) {
    app_message(a, "%s: %d more to undo, %d to redo", what, (int)h.undo_levels, (int)h.redo_levels);
  } else {
    app_message(a, "%s: %s", what, mss_result_string(a->last_edit));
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
  if (i < 0) app_message(a, "%s: no particle within %.2f m", what, MSS_PICK_RADIUS_DEFAULT);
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
    app_message(a, "attach: %s", mss_result_string(a->last_edit));
  }
}

void app_mouse_press(app* a, double x, double y) {
  int32_t i;
  a->mouse_down = 1;
  switch (a->mode) {
    case MODE_CREATE: {
      mss_particle_def p = mss_default_particle_def();
      p.x = x;
      p.y = y;
      a->last_edit = mss_world_add_particle(a->world, &p, &i);
      if (a->last_edit == MSS_OK) {
        app_message(a, "create: particle %d at (%.3f, %.3f)", (int)i, x, y);
      } else {
        app_message(a, "create: %s", mss_result_string(a->last_edit));
      }
      break;
    }
    case MODE_ATTACH: attach_click(a, x, y); break;
    case MODE_NAIL:
      i = pick(a, "nail", x, y);
      if (i < 0) break;
      a->last_edit = mss_world_toggle_nail(a->world, i);
      app_message(a, "nail: particle %d %s", (int)i, mss_world_nailed(a->world)[i] ? "nailed" : "free");
      break;
    case MODE_DRAG:
      end_drag_if_any(a);
      i = pick(a, "drag", x, y);
      if (i < 0) break;
      a->last_edit = mss_world_begin_drag(a->world, i, x, y);
      app_message(a, "drag: particle %d", (int)i);
      break;
    default: break;
  }
}

void app_mouse_move(app* a, double x, double y) {
  if (a->mode == MODE_DRAG && dragging(a)) {
    a->last_edit = mss_world_drag_to(a->world, x, y);
  }
}

void app_mouse_release(app* a, double x, double y) {
  a->mouse_down = 0;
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

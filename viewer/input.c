/* SPDX-License-Identifier: MIT */
/* input: SDL events -> app commands (see input.h). */
#include "input.h"

#include "panel.h"

/* ---- the keys: one table for the handler, the help overlay and scripts --- */

static void k_create(app* a, int arg) { (void)arg; app_set_mode(a, MODE_CREATE); }
static void k_attach(app* a, int arg) { (void)arg; app_set_mode(a, MODE_ATTACH); }
static void k_nail(app* a, int arg) { (void)arg; app_set_mode(a, MODE_NAIL); }
static void k_drag(app* a, int arg) { (void)arg; app_set_mode(a, MODE_DRAG); }
static void k_delete(app* a, int arg) { (void)arg; app_set_mode(a, MODE_DELETE); }
static void k_obstacle(app* a, int arg) { (void)arg; app_obstacle_mode(a); }
static void k_collisions(app* a, int arg) { (void)arg; app_toggle_collisions(a); }
static void k_point(app* a, int arg) { (void)arg; app_toggle_point_damping(a); }
static void k_spring(app* a, int arg) { (void)arg; app_toggle_spring_damping(a); }
static void k_stiffer(app* a, int arg) { (void)arg; app_change_stiffness(a, +1); }
static void k_softer(app* a, int arg) { (void)arg; app_change_stiffness(a, -1); }
static void k_double(app* a, int arg) { (void)arg; app_scale_stiffness(a, 2.0); }
static void k_halve(app* a, int arg) { (void)arg; app_scale_stiffness(a, 0.5); }
static void k_substeps(app* a, int arg) { app_set_substeps(a, 1 + arg); }
static void k_auto(app* a, int arg) { (void)arg; app_toggle_auto_substeps(a); }
static void k_euler(app* a, int arg) { (void)arg; app_set_integrator(a, MSS_EULER); }
static void k_modified(app* a, int arg) { (void)arg; app_set_integrator(a, MSS_SEMI_IMPLICIT); }
static void k_cycle(app* a, int arg) { (void)arg; app_cycle_integrator(a); }
static void k_gravity(app* a, int arg) { (void)arg; app_toggle_gravity(a); }
static void k_initialize(app* a, int arg) { (void)arg; app_initialize(a); }
static void k_unnail(app* a, int arg) { (void)arg; app_remove_nails(a); }
static void k_backup(app* a, int arg) { (void)arg; app_backup(a); }
static void k_restore(app* a, int arg) { (void)arg; app_undo(a); }
static void k_undo_edit(app* a, int arg) { (void)arg; app_undo_edit(a); }
static void k_redo_edit(app* a, int arg) { (void)arg; app_redo_edit(a); }
static void k_save(app* a, int arg) { (void)arg; app_save_key(a); }
static void k_open(app* a, int arg) { (void)arg; app_open_key(a); }
static void k_screenshot(app* a, int arg) { (void)arg; app_request_screenshot(a); }
static void k_pause(app* a, int arg) { (void)arg; app_toggle_pause(a); }
static void k_single(app* a, int arg) { (void)arg; app_single_step(a); }
static void k_help(app* a, int arg) { (void)arg; app_toggle_help(a); }
static void k_panel(app* a, int arg) { (void)arg; app_toggle_panel(a); }
static void k_view(app* a, int arg) { (void)arg; app_reset_view(a); }
static void k_zoom_in(app* a, int arg) { (void)arg; app_zoom_centre(a, INPUT_ZOOM_STEP); }
static void k_zoom_out(app* a, int arg) { (void)arg; app_zoom_centre(a, 1.0 / INPUT_ZOOM_STEP); }
static void k_quit(app* a, int arg) {
  (void)arg;
  if (a->save_prompt) {
    app_cancel_save(a); /* Ctrl+S's name field open (without the keyboard): Esc closes it */
  } else {
    a->quit = 1;
  }
}

/* A key (or a range of keys, first to last) with the modifiers it needs; a
 * row with keys NULL is listed under another row's label. The first row that
 * matches wins, so a Shift row comes before the plain row of its key. */
typedef struct binding {
  SDL_Keycode first, last;
  int ctrl, shift; /* 1: must be held; 0: must not (for Ctrl) / either (for Shift) */
  void (*run)(app* a, int arg); /* arg: the key's offset from first */
  const char* keys;
  const char* action;
} binding;

static const binding bindings[] = {
    {SDLK_c, SDLK_c, 0, 0, k_create, "C", "create mode: left click adds a particle (mass, radius: panel)"},
    {SDLK_a, SDLK_a, 0, 0, k_attach, "A", "attach mode: click two particles to join them"},
    {SDLK_n, SDLK_n, 0, 0, k_nail, "N", "nail mode: click toggles a particle's nail"},
    {SDLK_d, SDLK_d, 0, 0, k_drag, "D", "drag mode: press near a particle, or on an obstacle, and drag it"},
    {SDLK_x, SDLK_x, 0, 0, k_delete, "X", "delete mode: click a particle (with its springs), a spring or an obstacle"},
    {SDLK_o, SDLK_o, 0, 0, k_obstacle, "O", "obstacle mode: drag a segment, circle or box; O again: the next shape"},
    {SDLK_p, SDLK_p, 0, 0, k_point, "P", "point damping on/off (0.01 N s/m; value: panel)"},
    {SDLK_s, SDLK_s, 0, 0, k_spring, "S", "damped springs on/off (0.01 N s/m; value: panel)"},
    {SDLK_UP, SDLK_UP, 0, 1, k_double, "Shift+Up / Down", "K x2 / /2 (0.01 .. 1000, the slider's range)"},
    {SDLK_DOWN, SDLK_DOWN, 0, 1, k_halve, NULL, NULL},
    {SDLK_UP, SDLK_UP, 0, 0, k_stiffer, "Up / Down", "spring constant K +/- 0.1 (0.1 .. 10)"},
    {SDLK_DOWN, SDLK_DOWN, 0, 0, k_softer, NULL, NULL},
    {SDLK_1, SDLK_9, 0, 0, k_substeps, "1 - 9", "sub-steps per frame (h = 1/60/N; more: panel)"},
    {SDLK_t, SDLK_t, 0, 0, k_auto, "T", "automatic sub-steps on/off"},
    {SDLK_e, SDLK_e, 0, 0, k_euler, "E / M", "euler / semi_implicit (modified) Euler"},
    {SDLK_m, SDLK_m, 0, 0, k_modified, NULL, NULL},
    {SDLK_TAB, SDLK_TAB, 0, 0, k_cycle, "Tab", "cycle integrators (euler, semi_implicit, verlet, implicit, rk4)"},
    {SDLK_g, SDLK_g, 0, 0, k_gravity, "G", "gravity on/off"},
    {SDLK_l, SDLK_l, 0, 0, k_collisions, "L", "collisions between particles on/off (obstacles always collide)"},
    {SDLK_i, SDLK_i, 0, 0, k_initialize, "I", "initialize: the initial scene, its settings, create mode, the view"},
    {SDLK_r, SDLK_r, 0, 0, k_unnail, "R", "remove all nails"},
    {SDLK_b, SDLK_b, 0, 0, k_backup, "B / U", "backup / undo positions and velocities"},
    {SDLK_u, SDLK_u, 0, 0, k_restore, NULL, NULL},
    {SDLK_z, SDLK_z, 1, 1, k_redo_edit, NULL, NULL},
    {SDLK_z, SDLK_z, 1, 0, k_undo_edit, "Ctrl+Z / Ctrl+Y", "undo / redo the last edit (also Ctrl+Shift+Z)"},
    {SDLK_y, SDLK_y, 1, 0, k_redo_edit, NULL, NULL},
    {SDLK_s, SDLK_s, 1, 0, k_save, "Ctrl+S / Ctrl+O", "save (no file yet: a name in the panel) / open the scene or the browser's pick"},
    {SDLK_o, SDLK_o, 1, 0, k_open, NULL, NULL},
    {SDLK_SPACE, SDLK_SPACE, 0, 0, k_pause, "Space", "pause / run"},
    {SDLK_PERIOD, SDLK_PERIOD, 0, 0, k_single, ". / Right", "step one frame (pauses)"},
    {SDLK_RIGHT, SDLK_RIGHT, 0, 0, k_single, NULL, NULL},
    {SDLK_F12, SDLK_F12, 0, 0, k_screenshot, "F12", "screenshot: mss-0001.png, -0002 ... (the first free name; --out-dir)"},
    {SDLK_F1, SDLK_F1, 0, 0, k_panel, "F1", "parameter panel on/off (the scene's room and walls follow)"},
    {SDLK_EQUALS, SDLK_EQUALS, 0, 0, k_zoom_in, "+ / - / 0", "zoom in / out / back to the whole box (also the wheel)"},
    {SDLK_PLUS, SDLK_PLUS, 0, 0, k_zoom_in, NULL, NULL},
    {SDLK_KP_PLUS, SDLK_KP_PLUS, 0, 0, k_zoom_in, NULL, NULL},
    {SDLK_MINUS, SDLK_MINUS, 0, 0, k_zoom_out, NULL, NULL},
    {SDLK_KP_MINUS, SDLK_KP_MINUS, 0, 0, k_zoom_out, NULL, NULL},
    {SDLK_0, SDLK_0, 0, 0, k_view, NULL, NULL},
    {SDLK_h, SDLK_h, 0, 0, k_help, "H", "this help on/off"},
    {SDLK_ESCAPE, SDLK_ESCAPE, 0, 0, k_quit, "Esc", "quit (Ctrl+S's name field open: close it)"},
};
#define BINDING_COUNT ((int)(sizeof bindings / sizeof bindings[0]))

static const binding* find_binding(SDL_Keycode key, Uint16 mod, int ctrl) {
  int i;
  for (i = 0; i < BINDING_COUNT; ++i) {
    const binding* b = &bindings[i];
    if (key < b->first || key > b->last || b->ctrl != ctrl) continue;
    if (b->shift && !(mod & KMOD_SHIFT)) continue;
    return b;
  }
  return NULL;
}

/* Ctrl+key without a binding of its own acts as the key alone. */
static const binding* lookup(SDL_Keycode key, Uint16 mod) {
  const binding* b = NULL;
  if (mod & KMOD_CTRL) b = find_binding(key, mod, 1);
  return b ? b : find_binding(key, mod, 0);
}

int input_key_bound(SDL_Keycode key, Uint16 mod) { return lookup(key, mod) != NULL; }

int input_help_count(void) {
  int i, n = 0;
  for (i = 0; i < BINDING_COUNT; ++i) n += bindings[i].keys != NULL;
  return n + 2; /* and the two mouse rows */
}

input_key_help input_help_row(int k) {
  input_key_help row = {NULL, NULL};
  int i;
  if (k == input_help_count() - 2) {
    row.keys = "wheel";
    row.action = "zoom about the pointer";
    return row;
  }
  if (k == input_help_count() - 1) {
    row.keys = "right / middle drag";
    row.action = "pan the view";
    return row;
  }
  for (i = 0; i < BINDING_COUNT; ++i) {
    if (!bindings[i].keys) continue;
    if (k-- == 0) {
      row.keys = bindings[i].keys;
      row.action = bindings[i].action;
      break;
    }
  }
  return row;
}

static void handle_key(app* a, SDL_Keycode key, Uint16 mod) {
  const binding* b = lookup(key, mod);
  if (b) b->run(a, (int)(key - b->first));
}

/* ---- the mouse ------------------------------------------------------------ */

/* The conversion from pixels happens here and only here. */
static void to_world(const app* a, int sx, int sy, double* x, double* y) {
  view_screen_to_world(&a->view, (double)sx, (double)sy, x, y);
}

static int pan_button(Uint8 button) { return button == SDL_BUTTON_RIGHT || button == SDL_BUTTON_MIDDLE; }

int input_handle_event(app* a, const SDL_Event* e) {
  double x = 0.0, y = 0.0;
  if (e->type == SDL_MOUSEMOTION) {
    a->pointer_x = e->motion.x;
    a->pointer_y = e->motion.y;
  }
  if (panel_event(a, e)) return 0; /* the panel's: a click on it never reaches the scene */
  switch (e->type) {
    case SDL_QUIT: a->quit = 1; break;
    case SDL_KEYDOWN: handle_key(a, e->key.keysym.sym, e->key.keysym.mod); break;
    case SDL_MOUSEBUTTONDOWN:
      if (e->button.button == SDL_BUTTON_LEFT) {
        to_world(a, e->button.x, e->button.y, &x, &y);
        app_mouse_press(a, x, y);
      } else if (pan_button(e->button.button)) {
        a->panning = 1;
      }
      break;
    case SDL_MOUSEMOTION:
      if (a->panning) app_pan(a, (double)e->motion.xrel, (double)e->motion.yrel);
      to_world(a, e->motion.x, e->motion.y, &x, &y);
      app_mouse_move(a, x, y);
      break;
    case SDL_MOUSEBUTTONUP:
      if (e->button.button == SDL_BUTTON_LEFT) {
        to_world(a, e->button.x, e->button.y, &x, &y);
        app_mouse_release(a, x, y);
      } else if (pan_button(e->button.button)) {
        a->panning = 0;
      }
      break;
    case SDL_MOUSEWHEEL: {
      /* SDL 2.26 puts the pointer in the event; a wheel step zooms by INPUT_ZOOM_STEP */
      const double steps = e->wheel.preciseY != 0.0f ? (double)e->wheel.preciseY : (double)e->wheel.y;
      app_zoom(a, (double)e->wheel.mouseX, (double)e->wheel.mouseY, pow(INPUT_ZOOM_STEP, steps));
      break;
    }
    case SDL_WINDOWEVENT:
      if (e->window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
        app_resize(a, e->window.data1, e->window.data2);
        return 1;
      }
      break;
    default: break;
  }
  return 0;
}

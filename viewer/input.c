/* input: SDL events -> app commands (see input.h). */
#include "input.h"

static const input_key_help help_rows[] = {
    {"C", "create mode: left click adds a particle"},
    {"A", "attach mode: click two particles to join them"},
    {"N", "nail mode: click toggles a particle's nail"},
    {"D", "drag mode: press near a particle and drag it"},
    {"P", "point damping on/off (0.01 N s/m)"},
    {"S", "damped springs on/off (0.01 N s/m)"},
    {"Up / Down", "spring constant K +/- 0.1 (0.1 .. 10)"},
    {"1 - 9", "sub-steps per frame (h = 1/60/N)"},
    {"T", "automatic sub-steps on/off"},
    {"E / M", "euler / semi_implicit (modified) Euler"},
    {"Tab", "cycle integrators (euler, semi_implicit, verlet, implicit, rk4)"},
    {"G", "gravity on/off"},
    {"I", "initialize: the initial scene and controls"},
    {"R", "remove all nails"},
    {"B / U", "backup / undo positions and velocities"},
    {"Ctrl+Z / Ctrl+Y", "undo / redo the last edit (also Ctrl+Shift+Z)"},
    {"Ctrl+S / Ctrl+O", "save / open the scene file (the FILE argument)"},
    {"Space", "pause / run"},
    {". / Right", "step one frame (pauses)"},
    {"H", "this help on/off"},
    {"Esc", "quit"},
    {NULL, NULL}};

const input_key_help* input_help(void) { return help_rows; }

static void handle_key(app* a, SDL_Keycode key, Uint16 mod) {
  if (mod & KMOD_CTRL) {
    switch (key) {
      case SDLK_z:
        if (mod & KMOD_SHIFT) {
          app_redo_edit(a);
        } else {
          app_undo_edit(a);
        }
        return;
      case SDLK_y: app_redo_edit(a); return;
      case SDLK_s: app_save(a, NULL); return;
      case SDLK_o: app_open(a, NULL); return;
      default: break; /* any other Ctrl+key acts as the key alone */
    }
  }
  switch (key) {
    case SDLK_c: app_set_mode(a, MODE_CREATE); break;
    case SDLK_a: app_set_mode(a, MODE_ATTACH); break;
    case SDLK_n: app_set_mode(a, MODE_NAIL); break;
    case SDLK_d: app_set_mode(a, MODE_DRAG); break;
    case SDLK_p: app_toggle_point_damping(a); break;
    case SDLK_s: app_toggle_spring_damping(a); break;
    case SDLK_UP: app_change_stiffness(a, +1); break;
    case SDLK_DOWN: app_change_stiffness(a, -1); break;
    case SDLK_t: app_toggle_auto_substeps(a); break;
    case SDLK_e: app_set_integrator(a, MSS_EULER); break;
    case SDLK_m: app_set_integrator(a, MSS_SEMI_IMPLICIT); break;
    case SDLK_TAB: app_cycle_integrator(a); break;
    case SDLK_g: app_toggle_gravity(a); break;
    case SDLK_i: app_initialize(a); break;
    case SDLK_r: app_remove_nails(a); break;
    case SDLK_b: app_backup(a); break;
    case SDLK_u: app_undo(a); break;
    case SDLK_SPACE: app_toggle_pause(a); break;
    case SDLK_PERIOD:
    case SDLK_RIGHT: app_single_step(a); break;
    case SDLK_h: app_toggle_help(a); break;
    case SDLK_ESCAPE: a->quit = 1; break;
    default:
      if (key >= SDLK_1 && key <= SDLK_9) app_set_substeps(a, (int)(key - SDLK_0));
      break;
  }
}

/* The conversion from pixels happens here and only here. */
static void to_world(const app* a, int sx, int sy, double* x, double* y) {
  view_screen_to_world(&a->view, (double)sx, (double)sy, x, y);
}

int input_handle_event(app* a, const SDL_Event* e) {
  double x = 0.0, y = 0.0;
  switch (e->type) {
    case SDL_QUIT: a->quit = 1; break;
    case SDL_KEYDOWN: handle_key(a, e->key.keysym.sym, e->key.keysym.mod); break;
    case SDL_MOUSEBUTTONDOWN:
      if (e->button.button == SDL_BUTTON_LEFT) {
        to_world(a, e->button.x, e->button.y, &x, &y);
        app_mouse_press(a, x, y);
      }
      break;
    case SDL_MOUSEMOTION:
      to_world(a, e->motion.x, e->motion.y, &x, &y);
      app_mouse_move(a, x, y);
      break;
    case SDL_MOUSEBUTTONUP:
      if (e->button.button == SDL_BUTTON_LEFT) {
        to_world(a, e->button.x, e->button.y, &x, &y);
        app_mouse_release(a, x, y);
      }
      break;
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

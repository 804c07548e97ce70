/* app: the viewer's state and every command a key or a click can give.
 *
 * Live input and scripts both end in these functions (through input.c), so
 * a script exercises exactly what a user does. Nothing here touches SDL: the
 * window, the render target (render.h) and the font (hud.h) belong to
 * main.c, and drawing only reads a const app. The simulation clock is the
 * frame counter (one frame = 1/60 s simulated, whatever the wall clock). */
#ifndef MSS_VIEWER_APP_H
#define MSS_VIEWER_APP_H

#include "mss/mss.h"
#include "scene.h"
#include "view.h"

#define APP_FRAME_HZ 60             /* frames per simulated second, and the live window's pace */
#define APP_FRAME_DT (1.0 / APP_FRAME_HZ) /* s simulated per frame */
/* The library's defaults (mss_default_world_def, mss.h) are the viewer's:
 * gravity, K, the integrator, the drag stiffness, the capacities, the pick
 * radius, the energy guard's factor and the auto sub-steps' safety. These are
 * the viewer's own: */
#define APP_POINT_DAMPING 0.01      /* N s/m when P is on: the course's coefficient */
#define APP_SPRING_DAMPING 0.01     /* N s/m when S is on: the course's coefficient */
#define APP_K_MIN_TENTHS 1          /* K is kept in tenths so 90 presses of Up give exactly 10 */
#define APP_K_MAX_TENTHS 100
#define APP_AUTO_MAX_SUBSTEPS 64    /* a frame's budget: 64 sub-steps still draw at 60 Hz on a 100 x 100 cloth */
#define APP_MESSAGE_LEN 320
#define APP_PATH_LEN 1024
#define APP_DEFAULT_SCENE_FILE "scene.mss" /* Ctrl+S / Ctrl+O with no file on the command line */

typedef enum app_mode { MODE_CREATE = 0, MODE_ATTACH, MODE_NAIL, MODE_DRAG, MODE_COUNT_ } app_mode;

typedef struct app {
  mss_world* world;
  scene_kind scene;
  view view;

  /* controls (what the HUD shows) */
  app_mode mode;
  int k_tenths;          /* K = k_tenths / 10 */
  int substeps;          /* 1..9 */
  int auto_substeps;     /* T: mss_world_step_auto decides the count */
  int substeps_used;     /* the count the last frame really used */
  int auto_capped;       /* auto sub-steps hit APP_AUTO_MAX_SUBSTEPS last frame */
  mss_integrator integrator;
  int point_damping;     /* P */
  int spring_damping;    /* S */
  int gravity;           /* G */
  int paused;            /* Space */
  int step_once;         /* the single-step key: advance one frame while paused */
  int show_help;         /* H */
  double energy_guard;   /* factor; 0 = off (--no-energy-guard, see docs/viewer.md) */
  int quit;

  /* attach: up to two picks; after a spring both stay red until the next click */
  int32_t selection[2];
  int selection_count;
  int selection_done;    /* the pair made a spring; the next click starts over */
  int mouse_down;

  /* observation */
  mss_result last_status;   /* of the last step (or MSS_OK before any) */
  mss_result last_edit;     /* of the last edit command */
  long frame;               /* frames shown so far (paused or not): the script clock */
  long sim_frames;          /* frames stepped successfully: simulated time app_sim_time() */
  double frame_ms;          /* wall time of the last frame (live only) */
  int headless;             /* fixed HUD text, no window */
  char message[APP_MESSAGE_LEN];
  char scene_path[APP_PATH_LEN]; /* the scene file Ctrl+S writes and Ctrl+O opens */
} app;

/* Creates the world for `scene` with walls for a width x height window and
 * the course's defaults. On failure returns the libmss status (message set). */
mss_result app_init(app* a, scene_kind scene, int width, int height, double energy_guard);
void app_free(app* a);

/* One frame: step 1/60 s unless paused (or a pending single step). */
void app_frame(app* a);

/* Simulated time, s: the frames stepped successfully since the scene began. */
double app_sim_time(const app* a);

/* The current sub-step h and whether it exceeds the stable limit. */
double app_substep_h(const app* a);
int app_stability_warning(const app* a);
double app_stiffness(const app* a);        /* the K the keys control: 0.1 to 10 in steps of 0.1 */
double app_world_stiffness(const app* a);  /* the K the world has (a scene opened may lie outside that range) */
int app_stiffness_in_key_range(double k);  /* k within the keys' range, APP_K_MIN_TENTHS to APP_K_MAX_TENTHS */

/* Commands (keys). */
void app_set_mode(app* a, app_mode mode);
void app_toggle_point_damping(app* a);
void app_toggle_spring_damping(app* a);
void app_change_stiffness(app* a, int delta_tenths);
void app_set_substeps(app* a, int n);
void app_toggle_auto_substeps(app* a);
void app_set_integrator(app* a, mss_integrator integrator);
void app_cycle_integrator(app* a);
void app_toggle_gravity(app* a);
void app_initialize(app* a);
void app_remove_nails(app* a);
void app_backup(app* a);
void app_undo(app* a);
void app_toggle_pause(app* a);
void app_single_step(app* a);
void app_toggle_help(app* a);

/* Scene files and the edit history. path NULL: the current scene file
 * (scene_path); otherwise path becomes the current one. A failed save or open
 * changes nothing but the message; open returns 0 on success. */
void app_save(app* a, const char* path);
int app_open(app* a, const char* path);
void app_undo_edit(app* a);
void app_redo_edit(app* a);

/* Mouse, in world coordinates (input.c converts pixels once, through view). */
void app_mouse_press(app* a, double x, double y);
void app_mouse_move(app* a, double x, double y);
void app_mouse_release(app* a, double x, double y);

/* The window changed size: new mapping, new walls. */
void app_resize(app* a, int width, int height);

const char* app_mode_name(app_mode mode);

/* printf-style status line shown at the bottom of the window. */
void app_message(app* a, const char* fmt, ...);

#endif

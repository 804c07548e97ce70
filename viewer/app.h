/* SPDX-License-Identifier: MIT */
/* app: the viewer's state and every command a key or a click can give.
 *
 * Live input and scripts both end in these functions (through input.c), so
 * a script exercises exactly what a user does. Nothing here touches SDL: the
 * window, the render target (render.h) and the font (hud.h) belong to
 * main.c, and drawing only reads a const app. The simulation clock is the
 * frame counter (one frame = 1/60 s simulated, whatever the wall clock). */
#ifndef MSS_VIEWER_APP_H
#define MSS_VIEWER_APP_H

#include "browser.h"
#include "mss/mss.h"
#include "scene.h"
#include "view.h"

#ifdef __cplusplus
extern "C" { /* panel.cpp */
#endif

#define APP_FRAME_HZ 60             /* frames per simulated second, and the live window's pace */
#define APP_FRAME_DT (1.0 / APP_FRAME_HZ) /* s simulated per frame */
/* The library's defaults (mss_default_world_def, mss.h) are the viewer's:
 * gravity, K, the integrator, the drag stiffness, the capacities, the pick
 * radius, the energy guard's factor and the auto sub-steps' safety. These are
 * the viewer's own: */
#define APP_POINT_DAMPING 0.01      /* N s/m P switches on: the course's coefficient */
#define APP_SPRING_DAMPING 0.01     /* N s/m S switches on: the course's coefficient */
#define APP_K_MIN_TENTHS 1          /* the keys move K in tenths so 90 presses of Up give exactly 10 */
#define APP_K_MAX_TENTHS 100
#define APP_K_SLIDER_MIN 0.01       /* N: the panel's K slider, and Shift+Up / Shift+Down's range */
#define APP_K_SLIDER_MAX 1000.0
#define APP_KEY_SUBSTEPS_MAX 9      /* the number keys 1-9; the panel goes up to APP_AUTO_MAX_SUBSTEPS */
#define APP_AUTO_MAX_SUBSTEPS 64    /* a frame's budget: 64 sub-steps still draw at 60 Hz on a 100 x 100 cloth */
#define APP_MESSAGE_LEN 320
#define APP_PATH_LEN 1024
#define APP_DEFAULT_SCENE_FILE "scene.mss" /* Ctrl+O with no file on the command line; Ctrl+S's prefilled name */
#define APP_SCREENSHOT_FORMAT "mss-%04d.png" /* the screenshot key's files, numbered from 1 */
#define APP_SCREENSHOT_MAX 9999             /* ... up to this number */
#define APP_LINK_RADIUS 0.16        /* m, auto-attach's default radius: the default chain's spacing (0.15) reached */
#define APP_LINK_RADIUS_MAX 1.0     /* m, the panel's radius slider and the script's autoattach range */
#define APP_DELETE_SPRING_PX 6      /* the delete mode takes a spring this close to the cursor */
#define APP_PLOT_SAMPLES 600        /* the panel's plots show the last 10 s (one sample a frame) */
#define APP_OBSTACLE_PICK_PX 6      /* the drag and delete modes take an obstacle this close to the cursor */
#define APP_OBSTACLE_MIN_PX 3       /* the obstacle mode draws nothing from a drag shorter than this */

typedef enum app_mode { MODE_CREATE = 0, MODE_ATTACH, MODE_NAIL, MODE_DRAG, MODE_DELETE, MODE_OBSTACLE, MODE_COUNT_ } app_mode;

/* What the panel's plots show: one sample per frame, the last
 * APP_PLOT_SAMPLES of them in a ring. */
typedef enum app_series {
  SERIES_KINETIC = 0, /* J */
  SERIES_SPRING,      /* J */
  SERIES_GRAVITY,     /* J */
  SERIES_TOTAL,       /* J */
  SERIES_STEP_MS,     /* wall time of the frame's step, ms */
  SERIES_FRAME_MS,    /* wall time of the whole frame (step, draw, wait), ms; live only */
  SERIES_H,           /* the sub-step in use, s */
  SERIES_H_MAX,       /* the largest stable sub-step, s */
  SERIES_COUNT_
} app_series;

typedef struct app_plot {
  float v[SERIES_COUNT_][APP_PLOT_SAMPLES];
  int next;  /* where the next sample goes */
  int count; /* samples held, <= APP_PLOT_SAMPLES */
} app_plot;

typedef struct app {
  mss_world* world; /* its settings are the controls: K, damping, gravity, sub-steps, integrator ... */
  scene_kind scene;
  char scene_label[64]; /* what the dump and the panel call the scene: its kind, or the file opened */
  struct view view; /* "struct": a C++ file (panel.cpp) reads this header too */

  /* the viewer's own controls (the world holds the rest) */
  app_mode mode;
  int substeps_used;     /* the count the last frame really used */
  int auto_capped;       /* auto sub-steps hit APP_AUTO_MAX_SUBSTEPS last frame */
  double point_damping_on;   /* the c_p P switches on (the panel sets it), N s/m */
  double spring_damping_on;  /* the c_s S switches on, N s/m */
  double gravity_on[2];      /* the gravity G switches on, m/s^2 */
  double new_mass;           /* kg, of a particle the create mode adds */
  double new_radius;         /* m */
  int paused;            /* Space */
  int step_once;         /* the single-step key: advance one frame while paused */
  int show_help;         /* H */
  int show_panel;        /* F1: the parameter panel */
  int wall_clock;        /* show wall-clock times (live always; headless with --wall-clock) */
  double energy_guard;   /* factor; 0 = off (--no-energy-guard, see docs/viewer.md) */
  int quit;
  int screenshot_request; /* F12 presses waiting: main.c writes the next numbered screenshots (app_screenshot_name) */

  /* auto-attach: a particle the create mode adds is linked by springs to
   * every particle within link_radius m, one edit with them */
  int auto_attach;
  double link_radius;

  /* Ctrl+S without a scene file: the panel asks for a name */
  int scene_file_given;  /* a FILE argument, or a name saved to or opened since */
  int save_prompt;       /* the panel's name field is open */
  int save_focus;        /* the field takes the keyboard on the panel's next frame */
  int save_confirm;      /* Enter on save_name, an existing file: Enter again replaces it */
  char save_name[1024];

  /* the scene browser (browser.h); out_dir: where the viewer's own files go */
  browser scenes;
  char out_dir[1024];

  /* a panel slider being dragged: its changes apply at once, unrecorded, and
   * its release records them as one edit */
  int preview_open;
  mss_world_def preview_before;

  /* attach: up to two picks; after a spring both stay red until the next click */
  int32_t selection[2];
  int selection_count;
  int selection_done;    /* the pair made a spring; the next click starts over */
  int mouse_down;
  int panning;           /* the right or middle button is down: motion pans */
  int pointer_x, pointer_y; /* the pointer's last pixel */

  /* obstacles: the obstacle mode's shape and the drawing in progress (a
   * press, then a drag: segment end to end, circle centre to rim, box corner
   * to corner); the obstacle selected (drawn, picked) and one being moved or
   * reshaped: changed unrecorded while the gesture lasts, recorded as one
   * edit at its end */
  mss_obstacle_kind new_shape;
  int drawing;
  double draw_from[2], draw_to[2];
  int32_t obstacle_selected;     /* -1: none */
  int obstacle_moving;           /* the drag mode's button holds obstacle_selected */
  double obstacle_grab[2];       /* where the move's press was */
  int obstacle_edit_open;        /* an unrecorded change of obstacle_edit_index waits for its edit */
  int32_t obstacle_edit_index;
  double obstacle_before[MSS_OBSTACLE_GEOMETRY]; /* its geometry before the gesture */

  /* observation */
  mss_result last_status;   /* of the last step (or MSS_OK before any) */
  mss_result last_edit;     /* of the last edit command (a click that picks nothing: MSS_OK, nothing done) */
  long frame;               /* frames shown so far (paused or not): the script clock */
  long sim_frames;          /* frames stepped successfully: simulated time app_sim_time() */
  double frame_ms;          /* wall time of the last frame (live only) */
  double step_ms;           /* wall time of the last frame's step */
  int headless;             /* fixed HUD text, no window */
  app_plot plot;
  char message[APP_MESSAGE_LEN];
  char scene_path[APP_PATH_LEN]; /* the scene file Ctrl+S writes and Ctrl+O opens */
} app;

/* dir/name, or name itself when it is absolute or dir is empty: 0, or -1
 * when it does not fit size bytes (buf then holds it cut). */
int app_join_path(const char* dir, const char* name, char* buf, size_t size);

/* Creates the world for `scene` with walls for a width x height window
 * (with the panel shown or not) and the course's defaults. On failure returns the libmss status (message set). */
mss_result app_init(app* a, scene_kind scene, int width, int height, int panel, double energy_guard);
void app_free(app* a);

/* One frame: step 1/60 s unless paused (or a pending single step). */
void app_frame(app* a);

/* Simulated time, s: the frames stepped successfully since the scene began. */
double app_sim_time(const app* a);

/* The current sub-step h and whether it exceeds the stable limit. */
double app_substep_h(const app* a);
int app_stability_warning(const app* a);
mss_world_def app_def(const app* a);       /* the world's settings: what every control shows */
int app_stiffness_in_key_range(double k);  /* k within the keys' range, APP_K_MIN_TENTHS to APP_K_MAX_TENTHS */
int app_substeps_set(const app* a);        /* the world's substeps setting (N) */
int app_auto_substeps(const app* a);       /* the world's auto_substeps setting (T) */

/* Settings changed from the panel. app_edit_def: one edit (a checkbox, a
 * list). app_preview_def: a slider being dragged, applied at once but not
 * recorded; app_commit_preview, at its release, records the whole drag as
 * one edit (nothing when nothing changed). Both report what changed. */
void app_edit_def(app* a, const mss_world_def* d);
void app_preview_def(app* a, const mss_world_def* d);
void app_commit_preview(app* a);

/* The newest sample of a series, and sample k (0 = oldest held). */
float app_plot_last(const app* a, app_series s);

/* Commands (keys). */
void app_set_mode(app* a, app_mode mode);
void app_toggle_point_damping(app* a);
void app_toggle_spring_damping(app* a);
void app_change_stiffness(app* a, int delta_tenths);
/* K times factor, within the slider's range APP_K_SLIDER_MIN to _MAX (Shift+Up: 2, Shift+Down: 0.5). */
void app_scale_stiffness(app* a, double factor);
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
void app_toggle_panel(app* a);             /* the panel takes its room from the scene (walls follow) */
void app_reset_view(app* a);               /* zoom 1, centred */
void app_zoom(app* a, double sx, double sy, double factor); /* about the pixel (sx, sy) */
void app_zoom_centre(app* a, double factor);                /* about the scene's centre */
void app_pan(app* a, double dx_px, double dy_px);

/* Scene files and the edit history. path NULL: the current scene file
 * (scene_path); otherwise path becomes the current one. A failed save or open
 * changes nothing but the message; open returns 0 on success. */
void app_save(app* a, const char* path);
int app_open(app* a, const char* path);
/* Ctrl+S: saves to the scene file when there is one (a FILE argument, or a
 * name saved to or opened), else opens the panel's name field (shown with
 * the panel). app_save_as: the field's Enter; a name of an existing file
 * is saved only at a second Enter on it (save_confirm). Relative names are
 * taken in out_dir. app_cancel_save: Esc in the field. */
void app_save_key(app* a);
void app_save_as(app* a, const char* name);
void app_cancel_save(app* a);
/* Ctrl+O: the scene browser's entry opened last, else the scene file. */
void app_open_key(app* a);
/* The browser's entry k (browser.h): a built-in scene or a file, loaded
 * into the world as one edit (Ctrl+Z undoes it); a scene that needs more
 * room than the world has is refused, the message says so. 0 on success. */
int app_open_entry(app* a, int k);
/* The next free screenshot name in out_dir (APP_SCREENSHOT_FORMAT): 0, or
 * -1 when all APP_SCREENSHOT_MAX are taken (or the path is too long). */
int app_screenshot_name(const app* a, char* buf, size_t size);
/* F12: asks main.c for the next numbered screenshot. */
void app_request_screenshot(app* a);
/* Auto-attach on or off, with the radius (m, > 0, at most APP_LINK_RADIUS_MAX; <= 0: keep it). */
void app_set_auto_attach(app* a, int on, double radius);
void app_undo_edit(app* a);
void app_redo_edit(app* a);

/* Mouse, in world coordinates (input.c converts pixels once, through view). */
void app_mouse_press(app* a, double x, double y);
void app_mouse_move(app* a, double x, double y);
void app_mouse_release(app* a, double x, double y);

/* Contacts and obstacles. The collisions switch (L) and the obstacle mode
 * (O; O again in the mode: the next shape); an obstacle added or deleted as
 * one edit each (scripts, the panel); the selected one's geometry changed
 * live and recorded at the gesture's end (app_commit_obstacle: nothing when
 * nothing changed). */
void app_toggle_collisions(app* a);
void app_set_collisions(app* a, int on);
void app_obstacle_mode(app* a);
void app_set_obstacle_shape(app* a, mss_obstacle_kind kind);
void app_add_obstacle(app* a, mss_obstacle_kind kind, const double* geometry);
void app_delete_obstacle(app* a, int32_t i);
void app_preview_obstacle(app* a, int32_t i, const double* geometry);
void app_commit_obstacle(app* a);
const char* app_obstacle_kind_name(int kind);
/* The obstacle under the pointer that a click of the drag or delete mode
 * would take, or -1 (none, or another mode). */
int32_t app_hovered_obstacle(const app* a);
/* The obstacle mode's drawing in progress: its kind and geometry (0 when
 * there is none, or it is still too small to make one). */
int app_drawn_obstacle(const app* a, mss_obstacle_kind* kind, double* geometry);

/* The window changed size: new mapping, new walls. */
void app_resize(app* a, int width, int height);

const char* app_mode_name(app_mode mode);

/* printf-style status line shown at the bottom of the window. */
void app_message(app* a, const char* fmt, ...);

#ifdef __cplusplus
}
#endif

#endif

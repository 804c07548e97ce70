/* SPDX-License-Identifier: MIT */
/* script: timed input for headless and reproducible runs.
 *
 * A script is a text file of commands, one a line ('#' starts a comment),
 * run in order; only `wait` and `frame` let simulated time pass, so every
 * other command happens between two frames. Input commands become SDL events
 * handed to input_handle_event(), the function live input goes through.
 * The format is documented in docs/viewer.md:
 *
 *   wait N              run N frames (N >= 0)
 *   frame N             run until N frames have been simulated in all
 *   key NAME [COUNT]    press and release a key COUNT times (SDL key names:
 *                       C, Up, Down, Space, Tab, Escape, Right, 9, . ...;
 *                       Ctrl+ and Shift+ prefixes hold modifiers: Ctrl+Z)
 *   press [px] X Y      left button down at world (X, Y) m, or pixels with px
 *   move [px] X Y       mouse motion to there (left button still held if down)
 *   release [px] X Y    left button up there
 *   click [px] X Y      press and release at one point, between two frames
 *   wheel STEPS [px] X Y  move there and turn the wheel STEPS notches (> 0
 *                       zooms in; at most SCRIPT_MAX_WHEEL)
 *   resize W H          the window becomes W x H pixels
 *   screenshot PATH     draw the current frame and write it as PNG
 *   dump PATH           write the state as JSON (fields in docs/viewer.md)
 *   save PATH           save the scene to PATH (as Ctrl+S; PATH becomes the scene file)
 *   open PATH           open the scene file PATH (as Ctrl+O)
 *   set NAME VALUE...   set a setting of the world's table, checked by its
 *                       rule, as one edit (as the panel does)
 *   collisions on|off   particle-particle contact (as L), one edit
 *   segment X0 Y0 X1 Y1 [R]  add a static obstacle, one edit each (metres;
 *   circle X Y R             a segment's R 0 by default, a box's ANGLE in
 *   box CX CY HW HH [ANGLE]  radians); the new one is selected
 *   delete_obstacle I   remove obstacle I (those after it move down one)
 *   shape segment|circle|box  the obstacle mode (O), drawing that shape with
 *                       press / move / release
 *   autoattach on|off [R]  the create mode links a new particle to every
 *                       particle within R m (as the panel's checkbox and
 *                       slider; R in (0, APP_LINK_RADIUS_MAX], default kept)
 *   quit                stop, as Esc would
 *
 * A relative PATH is taken inside the --out-dir directory (default: the
 * current directory). */
#ifndef MSS_VIEWER_SCRIPT_H
#define MSS_VIEWER_SCRIPT_H

#include "app.h"

/* The largest counts a script may ask for: 10^8 frames is 19 days of
 * simulated time at 60 Hz, and a run stops on SIGINT or SIGTERM anyway. */
#define SCRIPT_MAX_FRAMES 100000000L
#define SCRIPT_MAX_KEYS 10000
#define SCRIPT_MAX_WHEEL 100 /* notches of one wheel command */

typedef struct script script;

/* What the script needs from the program around it. */
typedef struct script_host {
  void* ctx;
  int (*after_resize)(void* ctx);                    /* rebuild the render target; 0 = ok */
  int (*screenshot)(void* ctx, const char* path, char* err, size_t err_size); /* draw and save; 0 = ok, else err says why */
} script_host;

/* Parses the whole file up front, so a typo fails before anything runs.
 * On error returns NULL and writes "FILE:LINE: what is wrong" into err. */
script* script_load(const char* path, const char* out_dir, char* err, size_t err_size);
void script_free(script* s);

/* Runs commands until one asks for frames to pass. Returns the number of
 * frames the caller must now run before calling again (0 when the script has
 * finished), or -1 after a failed screenshot/dump (message in err). */
long script_tick(script* s, app* a, const script_host* host, char* err, size_t err_size);

int script_done(const script* s);

/* The full path of `path` relative to out_dir (or path itself when absolute). */
void script_out_path(const char* out_dir, const char* path, char* buf, size_t size);

#endif

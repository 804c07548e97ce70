/* SPDX-License-Identifier: MIT */
/* input: the single path from an SDL event to a viewer command.
 *
 * Live events from SDL_PollEvent and scripted events built by script.c both
 * come through input_handle_event(), and mouse positions are read from the
 * event's own fields (never SDL_GetMouseState), so a replayed script does
 * exactly what the same clicks in a window would. */
#ifndef MSS_VIEWER_INPUT_H
#define MSS_VIEWER_INPUT_H

#include <SDL.h>
#include <math.h>

#include "app.h"

/* Returns 1 when the event changed the window size (the caller rebuilds
 * its render target), else 0. */
int input_handle_event(app* a, const SDL_Event* e);

#define INPUT_ZOOM_STEP 1.25 /* one wheel step, one + or - */

/* Whether the key with these modifiers does something (scripts refuse keys
 * that do nothing). */
int input_key_bound(SDL_Keycode key, Uint16 mod);

/* One row of the key table: what the help overlay and `mss-viewer --keys`
 * list (docs/viewer.md's table is checked against it). */
typedef struct input_key_help {
  const char* keys;
  const char* action;
} input_key_help;

int input_help_count(void);
input_key_help input_help_row(int k);

#endif

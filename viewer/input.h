/* input: the single path from an SDL event to a viewer command.
 *
 * Live events from SDL_PollEvent and scripted events built by script.c both
 * come through input_handle_event(), and mouse positions are read from the
 * event's own fields (never SDL_GetMouseState), so a replayed script does
 * exactly what the same clicks in a window would. */
#ifndef MSS_VIEWER_INPUT_H
#define MSS_VIEWER_INPUT_H

#include <SDL.h>

#include "app.h"

/* Returns 1 when the event changed the window size (the caller rebuilds
 * its render target), else 0. */
int input_handle_event(app* a, const SDL_Event* e);

/* One row of the key table: what docs/viewer.md and the help overlay list. */
typedef struct input_key_help {
  const char* keys;
  const char* action;
} input_key_help;

/* The help rows, terminated by a row of NULLs. */
const input_key_help* input_help(void);

#endif

/* SPDX-License-Identifier: MIT */
/* hud: the heads-up text (mode, K, sub-steps, integrator, damping flags,
 * energy, frame time, stability warnings), the status message and the help
 * overlay, drawn with SDL2_ttf over the world picture. */
#ifndef MSS_VIEWER_HUD_H
#define MSS_VIEWER_HUD_H

#include <SDL.h>
#include <SDL_ttf.h>

#include "app.h"

/* Finds and opens the monospace font: $MSS_VIEWER_FONT, then the path found
 * at configure time, then the usual Debian place. Returns NULL (and prints
 * what to do) when none opens. The caller owns the font (TTF_CloseFont). */
TTF_Font* hud_open_font(int point_size);

/* The font file hud_open_font uses (the panel's too), or NULL. */
const char* hud_font_path(void);

/* Room for one HUD line, with its terminating NUL. */
#define HUD_LINE_LEN 320

/* Formats the first HUD line into buf (also used for the state dump's
 * "hud" field, so tests can read what the user sees). */
void hud_status_line(const app* a, char* buf, size_t size);

/* Formats the second line: the step's failure, or a stability warning with
 * advice that can help, or nothing (buf ""). */
void hud_warning_line(const app* a, char* buf, size_t size);

/* Draws the HUD with `font` into `r`; nothing without a font. */
void hud_draw(SDL_Renderer* r, TTF_Font* font, const app* a);

/* Draws the help overlay when it is on: last, above the panel, so none of
 * it is hidden; nothing without a font. */
void hud_draw_help(SDL_Renderer* r, TTF_Font* font, const app* a);

#endif

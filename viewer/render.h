/* SPDX-License-Identifier: MIT */
/* render: the picture of the world, drawn with SDL's software renderer into
 * the SDL_Surface of a render target (main.c owns it; the app holds no SDL
 * handle). One code path for live and headless runs:
 * a live window only gets the finished surface blitted onto it, so a
 * screenshot is the same pixels whether or not a display exists. */
#ifndef MSS_VIEWER_RENDER_H
#define MSS_VIEWER_RENDER_H

#include <SDL.h>

#include "app.h"

/* Colours the tests look for (tests/viewer/test_screenshots.py). */
#define RENDER_FREE_RGB 40, 200, 60      /* free particle: green */
#define RENDER_NAILED_RGB 240, 220, 30   /* nailed: yellow */
#define RENDER_SELECTED_RGB 235, 40, 40  /* selected (attach, drag target): red */
#define RENDER_BACKGROUND_RGB 18, 20, 28
#define RENDER_STRIP_RGB 30, 33, 44      /* the HUD's and the message's strips */
#define RENDER_WALL_RGB 120, 124, 150    /* VIEW_WALL_PX thick, outside the box */
#define RENDER_ANCHOR_RGB 250, 250, 250  /* the drag's anchor: a ring and a cross */
#define RENDER_ANCHOR_PX 6
#define RENDER_OBSTACLE_RGB 150, 80, 205           /* obstacles: purple, filled */
#define RENDER_OBSTACLE_HIGHLIGHT_RGB 215, 150, 255 /* the selected or hovered one, and one being drawn */
#define RENDER_OBSTACLE_MIN_PX 1.0  /* a thin segment (radius 0), or any obstacle zoomed out, is this thick at least (half width, px) */
#define RENDER_ZERO_REST_SCALE_M 0.5     /* a spring of rest length 0 (the drag's) is coloured as strained by length / this */

/* Everything draws into `surface` through `renderer`, live or headless. */
typedef struct render_target {
  SDL_Surface* surface;
  SDL_Renderer* renderer;
} render_target;

/* (Re)creates the surface and software renderer for the view's size.
 * Returns 0 on success, -1 with SDL_GetError() set. */
int render_target_resize(render_target* t, const view* v);
void render_target_free(render_target* t);

/* Draws walls, obstacles, springs and particles (not the HUD) into t->surface. */
void render_world(render_target* t, const app* a);

/* Writes the surface as PNG through out_file (whole or not at all).
 * Returns 0, or -1 with err saying why ("PATH: File too large"). */
int render_save_png(render_target* t, const char* path, char* err, size_t err_size);

#endif

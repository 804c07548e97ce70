/* render: the picture of the world, drawn with SDL's software renderer into
 * an SDL_Surface that the app owns. One code path for live and headless runs:
 * a live window only gets the finished surface blitted onto it, so a
 * screenshot is the same pixels whether or not a display exists. */
#ifndef MSS_VIEWER_RENDER_H
#define MSS_VIEWER_RENDER_H

#include "app.h"

/* Colours the tests look for (tests/viewer/test_screenshots.py). */
#define RENDER_FREE_RGB 40, 200, 60      /* free particle: green */
#define RENDER_NAILED_RGB 240, 220, 30   /* nailed: yellow */
#define RENDER_SELECTED_RGB 235, 40, 40  /* selected (attach, drag target): red */
#define RENDER_BACKGROUND_RGB 18, 20, 28
#define RENDER_WALL_RGB 120, 124, 150
#define RENDER_WALL_PX 3                 /* wall thickness drawn inside the box edge */

/* (Re)creates the surface and software renderer for the app's view size.
 * Returns 0 on success, -1 with SDL_GetError() set. */
int render_target_resize(app* a);
void render_target_free(app* a);

/* Draws walls, springs and particles (not the HUD) into a->surface. */
void render_world(app* a);

/* Writes the surface as PNG. Returns 0 on success. */
int render_save_png(app* a, const char* path);

#endif

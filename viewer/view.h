/* view: the one place where screen pixels and world metres meet.
 *
 * The world box follows the window: x in [-aspect, aspect], y in [-1, 1],
 * aspect = W / H, so one metre is H / 2 pixels on both axes and the box fills
 * the window exactly. Every mouse position and every drawn shape goes through
 * these functions, so a resize changes the mapping in one place only. */
#ifndef MSS_VIEWER_VIEW_H
#define MSS_VIEWER_VIEW_H

#include "mss/types.h"

/* Window sides in pixels: the view keeps at least VIEW_MIN_PX; the command
 * line and scripts take up to VIEW_MAX_PX. */
#define VIEW_MIN_PX 16
#define VIEW_MAX_PX 16384

typedef struct view {
  int width, height; /* window (and render surface) size in pixels */
} view;

/* The specification's map: x = 2 (sx / W - 0.5) aspect, y = -2 (sy / H - 0.5). */
void view_screen_to_world(const view* v, double sx, double sy, double* x, double* y);

/* The inverse map, in (fractional) pixels. */
void view_world_to_screen(const view* v, double x, double y, double* sx, double* sy);

/* Pixels per metre (the same on both axes). */
double view_scale(const view* v);

/* The wall box for this window size. */
mss_walls view_walls(const view* v);

#endif

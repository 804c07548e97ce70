/* SPDX-License-Identifier: MIT */
/* view: the one place where screen pixels and world metres meet.
 *
 * The window is cut into rooms that never overlap: the HUD's strip at the
 * top (VIEW_HUD_PX), the message strip at the bottom (VIEW_MESSAGE_PX), the
 * parameter panel on the right when it is shown (VIEW_PANEL_PX, at most half
 * the window), and the scene's room, the rest. The walls are drawn in a
 * margin of VIEW_WALL_PX around the scene's box, outside it, so a particle
 * resting on a wall shows whole.
 *
 * The box follows the scene's room: x in [-aspect, aspect], y in [-1, 1],
 * aspect = box width / box height, so at zoom 1 one metre is box height / 2
 * pixels on both axes and the box fills the room exactly. Zoom and pan move
 * the camera only (the walls stay): the box's centre point (cx, cy) is at
 * the room's centre and a metre is zoom * box height / 2 pixels. Every mouse
 * position and every drawn shape goes through these functions. */
#ifndef MSS_VIEWER_VIEW_H
#define MSS_VIEWER_VIEW_H

#include "mss/types.h"

#ifdef __cplusplus
extern "C" { /* panel.cpp */
#endif

/* Window sides in pixels: the view keeps at least VIEW_MIN_PX; the command
 * line and scripts take up to VIEW_MAX_PX. */
#define VIEW_MIN_PX 16
#define VIEW_MAX_PX 16384
#define VIEW_HUD_PX 40      /* two lines of the HUD's 14 px font */
#define VIEW_MESSAGE_PX 22  /* one line */
#define VIEW_PANEL_PX 330   /* the parameter panel's width, when shown */
#define VIEW_WALL_PX 3      /* the walls' thickness, drawn outside the box */
#define VIEW_MIN_BOX_PX 8   /* the box keeps at least this, however small the window */
#define VIEW_ZOOM_MIN 0.05
#define VIEW_ZOOM_MAX 200.0

typedef struct view {
  int width, height; /* window (and render surface) size in pixels */
  int panel;         /* the panel is shown */
  double zoom;       /* 1: the box fills the scene's room */
  double cx, cy;     /* m: the world point at the room's centre */
} view;

typedef struct view_rect {
  int x, y, w, h;
} view_rect;

/* A view of a width x height window: zoom 1, centred, no panel. */
view view_make(int width, int height);

/* The rooms, in pixels: the scene's box at zoom 1 (walls outside it), the
 * HUD strip, the message strip and the panel (w 0 when hidden). */
view_rect view_box(const view* v);
view_rect view_hud(const view* v);
view_rect view_message(const view* v);
view_rect view_panel(const view* v);

/* Pixel -> metres and back, zoom and pan included. */
void view_screen_to_world(const view* v, double sx, double sy, double* x, double* y);
void view_world_to_screen(const view* v, double x, double y, double* sx, double* sy);

/* Pixels per metre (the same on both axes), zoom included. */
double view_scale(const view* v);

/* The wall box for this window and panel (zoom and pan leave it alone). */
mss_walls view_walls(const view* v);

/* Zoom by factor about the pixel (sx, sy), which stays over the same world
 * point; clamped to [VIEW_ZOOM_MIN, VIEW_ZOOM_MAX]. */
void view_zoom_at(view* v, double sx, double sy, double factor);

/* Moves the picture by (dx, dy) pixels. */
void view_pan(view* v, double dx, double dy);

#ifdef __cplusplus
}
#endif

#endif

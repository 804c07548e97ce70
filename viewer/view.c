/* SPDX-License-Identifier: MIT */
/* view: the window's rooms and the screen <-> world map (see view.h). */
#include "view.h"

view view_make(int width, int height) {
  view v;
  v.width = width;
  v.height = height;
  v.panel = 0;
  v.zoom = 1.0;
  v.cx = 0.0;
  v.cy = 0.0;
  return v;
}

static int panel_px(const view* v) {
  if (!v->panel) return 0;
  return v->width / 2 < VIEW_PANEL_PX ? v->width / 2 : VIEW_PANEL_PX;
}

static int at_least(int value, int floor) { return value < floor ? floor : value; }

view_rect view_box(const view* v) {
  view_rect r;
  r.x = VIEW_WALL_PX;
  r.y = VIEW_HUD_PX + VIEW_WALL_PX;
  r.w = at_least(v->width - panel_px(v) - 2 * VIEW_WALL_PX, VIEW_MIN_BOX_PX);
  r.h = at_least(v->height - VIEW_HUD_PX - VIEW_MESSAGE_PX - 2 * VIEW_WALL_PX, VIEW_MIN_BOX_PX);
  return r;
}

view_rect view_hud(const view* v) {
  view_rect r = {0, 0, 0, VIEW_HUD_PX};
  r.w = v->width - panel_px(v);
  return r;
}

view_rect view_message(const view* v) {
  view_rect r = {0, 0, 0, VIEW_MESSAGE_PX};
  r.y = v->height - VIEW_MESSAGE_PX;
  r.w = v->width - panel_px(v);
  return r;
}

view_rect view_panel(const view* v) {
  view_rect r = {0, 0, 0, 0};
  r.w = panel_px(v);
  r.x = v->width - r.w;
  r.h = v->height;
  return r;
}

double view_scale(const view* v) { return 0.5 * (double)view_box(v).h * v->zoom; }

void view_screen_to_world(const view* v, double sx, double sy, double* x, double* y) {
  const view_rect b = view_box(v);
  const double s = view_scale(v);
  *x = v->cx + (sx - (b.x + 0.5 * b.w)) / s;
  *y = v->cy - (sy - (b.y + 0.5 * b.h)) / s;
}

void view_world_to_screen(const view* v, double x, double y, double* sx, double* sy) {
  const view_rect b = view_box(v);
  const double s = view_scale(v);
  *sx = b.x + 0.5 * b.w + (x - v->cx) * s;
  *sy = b.y + 0.5 * b.h - (y - v->cy) * s;
}

mss_walls view_walls(const view* v) {
  const view_rect b = view_box(v);
  const double aspect = (double)b.w / (double)b.h;
  mss_walls walls;
  walls.xmin = -aspect;
  walls.xmax = aspect;
  walls.ymin = -1.0;
  walls.ymax = 1.0;
  return walls;
}

void view_zoom_at(view* v, double sx, double sy, double factor) {
  double x0, y0, x1, y1, z = v->zoom * factor;
  if (!(factor > 0.0)) return;
  z = z < VIEW_ZOOM_MIN ? VIEW_ZOOM_MIN : z > VIEW_ZOOM_MAX ? VIEW_ZOOM_MAX : z;
  view_screen_to_world(v, sx, sy, &x0, &y0);
  v->zoom = z;
  view_screen_to_world(v, sx, sy, &x1, &y1);
  /* the point under the cursor stays there */
  v->cx += x0 - x1;
  v->cy += y0 - y1;
}

void view_pan(view* v, double dx, double dy) {
  const double s = view_scale(v);
  v->cx -= dx / s;
  v->cy += dy / s;
}

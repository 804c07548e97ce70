/* view: screen <-> world mapping (see view.h for the formulas). */
#include "view.h"

void view_screen_to_world(const view* v, double sx, double sy, double* x, double* y) {
  double aspect = (double)v->width / (double)v->height;
  *x = 2.0 * (sx / (double)v->width - 0.5) * aspect;
  *y = -2.0 * (sy / (double)v->height - 0.5);
}

void view_world_to_screen(const view* v, double x, double y, double* sx, double* sy) {
  double aspect = (double)v->width / (double)v->height;
  *sx = (x / (2.0 * aspect) + 0.5) * (double)v->width;
  *sy = (0.5 - y / 2.0) * (double)v->height;
}

double view_scale(const view* v) { return 0.5 * (double)v->height; }

mss_walls view_walls(const view* v) {
  double aspect = (double)v->width / (double)v->height;
  mss_walls walls;
  walls.xmin = -aspect;
  walls.xmax = aspect;
  walls.ymin = -1.0;
  walls.ymax = 1.0;
  return walls;
}

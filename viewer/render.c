/* SPDX-License-Identifier: MIT */
/* render: walls, obstacles, springs and particles into a render target's software surface. */
#include "render.h"

#include <SDL_image.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>

#include "out_file.h"

int render_target_resize(render_target* t, const view* v) {
  render_target_free(t);
  /* ARGB8888 with opaque alpha everywhere: what the software renderer draws
   * fastest and what IMG_SavePNG writes without surprises */
  t->surface = SDL_CreateRGBSurfaceWithFormat(0, v->width, v->height, 32, SDL_PIXELFORMAT_ARGB8888);
  if (!t->surface) return -1;
  t->renderer = SDL_CreateSoftwareRenderer(t->surface);
  if (!t->renderer) return -1;
  return 0;
}

void render_target_free(render_target* t) {
  if (t->renderer) SDL_DestroyRenderer(t->renderer);
  if (t->surface) SDL_FreeSurface(t->surface);
  t->renderer = NULL;
  t->surface = NULL;
}

/* Filled discs are drawn as one rectangle per pixel row; rows are batched
 * per colour, since one SDL call per row would dominate a 10000-particle cloth. */
#define RECT_BATCH 4096
typedef struct rect_batch {
  SDL_Rect rects[RECT_BATCH];
  int count;
} rect_batch;

static void batch_flush(SDL_Renderer* r, rect_batch* b) {
  if (b->count > 0) SDL_RenderFillRects(r, b->rects, b->count);
  b->count = 0;
}

/* Only the rows inside the w x h surface are drawn, so a huge disc costs at
 * most h rows. The caller keeps cx, cy and radius within a few surface sizes
 * of it, so no int arithmetic here can overflow. */
static void batch_disc(SDL_Renderer* r, rect_batch* b, int cx, int cy, int radius, int w, int h) {
  int dy, lo = -radius, hi = radius;
  if (cy + lo < 0) lo = -cy;
  if (cy + hi > h - 1) hi = h - 1 - cy;
  for (dy = lo; dy <= hi; ++dy) {
    /* +0.5: a disc of radius R covers pixel centres up to R + 1/2 away,
     * so a 1-pixel radius still draws a plus, not a dot */
    double span = (radius + 0.5) * (radius + 0.5) - (double)dy * dy;
    int half = (int)floor(sqrt(span > 0.0 ? span : 0.0));
    SDL_Rect* rc;
    if (half > w) half = w; /* wider than the surface: the clip does the rest */
    if (b->count == RECT_BATCH) batch_flush(r, b);
    rc = &b->rects[b->count++];
    rc->x = cx - half;
    rc->y = cy + dy;
    rc->w = 2 * half + 1;
    rc->h = 1;
  }
}

static int round_px(double v) { return (int)floor(v + 0.5); }

/* A segment is drawn only when its box meets the window (zoomed in, most of
 * a cloth is off screen) and its ends are small enough to become ints. */
static int line_visible(const app* a, double x0, double y0, double x1, double y1) {
  const double w = a->view.width, h = a->view.height, big = 4.0 * (w + h);
  if ((x0 < 0.0 && x1 < 0.0) || (x0 > w && x1 > w) || (y0 < 0.0 && y1 < 0.0) || (y0 > h && y1 > h)) return 0;
  return fabs(x0) < big && fabs(x1) < big && fabs(y0) < big && fabs(y1) < big;
}

/* Strain colour: grey at rest, towards orange stretched, towards blue
 * compressed; saturates at 50% strain. Hues chosen apart from the particle
 * colours so a screenshot test never confuses a spring with a particle. */
static void spring_colour(double strain, Uint8* r, Uint8* g, Uint8* b) {
  double t = strain / 0.5;
  if (t > 1.0) t = 1.0;
  if (t < -1.0) t = -1.0;
  if (t >= 0.0) {
    *r = (Uint8)(170 + 85 * t);
    *g = (Uint8)(170 - 40 * t);
    *b = (Uint8)(190 - 150 * t);
  } else {
    *r = (Uint8)(170 + 110 * t);
    *g = (Uint8)(170 + 10 * t);
    *b = (Uint8)(190 - 65 * t);
  }
}

/* The walls, drawn in the margin outside the world's box, so a particle
 * resting on one shows whole. From the world's walls (not the window), so a
 * wall that failed to follow the window would show. */
static void draw_walls(SDL_Renderer* r, const app* a) {
  const mss_world_def def = app_def(a);
  const int t = VIEW_WALL_PX;
  double x0, y0, x1, y1;
  SDL_Rect rc[4];
  if (!def.has_walls) return;
  view_world_to_screen(&a->view, def.walls.xmin, def.walls.ymax, &x0, &y0);
  view_world_to_screen(&a->view, def.walls.xmax, def.walls.ymin, &x1, &y1);
  {
    /* the box's pixels are [l, rgt) x [top, bot); the walls lie just outside */
    const double big = 4.0 * (a->view.width + a->view.height);
    const int l = round_px(x0 < -big ? -big : x0), top = round_px(y0 < -big ? -big : y0);
    const int rgt = round_px(x1 > big ? big : x1), bot = round_px(y1 > big ? big : y1);
    rc[0].x = l - t; rc[0].y = top - t; rc[0].w = rgt - l + 2 * t; rc[0].h = t; /* ceiling */
    rc[1].x = l - t; rc[1].y = bot; rc[1].w = rgt - l + 2 * t; rc[1].h = t;     /* floor */
    rc[2].x = l - t; rc[2].y = top; rc[2].w = t; rc[2].h = bot - top;           /* left */
    rc[3].x = rgt; rc[3].y = top; rc[3].w = t; rc[3].h = bot - top;             /* right */
  }
  SDL_SetRenderDrawColor(r, RENDER_WALL_RGB, 255);
  SDL_RenderFillRects(r, rc, 4);
}

/* ---- obstacles: filled in doubles, one pixel row at a time, so any zoom
 * (a circle far larger than the window, a box far off screen) costs at most
 * one rect per row of the window and never overflows an int. */

/* The rows [*lo, *hi] of the surface that [ymin, ymax] covers (pixel rows at
 * their centres, as round_px places a disc); 0 when none. */
static int rows_of(double ymin, double ymax, int h, int* lo, int* hi) {
  double a = ceil(ymin - 0.5), b = floor(ymax + 0.5);
  if (a < 0.0) a = 0.0;
  if (b > h - 1) b = h - 1;
  if (!(a <= b)) return 0;
  *lo = (int)a;
  *hi = (int)b;
  return 1;
}

/* One row's span [x0, x1] (doubles) as a rect, clamped to the surface's width. */
static void batch_span(SDL_Renderer* r, rect_batch* b, double x0, double x1, int y, int w) {
  SDL_Rect* rc;
  int l, rr;
  if (x1 < -1.0 || x0 > w + 1.0) return;
  if (x0 < -1.0) x0 = -1.0;
  if (x1 > w + 1.0) x1 = w + 1.0;
  l = round_px(x0);
  rr = round_px(x1);
  if (rr < l) rr = l;
  if (b->count == RECT_BATCH) batch_flush(r, b);
  rc = &b->rects[b->count++];
  rc->x = l;
  rc->y = y;
  rc->w = rr - l + 1;
  rc->h = 1;
}

/* A disc of radius rad px about (cx, cy) px. */
static void fill_disc(SDL_Renderer* r, rect_batch* b, double cx, double cy, double rad, int w, int h) {
  int y, lo, hi;
  if (!rows_of(cy - rad, cy + rad, h, &lo, &hi)) return;
  for (y = lo; y <= hi; ++y) {
    const double dy = y - cy, span = (rad + 0.5) * (rad + 0.5) - dy * dy;
    double half;
    if (span < 0.0) continue;
    half = sqrt(span);
    batch_span(r, b, cx - half, cx + half, y, w);
  }
}

/* A convex polygon of n corners (px, in order). */
static void fill_convex(SDL_Renderer* r, rect_batch* b, const double* xs, const double* ys, int n, int w, int h) {
  double ymin = ys[0], ymax = ys[0];
  int k, y, lo, hi;
  for (k = 1; k < n; ++k) {
    ymin = ys[k] < ymin ? ys[k] : ymin;
    ymax = ys[k] > ymax ? ys[k] : ymax;
  }
  if (!rows_of(ymin, ymax, h, &lo, &hi)) return;
  for (y = lo; y <= hi; ++y) {
    double x0 = INFINITY, x1 = -INFINITY;
    const double yc = y < ymin ? ymin : y > ymax ? ymax : (double)y; /* a row past a thin edge still gets its pixel */
    for (k = 0; k < n; ++k) {
      const double ax = xs[k], ay = ys[k], bx = xs[(k + 1) % n], by = ys[(k + 1) % n];
      double x;
      if ((yc < ay && yc < by) || (yc > ay && yc > by)) continue;
      x = ay == by ? ax : ax + (yc - ay) * (bx - ax) / (by - ay);
      if (ay == by) {
        x0 = fmin(x0, fmin(ax, bx));
        x1 = fmax(x1, fmax(ax, bx));
      } else {
        x0 = fmin(x0, x);
        x1 = fmax(x1, x);
      }
    }
    if (x0 <= x1) batch_span(r, b, x0, x1, y, w);
  }
}

/* One obstacle of the world's geometry (metres) in the colour set. */
static void fill_obstacle(SDL_Renderer* r, rect_batch* b, const app* a, int kind, const double* g) {
  const double scale = view_scale(&a->view);
  const int w = a->view.width, h = a->view.height;
  double sx, sy, ex, ey;
  view_world_to_screen(&a->view, g[0], g[1], &sx, &sy);
  if (kind == MSS_OBSTACLE_CIRCLE) {
    fill_disc(r, b, sx, sy, fmax(g[2] * scale, RENDER_OBSTACLE_MIN_PX), w, h);
  } else if (kind == MSS_OBSTACLE_SEGMENT) {
    /* a capsule: the band along the segment and a disc at each end */
    const double rad = fmax(g[4] * scale, RENDER_OBSTACLE_MIN_PX);
    double len, nx, ny, xs[4], ys[4];
    view_world_to_screen(&a->view, g[2], g[3], &ex, &ey);
    len = hypot(ex - sx, ey - sy);
    if (len > 0.0) {
      nx = -(ey - sy) / len * rad;
      ny = (ex - sx) / len * rad;
      xs[0] = sx + nx; ys[0] = sy + ny;
      xs[1] = ex + nx; ys[1] = ey + ny;
      xs[2] = ex - nx; ys[2] = ey - ny;
      xs[3] = sx - nx; ys[3] = sy - ny;
      fill_convex(r, b, xs, ys, 4, w, h);
    }
    if (g[4] > 0.0 || len == 0.0) {
      fill_disc(r, b, sx, sy, rad, w, h);
      fill_disc(r, b, ex, ey, rad, w, h);
    }
  } else if (kind == MSS_OBSTACLE_BOX) {
    /* the corners turned by the angle (counter-clockwise in the world: y is up) */
    const double c = cos(g[4]), s = sin(g[4]);
    const double hw = fmax(g[2] * scale, RENDER_OBSTACLE_MIN_PX), hh = fmax(g[3] * scale, RENDER_OBSTACLE_MIN_PX);
    static const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    double xs[4], ys[4];
    int k;
    for (k = 0; k < 4; ++k) {
      const double u = corner[k][0] * hw, v = corner[k][1] * hh;
      xs[k] = sx + u * c - v * s;
      ys[k] = sy - (u * s + v * c);
    }
    fill_convex(r, b, xs, ys, 4, w, h);
  }
}

/* Obstacles under the springs and particles: the plain ones, then the
 * selected and hovered one and the obstacle being drawn, lighter. */
static void draw_obstacles(SDL_Renderer* r, const app* a) {
  static rect_batch batch; /* 64 KiB: kept off the stack */
  const int32_t n = mss_world_obstacle_count(a->world);
  const uint8_t* kinds = mss_world_obstacle_kinds(a->world);
  const double* geometry = mss_world_obstacle_geometry(a->world);
  const int32_t hovered = app_hovered_obstacle(a);
  mss_obstacle_kind kind;
  double drawn[MSS_OBSTACLE_GEOMETRY];
  int32_t i;
  SDL_SetRenderDrawColor(r, RENDER_OBSTACLE_RGB, 255);
  for (i = 0; i < n; ++i) {
    if (i == hovered || i == a->obstacle_selected) continue;
    fill_obstacle(r, &batch, a, kinds[i], geometry + (size_t)i * MSS_OBSTACLE_GEOMETRY);
  }
  batch_flush(r, &batch);
  SDL_SetRenderDrawColor(r, RENDER_OBSTACLE_HIGHLIGHT_RGB, 255);
  for (i = 0; i < n; ++i) {
    if (i != hovered && i != a->obstacle_selected) continue;
    fill_obstacle(r, &batch, a, kinds[i], geometry + (size_t)i * MSS_OBSTACLE_GEOMETRY);
  }
  if (app_drawn_obstacle(a, &kind, drawn)) fill_obstacle(r, &batch, a, kind, drawn);
  batch_flush(r, &batch);
}

/* A spring's strain for its colour; a spring of rest length 0 (the drag's)
 * counts its length against RENDER_ZERO_REST_SCALE_M. */
static double strain_of(double len, double rest) {
  return rest > 0.0 ? (len - rest) / rest : len / RENDER_ZERO_REST_SCALE_M;
}

static void draw_springs(SDL_Renderer* r, const app* a) {
  const double* p = mss_world_positions_const(a->world);
  const int32_t* ends = mss_world_spring_ends(a->world);
  const double* rest = mss_world_rest_lengths(a->world);
  int32_t n = mss_world_spring_count(a->world);
  int32_t s;
  for (s = 0; s < n; ++s) {
    int32_t i = ends[2 * s], j = ends[2 * s + 1];
    double dx = p[2 * j] - p[2 * i], dy = p[2 * j + 1] - p[2 * i + 1];
    double x0, y0, x1, y1;
    Uint8 cr, cg, cb;
    spring_colour(strain_of(sqrt(dx * dx + dy * dy), rest[s]), &cr, &cg, &cb);
    SDL_SetRenderDrawColor(r, cr, cg, cb, 255);
    view_world_to_screen(&a->view, p[2 * i], p[2 * i + 1], &x0, &y0);
    view_world_to_screen(&a->view, p[2 * j], p[2 * j + 1], &x1, &y1);
    if (!line_visible(a, x0, y0, x1, y1)) continue;
    SDL_RenderDrawLine(r, round_px(x0), round_px(y0), round_px(x1), round_px(y1));
  }
}

/* The drag's anchor (the last particle while a drag is on): a ring with a
 * cross, RENDER_ANCHOR_PX in radius, so it shows at any zoom. */
static void draw_anchor(SDL_Renderer* r, const app* a) {
  const int32_t n = mss_world_particle_count(a->world);
  const double* p = mss_world_positions_const(a->world);
  const int k = RENDER_ANCHOR_PX;
  double sx, sy;
  int cx, cy, step;
  SDL_Point ring[33];
  if (mss_world_drag_target(a->world) < 0 || n < 1) return;
  view_world_to_screen(&a->view, p[2 * (n - 1)], p[2 * (n - 1) + 1], &sx, &sy);
  if (!line_visible(a, sx, sy, sx, sy)) return;
  cx = round_px(sx);
  cy = round_px(sy);
  for (step = 0; step <= 32; ++step) {
    const double t = 6.283185307179586 * step / 32.0;
    ring[step].x = cx + round_px(k * cos(t));
    ring[step].y = cy + round_px(k * sin(t));
  }
  SDL_SetRenderDrawColor(r, RENDER_ANCHOR_RGB, 255);
  SDL_RenderDrawLines(r, ring, 33);
  SDL_RenderDrawLine(r, cx - k, cy, cx + k, cy);
  SDL_RenderDrawLine(r, cx, cy - k, cx, cy + k);
}

static int is_selected(const app* a, int32_t i) {
  int k;
  if (a->mode == MODE_ATTACH) {
    for (k = 0; k < a->selection_count; ++k) {
      if (a->selection[k] == i) return 1;
    }
  }
  return i == mss_world_drag_target(a->world);
}

/* Three passes, one per colour, so each colour is one batch of rects. */
static void draw_particles(SDL_Renderer* r, const app* a) {
  static rect_batch batch; /* 64 KiB: kept off the stack */
  const double* p = mss_world_positions_const(a->world);
  const double* radius = mss_world_radii_const(a->world);
  const uint8_t* nailed = mss_world_nailed_const(a->world);
  int32_t n = mss_world_particle_count(a->world);
  double scale = view_scale(&a->view);
  int pass;
  for (pass = 0; pass < 3; ++pass) {
    int32_t i;
    if (pass == 0) SDL_SetRenderDrawColor(r, RENDER_FREE_RGB, 255);
    if (pass == 1) SDL_SetRenderDrawColor(r, RENDER_NAILED_RGB, 255);
    if (pass == 2) SDL_SetRenderDrawColor(r, RENDER_SELECTED_RGB, 255);
    for (i = 0; i < n; ++i) {
      int which = is_selected(a, i) ? 2 : (nailed[i] ? 1 : 0);
      double sx, sy;
      int rad;
      if (which != pass) continue;
      view_world_to_screen(&a->view, p[2 * i], p[2 * i + 1], &sx, &sy);
      {
        /* in doubles first: a particle far off screen, or huge, is skipped or
         * clamped before anything becomes an int */
        const double rpx = radius[i] * scale;
        const double wmax = a->view.width, hmax = a->view.height;
        if (!(sx + rpx >= -1.0 && sx - rpx <= wmax + 1.0 && sy + rpx >= -1.0 && sy - rpx <= hmax + 1.0)) continue;
        rad = rpx > 4.0 * (wmax + hmax) ? (int)(4.0 * (wmax + hmax)) : round_px(rpx);
      }
      if (rad < 1) rad = 1;
      batch_disc(r, &batch, round_px(sx), round_px(sy), rad, a->view.width, a->view.height);
    }
    batch_flush(r, &batch);
  }
}

void render_world(render_target* t, const app* a) {
  SDL_Renderer* r = t->renderer;
  const view_rect b = view_box(&a->view);
  SDL_Rect room;
  SDL_RenderSetClipRect(r, NULL);
  SDL_SetRenderDrawBlendMode(r, SDL_BLENDMODE_NONE);
  SDL_SetRenderDrawColor(r, RENDER_STRIP_RGB, 255);
  SDL_RenderClear(r);
  /* the scene's room: the box and its wall margin, nothing drawn beyond */
  room.x = b.x - VIEW_WALL_PX;
  room.y = b.y - VIEW_WALL_PX;
  room.w = b.w + 2 * VIEW_WALL_PX;
  room.h = b.h + 2 * VIEW_WALL_PX;
  SDL_SetRenderDrawColor(r, RENDER_BACKGROUND_RGB, 255);
  SDL_RenderFillRect(r, &room);
  SDL_RenderSetClipRect(r, &room);
  draw_walls(r, a);
  draw_obstacles(r, a);
  draw_springs(r, a);
  draw_particles(r, a);
  draw_anchor(r, a);
  SDL_RenderSetClipRect(r, NULL);
}

int render_save_png(render_target* t, const char* path, char* err, size_t err_size) {
  out_file o;
  SDL_RWops* rw;
  int failed;
  /* the software renderer batches commands: flush them into the surface */
  SDL_RenderFlush(t->renderer);
  if (out_file_open(&o, path, err, err_size) != 0) return -1;
  errno = 0;
  rw = SDL_RWFromFP(o.f, SDL_FALSE);
  failed = !rw || IMG_SavePNG_RW(t->surface, rw, 1) != 0 || ferror(o.f);
  if (failed && errno == 0) {
    /* not a write error of the file's: SDL's own words */
    snprintf(err, err_size, "%s: %s", path, SDL_GetError());
    out_file_commit(&o, path, 1, NULL, 0);
    return -1;
  }
  return out_file_commit(&o, path, failed, err, err_size);
}

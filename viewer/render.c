/* render: walls, springs and particles into a render target's software surface. */
#include "render.h"

#include <SDL_image.h>
#include <math.h>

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

static void draw_walls(SDL_Renderer* r, const app* a) {
  mss_world_def def;
  double x0, y0, x1, y1;
  SDL_Rect rc[4];
  int t = RENDER_WALL_PX;
  if (mss_world_get_def(a->world, &def) != MSS_OK || !def.has_walls) return;
  /* from the world's walls (not the window), so a wall that failed to follow
   * the window would show */
  view_world_to_screen(&a->view, def.walls.xmin, def.walls.ymax, &x0, &y0);
  view_world_to_screen(&a->view, def.walls.xmax, def.walls.ymin, &x1, &y1);
  {
    int l = round_px(x0), top = round_px(y0), rgt = round_px(x1) - 1, bot = round_px(y1) - 1;
    rc[0].x = l; rc[0].y = top; rc[0].w = rgt - l + 1; rc[0].h = t;           /* ceiling */
    rc[1].x = l; rc[1].y = bot - t + 1; rc[1].w = rgt - l + 1; rc[1].h = t;   /* floor */
    rc[2].x = l; rc[2].y = top; rc[2].w = t; rc[2].h = bot - top + 1;         /* left */
    rc[3].x = rgt - t + 1; rc[3].y = top; rc[3].w = t; rc[3].h = bot - top + 1; /* right */
  }
  SDL_SetRenderDrawColor(r, RENDER_WALL_RGB, 255);
  SDL_RenderFillRects(r, rc, 4);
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
    double len = sqrt(dx * dx + dy * dy);
    double strain = rest[s] > 0.0 ? (len - rest[s]) / rest[s] : 0.0;
    double x0, y0, x1, y1;
    Uint8 cr, cg, cb;
    spring_colour(strain, &cr, &cg, &cb);
    SDL_SetRenderDrawColor(r, cr, cg, cb, 255);
    view_world_to_screen(&a->view, p[2 * i], p[2 * i + 1], &x0, &y0);
    view_world_to_screen(&a->view, p[2 * j], p[2 * j + 1], &x1, &y1);
    SDL_RenderDrawLine(r, round_px(x0), round_px(y0), round_px(x1), round_px(y1));
  }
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
  SDL_SetRenderDrawBlendMode(r, SDL_BLENDMODE_NONE);
  SDL_SetRenderDrawColor(r, RENDER_BACKGROUND_RGB, 255);
  SDL_RenderClear(r);
  draw_walls(r, a);
  draw_springs(r, a);
  draw_particles(r, a);
}

int render_save_png(render_target* t, const char* path) {
  /* the software renderer batches commands: flush them into the surface */
  SDL_RenderFlush(t->renderer);
  return IMG_SavePNG(t->surface, path) == 0 ? 0 : -1;
}

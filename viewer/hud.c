/* hud: heads-up text and help overlay (see hud.h). */
#include "hud.h"

#include <stdio.h>
#include <stdlib.h>

#include "input.h"

/* the usual Debian place */
#define HUD_DEBIAN_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf"

#ifndef MSS_VIEWER_FONT_PATH
#define MSS_VIEWER_FONT_PATH HUD_DEBIAN_FONT
#endif

TTF_Font* hud_open_font(int point_size) {
  const char* candidates[3];
  int i;
  candidates[0] = getenv("MSS_VIEWER_FONT");
  candidates[1] = MSS_VIEWER_FONT_PATH;
  candidates[2] = HUD_DEBIAN_FONT;
  for (i = 0; i < 3; ++i) {
    TTF_Font* f;
    if (!candidates[i] || !candidates[i][0]) continue;
    f = TTF_OpenFont(candidates[i], point_size);
    if (f) return f;
  }
  fprintf(stderr,
          "mss-viewer: cannot open a font (tried $MSS_VIEWER_FONT, %s): install fonts-dejavu-core "
          "or set MSS_VIEWER_FONT to a .ttf file\n",
          MSS_VIEWER_FONT_PATH);
  return NULL;
}

void hud_status_line(const app* a, char* buf, size_t size) {
  mss_energy e;
  char steps[32];
  char frame_time[32];
  char k_text[32];
  if (mss_world_energy(a->world, &e) != MSS_OK) e.total = 0.0;
  if (a->auto_substeps) {
    snprintf(steps, sizeof steps, "N auto(%d)", a->substeps_used);
  } else {
    snprintf(steps, sizeof steps, "N %d", a->substeps);
  }
  {
    /* the world's K: in steps of 0.1 inside the keys' range, as it is outside it */
    const double k = app_world_stiffness(a);
    snprintf(k_text, sizeof k_text, app_stiffness_in_key_range(k) ? "%.1f" : "%.3g", k);
  }
  /* wall-clock frame time would make headless screenshots differ run to run */
  if (a->headless) {
    snprintf(frame_time, sizeof frame_time, "t %.2f s", app_sim_time(a));
  } else {
    snprintf(frame_time, sizeof frame_time, "%.1f ms", a->frame_ms);
  }
  snprintf(buf, size, "%s | K %s | %s | %s | P %s S %s G %s | E %.4g J | %s%s", app_mode_name(a->mode),
           k_text, steps, mss_integrator_name(a->integrator), a->point_damping ? "on" : "off",
           a->spring_damping ? "on" : "off", a->gravity ? "on" : "off", e.total, frame_time,
           a->paused ? " | PAUSED" : "");
}

/* A translucent box under text. */
static void fill_box(SDL_Renderer* r, const SDL_Rect* box, Uint8 red, Uint8 green, Uint8 blue, Uint8 alpha) {
  SDL_SetRenderDrawBlendMode(r, SDL_BLENDMODE_BLEND);
  SDL_SetRenderDrawColor(r, red, green, blue, alpha);
  SDL_RenderFillRect(r, box);
}

/* Draws one line of text at (x, y) over a dark box; returns its height. */
static int draw_text(SDL_Renderer* r, TTF_Font* font, int x, int y, const char* text, SDL_Color colour) {
  SDL_Surface* s;
  SDL_Texture* t;
  SDL_Rect dst, box;
  if (!font || !text[0]) return 0;
  s = TTF_RenderUTF8_Blended(font, text, colour);
  if (!s) return 0;
  t = SDL_CreateTextureFromSurface(r, s);
  dst.x = x;
  dst.y = y;
  dst.w = s->w;
  dst.h = s->h;
  box.x = x - 3;
  box.y = y;
  box.w = s->w + 6;
  box.h = s->h;
  fill_box(r, &box, 0, 0, 0, 160);
  if (t) {
    SDL_RenderCopy(r, t, NULL, &dst);
    SDL_DestroyTexture(t);
  }
  SDL_FreeSurface(s);
  return dst.h;
}

static void draw_help(SDL_Renderer* r, TTF_Font* font, const app* a) {
  const input_key_help* rows = input_help();
  const SDL_Color key_colour = {255, 230, 120, 255};
  const SDL_Color text_colour = {230, 230, 230, 255};
  int line = TTF_FontLineSkip(font);
  int n = 0, i, x0, y0;
  SDL_Rect box;
  int key_w = 0, text_w = 0;
  while (rows[n].keys) {
    int w = 0, h = 0;
    TTF_SizeUTF8(font, rows[n].keys, &w, &h);
    if (w > key_w) key_w = w;
    TTF_SizeUTF8(font, rows[n].action, &w, &h);
    if (w > text_w) text_w = w;
    ++n;
  }
  key_w += 16;
  box.w = key_w + text_w + 24;
  box.h = (n + 2) * line;
  box.x = (a->view.width - box.w) / 2;
  box.y = (a->view.height - box.h) / 2;
  if (box.x < 0) box.x = 0;
  if (box.y < 0) box.y = 0;
  fill_box(r, &box, 10, 10, 20, 220);
  x0 = box.x + 12;
  y0 = box.y + line / 2;
  draw_text(r, font, x0, y0, "mss-viewer keys (mouse: left button)", text_colour);
  for (i = 0; i < n; ++i) {
    int y = y0 + (i + 1) * line;
    draw_text(r, font, x0, y, rows[i].keys, key_colour);
    draw_text(r, font, x0 + key_w, y, rows[i].action, text_colour);
  }
}

void hud_draw(SDL_Renderer* r, TTF_Font* font, const app* a) {
  const SDL_Color white = {235, 235, 235, 255};
  const SDL_Color warn = {255, 90, 90, 255};
  const SDL_Color dim = {180, 190, 200, 255};
  char line[HUD_LINE_LEN];
  int y = 4;
  if (!font) return;
  hud_status_line(a, line, sizeof line);
  y += draw_text(r, font, 6, y, line, white);
  if (app_stability_warning(a)) {
    snprintf(line, sizeof line, "WARNING: sub-step h = %.4g s > max stable %.4g s: raise N (1-9) or lower K",
             app_substep_h(a), mss_world_max_stable_dt(a->world));
    y += draw_text(r, font, 6, y, line, warn);
  }
  if (a->last_status == MSS_ERR_UNSTABLE) {
    y += draw_text(r, font, 6, y, "UNSTABLE: the step blew up; libmss restored the state before it", warn);
  } else if (a->last_status != MSS_OK) {
    snprintf(line, sizeof line, "step failed: %s", mss_result_name(a->last_status));
    y += draw_text(r, font, 6, y, line, warn);
  }
  /* the message goes under the status lines: the floor, where particles
   * settle, stays uncovered */
  draw_text(r, font, 6, y, a->message, dim);
  if (a->show_help) draw_help(r, font, a);
}

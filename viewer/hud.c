/* SPDX-License-Identifier: MIT */
/* hud: heads-up text and help overlay (see hud.h). */
#include "hud.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input.h"

/* the usual Debian place */
#define HUD_DEBIAN_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf"

#ifndef MSS_VIEWER_FONT_PATH
#define MSS_VIEWER_FONT_PATH HUD_DEBIAN_FONT
#endif

const char* hud_font_path(void) {
  const char* candidates[3];
  int i;
  candidates[0] = getenv("MSS_VIEWER_FONT");
  candidates[1] = MSS_VIEWER_FONT_PATH;
  candidates[2] = HUD_DEBIAN_FONT;
  for (i = 0; i < 3; ++i) {
    FILE* f;
    if (!candidates[i] || !candidates[i][0]) continue;
    f = fopen(candidates[i], "rb");
    if (f) {
      fclose(f);
      return candidates[i];
    }
  }
  return NULL;
}

TTF_Font* hud_open_font(int point_size) {
  const char* path = hud_font_path();
  TTF_Font* f = path ? TTF_OpenFont(path, point_size) : NULL;
  if (f) return f;
  fprintf(stderr,
          "mss-viewer: cannot open a font (tried $MSS_VIEWER_FONT, %s): install fonts-dejavu-core "
          "or set MSS_VIEWER_FONT to a .ttf file\n",
          MSS_VIEWER_FONT_PATH);
  return NULL;
}

/* The status line; `brief`: without the fields the panel shows too (the
 * contacts, the time, PAUSED), for a strip too narrow for all of them. */
static void status_line(const app* a, int brief, char* buf, size_t size) {
  const mss_world_def d = app_def(a);
  mss_energy e;
  char steps[32];
  char frame_time[32];
  char k_text[32];
  char contacts[80];
  if (mss_world_energy(a->world, &e) != MSS_OK) e.total = 0.0;
  if (d.auto_substeps) {
    snprintf(steps, sizeof steps, "N auto(%d)", a->substeps_used);
  } else {
    snprintf(steps, sizeof steps, "N %d", (int)d.substeps);
  }
  /* the world's K: in steps of 0.1 inside the keys' range, as it is outside it */
  snprintf(k_text, sizeof k_text, app_stiffness_in_key_range(d.stiffness) ? "%.1f" : "%.3g", d.stiffness);
  /* wall-clock frame time would make headless screenshots differ run to run */
  if (!a->wall_clock) {
    snprintf(frame_time, sizeof frame_time, "t %.2f s", app_sim_time(a));
  } else {
    snprintf(frame_time, sizeof frame_time, "frame %.1f ms", a->frame_ms);
  }
  /* the last sub-step's contacts, when there can be any */
  contacts[0] = '\0';
  if (brief) frame_time[0] = '\0';
  if (!brief && (d.collisions || mss_world_obstacle_count(a->world) > 0)) {
    mss_contact_info c;
    if (mss_world_contact_info(a->world, &c) != MSS_OK) c.particle_pairs = c.obstacle_hits = 0;
    snprintf(contacts, sizeof contacts, " | contacts %lld pairs %lld obstacle", (long long)c.particle_pairs,
             (long long)c.obstacle_hits);
  }
  snprintf(buf, size, "%s | K %s | %s | %s | P %s S %s G %s | E %.4g J%s%s%s%s", app_mode_name(a->mode),
           k_text, steps, mss_integrator_name(d.integrator), d.point_damping != 0.0 ? "on" : "off",
           d.spring_damping != 0.0 ? "on" : "off", d.gravity[0] != 0.0 || d.gravity[1] != 0.0 ? "on" : "off",
           e.total, contacts, brief ? "" : " | ", frame_time, a->paused && !brief ? " | PAUSED" : "");
}

void hud_status_line(const app* a, char* buf, size_t size) { status_line(a, 0, buf, size); }

void hud_warning_line(const app* a, char* buf, size_t size) {
  const double hmax = mss_world_max_stable_dt(a->world);
  buf[0] = '\0';
  if (a->last_status == MSS_ERR_UNSTABLE) {
    snprintf(buf, size, "UNSTABLE: the step blew up; libmss restored the state before it");
  } else if (a->last_status != MSS_OK) {
    snprintf(buf, size, "step failed: %s", mss_result_name(a->last_status));
  } else if (app_stability_warning(a) && !(hmax > 0.0)) {
    /* undamped explicit Euler: no sub-step is stable, so no N helps */
    snprintf(buf, size, "WARNING: no sub-step is stable for %s here: add damping (P, S) or switch integrator (M, Tab)",
             mss_integrator_name(app_def(a).integrator));
  } else if (app_stability_warning(a)) {
    const double need = ceil(APP_FRAME_DT / hmax);
    snprintf(buf, size, "WARNING: sub-step h = %.4g s > max stable %.4g s: %s or lower K", app_substep_h(a), hmax,
             need <= APP_KEY_SUBSTEPS_MAX ? "raise N (1-9)" : need <= APP_AUTO_MAX_SUBSTEPS ? "raise N (panel) or T" : "damp (P, S)");
  }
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
  const int n = input_help_count();
  const SDL_Color key_colour = {255, 230, 120, 255};
  const SDL_Color text_colour = {230, 230, 230, 255};
  int line = TTF_FontLineSkip(font);
  int i, x0, y0;
  SDL_Rect box;
  int key_w = 0, text_w = 0;
  for (i = 0; i < n; ++i) {
    const input_key_help row = input_help_row(i);
    int w = 0, h = 0;
    TTF_SizeUTF8(font, row.keys, &w, &h);
    if (w > key_w) key_w = w;
    TTF_SizeUTF8(font, row.action, &w, &h);
    if (w > text_w) text_w = w;
  }
  key_w += 16;
  box.w = key_w + text_w + 24;
  box.h = (n + 2) * line;
  box.x = (a->view.width - box.w) / 2;
  box.y = (a->view.height - box.h) / 2;
  if (box.x < 0) box.x = 0;
  if (box.y < 0) box.y = 0;
  fill_box(r, &box, 10, 10, 20, 250); /* nearly opaque: the panel under it does not show through */
  x0 = box.x + 12;
  y0 = box.y + line / 2;
  draw_text(r, font, x0, y0, "mss-viewer keys (left button: the mode's action)", text_colour);
  for (i = 0; i < n; ++i) {
    int y = y0 + (i + 1) * line;
    const input_key_help row = input_help_row(i);
    draw_text(r, font, x0, y, row.keys, key_colour);
    draw_text(r, font, x0 + key_w, y, row.action, text_colour);
  }
}

/* Cuts `line` after the last " | " at which it fits `width` pixels (none: it
 * fits whole, or not even its first field does): the rest starts at the
 * returned offset, 0 for no cut. */
static size_t fit_fields(TTF_Font* font, char* line, int width) {
  size_t cut = 0;
  char* at = line;
  int w = 0, h = 0;
  if (TTF_SizeUTF8(font, line, &w, &h) != 0 || w <= width) return 0;
  while ((at = strstr(at, " | ")) != NULL) {
    *at = '\0';
    TTF_SizeUTF8(font, line, &w, &h);
    *at = ' ';
    if (w > width) break;
    cut = (size_t)(at - line);
    at += 3;
  }
  if (cut) line[cut] = '\0';
  return cut ? cut + 3 : 0;
}

void hud_draw(SDL_Renderer* r, TTF_Font* font, const app* a) {
  const SDL_Color white = {235, 235, 235, 255};
  const SDL_Color warn = {255, 90, 90, 255};
  const SDL_Color dim = {180, 190, 200, 255};
  const view_rect top = view_hud(&a->view), bottom = view_message(&a->view);
  char line[HUD_LINE_LEN];
  SDL_Rect clip;
  if (!font) return;
  /* each strip is its own room: text never spills onto the scene */
  clip.x = top.x;
  clip.y = top.y;
  clip.w = top.w;
  clip.h = top.h;
  SDL_RenderSetClipRect(r, &clip);
  hud_status_line(a, line, sizeof line);
  {
    /* a narrow strip (the panel shown in a small window): the status line
     * goes on in the second line, unless a warning needs it */
    char warning[HUD_LINE_LEN];
    size_t rest = fit_fields(font, line, top.w - 12);
    int w = 0, h = 0;
    hud_warning_line(a, warning, sizeof warning);
    if (rest && a->show_panel && (warning[0] || (TTF_SizeUTF8(font, line + rest, &w, &h) == 0 && w > top.w - 12))) {
      /* not even two rows hold it all (or the warning takes the second):
       * leave out what the panel shows anyway */
      status_line(a, 1, line, sizeof line);
      rest = fit_fields(font, line, top.w - 12);
    }
    draw_text(r, font, 6, top.y + 2, line, white);
    if (warning[0]) {
      draw_text(r, font, 6, top.y + 2 + TTF_FontLineSkip(font), warning, warn);
    } else if (rest) {
      draw_text(r, font, 6, top.y + 2 + TTF_FontLineSkip(font), line + rest, white);
    }
  }
  clip.x = bottom.x;
  clip.y = bottom.y;
  clip.w = bottom.w;
  clip.h = bottom.h;
  SDL_RenderSetClipRect(r, &clip);
  draw_text(r, font, 6, bottom.y + 2, a->message, dim);
  SDL_RenderSetClipRect(r, NULL);
}

void hud_draw_help(SDL_Renderer* r, TTF_Font* font, const app* a) {
  if (font && a->show_help) draw_help(r, font, a);
}

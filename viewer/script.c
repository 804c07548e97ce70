/* SPDX-License-Identifier: MIT */
/* script: parse and replay timed input (format in script.h, docs/viewer.md). */
#include "script.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "dump.h"
#include "input.h"
#include "parse.h"

typedef enum cmd_kind {
  CMD_WAIT,
  CMD_FRAME,
  CMD_KEY,
  CMD_PRESS,
  CMD_MOVE,
  CMD_RELEASE,
  CMD_CLICK,
  CMD_WHEEL,
  CMD_RESIZE,
  CMD_SCREENSHOT,
  CMD_DUMP,
  CMD_SAVE,
  CMD_OPEN,
  CMD_SET,
  CMD_TYPE,
  CMD_COLLISIONS,
  CMD_OBSTACLE,
  CMD_DELETE_OBSTACLE,
  CMD_SHAPE,
  CMD_AUTOATTACH,
  CMD_QUIT
} cmd_kind;

#define SCRIPT_PATH_MAX 1024

typedef struct cmd {
  cmd_kind kind;
  int line;
  long n;             /* wait/frame count, key repeat */
  SDL_Keycode key;
  Uint16 mod;         /* key: Ctrl / Shift held; click: Ctrl held (ctrl+left) */
  int pixels;         /* press/move/release/click/wheel: x, y are pixels, not metres */
  Uint8 button;       /* press/release/click: SDL_BUTTON_LEFT, _RIGHT or _MIDDLE */
  double steps;       /* wheel: notches, > 0 away from the user (zoom in) */
  double x, y;
  int w, h;
  char path[SCRIPT_PATH_MAX];
  int setting;        /* set: the row of the settings table */
  double values[MSS_OBSTACLE_GEOMETRY]; /* set: its numbers; segment, circle, box: the geometry */
  int obstacle;       /* segment, circle, box, shape: the kind; delete_obstacle: the index */
} cmd;

struct script {
  cmd* cmds;
  int count;
  int next;
  Uint32 buttons;     /* held, for the motion event's button state */
  int last_x, last_y; /* the pointer's pixel, for the motion's relative move */
  char out_dir[SCRIPT_PATH_MAX];
};

void script_out_path(const char* out_dir, const char* path, char* buf, size_t size) {
  (void)app_join_path(out_dir, path, buf, size); /* the buffers hold SCRIPT_PATH_MAX twice */
}

/* "Ctrl+Z", "ctrl+shift+z", "Shift+Tab": the modifiers, then the key name. */
static SDL_Keycode key_with_mods(const char* name, Uint16* mod);

static SDL_Keycode key_from_name(const char* name) {
  /* single letters: SDL keycodes for letters are the lower-case characters */
  if (name[0] && !name[1]) {
    unsigned char c = (unsigned char)name[0];
    if (isalpha(c)) return (SDL_Keycode)tolower(c);
    return (SDL_Keycode)c;
  }
  if (SDL_strcasecmp(name, "Esc") == 0) return SDLK_ESCAPE;
  return SDL_GetKeyFromName(name);
}

static SDL_Keycode key_with_mods(const char* name, Uint16* mod) {
  *mod = 0;
  for (;;) {
    if (SDL_strncasecmp(name, "Ctrl+", 5) == 0 && name[5]) {
      *mod |= KMOD_LCTRL;
      name += 5;
    } else if (SDL_strncasecmp(name, "Shift+", 6) == 0 && name[6]) {
      *mod |= KMOD_LSHIFT;
      name += 6;
    } else {
      break;
    }
  }
  return key_from_name(name);
}

/* Splits a line into at most 8 whitespace-separated words, in place. */
static int split(char* line, char** words, int max) {
  int n = 0;
  char* p = line;
  while (*p && n < max) {
    while (*p && isspace((unsigned char)*p)) ++p;
    if (!*p) break;
    words[n++] = p;
    while (*p && !isspace((unsigned char)*p)) ++p;
    if (*p) *p++ = '\0';
  }
  return n;
}

/* One command's words after its name: each parser fills c and returns 1, or
 * writes "FILE:LINE: why" into err and returns -1. */
typedef struct where {
  const char* file;
  int line;
  char* err;
  size_t err_size;
} where;
#define FAIL(w, ...)                                                                             \
  do {                                                                                           \
    int used_ = snprintf((w)->err, (w)->err_size, "%s:%d: ", (w)->file, (w)->line);              \
    if (used_ >= 0 && (size_t)used_ < (w)->err_size)                                            \
      snprintf((w)->err + used_, (w)->err_size - (size_t)used_, __VA_ARGS__);                    \
    return -1;                                                                                   \
  } while (0)

/* wait N, frame N */
static int parse_count(cmd* c, char** words, int n, const where* w) {
  if (n != 2 || !parse_long(words[1], &c->n) || c->n < 0 || c->n > SCRIPT_MAX_FRAMES)
    FAIL(w, "%s needs one whole number in [0, %ld]", words[0], (long)SCRIPT_MAX_FRAMES);
  return 1;
}

/* key NAME [COUNT] */
static int parse_key(cmd* c, char** words, int n, const where* w) {
  c->n = 1;
  if (n < 2 || n > 3 || (n == 3 && (!parse_long(words[2], &c->n) || c->n < 1 || c->n > SCRIPT_MAX_KEYS)))
    FAIL(w, "usage: key NAME [COUNT in 1 .. %d]", SCRIPT_MAX_KEYS);
  c->key = key_with_mods(words[1], &c->mod);
  if (c->key == SDLK_UNKNOWN) FAIL(w, "unknown key name '%s' (use SDL names: Up, Space, Tab, C ...)", words[1]);
  /* the keys of a panel field being typed in (type), bound in the viewer or not */
  if (c->key == SDLK_RETURN || c->key == SDLK_KP_ENTER || c->key == SDLK_BACKSPACE || c->key == SDLK_DELETE ||
      c->key == SDLK_HOME || c->key == SDLK_END || c->key == SDLK_LEFT)
    return 1;
  if (!input_key_bound(c->key, c->mod))
    FAIL(w, "key '%s' does nothing in the viewer (H, or docs/viewer.md, lists the keys)", words[1]);
  return 1;
}

/* press, move, release, click [left|right|middle] [px|world] X Y; wheel STEPS [px|world] X Y;
 * click ctrl+left ...: with Ctrl held (on a panel slider: type its value); click double+left ...:
 * two clicks, the second a double click */
static int parse_pointer(cmd* c, char** words, int n, const where* w) {
  int k = 1;
  c->button = SDL_BUTTON_LEFT;
  if (c->kind == CMD_CLICK && n >= 2 && SDL_strncasecmp(words[1], "ctrl+", 5) == 0) {
    c->mod = KMOD_LCTRL;
    words[1] += 5;
  } else if (c->kind == CMD_CLICK && n >= 2 && SDL_strncasecmp(words[1], "double+", 7) == 0) {
    c->n = 2; /* a double click: the second press says clicks = 2, as SDL does */
    words[1] += 7;
  }
  if (c->kind == CMD_WHEEL) {
    if (n < 2 || !parse_double(words[1], &c->steps) || fabs(c->steps) > SCRIPT_MAX_WHEEL)
      FAIL(w, "usage: wheel STEPS [px|world] X Y (STEPS in [-%d, %d], > 0 zooms in)", SCRIPT_MAX_WHEEL,
           SCRIPT_MAX_WHEEL);
    k = 2;
  } else if (n >= 2 &&
             (strcmp(words[1], "right") == 0 || strcmp(words[1], "middle") == 0 || strcmp(words[1], "left") == 0)) {
    c->button = words[1][0] == 'r' ? SDL_BUTTON_RIGHT : words[1][0] == 'm' ? SDL_BUTTON_MIDDLE : SDL_BUTTON_LEFT;
    k = 2;
  }
  if (n >= k + 1 && strcmp(words[k], "px") == 0) {
    c->pixels = 1;
    k++;
  } else if (n >= k + 1 && strcmp(words[k], "world") == 0) {
    k++;
  }
  if (n != k + 2 || !parse_double(words[k], &c->x) || !parse_double(words[k + 1], &c->y))
    FAIL(w, "usage: %s %s[px|world] X Y", words[0], c->kind == CMD_WHEEL ? "STEPS " : "[left|right|middle] ");
  return 1;
}

/* resize W H */
static int parse_resize(cmd* c, char** words, int n, const where* w) {
  long width = 0, height = 0;
  if (n != 3 || !parse_long(words[1], &width) || !parse_long(words[2], &height) || width < VIEW_MIN_PX ||
      height < VIEW_MIN_PX || width > VIEW_MAX_PX || height > VIEW_MAX_PX)
    FAIL(w, "usage: resize W H (%d .. %d pixels)", VIEW_MIN_PX, VIEW_MAX_PX);
  c->w = (int)width;
  c->h = (int)height;
  return 1;
}

/* screenshot, dump, save, open PATH */
static int parse_path(cmd* c, char** words, int n, const where* w) {
  if (n != 2 || strlen(words[1]) >= SCRIPT_PATH_MAX) FAIL(w, "usage: %s PATH (no spaces)", words[0]);
  strcpy(c->path, words[1]);
  return 1;
}

/* set NAME VALUE...: a row of the library's settings table, checked by its rule */
static int parse_set(cmd* c, char** words, int n, const where* w) {
  const mss_setting_info* info = n >= 2 ? mss_setting_find(words[1]) : NULL;
  mss_world_def probe = mss_default_world_def();
  char why[256] = "";
  int k;
  if (!info || info->fixed || n != 2 + info->count)
    FAIL(w, "usage: set NAME VALUE... (a setting of the world that can change, with %s)",
         info ? (info->count == 1 ? "one value" : "its values") : "its values");
  c->setting = (int)info->id;
  for (k = 0; k < info->count; ++k) {
    if (info->names) {
      int32_t value;
      if (mss_setting_value_from_name(info, words[2 + k], &value) != MSS_OK)
        FAIL(w, "set %s: unknown value '%s'", words[1], words[2 + k]);
      c->values[k] = (double)value;
    } else if (!parse_double(words[2 + k], &c->values[k])) {
      FAIL(w, "set %s: '%s' is not a number", words[1], words[2 + k]);
    }
  }
  if (mss_def_set_setting(&probe, c->setting, c->values, why, sizeof why) != MSS_OK) FAIL(w, "set: %s", why);
  return 1;
}

/* quit */
/* type TEXT: the characters as the keyboard gives them (each a key down, its text, a key up):
 * into a panel field being typed in, else to the viewer's keys */
static int parse_type(cmd* c, char** words, int n, const where* w) {
  const char* t;
  if (n != 2 || strlen(words[1]) >= SCRIPT_PATH_MAX) FAIL(w, "usage: type TEXT (no spaces)");
  for (t = words[1]; *t; ++t) {
    if (*t < 0x21 || *t > 0x7e) FAIL(w, "type: only printable ASCII characters");
  }
  strcpy(c->path, words[1]);
  return 1;
}

/* collisions on|off */
static int parse_collisions(cmd* c, char** words, int n, const where* w) {
  if (n != 2 || (strcmp(words[1], "on") != 0 && strcmp(words[1], "off") != 0)) FAIL(w, "usage: collisions on|off");
  c->n = strcmp(words[1], "on") == 0;
  return 1;
}

/* segment X0 Y0 X1 Y1 [R], circle X Y R, box CX CY HW HH [ANGLE]: world metres (radians),
 * in the geometry's order (types.h), checked by the library's rules when it runs */
static int parse_obstacle(cmd* c, char** words, int n, const where* w) {
  static const char* const usage[MSS_OBSTACLE_KIND_COUNT_] = {"segment X0 Y0 X1 Y1 [RADIUS]", "circle X Y RADIUS",
                                                              "box CX CY HALF_W HALF_H [ANGLE]"};
  const int kind = strcmp(words[0], "segment") == 0 ? MSS_OBSTACLE_SEGMENT
                   : strcmp(words[0], "circle") == 0 ? MSS_OBSTACLE_CIRCLE
                                                     : MSS_OBSTACLE_BOX;
  const int least = kind == MSS_OBSTACLE_CIRCLE ? 3 : 4, most = kind == MSS_OBSTACLE_CIRCLE ? 3 : 5;
  int k;
  c->obstacle = kind;
  if (n - 1 < least || n - 1 > most) FAIL(w, "usage: %s (metres)", usage[kind]);
  for (k = 0; k < n - 1; ++k) {
    if (!parse_double(words[1 + k], &c->values[k])) FAIL(w, "usage: %s: '%s' is not a number", usage[kind], words[1 + k]);
  }
  return 1;
}

/* delete_obstacle I */
static int parse_delete_obstacle(cmd* c, char** words, int n, const where* w) {
  long i = -1;
  if (n != 2 || !parse_long(words[1], &i) || i < 0 || i >= MSS_MAX_OBSTACLES)
    FAIL(w, "usage: delete_obstacle INDEX (0, 1, ...)");
  c->obstacle = (int)i;
  return 1;
}

/* shape segment|circle|box: the obstacle mode, drawing that shape */
static int parse_shape(cmd* c, char** words, int n, const where* w) {
  int k;
  for (k = 0; n == 2 && k < MSS_OBSTACLE_KIND_COUNT_; ++k) {
    if (strcmp(words[1], app_obstacle_kind_name(k)) == 0) {
      c->obstacle = k;
      return 1;
    }
  }
  FAIL(w, "usage: shape segment|circle|box");
}

/* autoattach on|off [RADIUS]: the create mode's links (metres, > 0, at most APP_LINK_RADIUS_MAX) */
static int parse_autoattach(cmd* c, char** words, int n, const where* w) {
  c->x = 0.0; /* no radius: keep it */
  if (n < 2 || n > 3 || (strcmp(words[1], "on") != 0 && strcmp(words[1], "off") != 0) ||
      (n == 3 && (!parse_double(words[2], &c->x) || !(c->x > 0.0) || c->x > APP_LINK_RADIUS_MAX)))
    FAIL(w, "usage: autoattach on|off [RADIUS in (0, %g] m]", APP_LINK_RADIUS_MAX);
  c->n = strcmp(words[1], "on") == 0;
  return 1;
}

static int parse_quit(cmd* c, char** words, int n, const where* w) {
  (void)c;
  (void)words;
  if (n != 1) FAIL(w, "quit takes no arguments");
  return 1;
}
#undef FAIL

/* The commands: each one's name, kind and parser. */
static const struct {
  const char* name;
  cmd_kind kind;
  int (*parse)(cmd* c, char** words, int n, const where* w);
} commands[] = {
    {"wait", CMD_WAIT, parse_count},          {"frame", CMD_FRAME, parse_count},
    {"key", CMD_KEY, parse_key},              {"press", CMD_PRESS, parse_pointer},
    {"move", CMD_MOVE, parse_pointer},        {"release", CMD_RELEASE, parse_pointer},
    {"click", CMD_CLICK, parse_pointer},      {"wheel", CMD_WHEEL, parse_pointer},
    {"resize", CMD_RESIZE, parse_resize},     {"screenshot", CMD_SCREENSHOT, parse_path},
    {"dump", CMD_DUMP, parse_path},           {"save", CMD_SAVE, parse_path},
    {"open", CMD_OPEN, parse_path},           {"set", CMD_SET, parse_set},
    {"type", CMD_TYPE, parse_type},           {"quit", CMD_QUIT, parse_quit},
    {"collisions", CMD_COLLISIONS, parse_collisions}, {"segment", CMD_OBSTACLE, parse_obstacle},
    {"circle", CMD_OBSTACLE, parse_obstacle},  {"box", CMD_OBSTACLE, parse_obstacle},
    {"delete_obstacle", CMD_DELETE_OBSTACLE, parse_delete_obstacle}, {"shape", CMD_SHAPE, parse_shape},
    {"autoattach", CMD_AUTOATTACH, parse_autoattach},
};

static int parse_line(char* text, int line, cmd* c, char* err, size_t err_size, const char* file) {
  char* words[8];
  char* hash = strchr(text, '#');
  const where w = {file, line, err, err_size};
  int n, i;
  if (hash) *hash = '\0';
  n = split(text, words, 8);
  if (n == 0) return 0; /* blank */
  memset(c, 0, sizeof *c);
  c->line = line;
  for (i = 0; i < (int)(sizeof commands / sizeof commands[0]); ++i) {
    if (strcmp(words[0], commands[i].name) == 0) {
      c->kind = commands[i].kind;
      return commands[i].parse(c, words, n, &w);
    }
  }
  snprintf(err, err_size, "%s:%d: unknown command '%s'", file, line, words[0]);
  return -1;
}

script* script_load(const char* path, const char* out_dir, char* err, size_t err_size) {
  FILE* f = fopen(path, "r");
  script* s;
  char line[2048];
  int lineno = 0, cap = 64;
  if (!f) {
    snprintf(err, err_size, "%s: cannot open script: %s", path, strerror(errno));
    return NULL;
  }
  s = (script*)calloc(1, sizeof *s);
  if (s) s->cmds = (cmd*)malloc(sizeof(cmd) * (size_t)cap);
  if (!s || !s->cmds) {
    snprintf(err, err_size, "out of memory");
    fclose(f);
    script_free(s);
    return NULL;
  }
  snprintf(s->out_dir, sizeof s->out_dir, "%s", out_dir ? out_dir : "");
  for (;;) {
    int r;
    memset(line, 1, sizeof line); /* so a NUL that fgets did not write marks a NUL byte read */
    if (!fgets(line, sizeof line, f)) break;
    ++lineno;
    {
      const char* nl = (const char*)memchr(line, '\n', sizeof line);
      const char* stop = (const char*)memchr(line, '\0', sizeof line);
      if ((nl && nl > stop) || (!nl && stop && stop + 1 < line + sizeof line && stop[1] != 1)) {
        snprintf(err, err_size, "%s:%d: the line holds a NUL byte: a script is text", path, lineno);
        fclose(f);
        script_free(s);
        return NULL;
      }
    }
    if (!strchr(line, '\n') && !feof(f)) {
      /* a cut line would run its tail as the next command */
      snprintf(err, err_size, "%s:%d: line too long (over %d characters)", path, lineno, (int)sizeof line - 2);
      fclose(f);
      script_free(s);
      return NULL;
    }
    if (s->count == cap) {
      cmd* grown = (cmd*)realloc(s->cmds, sizeof(cmd) * (size_t)cap * 2);
      if (!grown) {
        snprintf(err, err_size, "out of memory");
        fclose(f);
        script_free(s);
        return NULL;
      }
      s->cmds = grown;
      cap *= 2;
    }
    r = parse_line(line, lineno, &s->cmds[s->count], err, err_size, path);
    if (r < 0) {
      fclose(f);
      script_free(s);
      return NULL;
    }
    s->count += r;
  }
  fclose(f);
  return s;
}

void script_free(script* s) {
  if (!s) return;
  free(s->cmds);
  free(s);
}

int script_done(const script* s) { return s->next >= s->count; }

/* World metres to the integer pixel a mouse event carries. */
static void event_position(const app* a, const cmd* c, int* sx, int* sy) {
  double px = c->x, py = c->y;
  if (!c->pixels) view_world_to_screen(&a->view, c->x, c->y, &px, &py);
  /* far off screen is far enough: keep the pixel an int */
  px = px < -1e6 ? -1e6 : (px > 1e6 ? 1e6 : px);
  py = py < -1e6 ? -1e6 : (py > 1e6 ? 1e6 : py);
  *sx = (int)(px < 0 ? px - 0.5 : px + 0.5);
  *sy = (int)(py < 0 ? py - 0.5 : py + 0.5);
}

static void send_button(app* a, script* s, Uint32 type, Uint8 button, int sx, int sy, Uint8 clicks) {
  SDL_Event e;
  memset(&e, 0, sizeof e);
  e.type = type;
  e.button.button = button;
  e.button.state = type == SDL_MOUSEBUTTONDOWN ? SDL_PRESSED : SDL_RELEASED;
  e.button.clicks = clicks;
  e.button.x = sx;
  e.button.y = sy;
  if (type == SDL_MOUSEBUTTONDOWN) {
    s->buttons |= SDL_BUTTON(button);
  } else {
    s->buttons &= ~SDL_BUTTON(button);
  }
  input_handle_event(a, &e);
}

static void send_motion(app* a, script* s, int sx, int sy) {
  SDL_Event e;
  memset(&e, 0, sizeof e);
  e.type = SDL_MOUSEMOTION;
  e.motion.state = s->buttons;
  e.motion.x = sx;
  e.motion.y = sy;
  e.motion.xrel = sx - s->last_x;
  e.motion.yrel = sy - s->last_y;
  s->last_x = sx;
  s->last_y = sy;
  input_handle_event(a, &e);
}

/* Every mouse command first moves the pointer to its point; (sx, sy) is that
 * pixel, for a button event there. */
static void pointer_to(app* a, script* s, const cmd* c, int* sx, int* sy) {
  event_position(a, c, sx, sy);
  send_motion(a, s, *sx, *sy);
}

static void send_key(app* a, SDL_Keycode key, Uint16 mod) {
  SDL_Event e;
  memset(&e, 0, sizeof e);
  e.type = SDL_KEYDOWN;
  e.key.state = SDL_PRESSED;
  e.key.keysym.sym = key;
  e.key.keysym.mod = mod;
  e.key.keysym.scancode = SDL_GetScancodeFromKey(key);
  input_handle_event(a, &e);
  e.type = SDL_KEYUP;
  e.key.state = SDL_RELEASED;
  input_handle_event(a, &e);
}

/* One key going down or up, with the modifiers held. */
static void send_key_event(app* a, int down, SDL_Keycode key, Uint16 mod) {
  SDL_Event e;
  memset(&e, 0, sizeof e);
  e.type = down ? SDL_KEYDOWN : SDL_KEYUP;
  e.key.state = down ? SDL_PRESSED : SDL_RELEASED;
  e.key.keysym.sym = key;
  e.key.keysym.scancode = SDL_GetScancodeFromKey(key);
  e.key.keysym.mod = mod;
  input_handle_event(a, &e);
}

static void send_ctrl(app* a, int down) { send_key_event(a, down, SDLK_LCTRL, down ? KMOD_LCTRL : 0); }

static void send_text(app* a, const char* text) {
  SDL_Event e;
  const char* t;
  for (t = text; *t; ++t) {
    const SDL_Keycode key = (SDL_Keycode)(*t >= 'A' && *t <= 'Z' ? *t - 'A' + 'a' : *t);
    send_key_event(a, 1, key, 0);
    memset(&e, 0, sizeof e);
    e.type = SDL_TEXTINPUT;
    e.text.text[0] = *t;
    input_handle_event(a, &e);
    send_key_event(a, 0, key, 0);
  }
}

static int send_resize(app* a, const script_host* host, int w, int h) {
  SDL_Event e;
  memset(&e, 0, sizeof e);
  e.type = SDL_WINDOWEVENT;
  e.window.event = SDL_WINDOWEVENT_SIZE_CHANGED;
  e.window.data1 = w;
  e.window.data2 = h;
  if (input_handle_event(a, &e) && host->after_resize) return host->after_resize(host->ctx);
  return 0;
}

long script_tick(script* s, app* a, const script_host* host, char* err, size_t err_size) {
  while (s->next < s->count && !a->quit) {
    cmd* c = &s->cmds[s->next];
    char path[2 * SCRIPT_PATH_MAX + 2];
    char why[2 * SCRIPT_PATH_MAX + 256];
    int sx = 0, sy = 0;
    long i;
    ++s->next;
    switch (c->kind) {
      case CMD_WAIT:
        if (c->n > 0) return c->n;
        break;
      case CMD_FRAME:
        if (c->n > a->frame) return c->n - a->frame;
        break;
      case CMD_KEY:
        for (i = 0; i < c->n; ++i) send_key(a, c->key, c->mod);
        break;
      case CMD_PRESS:
        pointer_to(a, s, c, &sx, &sy); /* the pointer gets there before the button goes down */
        send_button(a, s, SDL_MOUSEBUTTONDOWN, c->button, sx, sy, 1);
        break;
      case CMD_MOVE: pointer_to(a, s, c, &sx, &sy); break;
      case CMD_RELEASE:
        pointer_to(a, s, c, &sx, &sy);
        send_button(a, s, SDL_MOUSEBUTTONUP, c->button, sx, sy, 1);
        break;
      case CMD_CLICK:
        pointer_to(a, s, c, &sx, &sy);
        if (c->mod) send_ctrl(a, 1);
        for (i = 1; i <= (c->n == 2 ? 2 : 1); ++i) {
          send_button(a, s, SDL_MOUSEBUTTONDOWN, c->button, sx, sy, (Uint8)i);
          send_button(a, s, SDL_MOUSEBUTTONUP, c->button, sx, sy, (Uint8)i);
        }
        if (c->mod) send_ctrl(a, 0);
        break;
      case CMD_TYPE: send_text(a, c->path); break;
      case CMD_WHEEL: {
        SDL_Event e;
        pointer_to(a, s, c, &sx, &sy);
        memset(&e, 0, sizeof e);
        e.type = SDL_MOUSEWHEEL;
        e.wheel.y = (Sint32)c->steps;
        e.wheel.preciseY = (float)c->steps;
        e.wheel.mouseX = sx;
        e.wheel.mouseY = sy;
        input_handle_event(a, &e);
        break;
      }
      case CMD_RESIZE:
        if (send_resize(a, host, c->w, c->h) != 0) {
          snprintf(err, err_size, "line %d: resize to %dx%d failed: %s", c->line, c->w, c->h, SDL_GetError());
          return -1;
        }
        break;
      case CMD_SCREENSHOT:
        script_out_path(s->out_dir, c->path, path, sizeof path);
        if (!host->screenshot) {
          snprintf(err, err_size, "line %d: cannot write screenshot %s: no picture to take", c->line, path);
          return -1;
        }
        if (host->screenshot(host->ctx, path, why, sizeof why) != 0) {
          snprintf(err, err_size, "line %d: cannot write screenshot %s", c->line, why);
          return -1;
        }
        break;
      case CMD_DUMP:
        script_out_path(s->out_dir, c->path, path, sizeof path);
        if (dump_state(a, path, why, sizeof why) != 0) {
          snprintf(err, err_size, "line %d: cannot write state dump %s", c->line, why);
          return -1;
        }
        break;
      case CMD_SAVE:
      case CMD_OPEN:
        /* like Ctrl+S / Ctrl+O on that file; a failure is the viewer's message, not a script error */
        script_out_path(s->out_dir, c->path, path, sizeof path);
        if (c->kind == CMD_SAVE) {
          app_save(a, path);
        } else {
          app_open(a, path);
        }
        break;
      case CMD_SET: {
        /* as the panel would: one edit */
        mss_world_def d = app_def(a);
        mss_def_set_setting(&d, c->setting, c->values, NULL, 0);
        app_edit_def(a, &d);
        break;
      }
      case CMD_COLLISIONS: app_set_collisions(a, (int)c->n); break;
      case CMD_OBSTACLE: app_add_obstacle(a, (mss_obstacle_kind)c->obstacle, c->values); break;
      case CMD_DELETE_OBSTACLE: app_delete_obstacle(a, c->obstacle); break;
      case CMD_SHAPE:
        if (a->mode != MODE_OBSTACLE) app_set_mode(a, MODE_OBSTACLE);
        app_set_obstacle_shape(a, (mss_obstacle_kind)c->obstacle);
        break;
      case CMD_AUTOATTACH: app_set_auto_attach(a, (int)c->n, c->x); break;
      case CMD_QUIT: a->quit = 1; break;
    }
  }
  return 0;
}

/* SPDX-License-Identifier: MIT */
/* mss-viewer: the SDL2 viewer of libmss.
 *
 * main.c: command line, SDL setup and the frame loop, live or headless.
 * One frame always simulates 1/60 s (the wall clock only paces the live
 * window), so a scripted run is the same on any machine. Keys, script format
 * and dump fields: docs/viewer.md. */
#define SDL_MAIN_HANDLED
#include <SDL.h>
#include <SDL_image.h>
#include <SDL_ttf.h>

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "app.h"
#include "dump.h"
#include "hud.h"
#include "input.h"
#include "panel.h"
#include "parse.h"
#include "record.h"
#include "render.h"
#include "script.h"

#define HUD_FONT_SIZE 14
#define DEFAULT_SCENE SCENE_CHAIN
/* with the panel shown, the box is 800 x 600 pixels: the specification's window */
#define DEFAULT_WIDTH (800 + 2 * VIEW_WALL_PX + VIEW_PANEL_PX)
#define DEFAULT_HEIGHT (600 + 2 * VIEW_WALL_PX + VIEW_HUD_PX + VIEW_MESSAGE_PX)

typedef struct options {
  const char* script;
  const char* out_dir;
  const char* screenshot;
  const char* dump_state;
  const char* record;  /* --record: the video file */
  const char* scene;
  const char* file;   /* the scene file: opened at start when it exists */
  const char* scenes; /* --scenes: the scene browser's folder */
  long frames;        /* -1: not given */
  long bench_frames;  /* 0: no benchmark */
  int width, height;
  int headless, window, energy_guard, panel, wall_clock;
  double guard_factor;
} options;

/* The scene names (scene.c's table), the default one marked if asked. */
static void put_scene_names(FILE* f, int mark_default) {
  int i;
  for (i = 0; i < SCENE_COUNT_; ++i) {
    fprintf(f, "%s%s%s", i ? ", " : "", scene_name((scene_kind)i),
            mark_default && i == DEFAULT_SCENE ? " (default)" : "");
  }
}

static void usage(FILE* f) {
  fprintf(f,
          "usage: mss-viewer [options] [FILE]\n"
          "  FILE                 scene file: opened at start if it exists; Ctrl+S saves to it,\n"
          "                       Ctrl+O opens it again (default: %s)\n"
          "  --scene NAME         ",
          APP_DEFAULT_SCENE_FILE);
  put_scene_names(f, 1);
  fprintf(f,
          "\n"
          "  --width W --height H window size in pixels (default %d x %d)\n"
          "  --script FILE        replay timed input (format: docs/viewer.md); runs headless\n"
          "  --out-dir DIR        where the script's relative paths, F12's screenshots and Ctrl+S's\n"
          "                       typed names go (created; default: the working directory)\n"
          "  --scenes DIR         the panel's scene browser lists DIR's .mss files (default: the\n"
          "                       FILE argument's folder, else the working directory)\n"
          "  --frames N           run until N frames have passed (headless: then stop)\n"
          "  --screenshot PATH    at the end, write the last frame as PNG\n"
          "  --dump-state PATH    at the end, write the state as JSON\n"
          "  --record PATH        record every frame as a video through ffmpeg: .mp4, .mkv, .webm, .gif\n"
          "  --headless           no window (SDL's dummy video driver, software rendering)\n"
          "  --window             show a window even with --script/--frames\n"
          "  --no-panel           start with the parameter panel hidden (F1 shows it)\n"
          "  --wall-clock         show step and frame times headless too (screenshots then differ run to run)\n"
          "  --no-energy-guard    let an unstable system blow up instead of being undone\n"
          "  --energy-guard F     undo a frame that multiplies the energy by more than F (default %g)\n"
          "  --bench-frames N     headless benchmark: step and draw N frames, print frames per second\n"
          "  --keys               the key table (as in docs/viewer.md); in the viewer: press H\n"
          "  --help               this text\n",
          DEFAULT_WIDTH, DEFAULT_HEIGHT, MSS_ENERGY_GUARD_DEFAULT_FACTOR);
}

static int parse_int_arg(const char* s, long lo, long hi, long* out) {
  long v;
  if (!parse_long(s, &v) || v < lo || v > hi) return 0;
  *out = v;
  return 1;
}

/* Returns 0 on success, 1 to exit successfully (help), -1 on error. */
static int parse_args(int argc, char** argv, options* o) {
  int i;
  memset(o, 0, sizeof *o);
  o->frames = -1;
  o->width = DEFAULT_WIDTH;
  o->height = DEFAULT_HEIGHT;
  o->energy_guard = MSS_ENERGY_GUARD_DEFAULT_ON; /* the library's default (mss.h) */
  o->panel = 1;
  o->guard_factor = MSS_ENERGY_GUARD_DEFAULT_FACTOR;
  o->scene = scene_name(DEFAULT_SCENE);
  for (i = 1; i < argc; ++i) {
    const char* arg = argv[i];
    const char* val = i + 1 < argc ? argv[i + 1] : NULL;
    long v = 0;
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      usage(stdout);
      return 1;
    } else if (strcmp(arg, "--keys") == 0) {
      int k;
      printf("| key | action |\n|---|---|\n");
      for (k = 0; k < input_help_count(); ++k) printf("| `%s` | %s |\n", input_help_row(k).keys, input_help_row(k).action);
      return 1;
    } else if (strcmp(arg, "--headless") == 0) {
      o->headless = 1;
    } else if (strcmp(arg, "--window") == 0) {
      o->window = 1;
    } else if (strcmp(arg, "--no-panel") == 0) {
      o->panel = 0;
    } else if (strcmp(arg, "--wall-clock") == 0) {
      o->wall_clock = 1;
    } else if (strcmp(arg, "--no-energy-guard") == 0) {
      o->energy_guard = 0;
    } else if (arg[0] != '-' && !o->file) {
      o->file = arg;
    } else if (!val) {
      fprintf(stderr, "mss-viewer: unknown option or missing value: %s (see --help)\n", arg);
      return -1;
    } else if (strcmp(arg, "--energy-guard") == 0) {
      if (!parse_double(val, &o->guard_factor) || !(o->guard_factor > 1.0)) {
        fprintf(stderr, "mss-viewer: --energy-guard needs a finite factor > 1, not %s\n", val);
        return -1;
      }
      ++i;
    } else if (strcmp(arg, "--script") == 0) {
      o->script = argv[++i];
    } else if (strcmp(arg, "--out-dir") == 0) {
      o->out_dir = argv[++i];
    } else if (strcmp(arg, "--scenes") == 0) {
      o->scenes = argv[++i];
    } else if (strcmp(arg, "--screenshot") == 0) {
      o->screenshot = argv[++i];
    } else if (strcmp(arg, "--dump-state") == 0) {
      o->dump_state = argv[++i];
    } else if (strcmp(arg, "--record") == 0) {
      o->record = argv[++i];
    } else if (strcmp(arg, "--scene") == 0) {
      o->scene = argv[++i];
    } else if (strcmp(arg, "--frames") == 0 && parse_int_arg(val, 0, 100000000L, &v)) {
      o->frames = v;
      ++i;
    } else if (strcmp(arg, "--bench-frames") == 0 && parse_int_arg(val, 1, 100000000L, &v)) {
      o->bench_frames = v;
      ++i;
    } else if (strcmp(arg, "--width") == 0 && parse_int_arg(val, VIEW_MIN_PX, VIEW_MAX_PX, &v)) {
      o->width = (int)v;
      ++i;
    } else if (strcmp(arg, "--height") == 0 && parse_int_arg(val, VIEW_MIN_PX, VIEW_MAX_PX, &v)) {
      o->height = (int)v;
      ++i;
    } else {
      fprintf(stderr, "mss-viewer: bad option or value: %s %s (see --help)\n", arg, val);
      return -1;
    }
  }
  if (scene_from_name(o->scene) < 0) {
    fprintf(stderr, "mss-viewer: unknown scene '%s' (", o->scene);
    put_scene_names(stderr, 0);
    fputs(")\n", stderr);
    return -1;
  }
  if (o->record) {
    char err[512];
    if (o->bench_frames > 0 || record_check(o->record, err, sizeof err) != 0) {
      fprintf(stderr, "mss-viewer: %s\n", o->bench_frames > 0 ? "--record does not go with --bench-frames" : err);
      return -1;
    }
  }
  return 0;
}

/* SDL video drivers that draw nowhere anyone can see. */
static int invisible_driver(const char* name) {
  return name && (strcmp(name, "dummy") == 0 || strcmp(name, "offscreen") == 0);
}

/* mkdir -p: the demo's output directory may not exist yet. */
static int make_dirs(const char* path) {
  char buf[1024];
  size_t i, n = strlen(path);
  if (n == 0 || n >= sizeof buf) return n == 0 ? 0 : -1;
  memcpy(buf, path, n + 1);
  for (i = 1; i <= n; ++i) {
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      buf[i] = c;
    }
  }
  return 0;
}

/* The app and the SDL handles around it: the app itself holds none. */
typedef struct viewer {
  app app;
  SDL_Window* window;    /* NULL when headless */
  render_target target;  /* the picture, live or headless */
  TTF_Font* font;        /* the HUD's */
  recorder* rec;         /* --record, while recording */
} viewer;

static void draw_frame(viewer* v) {
  render_world(&v->target, &v->app);
  hud_draw(v->target.renderer, v->font, &v->app);
  if (v->app.show_panel) panel_render(v->target.renderer);
  hud_draw_help(v->target.renderer, v->font, &v->app);
}

/* A new render target (start, resize): the panel draws with its renderer. */
static int new_target(viewer* v) {
  if (render_target_resize(&v->target, &v->app.view) != 0) return -1;
  if (panel_attach(v->target.renderer) != 0) {
    SDL_SetError("the panel cannot use the renderer");
    return -1;
  }
  return 0;
}

/* One frame of the app and of its panel's UI. */
static void frame(viewer* v) {
  app_frame(&v->app);
  panel_frame(&v->app);
}

static int host_after_resize(void* ctx) {
  viewer* v = (viewer*)ctx;
  if (v->window) {
    int w = 0, h = 0;
    SDL_GetWindowSize(v->window, &w, &h);
    if (w != v->app.view.width || h != v->app.view.height) {
      SDL_SetWindowSize(v->window, v->app.view.width, v->app.view.height);
    }
  }
  return new_target(v);
}

static int host_screenshot(void* ctx, const char* path, char* err, size_t err_size) {
  viewer* v = (viewer*)ctx;
  /* a screenshot before the first frame (or right after a resize) has the panel too */
  if (v->app.show_panel && !panel_has_frame()) panel_frame(&v->app);
  draw_frame(v);
  return render_save_png(&v->target, path, err, err_size);
}

/* F12 (app_request_screenshot): the next numbered file, and the message
 * saying what was written or why not. */
static void key_screenshot(viewer* v) {
  char path[1024], err[1024];
  app* a = &v->app;
  if (a->screenshot_request <= 0) return;
  --a->screenshot_request;
  key_screenshot(v); /* F12 pressed again before this frame: one file each */
  if (app_screenshot_name(a, path, sizeof path) != 0) {
    app_message(a, "screenshot failed: " APP_SCREENSHOT_FORMAT " to " APP_SCREENSHOT_FORMAT " all exist", 1,
                APP_SCREENSHOT_MAX);
  } else if (host_screenshot(v, path, err, sizeof err) != 0) {
    app_message(a, "screenshot failed: %s", err);
  } else {
    app_message(a, "screenshot: wrote %s", path);
  }
}

/* --record: the frame just drawn into the video. A failure (ffmpeg died)
 * ends the recording, reported, and returns -1: a headless run then stops
 * with exit status 1, a live window stays. Never a SIGPIPE death. */
static int record_drawn_frame(viewer* v) {
  char err[1024];
  if (!v->rec) return 0;
  SDL_RenderFlush(v->target.renderer);
  if (record_frame(v->rec, v->target.surface, err, sizeof err) == 0) return 0;
  fprintf(stderr, "mss-viewer: %s\n", err);
  app_message(&v->app, "recording stopped: ffmpeg failed");
  record_abort(v->rec);
  v->rec = NULL;
  return -1;
}

static void present(viewer* v) {
  SDL_Surface* ws = SDL_GetWindowSurface(v->window);
  if (!ws) return;
  SDL_RenderFlush(v->target.renderer);
  SDL_BlitSurface(v->target.surface, NULL, ws, NULL);
  SDL_UpdateWindowSurface(v->window);
}

/* Benchmark: step and draw every frame, timing each part; prints one table. */
static int run_bench(viewer* v, long frames) {
  app* a = &v->app;
  Uint64 freq = SDL_GetPerformanceFrequency();
  Uint64 t_step = 0, t_draw = 0, t0, t1, t2;
  long i;
  double total_s;
  for (i = 0; i < frames && !a->quit; ++i) {
    t0 = SDL_GetPerformanceCounter();
    frame(v);
    t1 = SDL_GetPerformanceCounter();
    draw_frame(v);
    SDL_RenderFlush(v->target.renderer);
    t2 = SDL_GetPerformanceCounter();
    t_step += t1 - t0;
    t_draw += t2 - t1;
  }
  total_s = (double)(t_step + t_draw) / (double)freq;
  printf("| scene | particles | springs | window | sub-steps | frames | fps | step ms/frame | draw ms/frame |\n");
  printf("|---|---|---|---|---|---|---|---|---|\n");
  printf("| %s | %d | %d | %dx%d | %s%d | %ld | %.1f | %.3f | %.3f |\n", scene_name(a->scene),
         (int)mss_world_particle_count(a->world), (int)mss_world_spring_count(a->world), a->view.width,
         a->view.height, app_auto_substeps(a) ? "auto " : "", a->substeps_used, i, (double)i / total_s,
         1000.0 * (double)t_step / (double)freq / (double)i, 1000.0 * (double)t_draw / (double)freq / (double)i);
  printf("last step status: %s\n", mss_result_name(a->last_status));
  return 0;
}

/* Runs the script up to its next wait: the frames to run before the next
 * command, or -1 (reported) on a script error. Headless and live share it. */
static long next_script_frames(viewer* v, script* s, const options* o) {
  script_host host;
  char err[1024];
  long pending;
  host.ctx = v;
  host.after_resize = host_after_resize;
  host.screenshot = host_screenshot;
  pending = script_tick(s, &v->app, &host, err, sizeof err);
  if (pending < 0) fprintf(stderr, "mss-viewer: script %s: %s\n", o->script, err);
  return pending;
}

/* SIGINT / SIGTERM: SDL turns them into a quit request. A headless run has
 * no event loop, so it asks between frames: it stops on a frame boundary,
 * never in the middle of a screenshot or a dump. */
static int interrupted(const app* a) {
  if (a->frame % 8 != 0) return 0;
  return SDL_QuitRequested() ? 1 : 0;
}

static int run_headless(viewer* v, script* s, const options* o) {
  app* a = &v->app;
  long pending = 0;
  while (!a->quit) {
    if (interrupted(a)) {
      fprintf(stderr, "mss-viewer: interrupted at frame %ld\n", a->frame);
      return 130;
    }
    if (s && pending == 0 && !script_done(s)) {
      pending = next_script_frames(v, s, o);
      if (pending < 0) return -1;
      key_screenshot(v);
    }
    if (pending == 0) {
      if (o->frames > a->frame) {
        pending = o->frames - a->frame;
      } else {
        break;
      }
    }
    /* headless draws only for screenshots and recordings: the picture is a
     * function of the state alone, so skipping unseen frames changes no pixel */
    frame(v);
    --pending;
    if (v->rec) {
      draw_frame(v);
      if (record_drawn_frame(v) != 0) return -1;
    }
  }
  return 0;
}

static int run_live(viewer* v, script* s, const options* o) {
  app* a = &v->app;
  long pending = 0;
  const Uint64 freq = SDL_GetPerformanceFrequency();
  while (!a->quit) {
    Uint64 start = SDL_GetPerformanceCounter();
    SDL_Event e;
    double elapsed_ms;
    if (s && pending == 0 && !script_done(s)) {
      pending = next_script_frames(v, s, o);
      if (pending < 0) return -1;
    }
    while (SDL_PollEvent(&e)) {
      if (input_handle_event(a, &e) && new_target(v) != 0) {
        fprintf(stderr, "mss-viewer: cannot resize the render target: %s\n", SDL_GetError());
        return -1;
      }
    }
    if (a->quit) break;
    key_screenshot(v); /* what the window shows now, before the next frame */
    frame(v);
    if (pending > 0) --pending;
    draw_frame(v);
    present(v);
    record_drawn_frame(v); /* a failed recording is reported; the window stays */
    if (o->frames >= 0 && a->frame >= o->frames) break;
    elapsed_ms = 1000.0 * (double)(SDL_GetPerformanceCounter() - start) / (double)freq;
    a->frame_ms = elapsed_ms;
    /* pace to about APP_FRAME_HZ; a slow machine just runs in slow motion */
    if (elapsed_ms < 1000.0 / APP_FRAME_HZ) SDL_Delay((Uint32)(1000.0 / APP_FRAME_HZ - elapsed_ms));
  }
  return 0;
}

/* The set-up of a run after the options: SDL and its add-ons, the app on
 * its scene, the font and the panel, the FILE argument, the window (live
 * runs), the render target and the recording. 0, or the exit code once it
 * has said why; what it set up is torn down by viewer_teardown either way. */
static int viewer_setup(viewer* v, const options* o, int headless) {
  char err[1024];
  mss_result r;
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    fprintf(stderr, "mss-viewer: SDL_Init: %s%s\n", SDL_GetError(),
            headless ? "" : " (no display? run with --headless or SDL_VIDEODRIVER=dummy)");
    return 1;
  }
  if (TTF_Init() != 0) {
    fprintf(stderr, "mss-viewer: TTF_Init: %s\n", TTF_GetError());
    return 1;
  }
  /* PNG writing: SDL_image loads its PNG backend here */
  IMG_Init(IMG_INIT_PNG);
  r = app_init(&v->app, (scene_kind)scene_from_name(o->scene), o->width, o->height, o->panel,
               o->energy_guard ? o->guard_factor : 0.0);
  v->app.headless = headless;
  v->app.wall_clock = !headless || o->wall_clock || o->bench_frames > 0;
  v->font = hud_open_font(HUD_FONT_SIZE);
  if (v->font && panel_init(hud_font_path(), (float)HUD_FONT_SIZE) != 0) return 1;
  if (r != MSS_OK || !v->font) {
    if (r != MSS_OK) fprintf(stderr, "mss-viewer: %s\n", v->app.message);
    return 1;
  }
  snprintf(v->app.out_dir, sizeof v->app.out_dir, "%s", o->out_dir ? o->out_dir : "");
  {
    /* the scene browser's folder: --scenes, else the FILE argument's, else the working directory */
    char dir[1024];
    const char* slash = o->file ? strrchr(o->file, '/') : NULL;
    if (o->scenes) {
      snprintf(dir, sizeof dir, "%s", o->scenes);
    } else if (slash) {
      snprintf(dir, sizeof dir, "%.*s", slash == o->file ? 1 : (int)(slash - o->file), o->file);
    } else {
      snprintf(dir, sizeof dir, ".");
    }
    if (browser_scan(&v->app.scenes, dir, err, sizeof err) != 0) {
      if (o->scenes) {
        fprintf(stderr, "mss-viewer: --scenes: %s\n", err);
        return 1;
      }
      app_message(&v->app, "%s", err);
    }
  }
  if (o->file) {
    FILE* probe = fopen(o->file, "rb");
    if (probe) {
      fclose(probe);
      if (app_open(&v->app, o->file) != 0) {
        fprintf(stderr, "mss-viewer: %s\n", v->app.message);
        return 1;
      }
    } else {
      snprintf(v->app.scene_path, sizeof v->app.scene_path, "%s", o->file);
      v->app.scene_file_given = 1;
      app_message(&v->app, "new scene file %s: Ctrl+S saves it", o->file);
    }
  }
  if (!headless) {
    const char* current = SDL_GetCurrentVideoDriver();
    /* with no display SDL may fall back to an invisible driver: a live run
     * there would spin forever unseen */
    if (!current || invisible_driver(current) || strcmp(current, "evdev") == 0) {
      fprintf(stderr, "mss-viewer: no display (SDL video driver: %s); run with --headless or a --script\n",
              current ? current : "none");
      return 1;
    }
    v->window = SDL_CreateWindow("mss-viewer", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, o->width, o->height,
                                 SDL_WINDOW_RESIZABLE);
    if (!v->window) {
      fprintf(stderr, "mss-viewer: cannot open a window: %s (run with --headless)\n", SDL_GetError());
      return 1;
    }
    SDL_SetWindowMinimumSize(v->window, VIEW_MIN_PX, VIEW_MIN_PX);
  }
  if (new_target(v) != 0) {
    fprintf(stderr, "mss-viewer: cannot create the render surface: %s\n", SDL_GetError());
    return 1;
  }
  if (o->record) {
    v->rec = record_open(o->record, v->target.surface->w, v->target.surface->h, v->target.surface->format->format,
                         err, sizeof err);
    if (!v->rec) {
      fprintf(stderr, "mss-viewer: %s\n", err);
      return 1;
    }
  }
  return 0;
}

/* The run (a benchmark, headless or live) and what it leaves: the
 * screenshot, the state dump and a complete video. The exit code: 0, 1, or
 * 130 when SIGINT or SIGTERM stopped it. */
static int viewer_run(viewer* v, script* s, const options* o, int headless) {
  char err[1024];
  int rc;
  if (o->bench_frames > 0) {
    rc = run_bench(v, o->bench_frames);
  } else if (headless) {
    rc = run_headless(v, s, o);
  } else {
    rc = run_live(v, s, o);
  }
  if (rc == 0 && o->screenshot && host_screenshot(v, o->screenshot, err, sizeof err) != 0) {
    fprintf(stderr, "mss-viewer: cannot write screenshot %s\n", err);
    rc = 1;
  }
  if (rc == 0 && o->dump_state && dump_state(&v->app, o->dump_state, err, sizeof err) != 0) {
    fprintf(stderr, "mss-viewer: cannot write state dump %s\n", err);
    rc = 1;
  }
  /* the recording failed on the way (reported): 130 when a stop ended it (a stalled encoder) */
  if (o->record && !v->rec) rc = rc == 130 || SDL_QuitRequested() ? 130 : 1;
  if (v->rec) {
    /* every way a run ends, SIGINT and SIGTERM too, ends with a complete video */
    int closed = record_close(v->rec, err, sizeof err);
    v->rec = NULL;
    fprintf(closed == 0 ? stdout : stderr, "mss-viewer: %s\n", err);
    if (closed != 0 && rc == 0) rc = 1;
  }
  return rc == 130 ? 130 : rc != 0 ? 1 : 0; /* 130: stopped by SIGINT or SIGTERM */
}

/* Everything viewer_setup set up, in reverse (each part safe when it was not). */
static void viewer_teardown(viewer* v, script* s) {
  panel_shutdown();
  record_abort(v->rec);
  render_target_free(&v->target);
  if (v->font) TTF_CloseFont(v->font);
  if (v->window) SDL_DestroyWindow(v->window);
  app_free(&v->app);
  script_free(s);
  TTF_Quit();
  IMG_Quit();
  SDL_Quit();
}

int main(int argc, char** argv) {
  options o;
  viewer v;
  script* s = NULL;
  char err[1024];
  int rc = 0, headless;
  const char* driver = getenv("SDL_VIDEODRIVER");

  SDL_SetMainReady();
  /* over a file size limit (ulimit -f) a write fails with EFBIG, which the
   * viewer reports, instead of a SIGXFSZ that kills it mid-file */
  signal(SIGXFSZ, SIG_IGN);
  rc = parse_args(argc, argv, &o);
  if (rc != 0) return rc > 0 ? 0 : 2;
  headless = o.headless || o.bench_frames > 0 ||
             ((o.script || o.frames >= 0) && !o.window) ||
             invisible_driver(driver);
  if (headless) SDL_SetHint(SDL_HINT_VIDEODRIVER, "dummy"); /* never touch a display */
  if (o.out_dir && make_dirs(o.out_dir) != 0) {
    fprintf(stderr, "mss-viewer: cannot create output directory %s: %s\n", o.out_dir, strerror(errno));
    return 1;
  }
  if (o.script) {
    s = script_load(o.script, o.out_dir, err, sizeof err);
    if (!s) {
      fprintf(stderr, "mss-viewer: %s\n", err);
      return 1;
    }
  }
  memset(&v, 0, sizeof v);
  rc = viewer_setup(&v, &o, headless);
  if (rc == 0) rc = viewer_run(&v, s, &o, headless);
  viewer_teardown(&v, s);
  return rc;
}

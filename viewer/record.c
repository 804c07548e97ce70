/* SPDX-License-Identifier: MIT */
/* record: raw frames through a pipe into an ffmpeg child (record.h). */
#include "record.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#define RECORD_PATH_LEN 4096
#define RECORD_MAX_ARGS 64
#define FPS_TEXT_(n) #n
#define FPS_TEXT(n) FPS_TEXT_(n)

/* A container: its extension, ffmpeg's muxer, the encoders to try in order
 * (the first this ffmpeg has wins), and what it needs around them. */
typedef struct format_spec {
  const char* ext;
  const char* muxer;
  const char* encoders[2];
  int yuv420; /* 4:2:0 chroma: both sides must be even, so an odd size is padded */
  int gif;    /* a palette per frame (palettegen / paletteuse) */
  int fps;    /* the file's frame rate: RECORD_FPS, but GIF_FPS for a GIF */
} format_spec;

/* A GIF's delays are whole centiseconds and players show a delay under 2 cs
 * as 10 cs, so 60 fps (1.67 cs) cannot be written: every frame is kept and
 * shown for 2 cs, and a GIF plays at 50/60 of real time. */
#define GIF_FPS 50

static const format_spec formats[] = {
    {".mp4", "mp4", {"libx264", "mpeg4"}, 1, 0, RECORD_FPS},
    {".mkv", "matroska", {"libx264", "mpeg4"}, 1, 0, RECORD_FPS},
    {".webm", "webm", {"libvpx-vp9", "libvpx"}, 1, 0, RECORD_FPS},
    {".gif", "gif", {"gif", NULL}, 0, 1, GIF_FPS},
};

/* Each encoder's quality settings: near-lossless for this flat, few-colour
 * picture while staying fast enough not to slow a live run (docs/viewer.md). */
static const struct {
  const char* name;
  const char* args[10];
} encoder_args[] = {
    {"libx264", {"-preset", "veryfast", "-crf", "18", "-pix_fmt", "yuv420p", NULL}},
    {"mpeg4", {"-q:v", "2", "-pix_fmt", "yuv420p", NULL}},
    {"libvpx-vp9", {"-deadline", "realtime", "-cpu-used", "8", "-row-mt", "1", "-crf", "30", "-b:v", "0"}},
    {"libvpx", {"-deadline", "realtime", "-cpu-used", "8", "-crf", "8", "-b:v", "8M", NULL}},
    {"gif", {NULL}},
};

struct recorder {
  pid_t pid;
  int fd;                   /* the pipe's write end: ffmpeg's stdin */
  int width, height;        /* the video's frames as fed (before any padding) */
  int out_width, out_height, out_fps;
  Uint32 format;
  int bytes_per_pixel;
  long frames;
  SDL_Surface* staging;     /* a resized window's frame, scaled to the video's size */
  struct sigaction old_pipe;
  char target[RECORD_PATH_LEN];
  char tmp[RECORD_PATH_LEN];
  const char* encoder;
};

static const format_spec* format_of(const char* path) {
  const char* slash = strrchr(path, '/');
  const char* dot = strrchr(path, '.');
  size_t i;
  if (!dot || (slash && dot < slash)) return NULL;
  for (i = 0; i < sizeof formats / sizeof formats[0]; ++i) {
    if (SDL_strcasecmp(dot, formats[i].ext) == 0) return &formats[i];
  }
  return NULL;
}

/* ffmpeg's full path from $PATH (as execvp would search it), so the check
 * before the run and the spawn agree. Returns 0 when found. */
static int find_ffmpeg(char* buf, size_t size) {
  const char* path = getenv("PATH");
  const char* p;
  if (!path) path = "/usr/bin:/bin";
  for (p = path;; ++p) {
    const char* end = strchr(p, ':');
    size_t n = end ? (size_t)(end - p) : strlen(p);
    int len = n == 0 ? snprintf(buf, size, "./ffmpeg") : snprintf(buf, size, "%.*s/ffmpeg", (int)n, p);
    struct stat st;
    if (len > 0 && (size_t)len < size && stat(buf, &st) == 0 && S_ISREG(st.st_mode) && access(buf, X_OK) == 0) {
      return 0;
    }
    if (!end) return -1;
    p = end;
  }
}

int record_check(const char* path, char* err, size_t err_size) {
  char ffmpeg[RECORD_PATH_LEN];
  if (!format_of(path)) {
    const char* dot = strrchr(path, '.');
    const char* slash = strrchr(path, '/');
    int has_ext = dot && !(slash && dot < slash);
    snprintf(err, err_size, "--record %s: %s%s%s is not a video format this viewer writes (use %s)", path,
             has_ext ? "the extension '" : "no extension", has_ext ? dot : "", has_ext ? "'" : "",
             RECORD_EXTENSIONS);
    return -1;
  }
  if (find_ffmpeg(ffmpeg, sizeof ffmpeg) != 0) {
    snprintf(err, err_size, "--record needs ffmpeg, which is not on PATH (Debian: apt install ffmpeg)");
    return -1;
  }
  return 0;
}

/* ffmpeg's name for SDL's pixel layout in memory; NULL when it has none. */
static const char* raw_pix_fmt(Uint32 format) {
  switch (format) {
    case SDL_PIXELFORMAT_BGRA32: return "bgra";
    case SDL_PIXELFORMAT_RGBA32: return "rgba";
    case SDL_PIXELFORMAT_ARGB32: return "argb";
    case SDL_PIXELFORMAT_ABGR32: return "abgr";
    case SDL_PIXELFORMAT_RGB24: return "rgb24";
    case SDL_PIXELFORMAT_BGR24: return "bgr24";
#if SDL_BYTEORDER == SDL_LIL_ENDIAN
    case SDL_PIXELFORMAT_RGB888: return "bgr0";
    case SDL_PIXELFORMAT_BGR888: return "rgb0";
#else
    case SDL_PIXELFORMAT_RGB888: return "0rgb";
    case SDL_PIXELFORMAT_BGR888: return "0bgr";
#endif
    default: return NULL;
  }
}

/* Starts argv[0] with stdin and stdout on the given descriptors (-1: /dev/null
 * for stdout), in a process group of its own (a Ctrl+C in the terminal is
 * the viewer's to handle: it then ends the video cleanly) and with default
 * signal handling. Returns the pid, or -1 with errno set. */
static pid_t spawn(char* const argv[], int in_fd, int out_fd) {
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t attr;
  sigset_t def, none;
  pid_t pid = -1;
  int rc;
  posix_spawn_file_actions_init(&fa);
  posix_spawnattr_init(&attr);
  sigemptyset(&none);
  sigemptyset(&def);
  sigaddset(&def, SIGPIPE); /* ignored here while recording; the child must not inherit that */
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  if (in_fd >= 0) posix_spawn_file_actions_adddup2(&fa, in_fd, 0);
  if (out_fd >= 0) {
    posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
  } else {
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  }
  rc = posix_spawn(&pid, argv[0], &fa, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    errno = rc;
    return -1;
  }
  return pid;
}

/* Waits for the child; describes a failure in msg. Returns 0 when it exited 0. */
static int wait_child(pid_t pid, char* msg, size_t size) {
  int st = 0;
  while (waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) {
      snprintf(msg, size, "waiting for ffmpeg: %s", strerror(errno));
      return -1;
    }
  }
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0) return 0;
  if (WIFEXITED(st)) {
    snprintf(msg, size, "ffmpeg exited with status %d (its message is above)", WEXITSTATUS(st));
  } else {
    snprintf(msg, size, "ffmpeg was killed by signal %d", WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  }
  return -1;
}

/* A pipe whose write end (ours) is not inherited by children. */
static int make_pipe(int fds[2]) {
  if (pipe(fds) != 0) return -1;
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  return 0;
}

/* Whether `ffmpeg -encoders` lists `name`. With none found (the probe failed)
 * every candidate counts as present and ffmpeg itself will say what is wrong. */
static int has_encoder(const char* listing, const char* name) {
  char word[64];
  if (!listing) return 1;
  snprintf(word, sizeof word, " %s ", name);
  return strstr(listing, word) != NULL;
}

/* ffmpeg -encoders into a malloc'd string (NULL if it cannot be run). */
static char* list_encoders(char* ffmpeg) {
  char* argv[4];
  int fds[2];
  pid_t pid;
  size_t len = 0, cap = 65536;
  char* buf;
  char msg[64];
  argv[0] = ffmpeg;
  argv[1] = (char*)"-hide_banner";
  argv[2] = (char*)"-encoders";
  argv[3] = NULL;
  if (make_pipe(fds) != 0) return NULL;
  pid = spawn(argv, -1, fds[1]);
  close(fds[1]);
  buf = pid < 0 ? NULL : (char*)malloc(cap);
  for (;;) {
    ssize_t n;
    if (!buf) break;
    if (len + 1 == cap) {
      char* grown = (char*)realloc(buf, cap * 2);
      if (!grown) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = grown;
      cap *= 2;
    }
    n = read(fds[0], buf + len, cap - 1 - len);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    len += (size_t)n;
  }
  close(fds[0]);
  if (buf) buf[len] = '\0';
  if (pid >= 0 && wait_child(pid, msg, sizeof msg) != 0) {
    free(buf);
    buf = NULL;
  }
  return buf;
}

/* The temporary file beside the target: same directory (so the final rename
 * stays on one file system), hidden, unique. Created with the permissions a
 * new file would get. Returns 0, or -1 with the reason in err. */
static int make_temp(recorder* r, char* err, size_t err_size) {
  const char* slash = strrchr(r->target, '/');
  int dir_len = slash ? (int)(slash - r->target + 1) : 0;
  int fd, n;
  mode_t mask;
  n = snprintf(r->tmp, sizeof r->tmp, "%.*s.%s.partial-XXXXXX", dir_len, r->target, r->target + dir_len);
  if (n < 0 || (size_t)n >= sizeof r->tmp) {
    snprintf(err, err_size, "the path is too long");
    return -1;
  }
  fd = mkstemp(r->tmp);
  if (fd < 0) {
    /* the directory without its last slash ("/" stays) */
    snprintf(err, err_size, "cannot create a file in %.*s: %s", dir_len > 1 ? dir_len - 1 : 1,
             dir_len ? r->target : ".", strerror(errno));
    r->tmp[0] = '\0';
    return -1;
  }
  mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  close(fd);
  return 0;
}

static void free_recorder(recorder* r) {
  if (r->staging) SDL_FreeSurface(r->staging);
  sigaction(SIGPIPE, &r->old_pipe, NULL);
  free(r);
}

/* The ffmpeg command line for spec / encoder into argv (strings kept in r and bufs). */
static void build_args(const recorder* r, const format_spec* spec, char* ffmpeg, const char* pix_fmt, char* size,
                       char* filter, char** argv) {
  const char* const head[] = {"-hide_banner", "-nostats", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt",
                              pix_fmt, "-s", size, "-r", FPS_TEXT(RECORD_FPS), "-i", "pipe:0", "-an"};
  size_t i, k = 0, e;
  argv[k++] = ffmpeg;
  for (i = 0; i < sizeof head / sizeof head[0]; ++i) argv[k++] = (char*)head[i];
  if (filter[0]) {
    argv[k++] = (char*)(spec->gif ? "-filter_complex" : "-vf");
    argv[k++] = filter;
  }
  argv[k++] = (char*)"-c:v";
  argv[k++] = (char*)r->encoder;
  for (e = 0; e < sizeof encoder_args / sizeof encoder_args[0]; ++e) {
    if (strcmp(encoder_args[e].name, r->encoder) != 0) continue;
    for (i = 0; i < sizeof encoder_args[e].args / sizeof encoder_args[e].args[0] && encoder_args[e].args[i]; ++i) {
      argv[k++] = (char*)encoder_args[e].args[i];
    }
  }
  if (spec->gif) {
    argv[k++] = (char*)"-r";
    argv[k++] = (char*)FPS_TEXT(GIF_FPS);
  }
  if (strcmp(spec->muxer, "mp4") == 0) {
    argv[k++] = (char*)"-movflags";
    argv[k++] = (char*)"+faststart"; /* the index up front: plays while downloading */
  }
  argv[k++] = (char*)"-f";
  argv[k++] = (char*)spec->muxer;
  argv[k++] = (char*)"-y"; /* the temporary file exists (mkstemp): overwrite it */
  argv[k++] = (char*)r->tmp;
  argv[k] = NULL;
}

recorder* record_open(const char* path, int width, int height, Uint32 format, char* err, size_t err_size) {
  const format_spec* spec = format_of(path);
  const char* pix_fmt = raw_pix_fmt(format);
  char ffmpeg[RECORD_PATH_LEN], size[32], filter[160], why[256];
  char* argv[RECORD_MAX_ARGS];
  char* listing;
  struct sigaction ign;
  recorder* r;
  int fds[2], i;
  if (record_check(path, err, err_size) != 0) return NULL;
  if (!pix_fmt) {
    snprintf(err, err_size, "--record: no ffmpeg pixel format for %s", SDL_GetPixelFormatName(format));
    return NULL;
  }
  if (strlen(path) + 32 >= RECORD_PATH_LEN) {
    snprintf(err, err_size, "--record %s: the path is too long", path);
    return NULL;
  }
  find_ffmpeg(ffmpeg, sizeof ffmpeg);
  r = (recorder*)calloc(1, sizeof *r);
  if (!r) {
    snprintf(err, err_size, "--record: out of memory");
    return NULL;
  }
  r->fd = -1;
  r->pid = -1;
  r->width = width;
  r->height = height;
  r->format = format;
  r->bytes_per_pixel = SDL_BYTESPERPIXEL(format);
  r->out_width = spec->yuv420 ? (width + 1) / 2 * 2 : width;
  r->out_height = spec->yuv420 ? (height + 1) / 2 * 2 : height;
  r->out_fps = spec->fps;
  snprintf(r->target, sizeof r->target, "%s", path);
  /* writing to a dead ffmpeg must give EPIPE, not kill the viewer */
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  sigaction(SIGPIPE, &ign, &r->old_pipe);

  listing = list_encoders(ffmpeg);
  for (i = 0; i < 2 && spec->encoders[i] && !r->encoder; ++i) {
    if (has_encoder(listing, spec->encoders[i])) r->encoder = spec->encoders[i];
  }
  free(listing);
  if (!r->encoder) {
    snprintf(err, err_size, "--record %s: this ffmpeg has no encoder for %s (wants %s%s%s)", path, spec->ext,
             spec->encoders[0], spec->encoders[1] ? " or " : "", spec->encoders[1] ? spec->encoders[1] : "");
    free_recorder(r);
    return NULL;
  }
  if (make_temp(r, why, sizeof why) != 0) {
    snprintf(err, err_size, "cannot record to %s: %s", path, why);
    free_recorder(r);
    return NULL;
  }
  snprintf(size, sizeof size, "%dx%d", width, height);
  filter[0] = '\0';
  if (spec->gif) {
    /* one palette per frame: streams (a palette for the whole video would keep every frame until the end) */
    snprintf(filter, sizeof filter,
             "setpts=N/%d/TB,split[a][b];[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1:dither=none",
             GIF_FPS);
  } else if (r->out_width != width || r->out_height != height) {
    snprintf(filter, sizeof filter, "pad=%d:%d", r->out_width, r->out_height);
  }
  build_args(r, spec, ffmpeg, pix_fmt, size, filter, argv);
  if (make_pipe(fds) != 0) {
    snprintf(err, err_size, "cannot record to %s: pipe: %s", path, strerror(errno));
    record_abort(r);
    return NULL;
  }
  r->pid = spawn(argv, fds[0], -1);
  close(fds[0]);
  r->fd = fds[1];
  /* never blocked in write(): an encoder that stops reading must not keep
   * SIGINT / SIGTERM out (write_all waits for it in short polls) */
  fcntl(r->fd, F_SETFL, fcntl(r->fd, F_GETFL) | O_NONBLOCK);
  if (r->pid < 0) {
    snprintf(err, err_size, "cannot record to %s: cannot start %s: %s", path, ffmpeg, strerror(errno));
    record_abort(r);
    return NULL;
  }
  return r;
}

/* How often a wait for ffmpeg looks for a stop request, and how long
 * ffmpeg has after one to finish its file. */
#define RECORD_POLL_MS 50
#define RECORD_STOP_GRACE_MS 2000

/* SIGINT or SIGTERM arrived (SDL makes them a quit request). */
static int stop_requested(void) { return SDL_QuitRequested() ? 1 : 0; }

/* Writes n bytes to ffmpeg's pipe (non-blocking), waiting for room in polls
 * of RECORD_POLL_MS; a stop request while ffmpeg does not read ends the
 * wait (-1, errno EINTR), so a stalled encoder never keeps the viewer. */
static int write_all(int fd, const Uint8* p, size_t n) {
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      struct pollfd pfd;
      pfd.fd = fd;
      pfd.events = POLLOUT;
      pfd.revents = 0;
      if (poll(&pfd, 1, RECORD_POLL_MS) == 0 && stop_requested()) {
        errno = EINTR;
        return -1;
      }
      continue;
    }
    if (w <= 0) return -1;
    p += w;
    n -= (size_t)w;
  }
  return 0;
}

/* Waits for ffmpeg to end; after a stop request it has RECORD_STOP_GRACE_MS
 * more (to write its trailer), then it is killed and the wait fails. */
static int wait_encoder(pid_t pid, char* msg, size_t size) {
  long waited_after_stop = -1;
  for (;;) {
    siginfo_t info;
    memset(&info, 0, sizeof info);
    /* has it ended? (WNOWAIT: wait_child reaps it and reads its status) */
    if (waitid(P_PID, (id_t)pid, &info, WEXITED | WNOHANG | WNOWAIT) != 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (info.si_pid == pid) break;
    if (waited_after_stop < 0 && stop_requested()) waited_after_stop = 0;
    if (waited_after_stop >= RECORD_STOP_GRACE_MS) {
      kill(pid, SIGKILL);
      wait_child(pid, msg, size);
      snprintf(msg, size, "ffmpeg did not finish within %d ms of the stop (SIGINT / SIGTERM): killed",
               RECORD_STOP_GRACE_MS);
      return -1;
    }
    SDL_Delay(RECORD_POLL_MS);
    if (waited_after_stop >= 0) waited_after_stop += RECORD_POLL_MS;
  }
  return 0;
}

/* A frame of another size than the video's, scaled to fit inside it (the
 * aspect kept, black bars around). NULL with SDL_GetError() on failure. */
static SDL_Surface* fit(recorder* r, SDL_Surface* frame) {
  SDL_Rect dst;
  double sx = (double)r->width / frame->w, sy = (double)r->height / frame->h;
  double s = sx < sy ? sx : sy;
  if (!r->staging) r->staging = SDL_CreateRGBSurfaceWithFormat(0, r->width, r->height, 32, r->format);
  if (!r->staging) return NULL;
  dst.w = (int)(frame->w * s + 0.5);
  dst.h = (int)(frame->h * s + 0.5);
  dst.x = (r->width - dst.w) / 2;
  dst.y = (r->height - dst.h) / 2;
  SDL_FillRect(r->staging, NULL, SDL_MapRGB(r->staging->format, 0, 0, 0));
  if (SDL_BlitScaled(frame, NULL, r->staging, &dst) != 0) return NULL;
  return r->staging;
}

int record_frame(recorder* r, SDL_Surface* frame, char* err, size_t err_size) {
  SDL_Surface* s = frame;
  size_t row = (size_t)r->width * (size_t)r->bytes_per_pixel;
  int y, rc = 0;
  if (frame->w != r->width || frame->h != r->height || frame->format->format != r->format) {
    s = fit(r, frame);
    if (!s) {
      snprintf(err, err_size, "recording frame %ld: %s", r->frames + 1, SDL_GetError());
      return -1;
    }
  }
  if (SDL_MUSTLOCK(s)) SDL_LockSurface(s);
  if ((size_t)s->pitch == row) {
    rc = write_all(r->fd, (const Uint8*)s->pixels, row * (size_t)r->height);
  } else {
    for (y = 0; y < r->height && rc == 0; ++y) rc = write_all(r->fd, (const Uint8*)s->pixels + (size_t)y * s->pitch, row);
  }
  if (SDL_MUSTLOCK(s)) SDL_UnlockSurface(s);
  if (rc != 0) {
    snprintf(err, err_size, "recording to %s: writing frame %ld to ffmpeg: %s", r->target, r->frames + 1,
             errno == EPIPE   ? "ffmpeg stopped reading (broken pipe)"
             : errno == EINTR ? "stopped (SIGINT / SIGTERM) while ffmpeg was not reading"
                              : strerror(errno));
    return -1;
  }
  ++r->frames;
  return 0;
}

int record_close(recorder* r, char* msg, size_t msg_size) {
  char why[256];
  int ok;
  close(r->fd); /* end of input: ffmpeg flushes the encoder and writes the trailer */
  r->fd = -1;
  ok = wait_encoder(r->pid, why, sizeof why) == 0 && wait_child(r->pid, why, sizeof why) == 0;
  r->pid = -1;
  if (ok && rename(r->tmp, r->target) != 0) {
    snprintf(why, sizeof why, "cannot rename the finished video onto it: %s", strerror(errno));
    ok = 0;
  }
  if (!ok) {
    snprintf(msg, msg_size, "recording to %s failed: %s", r->target, why);
    record_abort(r);
    return -1;
  }
  if (r->out_width != r->width || r->out_height != r->height) {
    snprintf(msg, msg_size, "recorded %ld frames (%d x %d padded to %d x %d, %d fps) to %s", r->frames, r->width,
             r->height, r->out_width, r->out_height, r->out_fps, r->target);
  } else {
    snprintf(msg, msg_size, "recorded %ld frames (%d x %d, %d fps) to %s", r->frames, r->width, r->height, r->out_fps,
             r->target);
  }
  free_recorder(r);
  return 0;
}

void record_abort(recorder* r) {
  if (!r) return;
  if (r->pid > 0) kill(r->pid, SIGKILL);
  if (r->fd >= 0) close(r->fd);
  if (r->pid > 0) {
    char why[64];
    wait_child(r->pid, why, sizeof why);
  }
  if (r->tmp[0]) unlink(r->tmp);
  free_recorder(r);
}

/* SPDX-License-Identifier: MIT */
/* Scene files, writing: the text of a scene (docs/scene-format.md), into a
 * caller's buffer or a file published atomically. On POSIX systems a save
 * writes a temporary file of its own (mkstemp: a fresh name, created
 * exclusively, never through a link) beside the target, syncs it, gives it
 * the target's permissions, renames it over the target and syncs the
 * directory: every file a reader can open is a whole scene, however many
 * processes save at once (the last rename wins). A saver holds a write
 * lock on its temporary file while it writes; a save that was killed
 * (SIGKILL, a power cut) leaves its temporary file behind, and the next
 * successful save of the same path removes each such file that nobody holds
 * and that has not changed for MSS__STALE_TMP_S seconds. Elsewhere, stdio
 * and rename(). */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#define MSS__POSIX_SAVE 1
#endif

#include <errno.h>
#include <locale.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene_file.h"

void mss__set_err(char* err, size_t size, const char* fmt, ...) {
  va_list ap;
  if (!err || size == 0) return;
  va_start(ap, fmt);
  vsnprintf(err, size, fmt, ap);
  va_end(ap);
}

char mss__locale_point(void) {
  const struct lconv* lc = localeconv();
  if (lc && lc->decimal_point && lc->decimal_point[0] && !lc->decimal_point[1] && lc->decimal_point[0] != '.') {
    return lc->decimal_point[0];
  }
  return '.';
}

typedef struct mss__out {
  FILE* f;        /* a file, or */
  char* buf;      /* a caller's buffer of `size` bytes */
  size_t size;
  size_t len;     /* bytes produced so far */
  bool failed;    /* a write to f failed */
  int error;      /* errno of the first failed write */
  char point;     /* the locale's decimal point */
  uint64_t hash;  /* FNV-1a of every byte so far, for the checksum line */
} mss__out;

static void mss__put(mss__out* o, const char* s) {
  const size_t n = strlen(s);
  size_t i;
  for (i = 0; i < n; i++) {
    o->hash ^= (unsigned char)s[i];
    o->hash *= MSS__FNV_PRIME;
  }
  if (o->f) {
    if (!o->failed && fwrite(s, 1, n, o->f) != n) {
      o->failed = true;
      o->error = errno;
    }
  } else if (o->buf && o->len + n < o->size) {
    memcpy(o->buf + o->len, s, n + 1);
  }
  o->len += n;
}

static void mss__out_init(mss__out* o) {
  memset(o, 0, sizeof *o);
  o->point = mss__locale_point();
  o->hash = MSS__FNV_BASIS;
}

/* A double as a C99 hex float, exact and independent of the locale. */
static void mss__put_double(mss__out* o, double v) {
  char tmp[64];
  char* p;
  snprintf(tmp, sizeof tmp, " %a", v);
  if (o->point != '.') {
    for (p = tmp; *p; ++p) {
      if (*p == o->point) *p = '.';
    }
  }
  mss__put(o, tmp);
}

static void mss__put_int(mss__out* o, long v) {
  char tmp[32];
  snprintf(tmp, sizeof tmp, " %ld", v);
  mss__put(o, tmp);
}

/* One line per row of the settings table: the name, then its numbers. */
static void mss__put_settings(mss__out* o, const mss_world_def* d) {
  int32_t i, k;
  for (i = 0; i < mss_setting_count(); ++i) {
    const mss_setting_info* s = mss_setting_at(i);
    double v[4];
    mss_def_get_setting(d, i, v);
    mss__put(o, s->name);
    switch (s->kind) {
      case MSS_SETTING_INT32:
      case MSS_SETTING_BOOL: mss__put_int(o, (long)v[0]); break;
      default:
        if (s->names) {
          mss__put(o, " ");
          mss__put(o, mss_setting_value_name(s, (int32_t)v[0]));
          break;
        }
        for (k = 0; k < s->count; ++k) mss__put_double(o, v[k]);
        break;
    }
    mss__put(o, "\n");
  }
}

const char* const mss__scene_obstacle_numbers[MSS_OBSTACLE_KIND_COUNT_][MSS_OBSTACLE_GEOMETRY] = {
    {"x0", "y0", "x1", "y1", "radius"},
    {"x", "y", "radius", "unused number 3", "unused number 4"},
    {"cx", "cy", "half_width", "half_height", "angle"}};

/* The numbers obstacle k's line carries: its five, or a circle's three
 * when the two it does not use are +0 (bit for bit: -0 is kept too). */
static int mss__obstacle_numbers(const mss_scene* sc, int32_t k) {
  static const double zero = 0.0;
  const double* g = sc->ogeom + (size_t)k * MSS_OBSTACLE_GEOMETRY;
  if (sc->okind[k] == MSS_OBSTACLE_CIRCLE && memcmp(&g[3], &zero, sizeof zero) == 0 &&
      memcmp(&g[4], &zero, sizeof zero) == 0) {
    return MSS__CIRCLE_NUMBERS;
  }
  return MSS_OBSTACLE_GEOMETRY;
}

/* The obstacles the loader would refuse (their arrays are the world's to
 * change, but a caller could write them): the check of
 * mss_world_add_obstacle, which names the obstacle and the value. */
static mss_result mss__check_saveable_obstacles(const mss_scene* sc, char* err, size_t err_size) {
  int32_t k;
  for (k = 0; k < sc->n_obstacles; ++k) {
    if (mss__check_obstacle((mss_obstacle_kind)sc->okind[k], sc->ogeom + (size_t)k * MSS_OBSTACLE_GEOMETRY,
                            (long)k) != MSS_OK) {
      mss__set_err(err, err_size, "cannot save: %s; nothing was written", mss__last_detail());
      return mss__refuse(NULL, MSS_ERR_BAD_STATE, NULL);
    }
  }
  return MSS_OK;
}

/* Checks what the user may have written through the state arrays: a file
 * the loader would refuse is never written. The loader's rules for a
 * particle (each value's own range, then what the world's settings can
 * simulate: mss__limits_of), worded for a save, with the value refused;
 * then the obstacles'. */
static mss_result mss__check_saveable(const mss_scene* sc, int32_t n, char* err, size_t err_size) {
  const mss__limits l = mss__limits_of(&sc->def);
  int32_t i;
  if (sc->def.particle_capacity > MSS_SCENE_MAX_CAPACITY || sc->def.spring_capacity > MSS_SCENE_MAX_CAPACITY) {
    mss__set_err(err, err_size,
                 "cannot save: the world's capacity (%ld particles, %ld springs) is over the scene format's limit "
                 "of %ld; nothing was written",
                 (long)sc->def.particle_capacity, (long)sc->def.spring_capacity, (long)MSS_SCENE_MAX_CAPACITY);
    return mss__refuse(NULL, MSS_ERR_BAD_VALUE, NULL);
  }
  for (i = 0; i < n; ++i) {
    const double m = sc->mass[i], r = sc->radius[i];
    char what[160] = "", a[32], b[32];
    if (!mss__finite(sc->x[2 * i]) || !mss__finite(sc->x[2 * i + 1])) {
      snprintf(what, sizeof what, "its position (%s, %s) is not finite", MSS__NUM(a, sc->x[2 * i]),
               MSS__NUM(b, sc->x[2 * i + 1]));
    } else if (!mss__finite(sc->v[2 * i]) || !mss__finite(sc->v[2 * i + 1])) {
      snprintf(what, sizeof what, "its velocity (%s, %s) is not finite", MSS__NUM(a, sc->v[2 * i]),
               MSS__NUM(b, sc->v[2 * i + 1]));
    } else if (!mss__mass_ok(m)) {
      snprintf(what, sizeof what, "its mass %s is not > 0 with a finite inverse", MSS__NUM(a, m));
    } else if (!mss__finite(r) || r < 0.0) {
      snprintf(what, sizeof what, "its radius %s is not >= 0", MSS__NUM(a, r));
    } else if (sc->nailed[i] > 1) {
      snprintf(what, sizeof what, "its nailed flag %d is not 0 or 1", (int)sc->nailed[i]);
    } else if (!mss__weight_ok(&l, m)) {
      snprintf(what, sizeof what, "its mass %s: its weight m g overflows at gravity %s", MSS__NUM(a, m),
               MSS__NUM(b, l.gmax));
    } else if (!mss__radius_fits(&l, r)) {
      snprintf(what, sizeof what, "its radius %s: 2 (r + contact_epsilon) must be below the box's smaller side %s",
               MSS__NUM(a, r), MSS__NUM(b, l.room + 2.0 * sc->def.contact_epsilon));
    }
    if (what[0] != '\0') {
      mss__set_err(err, err_size,
                   "cannot save: particle %ld is invalid (%s; was it written through a state array?); nothing "
                   "was written",
                   (long)i, what);
      return mss__refuse(NULL, MSS_ERR_BAD_STATE, NULL);
    }
  }
  return mss__check_saveable_obstacles(sc, err, err_size);
}

/* The first n particles and m springs of sc and all its obstacles, with w's
 * energy guard. */
static void mss__write_scene(const mss_world* w, const mss_scene* sc, int32_t n, int32_t m, mss__out* o) {
  int32_t i;
  mss__put(o, "# libmss scene (docs/scene-format.md). Numbers are C99 hex floats: 0x1.8p+1 = 3.\n");
  mss__put(o, "mss-scene");
  mss__put_int(o, MSS_SCENE_VERSION);
  mss__put(o, "\n");
  mss__put_settings(o, &sc->def);
  mss__put(o, MSS__ENERGY_GUARD_KEY);
  mss__put_int(o, w->guard_on);
  mss__put_double(o, w->guard_factor);
  mss__put(o, "\nparticles");
  mss__put_int(o, n);
  mss__put(o, "\n# p x y vx vy mass radius nailed group\n");
  for (i = 0; i < n; ++i) {
    mss__put(o, "p");
    mss__put_double(o, sc->x[2 * i]);
    mss__put_double(o, sc->x[2 * i + 1]);
    mss__put_double(o, sc->v[2 * i]);
    mss__put_double(o, sc->v[2 * i + 1]);
    mss__put_double(o, sc->mass[i]);
    mss__put_double(o, sc->radius[i]);
    mss__put_int(o, sc->nailed[i]);
    mss__put_int(o, sc->group[i]);
    mss__put(o, "\n");
  }
  mss__put(o, "springs");
  mss__put_int(o, m);
  mss__put(o, "\n# s a b rest_length stiffness (\"derived\": k = K / rest_length)\n");
  for (i = 0; i < m; ++i) {
    mss__put(o, "s");
    mss__put_int(o, sc->ends[2 * i]);
    mss__put_int(o, sc->ends[2 * i + 1]);
    mss__put_double(o, sc->rest[i]);
    if (sc->derived[i]) {
      mss__put(o, " derived");
    } else {
      mss__put_double(o, sc->k[i]);
    }
    mss__put(o, "\n");
  }
  mss__put(o, "obstacles");
  mss__put_int(o, sc->n_obstacles);
  mss__put(o, "\n# o segment x0 y0 x1 y1 radius | o circle x y radius | o box cx cy half_width half_height angle\n");
  for (i = 0; i < sc->n_obstacles; ++i) {
    const int count = mss__obstacle_numbers(sc, i);
    int k;
    mss__put(o, "o ");
    mss__put(o, mss__obstacle_kind_names[sc->okind[i]]);
    for (k = 0; k < count; ++k) mss__put_double(o, sc->ogeom[(size_t)i * MSS_OBSTACLE_GEOMETRY + (size_t)k]);
    mss__put(o, "\n");
  }
  {
    /* the checksum of every byte above this line (the reader checks it) */
    char line[64];
    snprintf(line, sizeof line, "%s %016llx\n", MSS__CHECKSUM_KEY, (unsigned long long)o->hash);
    mss__put(o, line);
  }
  mss__put(o, "end\n");
}

/* The particles and springs a save of w writes: all but the drag anchor and
 * its spring, which are the last ones. */
static int32_t mss__saved_particles(const mss_world* w) { return w->s.n_particles - (w->drag_target >= 0); }
static int32_t mss__saved_springs(const mss_world* w) { return w->s.n_springs - (w->drag_target >= 0); }

/* w's scene, as every save writes it. */
static void mss__write_world(const mss_world* w, mss__out* o) {
  mss__write_scene(w, &w->s, mss__saved_particles(w), mss__saved_springs(w), o);
}

/* The text of sc's first n particles and m springs into buf (the *_text saves). */
static mss_result mss__save_scene_text(const mss_world* w, const mss_scene* sc, int32_t n, int32_t m, char* buf,
                                       size_t size, size_t* out_len) {
  mss__out o;
  mss_result r;
  char why[MSS__FILE_ERROR_MAX] = "";
  r = mss__check_saveable(sc, n, why, sizeof why);
  if (r != MSS_OK) return mss__refuse_text(NULL, r, why, NULL, 0);
  mss__out_init(&o);
  o.buf = buf;
  o.size = size;
  if (buf && size > 0) buf[0] = '\0';
  mss__write_scene(w, sc, n, m, &o);
  *out_len = o.len;
  if (o.len >= size) {
    return mss__refuse(NULL, MSS_ERR_FULL, "the scene text takes %lu bytes and a NUL; the buffer has %lu",
                       (unsigned long)o.len, (unsigned long)size);
  }
  return MSS_OK;
}

mss_result mss_world_save_text(const mss_world* w, char* buf, size_t size, size_t* out_len) {
  if (!w || !out_len || (!buf && size > 0)) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  return mss__save_scene_text(w, &w->s, mss__saved_particles(w), mss__saved_springs(w), buf, size, out_len);
}

mss_result mss_world_save_initial_text(const mss_world* w, char* buf, size_t size, size_t* out_len) {
  mss_scene none;
  const mss_scene* sc = &none;
  if (!w || !out_len || (!buf && size > 0)) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (w->has_initial) {
    sc = &w->initial;
  } else {
    /* what restore_initial restores without one: the creation settings, no particles */
    memset(&none, 0, sizeof none);
    none.def = w->created;
  }
  return mss__save_scene_text(w, sc, sc->n_particles, sc->n_springs, buf, size, out_len);
}

/* What every save checks first: the arguments, a state the loader would
 * take, a file name. */
static mss_result mss__save_checks(const mss_world* w, const char* path, char* err, size_t err_size) {
  mss_result r;
  if (!w || !path) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  mss__set_err(err, err_size, "%s", "");
  r = mss__check_saveable(&w->s, mss__saved_particles(w), err, err_size);
  if (r != MSS_OK) return r;
  if (path[0] == '\0') {
    mss__set_err(err, err_size, "cannot save: the file name is empty");
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  return MSS_OK;
}

#ifdef MSS__POSIX_SAVE

/* The permissions a new file gets here: 0666 less the process's umask, read
 * from /proc where there is one (umask() itself would change it for every
 * thread for a moment), else 0644. */
static mode_t mss__new_file_mode(void) {
  FILE* f = fopen("/proc/self/status", "r");
  char line[128];
  mode_t mode = 0644;
  if (!f) return mode;
  while (fgets(line, sizeof line, f)) {
    unsigned int mask = 0;
    if (sscanf(line, "Umask: %o", &mask) == 1) {
      mode = (mode_t)(0666 & ~mask);
      break;
    }
  }
  fclose(f);
  return mode;
}

/* The directory part of path ("." for none), into buf; false when too long. */
static bool mss__dir_of(const char* path, char* buf, size_t size) {
  const char* slash = strrchr(path, '/');
  size_t n;
  if (!slash) {
    if (size < 2) return false;
    memcpy(buf, ".", 2);
    return true;
  }
  n = slash == path ? 1 : (size_t)(slash - path);
  if (n + 1 > size) return false;
  memcpy(buf, path, n);
  buf[n] = '\0';
  return true;
}

#define MSS__TMP_SUFFIX ".tmp.XXXXXX" /* mkstemp's template, after the target's name */
#define MSS__STALE_TMP_S 60           /* a temporary file unchanged this long, unlocked, is a dead save's */

/* What a file that is not a regular one is, for a message. */
static const char* mss__file_kind(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "a special file";
}

/* Whole-file write lock on fd, or false when another process holds one. */
static bool mss__lock(int fd) {
  struct flock l;
  memset(&l, 0, sizeof l);
  l.l_type = F_WRLCK;
  l.l_whence = SEEK_SET;
  return fcntl(fd, F_SETLK, &l) == 0;
}

/* The target's file name (after the last '/') and how many of its bytes
 * the temporary file's name keeps: all, unless NAME.tmp.XXXXXX would be
 * longer than the directory's name limit (pathconf, 255 where it says
 * nothing), when the name is cut so that the temporary name fits: a name
 * that fits the file system saves, however long. */
static const char* mss__tmp_base(const char* path, const char* dirname, size_t* keep) {
  const char* slash = strrchr(path, '/');
  const char* base = slash ? slash + 1 : path;
  const size_t suffix = sizeof MSS__TMP_SUFFIX - 1;
  long name_max = pathconf(dirname, _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  *keep = strlen(base);
  if (*keep + suffix > (size_t)name_max && (size_t)name_max > suffix) *keep = (size_t)name_max - suffix;
  return base;
}

/* Removes the temporary files of dead saves of `path`: PATH.tmp.XXXXXX (its
 * name cut as mss__tmp_base cuts it), regular files (never a link),
 * unchanged for MSS__STALE_TMP_S and not locked by a live saver. Best
 * effort: a file that cannot be examined stays. */
static void mss__sweep_dead_saves(const char* path, const char* dirname) {
  size_t blen = 0;
  const char* base = mss__tmp_base(path, dirname, &blen);
  const size_t nlen = blen + sizeof MSS__TMP_SUFFIX - 1;
  const time_t now = time(NULL);
  DIR* d = opendir(dirname);
  struct dirent* e;
  char full[4096];
  if (!d) return;
  while ((e = readdir(d)) != NULL) {
    struct stat st;
    int fd;
    if (strlen(e->d_name) != nlen || strncmp(e->d_name, base, blen) != 0 ||
        strncmp(e->d_name + blen, MSS__TMP_SUFFIX, 5) != 0) {
      continue;
    }
    if ((size_t)snprintf(full, sizeof full, "%s/%s", dirname, e->d_name) >= sizeof full) continue;
    if (lstat(full, &st) != 0 || !S_ISREG(st.st_mode) || now - st.st_mtime < MSS__STALE_TMP_S) continue;
    fd = open(full, O_RDWR | O_NOFOLLOW);
    if (fd < 0) continue;
    if (mss__lock(fd)) unlink(full);
    close(fd);
  }
  closedir(d);
}

static mss_result mss__save_file(const mss_world* w, const char* path, char* err, size_t err_size) {
  mss__out o;
  mss_result r;
  char* tmp;
  size_t plen, keep = 0;
  struct stat st;
  mode_t mode;
  FILE* f;
  int fd, dir;
  char dirname[4096];
  bool have_dir;
  r = mss__save_checks(w, path, err, err_size);
  if (r != MSS_OK) return r;
  have_dir = mss__dir_of(path, dirname, sizeof dirname);
  /* PATH.tmp.XXXXXX, the name cut to fit */
  plen = (size_t)(mss__tmp_base(path, have_dir ? dirname : ".", &keep) - path) + keep;
  /* the target keeps its permissions but setuid, setgid and sticky (a scene
   * is no program); a new one gets the usual ones. A target that is not a
   * regular file (a device, a FIFO, a socket, a directory) is never replaced. */
  if (stat(path, &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      mss__set_err(err, err_size, "cannot save %s: it is %s, not a regular file; it was not touched", path,
                   mss__file_kind(st.st_mode));
      return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
    }
    mode = st.st_mode & 0777;
  } else {
    mode = mss__new_file_mode();
  }
  tmp = mss__malloc(plen + sizeof MSS__TMP_SUFFIX);
  if (!tmp) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  memcpy(tmp, path, plen);
  memcpy(tmp + plen, MSS__TMP_SUFFIX, sizeof MSS__TMP_SUFFIX);
  fd = mkstemp(tmp);
  if (fd < 0) {
    mss__set_err(err, err_size, "cannot save %s: cannot create a temporary file beside it: %s; %s was not touched",
                 path, strerror(errno), path);
    mss__free(tmp);
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  /* held until the file is closed: a sweep never takes a live save's file */
  mss__lock(fd);
  f = fdopen(fd, "wb");
  if (!f) {
    const int e = errno;
    close(fd);
    unlink(tmp);
    mss__set_err(err, err_size, "cannot save %s: %s; %s was not touched", path, strerror(e), path);
    mss__free(tmp);
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  mss__out_init(&o);
  o.f = f;
  mss__write_world(w, &o);
  if (!o.failed && fflush(f) != 0) {
    o.failed = true;
    o.error = errno;
  }
  /* the data must be on disk before the rename makes it the file */
  if (!o.failed && fsync(fd) != 0) {
    o.failed = true;
    o.error = errno;
  }
  if (!o.failed && fchmod(fd, mode) != 0) {
    o.failed = true;
    o.error = errno;
  }
  if (fclose(f) != 0 && !o.failed) {
    o.failed = true;
    o.error = errno;
  }
  if (o.failed) {
    unlink(tmp);
    mss__set_err(err, err_size, "cannot save %s: writing the temporary file %s failed: %s; %s was not touched",
                 path, tmp, strerror(o.error), path);
    mss__free(tmp);
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  if (rename(tmp, path) != 0) {
    const int e = errno;
    unlink(tmp);
    mss__set_err(err, err_size, "cannot save %s: renaming %s to it failed: %s; %s was not touched", path, tmp,
                 strerror(e), path);
    mss__free(tmp);
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  mss__free(tmp);
  /* the rename itself must reach the disk too */
  if (have_dir) {
    dir = open(dirname, O_RDONLY);
    if (dir >= 0) {
      fsync(dir);
      close(dir);
    }
    mss__sweep_dead_saves(path, dirname);
  }
  return MSS_OK;
}

#else

static mss_result mss__save_file(const mss_world* w, const char* path, char* err, size_t err_size) {
  mss__out o;
  mss_result r;
  char* tmp;
  size_t plen;
  FILE* f;
  bool failed;
  r = mss__save_checks(w, path, err, err_size);
  if (r != MSS_OK) return r;
  plen = strlen(path);
  tmp = mss__malloc(plen + 5);
  if (!tmp) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  memcpy(tmp, path, plen);
  memcpy(tmp + plen, ".tmp", 5);
  errno = 0;
  f = fopen(tmp, "wb");
  if (!f) {
    mss__set_err(err, err_size, "cannot save %s: cannot create the temporary file %s: %s; %s was not touched",
                 path, tmp, strerror(errno), path);
    mss__free(tmp);
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  mss__out_init(&o);
  o.f = f;
  mss__write_world(w, &o);
  errno = 0;
  failed = o.failed || fflush(f) != 0 || ferror(f);
#ifdef MSS__HAVE_FSYNC
  /* the data must be on disk before the rename makes it the file */
  if (!failed && fsync(fileno(f)) != 0) failed = true;
#endif
  if (fclose(f) != 0) failed = true;
  if (failed) {
    mss__set_err(err, err_size, "cannot save %s: writing the temporary file %s failed: %s; %s was not touched",
                 path, tmp, errno ? strerror(errno) : "write error", path);
    remove(tmp);
    mss__free(tmp);
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  errno = 0;
  if (rename(tmp, path) != 0) {
    mss__set_err(err, err_size, "cannot save %s: renaming %s to it failed: %s; %s was not touched", path, tmp,
                 strerror(errno), path);
    remove(tmp);
    mss__free(tmp);
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  mss__free(tmp);
  return MSS_OK;
}

#endif

mss_result mss_world_save(const mss_world* w, const char* path, char* err, size_t err_size) {
  char why[MSS__FILE_ERROR_MAX] = "";
  return mss__refuse_text(NULL, mss__save_file(w, path, why, sizeof why), why, err, err_size);
}

/* Scene files: save and load a whole scene as versioned text
 * (docs/scene-format.md). Only the C library: stdio, strtod, rename.
 *
 * Loading never half-succeeds: the file is read and checked completely into
 * temporary storage that grows with the lines actually read (a count that
 * promises more lines than the file has costs nothing), and only then copied
 * into the world. Saving goes through "<path>.tmp" and rename(), so the old
 * file survives a crash or a full disk mid-save. */
#if defined(__unix__) || defined(__APPLE__)
/* fileno() and fsync(): flush the temporary file to disk before the rename */
#define _POSIX_C_SOURCE 200809L
#include <unistd.h>
#define MSS__HAVE_FSYNC 1
#endif

#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

static const char* const mss__integrator_names[MSS_INTEGRATOR_COUNT_] = {"euler", "semi_implicit", "verlet",
                                                                        "implicit", "rk4"};

static void mss__set_err(char* err, size_t size, const char* fmt, ...) {
  va_list ap;
  if (!err || size == 0) return;
  va_start(ap, fmt);
  vsnprintf(err, size, fmt, ap);
  va_end(ap);
}

/* The decimal point of the current locale, when it is not '.': printf and
 * strtod follow LC_NUMERIC, the file format does not. */
static char mss__locale_point(void) {
  const struct lconv* lc = localeconv();
  if (lc && lc->decimal_point && lc->decimal_point[0] && !lc->decimal_point[1] && lc->decimal_point[0] != '.') {
    return lc->decimal_point[0];
  }
  return '.';
}

/* ==== Writing ================================================================ */

typedef struct mss__out {
  FILE* f;        /* a file, or */
  char* buf;      /* a caller's buffer of `size` bytes */
  size_t size;
  size_t len;     /* bytes produced so far */
  int failed;     /* a write to f failed */
  char point;     /* the locale's decimal point */
} mss__out;

static void mss__put(mss__out* o, const char* s) {
  const size_t n = strlen(s);
  if (o->f) {
    if (!o->failed && fwrite(s, 1, n, o->f) != n) o->failed = 1;
  } else if (o->buf && o->len + n < o->size) {
    memcpy(o->buf + o->len, s, n + 1);
  }
  o->len += n;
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

static void mss__put_setting(mss__out* o, const char* name, const double* v, int count) {
  int i;
  mss__put(o, name);
  for (i = 0; i < count; ++i) mss__put_double(o, v[i]);
  mss__put(o, "\n");
}

/* Checks what the user may have written through the state arrays: a file
 * the loader would refuse is never written. */
static mss_result mss__check_saveable(const mss_world* w, int32_t n, char* err, size_t err_size) {
  int32_t i;
  if (w->def.particle_capacity > MSS_SCENE_MAX_CAPACITY || w->def.spring_capacity > MSS_SCENE_MAX_CAPACITY) {
    mss__set_err(err, err_size,
                 "cannot save: the world's capacity (%ld particles, %ld springs) is over the scene format's limit "
                 "of %ld; nothing was written",
                 (long)w->def.particle_capacity, (long)w->def.spring_capacity, (long)MSS_SCENE_MAX_CAPACITY);
    return MSS_ERR_BAD_VALUE;
  }
  for (i = 0; i < n; ++i) {
    const char* what = NULL;
    if (!mss__finite(w->x[2 * i]) || !mss__finite(w->x[2 * i + 1])) {
      what = "its position is not finite";
    } else if (!mss__finite(w->v[2 * i]) || !mss__finite(w->v[2 * i + 1])) {
      what = "its velocity is not finite";
    } else if (!mss__mass_ok(w->mass[i])) {
      what = "its mass is not > 0 with a finite inverse";
    } else if (!mss__finite(w->radius[i]) || w->radius[i] < 0.0) {
      what = "its radius is not >= 0";
    } else if (w->nailed[i] > 1) {
      what = "its nailed flag is not 0 or 1";
    }
    if (what) {
      mss__set_err(err, err_size,
                   "cannot save: particle %ld is invalid (%s; was it written through a state array?); nothing "
                   "was written",
                   (long)i, what);
      return MSS_ERR_BAD_STATE;
    }
  }
  return MSS_OK;
}

static void mss__write_scene(const mss_world* w, mss__out* o) {
  const mss_world_def* d = &w->def;
  const int dragging = w->drag_target >= 0;
  const int32_t n = w->n - dragging, m = w->m - dragging; /* the anchor and its spring are last */
  double v[4];
  int32_t i;
  mss__put(o, "# libmss scene (docs/scene-format.md). Numbers are C99 hex floats: 0x1.8p+1 = 3.\n");
  mss__put(o, "mss-scene");
  mss__put_int(o, MSS_SCENE_VERSION);
  mss__put(o, "\ncapacity");
  mss__put_int(o, d->particle_capacity);
  mss__put_int(o, d->spring_capacity);
  mss__put(o, "\n");
  mss__put_setting(o, "gravity", d->gravity, 2);
  v[0] = d->walls.xmin;
  v[1] = d->walls.ymin;
  v[2] = d->walls.xmax;
  v[3] = d->walls.ymax;
  if (d->has_walls) {
    mss__put_setting(o, "walls", v, 4);
  } else if (mss__check_walls(&d->walls) == MSS_OK) {
    /* no walls, but the box the world keeps for when they come back */
    mss__put_setting(o, "walls off", v, 4);
  } else {
    mss__put(o, "walls none\n");
  }
  mss__put_setting(o, "restitution", &d->restitution, 1);
  mss__put_setting(o, "contact_epsilon", &d->contact_epsilon, 1);
  mss__put(o, "integrator ");
  mss__put(o, mss__integrator_names[d->integrator]);
  mss__put(o, "\n");
  mss__put_setting(o, "point_damping", &d->point_damping, 1);
  mss__put_setting(o, "spring_damping", &d->spring_damping, 1);
  mss__put_setting(o, "stiffness", &d->stiffness, 1);
  mss__put_setting(o, "drag_stiffness", &d->drag_stiffness, 1);
  mss__put(o, "energy_guard");
  mss__put_int(o, w->guard_on);
  mss__put_double(o, w->guard_factor);
  mss__put(o, "\nparticles");
  mss__put_int(o, n);
  mss__put(o, "\n# p x y vx vy mass radius nailed\n");
  for (i = 0; i < n; ++i) {
    mss__put(o, "p");
    mss__put_double(o, w->x[2 * i]);
    mss__put_double(o, w->x[2 * i + 1]);
    mss__put_double(o, w->v[2 * i]);
    mss__put_double(o, w->v[2 * i + 1]);
    mss__put_double(o, w->mass[i]);
    mss__put_double(o, w->radius[i]);
    mss__put_int(o, w->nailed[i]);
    mss__put(o, "\n");
  }
  mss__put(o, "springs");
  mss__put_int(o, m);
  mss__put(o, "\n# s a b rest_length stiffness (\"derived\": k = K / rest_length)\n");
  for (i = 0; i < m; ++i) {
    mss__put(o, "s");
    mss__put_int(o, w->ends[2 * i]);
    mss__put_int(o, w->ends[2 * i + 1]);
    mss__put_double(o, w->rest[i]);
    if (w->derived[i]) {
      mss__put(o, " derived");
    } else {
      mss__put_double(o, w->k[i]);
    }
    mss__put(o, "\n");
  }
  mss__put(o, "end\n");
}

mss_result mss_world_save_text(const mss_world* w, char* buf, size_t size, size_t* out_len) {
  mss__out o;
  mss_result r;
  if (!w || !out_len || (!buf && size > 0)) return MSS_ERR_NULL;
  r = mss__check_saveable(w, w->n - (w->drag_target >= 0), NULL, 0);
  if (r != MSS_OK) return r;
  memset(&o, 0, sizeof o);
  o.buf = buf;
  o.size = size;
  o.point = mss__locale_point();
  if (buf) buf[0] = '\0';
  mss__write_scene(w, &o);
  *out_len = o.len;
  return o.len < size ? MSS_OK : MSS_ERR_FULL;
}

mss_result mss_world_save(const mss_world* w, const char* path, char* err, size_t err_size) {
  mss__out o;
  mss_result r;
  char* tmp;
  size_t plen;
  FILE* f;
  int failed;
  if (!w || !path) return MSS_ERR_NULL;
  mss__set_err(err, err_size, "%s", "");
  r = mss__check_saveable(w, w->n - (w->drag_target >= 0), err, err_size);
  if (r != MSS_OK) return r;
  plen = strlen(path);
  if (plen == 0) {
    mss__set_err(err, err_size, "cannot save: the file name is empty");
    return MSS_ERR_FILE_IO;
  }
  tmp = malloc(plen + 5);
  if (!tmp) return MSS_ERR_NO_MEMORY;
  memcpy(tmp, path, plen);
  memcpy(tmp + plen, ".tmp", 5);
  errno = 0;
  f = fopen(tmp, "wb");
  if (!f) {
    mss__set_err(err, err_size, "cannot save %s: cannot create the temporary file %s: %s; %s was not touched",
                 path, tmp, strerror(errno), path);
    free(tmp);
    return MSS_ERR_FILE_IO;
  }
  memset(&o, 0, sizeof o);
  o.f = f;
  o.point = mss__locale_point();
  mss__write_scene(w, &o);
  errno = 0;
  failed = o.failed || fflush(f) != 0 || ferror(f);
#ifdef MSS__HAVE_FSYNC
  /* the data must be on disk before the rename makes it the file */
  if (!failed && fsync(fileno(f)) != 0) failed = 1;
#endif
  if (fclose(f) != 0) failed = 1;
  if (failed) {
    mss__set_err(err, err_size, "cannot save %s: writing the temporary file %s failed: %s; %s was not touched",
                 path, tmp, errno ? strerror(errno) : "write error", path);
    remove(tmp);
    free(tmp);
    return MSS_ERR_FILE_IO;
  }
  errno = 0;
  if (rename(tmp, path) != 0) {
    mss__set_err(err, err_size, "cannot save %s: renaming %s to it failed: %s; %s was not touched", path, tmp,
                 strerror(errno), path);
    remove(tmp);
    free(tmp);
    return MSS_ERR_FILE_IO;
  }
  free(tmp);
  return MSS_OK;
}

/* ==== Reading ================================================================ */

#define MSS__MAX_FIELDS 16

typedef struct mss__in {
  FILE* f;              /* a file, or */
  const char* text;     /* a buffer of len bytes */
  size_t len, pos;
  const char* name;     /* for messages */
  long line;            /* number of the line in buf */
  char buf[MSS_SCENE_MAX_LINE + 2];
  char* field[MSS__MAX_FIELDS];
  int nfields;
  char* err;
  size_t err_size;
} mss__in;

/* "NAME:LINE: what" into the error buffer; returns code. */
static mss_result mss__fail(mss__in* in, mss_result code, const char* fmt, ...) {
  char what[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  mss__set_err(in->err, in->err_size, "%s:%ld: %s", in->name, in->line, what);
  return code;
}

static int mss__getc(mss__in* in) {
  if (in->f) return getc(in->f);
  if (in->pos >= in->len) return EOF;
  return (unsigned char)in->text[in->pos++];
}

/* Reads the next line that has fields (comments and blank lines skipped)
 * and splits it. Returns 1 for a line, 0 at the end, or an error. */
static mss_result mss__next_line(mss__in* in, int* got) {
  for (;;) {
    size_t n = 0;
    int c = 0, any = 0;
    char* p;
    in->line++;
    while ((c = mss__getc(in)) != EOF && c != '\n') {
      any = 1;
      if (c == '\0') return mss__fail(in, MSS_ERR_FILE_FORMAT, "the line holds a NUL byte: this is not a text file");
      if (n >= MSS_SCENE_MAX_LINE) {
        return mss__fail(in, MSS_ERR_FILE_FORMAT, "the line is longer than %d bytes", MSS_SCENE_MAX_LINE);
      }
      in->buf[n++] = (char)c;
    }
    if (in->f && ferror(in->f)) return mss__fail(in, MSS_ERR_FILE_IO, "reading failed: %s", strerror(errno));
    if (c == EOF && !any) {
      *got = 0;
      return MSS_OK;
    }
    in->buf[n] = '\0';
    p = strchr(in->buf, '#');
    if (p) *p = '\0';
    in->nfields = 0;
    p = in->buf;
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f' || *p == '\v') ++p;
      if (!*p) break;
      if (in->nfields == MSS__MAX_FIELDS) {
        return mss__fail(in, MSS_ERR_FILE_FORMAT, "more than %d fields on one line", MSS__MAX_FIELDS);
      }
      in->field[in->nfields++] = p;
      while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\f' && *p != '\v') ++p;
      if (*p) *p++ = '\0';
    }
    if (in->nfields > 0) {
      *got = 1;
      return MSS_OK;
    }
  }
}

/* The next line with fields, which must exist: the end of the file here means
 * the file was cut short. */
static mss_result mss__need_line(mss__in* in, const char* expected) {
  int got = 0;
  mss_result r = mss__next_line(in, &got);
  if (r != MSS_OK) return r;
  if (!got) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "the file ends here, but %s should follow: the file is truncated",
                     expected);
  }
  return MSS_OK;
}

static mss_result mss__expect_fields(mss__in* in, int count, const char* usage) {
  if (in->nfields != count) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "'%s' needs %d field%s (%s), found %d", in->field[0], count - 1,
                     count == 2 ? "" : "s", usage, in->nfields - 1);
  }
  return MSS_OK;
}

/* A whole decimal integer in [lo, hi]. */
static mss_result mss__parse_long(mss__in* in, const char* s, long lo, long hi, const char* what, long* out,
                                  mss_result range_code) {
  char* end = NULL;
  long v;
  errno = 0;
  v = strtol(s, &end, 10);
  if (end == s || *end || (*s != '-' && *s != '+' && (*s < '0' || *s > '9'))) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "%s: '%s' is not a whole number", what, s);
  }
  if (errno == ERANGE || v < lo || v > hi) {
    return mss__fail(in, range_code, "%s: %s is outside [%ld, %ld]", what, s, lo, hi);
  }
  *out = v;
  return MSS_OK;
}

/* A finite double, hex float or decimal, read the same in every locale. */
static mss_result mss__parse_double(mss__in* in, const char* s, const char* what, double* out) {
  static const char allowed[] = "0123456789abcdefABCDEFxXpP+-.infatyINFATY";
  char tmp[128];
  char* end = NULL;
  const char point = mss__locale_point();
  size_t i, n = strlen(s);
  double v;
  if (n == 0 || n >= sizeof tmp || strspn(s, allowed) != n) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "%s: '%.40s' is not a number", what, s);
  }
  for (i = 0; i <= n; ++i) tmp[i] = (s[i] == '.') ? point : s[i];
  v = strtod(tmp, &end);
  if (end == tmp || *end) return mss__fail(in, MSS_ERR_FILE_FORMAT, "%s: '%s' is not a number", what, s);
  if (!mss__finite(v)) {
    return mss__fail(in, MSS_ERR_NOT_FINITE, "%s: '%s' is not a finite number (NaN, infinite or too large)", what,
                     s);
  }
  *out = v;
  return MSS_OK;
}

/* Growable arrays: storage follows the lines read, not the counts promised. */
typedef struct mss__scene_buf {
  int32_t n, m, pcap, scap;
  double *x, *v, *mass, *radius, *rest, *k;
  uint8_t *nailed, *derived;
  int32_t* ends;
  long* sline;          /* the line of each spring, for duplicate messages */
} mss__scene_buf;

static void mss__scene_buf_free(mss__scene_buf* b) {
  free(b->x);
  free(b->v);
  free(b->mass);
  free(b->radius);
  free(b->nailed);
  free(b->rest);
  free(b->k);
  free(b->derived);
  free(b->ends);
  free(b->sline);
  memset(b, 0, sizeof *b);
}

static int mss__grow(void** p, size_t count, size_t size) {
  void* q = realloc(*p, count * size);
  if (!q) return 0;
  *p = q;
  return 1;
}

static int mss__grow_particles(mss__scene_buf* b, int32_t want) {
  int32_t cap = b->pcap ? b->pcap : 64;
  size_t c;
  while (cap < want) cap = cap > INT32_MAX / 2 ? INT32_MAX : cap * 2;
  c = (size_t)cap;
  if (!mss__grow((void**)&b->x, 2 * c, sizeof(double)) || !mss__grow((void**)&b->v, 2 * c, sizeof(double)) ||
      !mss__grow((void**)&b->mass, c, sizeof(double)) || !mss__grow((void**)&b->radius, c, sizeof(double)) ||
      !mss__grow((void**)&b->nailed, c, 1)) {
    return 0;
  }
  b->pcap = cap;
  return 1;
}

static int mss__grow_springs(mss__scene_buf* b, int32_t want) {
  int32_t cap = b->scap ? b->scap : 64;
  size_t c;
  while (cap < want) cap = cap > INT32_MAX / 2 ? INT32_MAX : cap * 2;
  c = (size_t)cap;
  if (!mss__grow((void**)&b->ends, 2 * c, sizeof(int32_t)) || !mss__grow((void**)&b->rest, c, sizeof(double)) ||
      !mss__grow((void**)&b->k, c, sizeof(double)) || !mss__grow((void**)&b->derived, c, 1) ||
      !mss__grow((void**)&b->sline, c, sizeof(long))) {
    return 0;
  }
  b->scap = cap;
  return 1;
}

/* What a file holds, checked. */
typedef struct mss__parsed {
  mss_world_def def;
  int has_capacity;
  int guard_on;
  double guard_factor;
  mss__scene_buf b;
} mss__parsed;

/* The settings lines, by name; each may appear once, in any order, and a
 * missing one keeps its default (mss_default_world_def). */
enum {
  MSS__S_CAPACITY,
  MSS__S_GRAVITY,
  MSS__S_WALLS,
  MSS__S_RESTITUTION,
  MSS__S_EPSILON,
  MSS__S_INTEGRATOR,
  MSS__S_POINT_DAMPING,
  MSS__S_SPRING_DAMPING,
  MSS__S_STIFFNESS,
  MSS__S_DRAG_STIFFNESS,
  MSS__S_ENERGY_GUARD,
  MSS__S_COUNT
};
static const char* const mss__setting_names[MSS__S_COUNT] = {
    "capacity",      "gravity",        "walls",     "restitution",    "contact_epsilon", "integrator",
    "point_damping", "spring_damping", "stiffness", "drag_stiffness", "energy_guard"};

/* One scalar setting with its lower bound: `strict` for > lo, else >= lo;
 * hi < lo means no upper bound. */
static mss_result mss__scalar(mss__in* in, double* out, double lo, int strict, double hi) {
  mss_result r = mss__expect_fields(in, 2, "one number");
  double v = 0.0;
  if (r == MSS_OK) r = mss__parse_double(in, in->field[1], in->field[0], &v);
  if (r != MSS_OK) return r;
  if ((strict ? !(v > lo) : !(v >= lo)) || (hi >= lo && v > hi)) {
    if (hi >= lo) return mss__fail(in, MSS_ERR_BAD_VALUE, "%s %s is outside [%g, %g]", in->field[0], in->field[1], lo, hi);
    return mss__fail(in, MSS_ERR_BAD_VALUE, "%s %s must be %s %g", in->field[0], in->field[1], strict ? ">" : ">=",
                     lo);
  }
  *out = v;
  return MSS_OK;
}

static mss_result mss__setting(mss__in* in, mss__parsed* s, int which) {
  mss_world_def* d = &s->def;
  mss_result r = MSS_OK;
  long a = 0, b = 0;
  int i;
  switch (which) {
    case MSS__S_CAPACITY:
      r = mss__expect_fields(in, 3, "particles springs");
      if (r == MSS_OK) {
        r = mss__parse_long(in, in->field[1], 1, MSS_SCENE_MAX_CAPACITY, "particle capacity", &a,
                            MSS_ERR_FILE_FORMAT);
      }
      if (r == MSS_OK) {
        r = mss__parse_long(in, in->field[2], 0, MSS_SCENE_MAX_CAPACITY, "spring capacity", &b,
                            MSS_ERR_FILE_FORMAT);
      }
      if (r != MSS_OK) return r;
      d->particle_capacity = (int32_t)a;
      d->spring_capacity = (int32_t)b;
      s->has_capacity = 1;
      return MSS_OK;
    case MSS__S_GRAVITY:
      r = mss__expect_fields(in, 3, "gx gy");
      if (r == MSS_OK) r = mss__parse_double(in, in->field[1], "gravity x", &d->gravity[0]);
      if (r == MSS_OK) r = mss__parse_double(in, in->field[2], "gravity y", &d->gravity[1]);
      return r;
    case MSS__S_WALLS: {
      double v[4];
      const int off = in->nfields >= 2 && strcmp(in->field[1], "off") == 0;
      if (in->nfields == 2 && strcmp(in->field[1], "none") == 0) {
        d->has_walls = 0;
        return MSS_OK;
      }
      if (in->nfields != 5 + off) {
        return mss__fail(in, MSS_ERR_FILE_FORMAT,
                         "'walls' needs xmin ymin xmax ymax, 'off xmin ymin xmax ymax' or 'none'");
      }
      for (i = 0; i < 4 && r == MSS_OK; ++i) r = mss__parse_double(in, in->field[i + 1 + off], "walls", &v[i]);
      if (r != MSS_OK) return r;
      if (!(v[0] < v[2]) || !(v[1] < v[3])) {
        return mss__fail(in, MSS_ERR_BAD_WALLS, "walls need xmin < xmax and ymin < ymax");
      }
      d->has_walls = !off;
      d->walls.xmin = v[0];
      d->walls.ymin = v[1];
      d->walls.xmax = v[2];
      d->walls.ymax = v[3];
      return MSS_OK;
    }
    case MSS__S_RESTITUTION: return mss__scalar(in, &d->restitution, 0.0, 0, 1.0);
    case MSS__S_EPSILON: return mss__scalar(in, &d->contact_epsilon, 0.0, 0, -1.0);
    case MSS__S_INTEGRATOR:
      r = mss__expect_fields(in, 2, "a name");
      if (r != MSS_OK) return r;
      for (i = 0; i < MSS_INTEGRATOR_COUNT_; ++i) {
        if (strcmp(in->field[1], mss__integrator_names[i]) == 0) {
          d->integrator = (mss_integrator)i;
          return MSS_OK;
        }
      }
      return mss__fail(in, MSS_ERR_BAD_INTEGRATOR,
                       "unknown integrator '%.40s' (euler, semi_implicit, verlet, implicit, rk4)", in->field[1]);
    case MSS__S_POINT_DAMPING: return mss__scalar(in, &d->point_damping, 0.0, 0, -1.0);
    case MSS__S_SPRING_DAMPING: return mss__scalar(in, &d->spring_damping, 0.0, 0, -1.0);
    case MSS__S_STIFFNESS: return mss__scalar(in, &d->stiffness, 0.0, 1, -1.0);
    case MSS__S_DRAG_STIFFNESS: return mss__scalar(in, &d->drag_stiffness, 0.0, 1, -1.0);
    case MSS__S_ENERGY_GUARD:
      r = mss__expect_fields(in, 3, "on factor");
      if (r == MSS_OK) r = mss__parse_long(in, in->field[1], 0, 1, "energy_guard on", &a, MSS_ERR_BAD_VALUE);
      if (r == MSS_OK) r = mss__parse_double(in, in->field[2], "energy_guard factor", &s->guard_factor);
      if (r != MSS_OK) return r;
      if (!(s->guard_factor > 1.0)) {
        return mss__fail(in, MSS_ERR_BAD_VALUE, "energy_guard factor %s must be > 1", in->field[2]);
      }
      s->guard_on = (int)a;
      return MSS_OK;
    default: break;
  }
  return mss__fail(in, MSS_ERR_FILE_FORMAT, "internal: unknown setting");
}

static mss_result mss__particle_line(mss__in* in, mss__scene_buf* b, int32_t i, long count) {
  static const char* const names[6] = {"x", "y", "vx", "vy", "mass", "radius"};
  double v[6];
  long nailed = 0;
  mss_result r;
  int k;
  char what[64];
  if (strcmp(in->field[0], "p") != 0) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT,
                     "expected particle %ld of %ld ('p x y vx vy mass radius nailed'), found '%.40s': the "
                     "particles line promises more particles than the file has",
                     (long)i, count, in->field[0]);
  }
  r = mss__expect_fields(in, 8, "x y vx vy mass radius nailed");
  for (k = 0; k < 6 && r == MSS_OK; ++k) {
    snprintf(what, sizeof what, "particle %ld: %s", (long)i, names[k]);
    r = mss__parse_double(in, in->field[k + 1], what, &v[k]);
    if (r == MSS_ERR_NOT_FINITE && k == 4) r = mss__fail(in, MSS_ERR_BAD_MASS, "particle %ld: mass '%s' is not finite", (long)i, in->field[5]);
    if (r == MSS_ERR_NOT_FINITE && k == 5) r = mss__fail(in, MSS_ERR_BAD_RADIUS, "particle %ld: radius '%s' is not finite", (long)i, in->field[6]);
  }
  if (r == MSS_OK) {
    snprintf(what, sizeof what, "particle %ld: nailed", (long)i);
    r = mss__parse_long(in, in->field[7], 0, 1, what, &nailed, MSS_ERR_BAD_VALUE);
  }
  if (r != MSS_OK) return r;
  if (!mss__mass_ok(v[4])) {
    return mss__fail(in, MSS_ERR_BAD_MASS, "particle %ld: mass %s must be > 0 with a finite inverse", (long)i,
                     in->field[5]);
  }
  if (!(v[5] >= 0.0)) {
    return mss__fail(in, MSS_ERR_BAD_RADIUS, "particle %ld: radius %s must be >= 0", (long)i, in->field[6]);
  }
  if (i >= b->pcap && !mss__grow_particles(b, i + 1)) return MSS_ERR_NO_MEMORY;
  b->x[2 * i] = v[0];
  b->x[2 * i + 1] = v[1];
  /* a nailed particle has no velocity, as when added through the API */
  b->v[2 * i] = nailed ? 0.0 : v[2];
  b->v[2 * i + 1] = nailed ? 0.0 : v[3];
  b->mass[i] = v[4];
  b->radius[i] = v[5];
  b->nailed[i] = (uint8_t)nailed;
  return MSS_OK;
}

static mss_result mss__spring_line(mss__in* in, mss__parsed* s, int32_t j) {
  mss__scene_buf* b = &s->b;
  long ends[2] = {0, 0};
  double rest = 0.0, k = 0.0;
  int derived, e;
  mss_result r;
  char what[64];
  if (strcmp(in->field[0], "s") != 0) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT,
                     "expected spring %ld ('s a b rest_length stiffness'), found '%.40s': the springs line "
                     "promises more springs than the file has",
                     (long)j, in->field[0]);
  }
  r = mss__expect_fields(in, 5, "a b rest_length stiffness-or-derived");
  if (r != MSS_OK) return r;
  for (e = 0; e < 2; ++e) {
    snprintf(what, sizeof what, "spring %ld: end %c", (long)j, e ? 'b' : 'a');
    r = mss__parse_long(in, in->field[e + 1], LONG_MIN, LONG_MAX, what, &ends[e], MSS_ERR_BAD_INDEX);
    if (r != MSS_OK) return r;
    if (ends[e] < 0 || ends[e] >= (long)b->n) {
      return mss__fail(in, MSS_ERR_BAD_INDEX,
                       "spring %ld: end %s is not a particle (there are %ld, numbered from 0)", (long)j,
                       in->field[e + 1], (long)b->n);
    }
  }
  if (ends[0] == ends[1]) {
    return mss__fail(in, MSS_ERR_SELF_SPRING, "spring %ld joins particle %ld to itself", (long)j, ends[0]);
  }
  snprintf(what, sizeof what, "spring %ld: rest length", (long)j);
  r = mss__parse_double(in, in->field[3], what, &rest);
  if (r != MSS_OK) return r;
  if (rest < 0.0) return mss__fail(in, MSS_ERR_BAD_VALUE, "spring %ld: rest length %s must be >= 0", (long)j, in->field[3]);
  derived = strcmp(in->field[4], "derived") == 0;
  if (derived) {
    if (!(rest > 0.0) || !mss__finite(s->def.stiffness / rest)) {
      return mss__fail(in, MSS_ERR_ZERO_LENGTH,
                       "spring %ld: a derived stiffness K / l needs a rest length > 0 (give a stiffness instead)",
                       (long)j);
    }
    k = s->def.stiffness / rest;
  } else {
    snprintf(what, sizeof what, "spring %ld: stiffness", (long)j);
    r = mss__parse_double(in, in->field[4], what, &k);
    if (r != MSS_OK) return r;
    if (k < 0.0) return mss__fail(in, MSS_ERR_BAD_VALUE, "spring %ld: stiffness %s must be >= 0", (long)j, in->field[4]);
  }
  if (j >= b->scap && !mss__grow_springs(b, j + 1)) return MSS_ERR_NO_MEMORY;
  b->ends[2 * j] = (int32_t)ends[0];
  b->ends[2 * j + 1] = (int32_t)ends[1];
  b->rest[j] = rest;
  b->k[j] = k;
  b->derived[j] = (uint8_t)derived;
  b->sline[j] = in->line;
  return MSS_OK;
}

/* Duplicates (in either order), by sorting (lo, hi, index): memory follows
 * the springs read. */
typedef struct mss__pair_ref {
  int32_t lo, hi, j;
} mss__pair_ref;

static int mss__pair_cmp(const void* pa, const void* pb) {
  const mss__pair_ref* a = pa;
  const mss__pair_ref* b = pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  return a->j < b->j ? -1 : (a->j > b->j);
}

static mss_result mss__check_duplicates(mss__in* in, const mss__scene_buf* b) {
  mss__pair_ref* refs;
  int32_t g, first = -1, second = -1;
  if (b->m < 2) return MSS_OK;
  refs = malloc((size_t)b->m * sizeof *refs);
  if (!refs) return MSS_ERR_NO_MEMORY;
  for (g = 0; g < b->m; ++g) {
    const int32_t a = b->ends[2 * g], c = b->ends[2 * g + 1];
    refs[g].lo = a < c ? a : c;
    refs[g].hi = a < c ? c : a;
    refs[g].j = g;
  }
  qsort(refs, (size_t)b->m, sizeof *refs, mss__pair_cmp);
  /* groups of equal pairs are sorted by index: the second of a group is a
   * duplicate of the first; report the one that comes first in the file */
  for (g = 1; g < b->m; ++g) {
    const int starts_group = g == 1 || refs[g - 2].lo != refs[g - 1].lo || refs[g - 2].hi != refs[g - 1].hi;
    if (starts_group && refs[g].lo == refs[g - 1].lo && refs[g].hi == refs[g - 1].hi &&
        (second < 0 || refs[g].j < second)) {
      second = refs[g].j;
      first = refs[g - 1].j;
    }
  }
  free(refs);
  if (second < 0) return MSS_OK;
  in->line = b->sline[second];
  return mss__fail(in, MSS_ERR_DUPLICATE,
                   "spring %ld joins particles %ld and %ld again (spring %ld on line %ld already does)",
                   (long)second, (long)b->ends[2 * second], (long)b->ends[2 * second + 1], (long)first,
                   b->sline[first]);
}

/* Reads and checks a whole scene. limit_p / limit_s: the capacity of the
 * world it goes into (0: a new world, limited by the file's capacity). */
static mss_result mss__parse(mss__in* in, mss__parsed* s, int32_t limit_p, int32_t limit_s) {
  long seen[MSS__S_COUNT];
  long count = 0, version = 0;
  int32_t i;
  int got = 0, which;
  mss_result r;
  memset(s, 0, sizeof *s);
  s->def = mss_default_world_def();
  s->guard_factor = 10.0;
  memset(seen, 0, sizeof seen);

  /* the version line */
  r = mss__next_line(in, &got);
  if (r != MSS_OK) return r;
  if (!got) return mss__fail(in, MSS_ERR_FILE_FORMAT, "the file is empty: a scene file starts with 'mss-scene %d'", MSS_SCENE_VERSION);
  if (strcmp(in->field[0], "mss-scene") != 0 || in->nfields != 2) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "not a libmss scene file: the first line must be 'mss-scene %d'",
                     MSS_SCENE_VERSION);
  }
  r = mss__parse_long(in, in->field[1], 0, LONG_MAX, "version", &version, MSS_ERR_FILE_FORMAT);
  if (r != MSS_OK) return r;
  if (version != MSS_SCENE_VERSION) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "unknown scene file version %ld: this libmss reads version %d",
                     version, MSS_SCENE_VERSION);
  }

  /* settings, up to the particles line */
  for (;;) {
    r = mss__need_line(in, "the settings and a 'particles N' line");
    if (r != MSS_OK) return r;
    if (strcmp(in->field[0], "particles") == 0) break;
    for (which = 0; which < MSS__S_COUNT; ++which) {
      if (strcmp(in->field[0], mss__setting_names[which]) == 0) break;
    }
    if (which == MSS__S_COUNT) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "unknown setting '%.40s' (before the 'particles' line)", in->field[0]);
    }
    if (seen[which]) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "'%s' is given twice (first on line %ld)", in->field[0],
                       seen[which]);
    }
    seen[which] = in->line;
    r = mss__setting(in, s, which);
    if (r != MSS_OK) return r;
  }
  /* each value was checked on its line; this is the library's own rule */
  if (mss__check_def(&s->def) != MSS_OK) return mss__fail(in, MSS_ERR_BAD_VALUE, "the settings are not valid together");

  /* particles */
  r = mss__expect_fields(in, 2, "the number of particles");
  if (r == MSS_OK) {
    r = mss__parse_long(in, in->field[1], 0, MSS_SCENE_MAX_CAPACITY, "particles", &count, MSS_ERR_FILE_FORMAT);
  }
  if (r != MSS_OK) return r;
  if (limit_p > 0 && count > limit_p) {
    return mss__fail(in, MSS_ERR_FULL, "%ld particles do not fit in this world, which holds at most %ld", count,
                     (long)limit_p);
  }
  if (limit_p == 0 && s->has_capacity && count > s->def.particle_capacity) {
    return mss__fail(in, MSS_ERR_FULL, "%ld particles are more than the particle capacity %ld (line %ld)", count,
                     (long)s->def.particle_capacity, seen[MSS__S_CAPACITY]);
  }
  for (i = 0; i < (int32_t)count; ++i) {
    r = mss__need_line(in, "more particle lines");
    if (r == MSS_OK) r = mss__particle_line(in, &s->b, i, count);
    if (r != MSS_OK) return r;
    s->b.n = i + 1;
  }

  /* springs */
  r = mss__need_line(in, "a 'springs N' line");
  if (r != MSS_OK) return r;
  if (strcmp(in->field[0], "springs") != 0) {
    if (strcmp(in->field[0], "p") == 0) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "more particle lines than the %ld the particles line announces", count);
    }
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "expected 'springs N', found '%.40s'", in->field[0]);
  }
  r = mss__expect_fields(in, 2, "the number of springs");
  if (r == MSS_OK) {
    r = mss__parse_long(in, in->field[1], 0, MSS_SCENE_MAX_CAPACITY, "springs", &count, MSS_ERR_FILE_FORMAT);
  }
  if (r != MSS_OK) return r;
  if (limit_p > 0 && count > limit_s) {
    return mss__fail(in, MSS_ERR_FULL, "%ld springs do not fit in this world, which holds at most %ld", count,
                     (long)limit_s);
  }
  if (limit_p == 0 && s->has_capacity && count > s->def.spring_capacity) {
    return mss__fail(in, MSS_ERR_FULL, "%ld springs are more than the spring capacity %ld (line %ld)", count,
                     (long)s->def.spring_capacity, seen[MSS__S_CAPACITY]);
  }
  for (i = 0; i < (int32_t)count; ++i) {
    r = mss__need_line(in, "more spring lines");
    if (r == MSS_OK) r = mss__spring_line(in, s, i);
    if (r != MSS_OK) return r;
    s->b.m = i + 1;
  }

  r = mss__need_line(in, "the 'end' line");
  if (r != MSS_OK) return r;
  if (strcmp(in->field[0], "end") != 0 || in->nfields != 1) {
    if (strcmp(in->field[0], "s") == 0) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "more spring lines than the %ld the springs line announces", count);
    }
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "expected 'end', found '%.40s'", in->field[0]);
  }
  r = mss__next_line(in, &got);
  if (r != MSS_OK) return r;
  if (got) return mss__fail(in, MSS_ERR_FILE_FORMAT, "text after 'end': '%.40s'", in->field[0]);

  r = mss__check_duplicates(in, &s->b);
  if (r != MSS_OK) return r;
  if (!s->has_capacity) {
    /* no capacity line: the defaults, or more when the scene needs it */
    if (s->b.n > s->def.particle_capacity) s->def.particle_capacity = s->b.n;
    if (s->b.m > s->def.spring_capacity) s->def.spring_capacity = s->b.m;
    if (s->def.particle_capacity < 1) s->def.particle_capacity = 1;
  }
  return MSS_OK;
}

/* Copies a checked scene into w (capacities are w's). Allocates nothing but
 * the integrator's scratch, which is asked for first. */
static mss_result mss__commit(mss_world* w, const mss__parsed* s) {
  const mss__scene_buf* b = &s->b;
  const size_t n = (size_t)b->n, m = (size_t)b->m;
  mss_world_def d = s->def;
  int32_t i;
  mss_result r = mss__ensure_scratch(w, d.integrator);
  if (r != MSS_OK) return r;
  d.particle_capacity = w->def.particle_capacity;
  d.spring_capacity = w->def.spring_capacity;
  mss__history_begin(w);
  w->def = d;
  w->n = b->n;
  w->m = b->m;
  if (n) {
    memcpy(w->x, b->x, 2 * n * sizeof(double));
    memcpy(w->v, b->v, 2 * n * sizeof(double));
    memcpy(w->mass, b->mass, n * sizeof(double));
    memcpy(w->radius, b->radius, n * sizeof(double));
    memcpy(w->nailed, b->nailed, n);
  }
  if (m) {
    memcpy(w->ends, b->ends, 2 * m * sizeof(int32_t));
    memcpy(w->rest, b->rest, m * sizeof(double));
    memcpy(w->k, b->k, m * sizeof(double));
    memcpy(w->derived, b->derived, m);
  }
  for (i = 0; i < w->n; ++i) w->inv_mass[i] = w->nailed[i] ? 0.0 : 1.0 / w->mass[i];
  mss__pairs_rebuild(&w->pairs, w->ends, w->m);
  mss__guard_reset(w);
  mss__history_end(w);
  return MSS_OK;
}

static void mss__in_text(mss__in* in, const char* text, size_t len, char* err, size_t err_size) {
  memset(in, 0, sizeof *in);
  in->text = text;
  in->len = len;
  in->name = "scene text";
  in->err = err;
  in->err_size = err_size;
}

static mss_result mss__in_file(mss__in* in, const char* path, char* err, size_t err_size) {
  memset(in, 0, sizeof *in);
  in->name = path;
  in->err = err;
  in->err_size = err_size;
  errno = 0;
  in->f = fopen(path, "rb");
  if (!in->f) {
    mss__set_err(err, err_size, "cannot open %s: %s", path, strerror(errno));
    return MSS_ERR_FILE_IO;
  }
  return MSS_OK;
}

static mss_result mss__load_new(mss__in* in, mss_world** out) {
  mss__parsed s;
  mss_world* w = NULL;
  mss_result r = mss__parse(in, &s, 0, 0);
  if (r == MSS_OK) {
    r = mss_world_create(&s.def, &w);
    if (r != MSS_OK) mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
  }
  if (r == MSS_OK) {
    w->history.recording = 0; /* the loaded scene is where the history starts */
    r = mss__commit(w, &s);
    w->history.recording = 1;
    if (r == MSS_OK) r = mss_world_set_energy_guard(w, s.guard_on, s.guard_factor);
    if (r != MSS_OK) {
      mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
      mss_world_destroy(w);
      w = NULL;
    }
  }
  if (r == MSS_ERR_NO_MEMORY && in->err && in->err_size && !in->err[0]) {
    mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
  }
  mss__scene_buf_free(&s.b);
  *out = w;
  return r;
}

static mss_result mss__load_into(mss__in* in, mss_world* w) {
  mss__parsed s;
  mss_result r = mss__parse(in, &s, w->def.particle_capacity, w->def.spring_capacity);
  if (r == MSS_OK) {
    r = mss__commit(w, &s);
    if (r != MSS_OK) mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
  }
  if (r == MSS_ERR_NO_MEMORY && in->err && in->err_size && !in->err[0]) {
    mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
  }
  mss__scene_buf_free(&s.b);
  return r;
}

mss_result mss_world_load(const char* path, mss_world** out, char* err, size_t err_size) {
  mss__in in;
  mss_result r;
  if (!path || !out) return MSS_ERR_NULL;
  *out = NULL;
  mss__set_err(err, err_size, "%s", "");
  r = mss__in_file(&in, path, err, err_size);
  if (r != MSS_OK) return r;
  r = mss__load_new(&in, out);
  fclose(in.f);
  return r;
}

mss_result mss_world_load_text(const char* text, size_t len, mss_world** out, char* err, size_t err_size) {
  mss__in in;
  if (!out || (!text && len > 0)) return MSS_ERR_NULL;
  *out = NULL;
  mss__set_err(err, err_size, "%s", "");
  mss__in_text(&in, text, len, err, err_size);
  return mss__load_new(&in, out);
}

mss_result mss_world_load_into(mss_world* w, const char* path, char* err, size_t err_size) {
  mss__in in;
  mss_result r;
  if (!w || !path) return MSS_ERR_NULL;
  mss__set_err(err, err_size, "%s", "");
  if (w->drag_target >= 0) {
    mss__set_err(err, err_size, "cannot open %s during a drag: end the drag first", path);
    return MSS_ERR_DRAG_ACTIVE;
  }
  r = mss__in_file(&in, path, err, err_size);
  if (r != MSS_OK) return r;
  r = mss__load_into(&in, w);
  fclose(in.f);
  return r;
}

mss_result mss_world_load_text_into(mss_world* w, const char* text, size_t len, char* err, size_t err_size) {
  mss__in in;
  if (!w || (!text && len > 0)) return MSS_ERR_NULL;
  mss__set_err(err, err_size, "%s", "");
  if (w->drag_target >= 0) {
    mss__set_err(err, err_size, "cannot load a scene during a drag: end the drag first");
    return MSS_ERR_DRAG_ACTIVE;
  }
  mss__in_text(&in, text, len, err, err_size);
  return mss__load_into(&in, w);
}

/* SPDX-License-Identifier: MIT */
/* Scene files, reading (docs/scene-format.md). Only the C library: stdio,
 * strtod.
 *
 * Loading never half-succeeds: the file is read and checked completely into
 * a staging scene that grows with the lines actually read (a count that
 * promises more lines than the file has costs nothing), and only then made
 * the world's scene. Each value is checked by the same rule the API uses:
 * the settings by their row of the settings table (mss_def_set_setting),
 * particles as mss_world_add_particle checks them, springs as
 * mss_world_add_spring resolves them. */
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "scene_file.h"

#define MSS__MAX_FIELDS 16

typedef struct mss__in {
  FILE* f;              /* a file, or */
  const char* text;     /* a buffer of len bytes */
  size_t len, pos;
  const char* name;     /* for messages */
  long version;         /* of the file, from its first line */
  long line;            /* number of the line in buf */
  char buf[MSS_SCENE_MAX_LINE + 2];
  char* field[MSS__MAX_FIELDS];
  int nfields;
  char* err;
  size_t err_size;
  uint64_t hash;        /* FNV-1a of every byte read so far */
  uint64_t line_hash;   /* ... and of those before the current line */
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
  int c;
  if (in->f) {
    c = getc(in->f);
  } else {
    c = in->pos >= in->len ? EOF : (unsigned char)in->text[in->pos++];
  }
  if (c != EOF) {
    in->hash ^= (unsigned char)c;
    in->hash *= MSS__FNV_PRIME;
  }
  return c;
}

/* Reads the next line that has fields (comments and blank lines skipped)
 * and splits it. Returns 1 for a line, 0 at the end, or an error. */
static mss_result mss__next_line(mss__in* in, int* got) {
  for (;;) {
    size_t n = 0;
    int c = 0, any = 0;
    char* p;
    in->line++;
    in->line_hash = in->hash;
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

/* A double, hex float or decimal, read the same in every locale; NaN and
 * infinities are refused unless `any` is set (the caller's check then says
 * what is wrong with them). */
static mss_result mss__read_double(mss__in* in, const char* s, const char* what, double* out, bool any) {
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
  if (!any && !mss__finite(v)) {
    return mss__fail(in, MSS_ERR_NOT_FINITE, "%s: '%s' is not a finite number (NaN, infinite or too large)", what,
                     s);
  }
  *out = v;
  return MSS_OK;
}

static mss_result mss__parse_double(mss__in* in, const char* s, const char* what, double* out) {
  return mss__read_double(in, s, what, out, false);
}

/* What a file holds, checked: the scene, the lines its settings and springs
 * came from (for messages), the energy guard. */
typedef struct mss__parsed {
  mss_scene scene;
  long* spring_line;
  int32_t spring_lines;      /* rows of spring_line */
  long seen[64];             /* the line of each setting row, 0 when not given */
  long guard_line;
  bool guard_on;
  double guard_factor;
} mss__parsed;

static void mss__parsed_free(mss__parsed* s) {
  mss__scene_free(&s->scene);
  mss__free(s->spring_line);
  s->spring_line = NULL;
}

/* Marks row `id` as given on this line; a row given twice is an error. */
static mss_result mss__mark_seen(mss__in* in, mss__parsed* s, int32_t id) {
  if (s->seen[id]) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "'%s' is given twice (first on line %ld)", mss_setting_at(id)->name,
                     s->seen[id]);
  }
  s->seen[id] = in->line;
  return MSS_OK;
}

/* Sets row `id` from values, with the table's check. */
static mss_result mss__apply_setting(mss__in* in, mss__parsed* s, int32_t id, const double* v) {
  char msg[256];
  const mss_result r = mss_def_set_setting(&s->scene.def, id, v, msg, sizeof msg);
  if (r != MSS_OK) return mss__fail(in, r, "%s", msg);
  return MSS_OK;
}

/* Version 1's forms: "capacity P S", and "walls off BOX" / "walls none". */
static mss_result mss__legacy_setting(mss__in* in, mss__parsed* s, bool* done) {
  double v[4];
  long p = 0, q = 0;
  int i;
  mss_result r = MSS_OK;
  *done = true;
  if (strcmp(in->field[0], "capacity") == 0) {
    r = mss__expect_fields(in, 3, "particles springs");
    if (r == MSS_OK) r = mss__parse_long(in, in->field[1], 1, MSS_SCENE_MAX_CAPACITY, "particle capacity", &p, MSS_ERR_FILE_FORMAT);
    if (r == MSS_OK) r = mss__parse_long(in, in->field[2], 0, MSS_SCENE_MAX_CAPACITY, "spring capacity", &q, MSS_ERR_FILE_FORMAT);
    if (r == MSS_OK) r = mss__mark_seen(in, s, MSS_SETTING_ID_particle_capacity);
    if (r == MSS_OK) r = mss__mark_seen(in, s, MSS_SETTING_ID_spring_capacity);
    if (r != MSS_OK) return r;
    s->scene.def.particle_capacity = (int32_t)p;
    s->scene.def.spring_capacity = (int32_t)q;
    return MSS_OK;
  }
  if (strcmp(in->field[0], "walls") == 0 && in->nfields >= 2 &&
      (strcmp(in->field[1], "off") == 0 || strcmp(in->field[1], "none") == 0)) {
    const bool none = strcmp(in->field[1], "none") == 0;
    if (in->nfields != (none ? 2 : 6)) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "'walls' needs xmin ymin xmax ymax, 'off xmin ymin xmax ymax' or 'none'");
    }
    r = mss__mark_seen(in, s, MSS_SETTING_ID_walls);
    if (r == MSS_OK) r = mss__mark_seen(in, s, MSS_SETTING_ID_has_walls);
    for (i = 0; i < 4 && r == MSS_OK && !none; ++i) r = mss__parse_double(in, in->field[i + 2], "walls", &v[i]);
    if (r == MSS_OK && !none) r = mss__apply_setting(in, s, MSS_SETTING_ID_walls, v);
    s->scene.def.has_walls = false;
    return r;
  }
  *done = false;
  return MSS_OK;
}

/* One settings line: a row of the table, or the energy guard. */
static mss_result mss__setting_line(mss__in* in, mss__parsed* s) {
  const mss_setting_info* row;
  double v[4];
  long whole = 0;
  int32_t k;
  bool done = false;
  mss_result r = mss__legacy_setting(in, s, &done);
  if (done || r != MSS_OK) return r;
  if (strcmp(in->field[0], MSS__ENERGY_GUARD_KEY) == 0) {
    if (s->guard_line) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "'%s' is given twice (first on line %ld)", in->field[0], s->guard_line);
    }
    s->guard_line = in->line;
    r = mss__expect_fields(in, 3, "on factor");
    if (r == MSS_OK) r = mss__parse_long(in, in->field[1], 0, 1, "energy_guard on", &whole, MSS_ERR_BAD_VALUE);
    if (r == MSS_OK) r = mss__parse_double(in, in->field[2], "energy_guard factor", &s->guard_factor);
    if (r != MSS_OK) return r;
    if (!(s->guard_factor > 1.0)) {
      return mss__fail(in, MSS_ERR_BAD_VALUE, "energy_guard factor %s must be > 1", in->field[2]);
    }
    s->guard_on = whole != 0;
    return MSS_OK;
  }
  row = mss_setting_find(in->field[0]);
  if (!row) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "unknown setting '%.40s' (before the 'particles' line)", in->field[0]);
  }
  r = mss__mark_seen(in, s, row->id);
  if (r == MSS_OK) r = mss__expect_fields(in, 1 + row->count, row->names ? "a name" : row->count == 1 ? "one number" : row->count == 2 ? "two numbers" : "four numbers");
  if (r != MSS_OK) return r;
  for (k = 0; k < row->count; ++k) {
    const char* f = in->field[1 + k];
    if (row->names) {
      int32_t value = 0;
      const mss_result named = mss_setting_value_from_name(row, f, &value);
      if (named != MSS_OK) {
        char choices[256];
        return mss__fail(in, named, "unknown %s '%.40s' (%s)", row->name, f, mss__choices(row, choices, sizeof choices));
      }
      v[k] = (double)value;
    } else if (row->kind == MSS_SETTING_INT32 || row->kind == MSS_SETTING_BOOL) {
      r = mss__parse_long(in, f, LONG_MIN, LONG_MAX, row->name, &whole, MSS_ERR_FILE_FORMAT);
      if (r != MSS_OK) return r;
      v[k] = (double)whole;
    } else {
      static const char* const parts[2][4] = {{"x", "y", "", ""}, {"xmin", "ymin", "xmax", "ymax"}};
      char what[64];
      snprintf(what, sizeof what, "%s%s%s", row->name, row->count > 1 ? " " : "",
               row->count > 1 ? parts[row->count == 4][k] : "");
      r = mss__parse_double(in, f, what, &v[k]);
      if (r != MSS_OK) return r;
    }
  }
  return mss__apply_setting(in, s, row->id, v);
}

static mss_result mss__particle_line(mss__in* in, mss__parsed* s, int32_t i, long count) {
  static const char* const names[6] = {"x", "y", "vx", "vy", "mass", "radius"};
  /* version 3 added the collision group; an older file's particles are in group 0 */
  const bool grouped = in->version >= MSS__SCENE_CONTACTS_VERSION;
  const char* const usage = grouped ? "x y vx vy mass radius nailed group" : "x y vx vy mass radius nailed";
  mss_scene* sc = &s->scene;
  mss_particle_def p = mss_default_particle_def();
  double v[6];
  long nailed = 0, group = 0;
  mss_result r;
  int k;
  char what[64];
  if (strcmp(in->field[0], "p") != 0) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT,
                     "expected particle %ld of %ld ('p %s'), found '%.40s': the particles line promises more "
                     "particles than the file has",
                     (long)i, count, usage, in->field[0]);
  }
  r = mss__expect_fields(in, grouped ? 9 : 8, usage);
  for (k = 0; k < 6 && r == MSS_OK; ++k) {
    snprintf(what, sizeof what, "particle %ld: %s", (long)i, names[k]);
    r = mss__read_double(in, in->field[k + 1], what, &v[k], true);
  }
  if (r == MSS_OK) {
    snprintf(what, sizeof what, "particle %ld: nailed", (long)i);
    r = mss__parse_long(in, in->field[7], 0, 1, what, &nailed, MSS_ERR_BAD_VALUE);
  }
  if (r == MSS_OK && grouped) {
    snprintf(what, sizeof what, "particle %ld: group", (long)i);
    r = mss__parse_long(in, in->field[8], INT32_MIN, INT32_MAX, what, &group, MSS_ERR_BAD_VALUE);
  }
  if (r != MSS_OK) return r;
  p.x = v[0];
  p.y = v[1];
  p.vx = v[2];
  p.vy = v[3];
  p.mass = v[4];
  p.radius = v[5];
  p.nailed = nailed != 0;
  p.group = (int32_t)group;
  r = mss__check_particle(&sc->def, &p, (long)i);
  if (r != MSS_OK && mss__finite(v[4]) && mss__mass_ok(v[4]) && mss__finite(v[5]) && v[5] >= 0.0 &&
      (r == MSS_ERR_BAD_MASS || r == MSS_ERR_BAD_RADIUS)) {
    /* a good value the settings cannot simulate */
    return mss__fail(in, r, "particle %ld: %s %s %s", (long)i, names[r == MSS_ERR_BAD_MASS ? 4 : 5],
                     in->field[r == MSS_ERR_BAD_MASS ? 5 : 6],
                     r == MSS_ERR_BAD_MASS ? "times the gravity overflows" : "does not fit the walls (2 (r + eps) >= a side)");
  }
  if (r != MSS_OK) {
    /* the field the check refused, quoted as the file has it */
    k = r == MSS_ERR_BAD_MASS ? 4 : r == MSS_ERR_BAD_RADIUS ? 5 : 0;
    while (r == MSS_ERR_NOT_FINITE && k < 3 && mss__finite(v[k])) ++k;
    if (!mss__finite(v[k])) {
      return mss__fail(in, r, "particle %ld: %s '%s' is not a finite number (NaN, infinite or too large)", (long)i,
                       names[k], in->field[k + 1]);
    }
    return mss__fail(in, r, "particle %ld: %s %s must be %s", (long)i, names[k], in->field[k + 1],
                     k == 4 ? "> 0 with a finite inverse" : ">= 0");
  }
  if (i >= sc->particle_rows && mss__scene_reserve(sc, i + 1, sc->spring_rows, sc->obstacle_rows) != MSS_OK) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  sc->x[2 * i] = p.x;
  sc->x[2 * i + 1] = p.y;
  /* a nailed particle has no velocity, as when added through the API */
  sc->v[2 * i] = p.nailed ? 0.0 : p.vx;
  sc->v[2 * i + 1] = p.nailed ? 0.0 : p.vy;
  sc->mass[i] = p.mass;
  sc->radius[i] = p.radius;
  sc->nailed[i] = (uint8_t)p.nailed;
  sc->group[i] = p.group;
  sc->n_particles = i + 1;
  return MSS_OK;
}

static mss_result mss__spring_line(mss__in* in, mss__parsed* s, int32_t j) {
  mss_scene* sc = &s->scene;
  mss_spring_def d = mss_default_spring_def();
  long ends[2] = {0, 0};
  double rest = 0.0, k = 0.0;
  int e;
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
  for (e = 0; e < 2 && r == MSS_OK; ++e) {
    snprintf(what, sizeof what, "spring %ld: end %c", (long)j, e ? 'b' : 'a');
    r = mss__parse_long(in, in->field[e + 1], INT32_MIN, INT32_MAX, what, &ends[e], MSS_ERR_BAD_INDEX);
  }
  if (r == MSS_OK) {
    snprintf(what, sizeof what, "spring %ld: rest length", (long)j);
    r = mss__read_double(in, in->field[3], what, &d.rest_length, true);
  }
  d.derived_stiffness = strcmp(in->field[4], "derived") == 0;
  if (r == MSS_OK && !d.derived_stiffness) {
    snprintf(what, sizeof what, "spring %ld: stiffness", (long)j);
    r = mss__read_double(in, in->field[4], what, &d.stiffness, true);
  }
  if (r != MSS_OK) return r;
  d.a = (int32_t)ends[0];
  d.b = (int32_t)ends[1];
  d.rest_from_distance = false;
  r = mss__resolve_spring(sc, &d, (long)j, &rest, &k);
  switch (r) {
    case MSS_OK: break;
    case MSS_ERR_BAD_INDEX:
      return mss__fail(in, r, "spring %ld: end %ld is not a particle (there are %ld, numbered from 0)", (long)j,
                       d.a < 0 || d.a >= sc->n_particles ? ends[0] : ends[1], (long)sc->n_particles);
    case MSS_ERR_SELF_SPRING:
      return mss__fail(in, r, "spring %ld joins particle %ld to itself", (long)j, ends[0]);
    case MSS_ERR_ZERO_LENGTH:
      return mss__fail(in, r, "spring %ld: a derived stiffness K / l needs a rest length > 0 (give a stiffness instead)",
                       (long)j);
    default: {
      /* the rest length or the stiffness: quote the one that is wrong */
      const bool rest_bad = !mss__finite(d.rest_length) || d.rest_length < 0.0;
      const char* what = rest_bad || d.derived_stiffness ? "rest length" : "stiffness";
      const char* text = rest_bad || d.derived_stiffness ? in->field[3] : in->field[4];
      if (r == MSS_ERR_NOT_FINITE) {
        return mss__fail(in, r, "spring %ld: %s '%s' is not a finite number (NaN, infinite or too large)", (long)j,
                         what, text);
      }
      if (!rest_bad && d.derived_stiffness && !mss__finite(sc->def.stiffness / d.rest_length)) {
        return mss__fail(in, r, "spring %ld: rest length %s gives a derived stiffness K / l that overflows", (long)j,
                         text);
      }
      if (rest_bad || (!d.derived_stiffness && d.stiffness < 0.0)) {
        return mss__fail(in, r, "spring %ld: %s %s must be >= 0", (long)j, what, text);
      }
      {
        /* a finite k >= 0 refused: its energy in the box overflows (mss__spring_fits) */
        char k[32];
        return mss__fail(in, r, "spring %ld: stiffness %s: its energy in the box, k (D + l)^2 with D the box's "
                         "diagonal, overflows", (long)j,
                         d.derived_stiffness ? MSS__NUM(k, sc->def.stiffness / d.rest_length) : in->field[4]);
      }
    }
  }
  if (j >= sc->spring_rows && mss__scene_reserve(sc, sc->particle_rows, j + 1, sc->obstacle_rows) != MSS_OK) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  if (j >= s->spring_lines) {
    const int32_t rows = sc->spring_rows;
    long* grown = mss__realloc(s->spring_line, (size_t)rows * sizeof(long));
    if (!grown) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
    s->spring_line = grown;
    s->spring_lines = rows;
  }
  sc->ends[2 * j] = d.a;
  sc->ends[2 * j + 1] = d.b;
  sc->rest[j] = rest;
  sc->k[j] = k;
  sc->derived[j] = (uint8_t)d.derived_stiffness;
  s->spring_line[j] = in->line;
  sc->n_springs = j + 1;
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

static mss_result mss__check_duplicates(mss__in* in, const mss__parsed* s) {
  const mss_scene* b = &s->scene;
  mss__pair_ref* refs;
  int32_t g, first = -1, second = -1;
  if (b->n_springs < 2) return MSS_OK;
  refs = mss__malloc((size_t)b->n_springs * sizeof *refs);
  if (!refs) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  for (g = 0; g < b->n_springs; ++g) {
    const int32_t a = b->ends[2 * g], c = b->ends[2 * g + 1];
    refs[g].lo = a < c ? a : c;
    refs[g].hi = a < c ? c : a;
    refs[g].j = g;
  }
  qsort(refs, (size_t)b->n_springs, sizeof *refs, mss__pair_cmp);
  /* groups of equal pairs are sorted by index: the second of a group is a
   * duplicate of the first; report the one that comes first in the file */
  for (g = 1; g < b->n_springs; ++g) {
    const int starts_group = g == 1 || refs[g - 2].lo != refs[g - 1].lo || refs[g - 2].hi != refs[g - 1].hi;
    if (starts_group && refs[g].lo == refs[g - 1].lo && refs[g].hi == refs[g - 1].hi &&
        (second < 0 || refs[g].j < second)) {
      second = refs[g].j;
      first = refs[g - 1].j;
    }
  }
  mss__free(refs);
  if (second < 0) return MSS_OK;
  in->line = s->spring_line[second];
  return mss__fail(in, MSS_ERR_DUPLICATE,
                   "spring %ld joins particles %ld and %ld again (spring %ld on line %ld already does)",
                   (long)second, (long)b->ends[2 * second], (long)b->ends[2 * second + 1], (long)first,
                   s->spring_line[first]);
}

/* The count line of a section ("particles N", "springs N", "obstacles N")
 * and its limit: the capacity (row capacity_row of the settings) of the
 * world `into` for load_into, else the file's. */
static mss_result mss__count_line(mss__in* in, mss__parsed* s, const char* section, const mss_world_def* into,
                                  int32_t capacity_row, const char* capacity_words, long* count) {
  const int32_t i = capacity_row;
  const mss_setting_info* row = mss_setting_at(i);
  double cap = 0.0, limit = 0.0;
  char usage[32];
  mss_result r;
  snprintf(usage, sizeof usage, "the number of %s", section);
  r = mss__expect_fields(in, 2, usage);
  if (r == MSS_OK) r = mss__parse_long(in, in->field[1], 0, (long)row->max, section, count, MSS_ERR_FILE_FORMAT);
  if (r != MSS_OK) return r;
  mss_def_get_setting(&s->scene.def, i, &cap);
  if (into) mss_def_get_setting(into, i, &limit);
  if (into && *count > (long)limit) {
    return mss__fail(in, MSS_ERR_FULL, "%ld %s do not fit in this world, which holds at most %ld", *count, section,
                     (long)limit);
  }
  if (!into && s->seen[i] && *count > (long)cap) {
    return mss__fail(in, MSS_ERR_FULL, "%ld %s are more than the %s %ld (line %ld)", *count, section,
                     capacity_words, (long)cap, s->seen[i]);
  }
  return MSS_OK;
}

/* The first line: 'mss-scene V', V a version this library reads. */
static mss_result mss__version_line(mss__in* in) {
  long version = 0;
  int got = 0;
  mss_result r = mss__next_line(in, &got);
  if (r != MSS_OK) return r;
  if (!got) return mss__fail(in, MSS_ERR_FILE_FORMAT, "the file is empty: a scene file starts with 'mss-scene %d'", MSS_SCENE_VERSION);
  if (strcmp(in->field[0], "mss-scene") != 0 || in->nfields != 2) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "not a libmss scene file: the first line must be 'mss-scene %d'",
                     MSS_SCENE_VERSION);
  }
  r = mss__parse_long(in, in->field[1], 0, LONG_MAX, "version", &version, MSS_ERR_FILE_FORMAT);
  if (r != MSS_OK) return r;
  if (version < MSS__SCENE_OLDEST_VERSION || version > MSS_SCENE_VERSION) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "unknown scene file version %ld: this libmss reads versions %d to %d",
                     version, MSS__SCENE_OLDEST_VERSION, MSS_SCENE_VERSION);
  }
  in->version = version;
  return MSS_OK;
}

/* The settings, up to the 'particles N' line (left as the current line),
 * each checked on its line and then all together by the library's rule. */
static mss_result mss__settings_lines(mss__in* in, mss__parsed* s) {
  char msg[256];
  mss_result r;
  for (;;) {
    r = mss__need_line(in, "the settings and a 'particles N' line");
    if (r != MSS_OK) return r;
    if (strcmp(in->field[0], "particles") == 0) break;
    r = mss__setting_line(in, s);
    if (r != MSS_OK) return r;
  }
  r = mss_def_check(&s->scene.def, msg, sizeof msg);
  if (r != MSS_OK) return mss__fail(in, r, "the settings are not valid together: %s", msg);
  return MSS_OK;
}

/* The particles (from the current 'particles N' line) and the springs
 * ('springs N' and its lines); *springs gets N of the springs. */
static mss_result mss__body_lines(mss__in* in, mss__parsed* s, const mss_world_def* into, long* springs) {
  long count = 0;
  int32_t i;
  mss_result r = mss__count_line(in, s, "particles", into, MSS_SETTING_ID_particle_capacity, "particle capacity",
                                 &count);
  if (r != MSS_OK) return r;
  for (i = 0; i < (int32_t)count; ++i) {
    r = mss__need_line(in, "more particle lines");
    if (r == MSS_OK) r = mss__particle_line(in, s, i, count);
    if (r != MSS_OK) return r;
  }
  r = mss__need_line(in, "a 'springs N' line");
  if (r != MSS_OK) return r;
  if (strcmp(in->field[0], "springs") != 0) {
    if (strcmp(in->field[0], "p") == 0) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "more particle lines than the %ld the particles line announces", count);
    }
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "expected 'springs N', found '%.40s'", in->field[0]);
  }
  r = mss__count_line(in, s, "springs", into, MSS_SETTING_ID_spring_capacity, "spring capacity", springs);
  if (r != MSS_OK) return r;
  for (i = 0; i < (int32_t)*springs; ++i) {
    r = mss__need_line(in, "more spring lines");
    if (r == MSS_OK) r = mss__spring_line(in, s, i);
    if (r != MSS_OK) return r;
  }
  return MSS_OK;
}

/* The last section before the end, for the message of one line too many:
 * the key of its lines, its name and the count its line announced. */
typedef struct mss__tail {
  const char* key;
  const char* section;
  long count;
} mss__tail;

/* One obstacle line, 'o KIND numbers' (MSS_OBSTACLE_GEOMETRY numbers, or
 * a circle's three), checked as mss_world_add_obstacle checks it. */
static mss_result mss__obstacle_line(mss__in* in, mss__parsed* s, int32_t k, long count) {
  mss_scene* sc = &s->scene;
  double g[MSS_OBSTACLE_GEOMETRY] = {0.0, 0.0, 0.0, 0.0, 0.0};
  int kind, n, i;
  mss_result r = MSS_OK;
  char what[64];
  if (strcmp(in->field[0], "o") != 0) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT,
                     "expected obstacle %ld of %ld ('o segment|circle|box numbers'), found '%.40s': the obstacles "
                     "line promises more obstacles than the file has",
                     (long)k, count, in->field[0]);
  }
  if (in->nfields < 2) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "obstacle %ld: 'o' needs a kind (segment, circle, box) and its numbers",
                     (long)k);
  }
  for (kind = 0; kind < MSS_OBSTACLE_KIND_COUNT_; ++kind) {
    if (strcmp(in->field[1], mss__obstacle_kind_names[kind]) == 0) break;
  }
  if (kind == MSS_OBSTACLE_KIND_COUNT_) {
    return mss__fail(in, MSS_ERR_BAD_VALUE, "obstacle %ld: unknown kind '%.40s' (segment, circle, box)", (long)k,
                     in->field[1]);
  }
  n = in->nfields - 2;
  if (n != MSS_OBSTACLE_GEOMETRY && !(kind == MSS_OBSTACLE_CIRCLE && n == MSS__CIRCLE_NUMBERS)) {
    const int want = kind == MSS_OBSTACLE_CIRCLE ? MSS__CIRCLE_NUMBERS : MSS_OBSTACLE_GEOMETRY;
    char usage[64] = "";
    for (i = 0; i < want; ++i) {
      if (i) strcat(usage, " ");
      strcat(usage, mss__scene_obstacle_numbers[kind][i]);
    }
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "obstacle %ld: a %s needs %d numbers (%s), found %d", (long)k,
                     mss__obstacle_kind_names[kind], want, usage, n);
  }
  for (i = 0; i < n && r == MSS_OK; ++i) {
    snprintf(what, sizeof what, "obstacle %ld (a %s): %s", (long)k, mss__obstacle_kind_names[kind],
             mss__scene_obstacle_numbers[kind][i]);
    r = mss__parse_double(in, in->field[i + 2], what, &g[i]);
  }
  if (r != MSS_OK) return r;
  r = mss__check_obstacle((mss_obstacle_kind)kind, g, (long)k);
  if (r != MSS_OK) return mss__fail(in, r, "%s", mss__last_detail());
  if (k >= sc->obstacle_rows && mss__scene_reserve(sc, sc->particle_rows, sc->spring_rows, k + 1) != MSS_OK) {
    return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  }
  sc->okind[k] = (uint8_t)kind;
  memcpy(sc->ogeom + (size_t)k * MSS_OBSTACLE_GEOMETRY, g, sizeof g);
  sc->n_obstacles = k + 1;
  return MSS_OK;
}

/* The obstacles section, when the current line starts one ('obstacles N',
 * then its lines; version 3 on, and optional there); the line after it
 * becomes the current one. *tail names the last section read. */
static mss_result mss__obstacle_section(mss__in* in, mss__parsed* s, const mss_world_def* into, mss__tail* tail) {
  long count = 0;
  int32_t k;
  mss_result r;
  if (strcmp(in->field[0], "o") == 0 && in->version >= MSS__SCENE_CONTACTS_VERSION) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "an obstacle line before any 'obstacles N' line");
  }
  if (strcmp(in->field[0], "obstacles") != 0) return MSS_OK;
  if (in->version < MSS__SCENE_CONTACTS_VERSION) {
    return mss__fail(in, MSS_ERR_FILE_FORMAT,
                     "an 'obstacles' section needs a version %d file; this one is version %ld (its first line)",
                     MSS__SCENE_CONTACTS_VERSION, in->version);
  }
  r = mss__count_line(in, s, "obstacles", into, MSS_SETTING_ID_obstacle_capacity, "obstacle capacity", &count);
  for (k = 0; k < (int32_t)count && r == MSS_OK; ++k) {
    r = mss__need_line(in, "more obstacle lines");
    if (r == MSS_OK) r = mss__obstacle_line(in, s, k, count);
  }
  if (r != MSS_OK) return r;
  tail->key = "o";
  tail->section = "obstacle";
  tail->count = count;
  return mss__need_line(in, "the 'end' line");
}

/* The end, from the current line: an optional checksum line (of every byte
 * before it), 'end', and nothing after it. */
static mss_result mss__end_lines(mss__in* in, const mss__tail* tail) {
  int got = 0;
  mss_result r = MSS_OK;
  if (strcmp(in->field[0], MSS__CHECKSUM_KEY) == 0) {
    const uint64_t expected = in->line_hash;
    char* end = NULL;
    unsigned long long got_hash;
    r = mss__expect_fields(in, 2, "16 hex digits");
    if (r != MSS_OK) return r;
    errno = 0;
    got_hash = strtoull(in->field[1], &end, 16);
    if (strlen(in->field[1]) != 16 || *end || errno) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "the checksum '%.40s' is not 16 hex digits", in->field[1]);
    }
    if ((uint64_t)got_hash != expected) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT,
                       "the checksum %s does not match the file's content (%016llx): the file was changed or "
                       "damaged after it was saved",
                       in->field[1], (unsigned long long)expected);
    }
    r = mss__need_line(in, "the 'end' line");
    if (r != MSS_OK) return r;
  }
  if (strcmp(in->field[0], "end") != 0 || in->nfields != 1) {
    if (strcmp(in->field[0], tail->key) == 0) {
      return mss__fail(in, MSS_ERR_FILE_FORMAT, "more %s lines than the %ld the %ss line announces", tail->section,
                       tail->count, tail->section);
    }
    return mss__fail(in, MSS_ERR_FILE_FORMAT, "expected 'end', found '%.40s'", in->field[0]);
  }
  r = mss__next_line(in, &got);
  if (r != MSS_OK) return r;
  if (got) return mss__fail(in, MSS_ERR_FILE_FORMAT, "text after 'end': '%.40s'", in->field[0]);
  return MSS_OK;
}

/* Reads and checks a whole scene into *s: the version, the settings, the
 * particles and springs, the obstacles, the end; then the checks across
 * lines. into: the settings of an existing world it goes into, whose
 * capacities limit it; NULL: a new world, limited by the file's. */
static mss_result mss__parse(mss__in* in, mss__parsed* s, const mss_world_def* into) {
  mss__tail tail = {"s", "spring", 0};
  mss_result r;
  memset(s, 0, sizeof *s);
  s->guard_on = MSS_ENERGY_GUARD_DEFAULT_ON; /* a file without the line: the default */
  s->guard_factor = MSS_ENERGY_GUARD_DEFAULT_FACTOR;
  r = mss__scene_alloc(&s->scene, 0, 0, 0); /* default settings; rows follow the lines read */
  if (r == MSS_OK) r = mss__version_line(in);
  if (r == MSS_OK) r = mss__settings_lines(in, s);
  if (r == MSS_OK) r = mss__body_lines(in, s, into, &tail.count);
  if (r == MSS_OK) r = mss__need_line(in, "the 'end' line");
  if (r == MSS_OK) r = mss__obstacle_section(in, s, into, &tail);
  if (r == MSS_OK) r = mss__end_lines(in, &tail);
  if (r == MSS_OK) r = mss__check_duplicates(in, s);
  if (r != MSS_OK) return r;
  /* a capacity not given: the default, or more when the scene needs it */
  {
    mss_world_def* d = &s->scene.def;
    if (!s->seen[MSS_SETTING_ID_particle_capacity] && s->scene.n_particles > d->particle_capacity)
      d->particle_capacity = s->scene.n_particles;
    if (!s->seen[MSS_SETTING_ID_spring_capacity] && s->scene.n_springs > d->spring_capacity)
      d->spring_capacity = s->scene.n_springs;
    if (!s->seen[MSS_SETTING_ID_obstacle_capacity] && s->scene.n_obstacles > d->obstacle_capacity)
      d->obstacle_capacity = s->scene.n_obstacles;
  }
  return MSS_OK;
}

/* Makes a checked scene the world's, as one edit. Allocates nothing but the
 * integrator's scratch, which is asked for first. */
static mss_result mss__commit(mss_world* w, const mss__parsed* s) {
  mss_result r = mss__world_prepare_scene(w, &s->scene);
  if (r != MSS_OK) return r;
  mss__history_begin(w);
  mss__world_set_scene(w, &s->scene);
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
  in->hash = MSS__FNV_BASIS;
}

static mss_result mss__in_file(mss__in* in, const char* path, char* err, size_t err_size) {
  memset(in, 0, sizeof *in);
  in->name = path;
  in->err = err;
  in->err_size = err_size;
  in->hash = MSS__FNV_BASIS;
  errno = 0;
  in->f = fopen(path, "rb");
  if (!in->f) {
    mss__set_err(err, err_size, "cannot open %s: %s", path, strerror(errno));
    return mss__refuse(NULL, MSS_ERR_FILE_IO, NULL);
  }
  return MSS_OK;
}

static mss_result mss__load_new(mss__in* in, mss_world** out) {
  mss__parsed s;
  mss_world* w = NULL;
  mss_result r = mss__parse(in, &s, NULL);
  if (r == MSS_OK) {
    r = mss_world_create(&s.scene.def, &w);
    if (r != MSS_OK) mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
  }
  if (r == MSS_OK) {
    w->history.recording = false; /* the loaded scene is where the history starts */
    r = mss__commit(w, &s);
    w->history.recording = true;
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
  mss__parsed_free(&s);
  *out = w;
  return r;
}

static mss_result mss__load_into(mss__in* in, mss_world* w) {
  mss__parsed s;
  mss_result r = mss__parse(in, &s, &w->s.def);
  if (r == MSS_OK) {
    /* the world keeps its capacities (mss__world_set_scene keeps the
     * particles' and springs'); its obstacle arrays are of its own */
    s.scene.def.obstacle_capacity = w->s.def.obstacle_capacity;
    r = mss__commit(w, &s);
    if (r != MSS_OK) mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
  }
  if (r == MSS_ERR_NO_MEMORY && in->err && in->err_size && !in->err[0]) {
    mss__set_err(in->err, in->err_size, "%s: %s", in->name, mss_result_string(r));
  }
  mss__parsed_free(&s);
  return r;
}

static mss_result mss__load(const char* path, mss_world** out, char* err, size_t err_size) {
  mss__in in;
  mss_result r;
  if (!path || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = NULL;
  mss__set_err(err, err_size, "%s", "");
  r = mss__in_file(&in, path, err, err_size);
  if (r != MSS_OK) return r;
  r = mss__load_new(&in, out);
  fclose(in.f);
  return r;
}

static mss_result mss__load_text(const char* text, size_t len, mss_world** out, char* err, size_t err_size) {
  mss__in in;
  if (!out || (!text && len > 0)) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = NULL;
  mss__set_err(err, err_size, "%s", "");
  mss__in_text(&in, text, len, err, err_size);
  return mss__load_new(&in, out);
}

static mss_result mss__load_file_into(mss_world* w, const char* path, char* err, size_t err_size) {
  mss__in in;
  mss_result r;
  if (!w || !path) return mss__refuse(w, MSS_ERR_NULL, NULL);
  mss__set_err(err, err_size, "%s", "");
  if (w->drag_target >= 0) {
    mss__set_err(err, err_size, "cannot open %s during a drag: end the drag first", path);
    return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  }
  r = mss__in_file(&in, path, err, err_size);
  if (r != MSS_OK) return r;
  r = mss__load_into(&in, w);
  fclose(in.f);
  return r;
}

static mss_result mss__load_text_into(mss_world* w, const char* text, size_t len, char* err, size_t err_size) {
  mss__in in;
  if (!w || (!text && len > 0)) return mss__refuse(w, MSS_ERR_NULL, NULL);
  mss__set_err(err, err_size, "%s", "");
  if (w->drag_target >= 0) {
    mss__set_err(err, err_size, "cannot load a scene during a drag: end the drag first");
    return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  }
  mss__in_text(&in, text, len, err, err_size);
  return mss__load_into(&in, w);
}

mss_result mss_world_load(const char* path, mss_world** out, char* err, size_t err_size) {
  char why[MSS__FILE_ERROR_MAX] = "";
  return mss__refuse_text(NULL, mss__load(path, out, why, sizeof why), why, err, err_size);
}

mss_result mss_world_load_text(const char* text, size_t len, mss_world** out, char* err, size_t err_size) {
  char why[MSS__FILE_ERROR_MAX] = "";
  return mss__refuse_text(NULL, mss__load_text(text, len, out, why, sizeof why), why, err, err_size);
}

mss_result mss_world_load_into(mss_world* w, const char* path, char* err, size_t err_size) {
  char why[MSS__FILE_ERROR_MAX] = "";
  return mss__refuse_text(w, mss__load_file_into(w, path, why, sizeof why), why, err, err_size);
}

mss_result mss_world_load_text_into(mss_world* w, const char* text, size_t len, char* err, size_t err_size) {
  char why[MSS__FILE_ERROR_MAX] = "";
  return mss__refuse_text(w, mss__load_text_into(w, text, len, why, sizeof why), why, err, err_size);
}

/* The text as what restore_initial restores (mss_world_load_initial_text):
 * marked, the initial scene; else the creation settings, with no scene. */
static mss_result mss__load_initial(mss__in* in, mss_world* w, bool marked) {
  mss__parsed s;
  mss_result r = mss__parse(in, &s, &w->s.def);
  if (r == MSS_OK && !marked && (s.scene.n_particles > 0 || s.scene.n_springs > 0 || s.scene.n_obstacles > 0)) {
    r = mss__fail(in, MSS_ERR_BAD_VALUE,
                  "the creation settings hold no scene, and this text has %ld particles and %ld springs (and %ld "
                  "obstacles): load it as a marked initial scene",
                  (long)s.scene.n_particles, (long)s.scene.n_springs, (long)s.scene.n_obstacles);
  }
  if (r == MSS_OK) {
    s.scene.def.particle_capacity = w->s.def.particle_capacity;
    s.scene.def.spring_capacity = w->s.def.spring_capacity;
    s.scene.def.obstacle_capacity = w->s.def.obstacle_capacity;
    if (marked) {
      mss__scene_copy(&w->initial, &s.scene);
    } else {
      w->created = s.scene.def;
    }
    w->has_initial = marked;
  }
  mss__parsed_free(&s);
  return r;
}

mss_result mss_world_load_initial_text(mss_world* w, const char* text, size_t len, bool marked, char* err,
                                       size_t err_size) {
  char why[MSS__FILE_ERROR_MAX] = "";
  mss__in in;
  mss_result r;
  if (!w || (!text && len > 0)) return mss__refuse(w, MSS_ERR_NULL, NULL);
  mss__in_text(&in, text, len, why, sizeof why);
  r = mss__load_initial(&in, w, marked);
  return mss__refuse_text(w, r, why, err, err_size);
}

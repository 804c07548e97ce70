/* SPDX-License-Identifier: MIT */
/* The world's settings, driven by MSS_SETTINGS_TABLE (types.h): the
 * defaults, the range checks, equality and hash, and generic access by row. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

#define MSS__COUNT_MSS_SETTING_INT32 1
#define MSS__COUNT_MSS_SETTING_BOOL 1
#define MSS__COUNT_MSS_SETTING_DOUBLE 1
#define MSS__COUNT_MSS_SETTING_VEC2 2
#define MSS__COUNT_MSS_SETTING_BOX 4
#define MSS__COUNT_MSS_SETTING_ENUM 1

/* Every enumeration is stored as an int (read and written as one below). */
typedef char mss__enums_are_ints[(sizeof(mss_integrator) == sizeof(int) && sizeof(mss_wall_contact) == sizeof(int)) ? 1 : -1];

const mss_setting_info mss__settings[] = {
#define MSS__ROW_(name, kind, ctype, def, lo, hi, flags, unit, names, doc)                                     \
  {MSS_SETTING_ID_##name, #name, kind, MSS__COUNT_##kind, lo, hi, ((flags) & MSS_SETTING_MIN_OPEN) != 0,       \
   ((flags) & MSS_SETTING_FIXED) != 0, ((flags) & MSS_SETTING_RUNTIME) != 0, \
   ((flags) & MSS_SETTING_HASH_IF_SET) != 0, unit, doc, offsetof(mss_world_def, name), \
   names},
    MSS_SETTINGS_TABLE(MSS__ROW_)
#undef MSS__ROW_
};
#define MSS__SETTING_COUNT ((int32_t)(sizeof mss__settings / sizeof mss__settings[0]))

mss_world_def mss_default_world_def(void) {
  static const mss_world_def d = {
#define MSS__DEFAULT_(name, kind, ctype, def, lo, hi, flags, unit, names, doc) .name = def,
      MSS_SETTINGS_TABLE(MSS__DEFAULT_)
#undef MSS__DEFAULT_
  };
  return d;
}

int32_t mss_setting_count(void) { return MSS__SETTING_COUNT; }

const mss_setting_info* mss_setting_at(int32_t i) {
  return i >= 0 && i < MSS__SETTING_COUNT ? &mss__settings[i] : NULL;
}

const mss_setting_info* mss_setting_find(const char* name) {
  int32_t i;
  if (!name) return NULL;
  for (i = 0; i < MSS__SETTING_COUNT; i++) {
    if (strcmp(mss__settings[i].name, name) == 0) return &mss__settings[i];
  }
  return NULL;
}

/* The bytes a row's field takes in mss_world_def. */
static size_t mss__field_size(const mss_setting_info* s) {
  switch (s->kind) {
    case MSS_SETTING_INT32: return sizeof(int32_t);
    case MSS_SETTING_BOOL: return sizeof(bool);
    default: return s->names ? sizeof(int) : (size_t)s->count * sizeof(double);
  }
}

static void mss__get(const mss_world_def* d, const mss_setting_info* s, double* v) {
  const char* p = (const char*)d + s->offset;
  int32_t i;
  if (s->names) {
    int e;
    memcpy(&e, p, sizeof e);
    v[0] = (double)e;
    return;
  }
  switch (s->kind) {
    case MSS_SETTING_INT32: v[0] = *(const int32_t*)(const void*)p; break;
    case MSS_SETTING_BOOL: v[0] = *(const bool*)(const void*)p ? 1.0 : 0.0; break;
    default:
      for (i = 0; i < s->count; i++) v[i] = ((const double*)(const void*)p)[i];
      break;
  }
}

static void mss__put(mss_world_def* d, const mss_setting_info* s, const double* v) {
  char* p = (char*)d + s->offset;
  int32_t i;
  if (s->names) {
    const int e = (int)v[0];
    memcpy(p, &e, sizeof e);
    return;
  }
  switch (s->kind) {
    case MSS_SETTING_INT32: *(int32_t*)(void*)p = (int32_t)v[0]; break;
    case MSS_SETTING_BOOL: *(bool*)(void*)p = v[0] != 0.0; break;
    default:
      for (i = 0; i < s->count; i++) ((double*)(void*)p)[i] = v[i];
      break;
  }
}

static void mss__say(char* err, size_t size, const char* fmt, ...) {
  va_list ap;
  if (!err || size == 0) return;
  va_start(ap, fmt);
  vsnprintf(err, size, fmt, ap);
  va_end(ap);
}

void mss__format_number(char* buf, size_t size, double v) {
  int digits;
  /* the shortest form that reads back as the same double */
  for (digits = 1; digits <= 17; digits++) {
    snprintf(buf, size, "%.*g", digits, v);
    if (strtod(buf, NULL) == v) return;
  }
}

/* The row's check: what mss_world_create and the scene reader refuse. */
static mss_result mss__validate(const mss_setting_info* s, const double* v, char* err, size_t size) {
  char a[32], lo[32], hi[32];
  int32_t i;
  for (i = 0; i < s->count; i++) {
    if (!mss__finite(v[i])) {
      mss__say(err, size, "%s: %s is not a finite number", s->name, isnan(v[i]) ? "NaN" : "infinity");
      return s->kind == MSS_SETTING_BOX ? MSS_ERR_BAD_WALLS : MSS_ERR_NOT_FINITE;
    }
  }
  if (s->kind == MSS_SETTING_BOX) {
    if (!(v[0] < v[2]) || !(v[1] < v[3])) {
      char b[32], c[32], d[32];
      mss__format_number(a, sizeof a, v[0]);
      mss__format_number(b, sizeof b, v[1]);
      mss__format_number(c, sizeof c, v[2]);
      mss__format_number(d, sizeof d, v[3]);
      mss__say(err, size, "%s (%s, %s, %s, %s) need xmin < xmax and ymin < ymax", s->name, a, b, c, d);
      return MSS_ERR_BAD_WALLS;
    }
    return MSS_OK;
  }
  for (i = 0; i < s->count; i++) {
    const bool whole = s->kind == MSS_SETTING_INT32 || s->kind == MSS_SETTING_BOOL || s->names;
    const bool low = s->min_open ? !(v[i] > s->min) : !(v[i] >= s->min);
    if (low || v[i] > s->max || (whole && v[i] != floor(v[i]))) {
      const mss_result code = s->id == MSS_SETTING_ID_integrator ? MSS_ERR_BAD_INTEGRATOR : MSS_ERR_BAD_VALUE;
      mss__format_number(a, sizeof a, v[i]);
      mss__format_number(lo, sizeof lo, s->min);
      mss__format_number(hi, sizeof hi, s->max);
      if (whole && v[i] != floor(v[i])) {
        mss__say(err, size, "%s %s must be a whole number", s->name, a);
      } else if (s->max == INFINITY) {
        mss__say(err, size, "%s %s must be %s %s", s->name, a, s->min_open ? ">" : ">=", lo);
      } else {
        mss__say(err, size, "%s %s is outside [%s, %s]", s->name, a, lo, hi);
      }
      return code;
    }
  }
  return MSS_OK;
}

#define MSS__NO_SETTING "there is no setting %ld (there are %ld)"

mss_result mss_def_get_setting(const mss_world_def* def, int32_t i, double* values) {
  if (!def || !values) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (i < 0 || i >= MSS__SETTING_COUNT) {
    return mss__refuse(NULL, MSS_ERR_BAD_VALUE, MSS__NO_SETTING, (long)i, (long)MSS__SETTING_COUNT);
  }
  mss__get(def, &mss__settings[i], values);
  return MSS_OK;
}

mss_result mss_def_set_setting(mss_world_def* def, int32_t i, const double* values, char* err, size_t err_size) {
  char why[MSS_ERROR_MESSAGE_MAX];
  mss_result r;
  mss__say(err, err_size, "%s", "");
  if (!def || !values) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (i < 0 || i >= MSS__SETTING_COUNT) {
    mss__say(why, sizeof why, MSS__NO_SETTING, (long)i, (long)MSS__SETTING_COUNT);
    return mss__refuse_text(NULL, MSS_ERR_BAD_VALUE, why, err, err_size);
  }
  r = mss__validate(&mss__settings[i], values, why, sizeof why);
  if (r != MSS_OK) return mss__refuse_text(NULL, r, why, err, err_size);
  mss__put(def, &mss__settings[i], values);
  return MSS_OK;
}

mss_result mss_def_check(const mss_world_def* def, char* err, size_t err_size) {
  char why[MSS_ERROR_MESSAGE_MAX];
  int32_t i;
  mss__say(err, err_size, "%s", "");
  if (!def) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  for (i = 0; i < MSS__SETTING_COUNT; i++) {
    const mss_setting_info* s = &mss__settings[i];
    double v[4];
    mss_result r;
    /* the box a world without walls keeps is only a memory (mss__normalized) */
    if (s->kind == MSS_SETTING_BOX && !def->has_walls) continue;
    mss__get(def, s, v);
    if (s->kind == MSS_SETTING_BOOL) {
      /* a bool read from memory the caller filled byte by byte */
      unsigned char byte;
      memcpy(&byte, (const char*)def + s->offset, 1);
      if (byte > 1) {
        mss__say(why, sizeof why, "%s holds %u, not a bool", s->name, (unsigned)byte);
        return mss__refuse_text(NULL, MSS_ERR_BAD_VALUE, why, err, err_size);
      }
    }
    r = mss__validate(s, v, why, sizeof why);
    if (r != MSS_OK) return mss__refuse_text(NULL, r, why, err, err_size);
  }
  {
    /* across rows: with walls, the drag spring's energy in the box (the
     * bound every spring keeps, mss__spring_fits) */
    const mss__limits l = mss__limits_of(def);
    if (!mss__spring_fits(&l, def->drag_stiffness, 0.0)) {
      char a[32];
      mss__say(why, sizeof why, "drag_stiffness %s: its energy in the box, k D^2, overflows",
               MSS__NUM(a, def->drag_stiffness));
      return mss__refuse_text(NULL, MSS_ERR_BAD_VALUE, why, err, err_size);
    }
  }
  return MSS_OK;
}

bool mss__def_equal(const mss_world_def* a, const mss_world_def* b) {
  int32_t i;
  for (i = 0; i < MSS__SETTING_COUNT; i++) {
    const mss_setting_info* s = &mss__settings[i];
    if (memcmp((const char*)a + s->offset, (const char*)b + s->offset, mss__field_size(s)) != 0) return false;
  }
  return true;
}

void mss__def_hash(mss__fnv* h, const mss_world_def* d) {
  int32_t i, k;
  for (i = 0; i < MSS__SETTING_COUNT; i++) {
    const mss_setting_info* s = &mss__settings[i];
    double v[4];
    if (s->runtime) continue;
    mss__get(d, s, v);
    if (s->hash_if_set) {
      const mss_world_def dflt = mss_default_world_def();
      double u[4];
      int same = 1;
      mss__get(&dflt, s, u);
      for (k = 0; k < s->count; k++) same = same && v[k] == u[k];
      if (same) continue;
    }
    if (s->kind == MSS_SETTING_INT32 || s->kind == MSS_SETTING_BOOL || s->names) {
      mss__fnv_int(h, (int64_t)v[0]);
    } else {
      for (k = 0; k < s->count; k++) mss__fnv_double(h, v[k]);
    }
  }
}

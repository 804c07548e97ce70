/* SPDX-License-Identifier: MIT */
/* The scene type (world_internal.h): one allocation holding every particle
 * and spring array, and its copy, equality and hash, written once for the
 * world, the initial scene, the history and the scene reader. */
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

/* Each array starts on a cache line. */
#define MSS__ALIGN 64u

static size_t mss__align(size_t bytes) { return (bytes + (MSS__ALIGN - 1)) / MSS__ALIGN * MSS__ALIGN; }

size_t mss__scene_bytes(int32_t particle_rows, int32_t spring_rows, int32_t obstacle_rows) {
  size_t total = MSS__ALIGN; /* room to align the first array */
  const size_t p = particle_rows > 0 ? (size_t)particle_rows : 0, s = spring_rows > 0 ? (size_t)spring_rows : 0;
  const size_t o = obstacle_rows > 0 ? (size_t)obstacle_rows : 0;
  /* 64 bytes or less per row of any kind: refuse what could overflow */
  if (p > SIZE_MAX / 256 || s > SIZE_MAX / 256 || o > SIZE_MAX / 256) return 0;
#define MSS__BYTES_P_(name, type, per_row) total += mss__align(p * (per_row) * sizeof(type));
#define MSS__BYTES_S_(name, type, per_row) total += mss__align(s * (per_row) * sizeof(type));
#define MSS__BYTES_O_(name, type, per_row) total += mss__align(o * (per_row) * sizeof(type));
  MSS__PARTICLE_ARRAYS(MSS__BYTES_P_)
  MSS__SPRING_ARRAYS(MSS__BYTES_S_)
  MSS__OBSTACLE_ARRAYS(MSS__BYTES_O_)
#undef MSS__BYTES_P_
#undef MSS__BYTES_S_
#undef MSS__BYTES_O_
  return total;
}

mss_result mss__scene_alloc(mss_scene* s, int32_t particle_rows, int32_t spring_rows, int32_t obstacle_rows) {
  const size_t bytes = mss__scene_bytes(particle_rows, spring_rows, obstacle_rows);
  unsigned char* p;
  memset(s, 0, sizeof *s);
  s->def = mss_default_world_def();
  if (bytes == 0) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  s->block = mss__calloc(1, bytes);
  if (!s->block) return mss__refuse(NULL, MSS_ERR_NO_MEMORY, NULL);
  s->particle_rows = particle_rows;
  s->spring_rows = spring_rows;
  s->obstacle_rows = obstacle_rows;
  p = (unsigned char*)s->block;
  p += (MSS__ALIGN - (uintptr_t)p % MSS__ALIGN) % MSS__ALIGN;
#define MSS__CARVE_P_(name, type, per_row)                                 \
  s->name = (type*)(void*)p;                                              \
  p += mss__align((size_t)particle_rows * (per_row) * sizeof(type));
#define MSS__CARVE_S_(name, type, per_row)                                 \
  s->name = (type*)(void*)p;                                              \
  p += mss__align((size_t)spring_rows * (per_row) * sizeof(type));
#define MSS__CARVE_O_(name, type, per_row)                                 \
  s->name = (type*)(void*)p;                                              \
  p += mss__align((size_t)obstacle_rows * (per_row) * sizeof(type));
  MSS__PARTICLE_ARRAYS(MSS__CARVE_P_)
  MSS__SPRING_ARRAYS(MSS__CARVE_S_)
  MSS__OBSTACLE_ARRAYS(MSS__CARVE_O_)
#undef MSS__CARVE_P_
#undef MSS__CARVE_S_
#undef MSS__CARVE_O_
  return MSS_OK;
}

void mss__scene_free(mss_scene* s) {
  mss__free(s->block);
  memset(s, 0, sizeof *s);
}

void mss__scene_copy_prefix(mss_scene* dst, const mss_scene* src, int32_t n, int32_t m) {
  dst->n_particles = n;
  dst->n_springs = m;
  dst->n_obstacles = src->n_obstacles;
  dst->def = src->def;
  if (src->n_obstacles > 0) {
#define MSS__COPY_O_(name, type, per_row) \
  memcpy(dst->name, src->name, (size_t)src->n_obstacles * (per_row) * sizeof(type));
    MSS__OBSTACLE_ARRAYS(MSS__COPY_O_)
#undef MSS__COPY_O_
  }
  if (n > 0) {
#define MSS__COPY_P_(name, type, per_row) memcpy(dst->name, src->name, (size_t)n * (per_row) * sizeof(type));
    MSS__PARTICLE_ARRAYS(MSS__COPY_P_)
#undef MSS__COPY_P_
  }
  if (m > 0) {
#define MSS__COPY_S_(name, type, per_row) memcpy(dst->name, src->name, (size_t)m * (per_row) * sizeof(type));
    MSS__SPRING_ARRAYS(MSS__COPY_S_)
#undef MSS__COPY_S_
  }
}

void mss__scene_copy(mss_scene* dst, const mss_scene* src) {
  mss__scene_copy_prefix(dst, src, src->n_particles, src->n_springs);
}

void mss__scene_copy_rows(mss_scene* dst, int32_t to, const mss_scene* src, int32_t from, int32_t count,
                          int which) {
  if (count <= 0 || (dst == src && to == from)) return;
#define MSS__MOVE_(name, type, per_row)                                                      \
  memmove(dst->name + (size_t)to * (per_row), src->name + (size_t)from * (per_row),           \
          (size_t)count * (per_row) * sizeof(type));
  if (which == MSS__ROWS_SPRINGS) {
    MSS__SPRING_ARRAYS(MSS__MOVE_)
  } else if (which == MSS__ROWS_OBSTACLES) {
    MSS__OBSTACLE_ARRAYS(MSS__MOVE_)
  } else {
    MSS__PARTICLE_ARRAYS(MSS__MOVE_)
  }
#undef MSS__MOVE_
}

void mss__scene_move_rows(mss_scene* s, int which, int32_t to, int32_t from, int32_t count) {
  mss__scene_copy_rows(s, to, s, from, count, which);
}

bool mss__scene_rows_equal(const mss_scene* a, int32_t ia, const mss_scene* b, int32_t ib, int32_t count,
                           int which) {
  if (count <= 0) return true;
#define MSS__ROWS_CMP_(name, type, per_row)                                                  \
  if (memcmp(a->name + (size_t)ia * (per_row), b->name + (size_t)ib * (per_row),              \
             (size_t)count * (per_row) * sizeof(type)) != 0)                                  \
    return false;
  if (which == MSS__ROWS_SPRINGS) {
    MSS__SPRING_ARRAYS(MSS__ROWS_CMP_)
  } else if (which == MSS__ROWS_OBSTACLES) {
    MSS__OBSTACLE_ARRAYS(MSS__ROWS_CMP_)
  } else {
    MSS__PARTICLE_ARRAYS(MSS__ROWS_CMP_)
  }
#undef MSS__ROWS_CMP_
  return true;
}

/* Rows for `want`, at least double `have` (so a caller growing one row at a
 * time copies O(n) in all). */
static int32_t mss__grown(int32_t have, int32_t want) {
  int32_t g = have > INT32_MAX / 2 ? INT32_MAX : 2 * have;
  if (g < 64) g = 64;
  return want > g ? want : g;
}

mss_result mss__scene_reserve(mss_scene* s, int32_t particle_rows, int32_t spring_rows, int32_t obstacle_rows) {
  mss_scene grown;
  mss_result r;
  if (particle_rows <= s->particle_rows && spring_rows <= s->spring_rows && obstacle_rows <= s->obstacle_rows) {
    return MSS_OK;
  }
  particle_rows = particle_rows > s->particle_rows ? mss__grown(s->particle_rows, particle_rows) : s->particle_rows;
  spring_rows = spring_rows > s->spring_rows ? mss__grown(s->spring_rows, spring_rows) : s->spring_rows;
  obstacle_rows = obstacle_rows > s->obstacle_rows ? mss__grown(s->obstacle_rows, obstacle_rows) : s->obstacle_rows;
  r = mss__scene_alloc(&grown, particle_rows, spring_rows, obstacle_rows);
  if (r != MSS_OK) return r;
  mss__scene_copy(&grown, s);
  mss__scene_free(s);
  *s = grown;
  return MSS_OK;
}

bool mss__scene_equal(const mss_scene* a, const mss_scene* b) {
  return a->n_particles == b->n_particles && a->n_springs == b->n_springs && a->n_obstacles == b->n_obstacles &&
         mss__def_equal(&a->def, &b->def) &&
         mss__scene_rows_equal(a, 0, b, 0, a->n_particles, MSS__ROWS_PARTICLES) &&
         mss__scene_rows_equal(a, 0, b, 0, a->n_springs, MSS__ROWS_SPRINGS) &&
         mss__scene_rows_equal(a, 0, b, 0, a->n_obstacles, MSS__ROWS_OBSTACLES);
}

/* Some particle of s has a nonzero collision group. */
static bool mss__any_group(const mss_scene* s) {
  int32_t i;
  for (i = 0; i < s->n_particles; i++) {
    if (s->group[i] != 0) return true;
  }
  return false;
}

/* What came with contacts (the groups, the obstacles, their settings) is
 * hashed only where a scene uses it: a scene without it hashes as before. */
void mss__scene_hash(mss__fnv* h, const mss_scene* s) {
  const size_t n = (size_t)s->n_particles, m = (size_t)s->n_springs, o = (size_t)s->n_obstacles;
  mss__fnv_int(h, s->n_particles);
  mss__fnv_int(h, s->n_springs);
#define MSS__HASH_P_(name, type, per_row) \
  if ((const void*)s->name != (const void*)s->group) mss__fnv_bytes(h, s->name, n * (per_row) * sizeof(type));
#define MSS__HASH_S_(name, type, per_row) mss__fnv_bytes(h, s->name, m * (per_row) * sizeof(type));
#define MSS__HASH_O_(name, type, per_row) mss__fnv_bytes(h, s->name, o * (per_row) * sizeof(type));
  MSS__PARTICLE_ARRAYS(MSS__HASH_P_)
  MSS__SPRING_ARRAYS(MSS__HASH_S_)
  if (mss__any_group(s)) mss__fnv_bytes(h, s->group, n * sizeof(int32_t));
  if (o > 0) {
    mss__fnv_int(h, s->n_obstacles);
    MSS__OBSTACLE_ARRAYS(MSS__HASH_O_)
  }
#undef MSS__HASH_P_
#undef MSS__HASH_S_
#undef MSS__HASH_O_
  mss__def_hash(h, &s->def);
}

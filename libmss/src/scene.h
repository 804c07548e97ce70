/* SPDX-License-Identifier: MIT */
/* The scene type (scene.c), its settings (settings.c, names.c), the pair set of its springs (pair_set.c), the spring helpers (spring.c) and a world's change of scene (world.c). Private; not installed. */
#ifndef MSS_SCENE_H
#define MSS_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"

/* Open-addressing set of unordered particle pairs, to refuse duplicate springs
 * in O(1). Sized at creation for the spring capacity; never grows. */
typedef struct mss_pair_set {
  uint64_t* keys;   /* 0: empty, else (lo + 1) << 32 | (hi + 1) */
  size_t mask;      /* table size - 1 (a power of two) */
} mss_pair_set;

/* The scene: particles, springs and settings. One type for the world's own
 * storage, the initial scene, every history snapshot and the loader's
 * staging (scene.c writes its allocation, copy, equality, hash and free
 * once). The arrays are listed once, below, with the numbers each row holds;
 * all of them live in one allocation. */
#define MSS__PARTICLE_ARRAYS(X) \
  X(x, double, 2)      /* position, interleaved x, y */ \
  X(v, double, 2)      /* velocity */ \
  X(mass, double, 1) \
  X(radius, double, 1) \
  X(nailed, uint8_t, 1) \
  X(group, int32_t, 1) /* collision group, 0: collides with all */
#define MSS__SPRING_ARRAYS(X) \
  X(ends, int32_t, 2)  /* a, b */ \
  X(rest, double, 1)   /* rest length */ \
  X(k, double, 1)      /* stiffness */ \
  X(derived, uint8_t, 1) /* 1 when k = K / rest */
#define MSS__OBSTACLE_ARRAYS(X) \
  X(okind, uint8_t, 1) /* mss_obstacle_kind */ \
  X(ogeom, double, MSS_OBSTACLE_GEOMETRY)

typedef struct mss_scene {
  int32_t n_particles, n_springs, n_obstacles;       /* rows in use */
  int32_t particle_rows, spring_rows, obstacle_rows; /* rows allocated */
#define MSS__ARRAY_FIELD_(name, type, per_row) type* name;
  MSS__PARTICLE_ARRAYS(MSS__ARRAY_FIELD_)
  MSS__SPRING_ARRAYS(MSS__ARRAY_FIELD_)
  MSS__OBSTACLE_ARRAYS(MSS__ARRAY_FIELD_)
#undef MSS__ARRAY_FIELD_
  mss_world_def def;
  void* block;                        /* the one allocation behind the arrays */
} mss_scene;

/* FNV-1a, for the world hash. */
typedef struct mss__fnv {
  uint64_t h;
} mss__fnv;
void mss__fnv_bytes(mss__fnv* s, const void* data, size_t size);
void mss__fnv_int(mss__fnv* s, int64_t v);
void mss__fnv_double(mss__fnv* s, double v);

/* scene.c. alloc: rows for particle_rows particles, spring_rows springs and
 * obstacle_rows obstacles, zeroed, counts 0, default settings. reserve: at least that many rows,
 * keeping the content (NO_MEMORY leaves it as it was). copy: counts,
 * settings and the rows in use of src into dst, which has the rows (every
 * obstacle of src included). equal:
 * the same counts, settings and rows in use, bit for bit. bytes: the memory
 * a scene of that many rows takes, or 0 when it would not fit a size_t. */
mss_result mss__scene_alloc(mss_scene* s, int32_t particle_rows, int32_t spring_rows, int32_t obstacle_rows);
mss_result mss__scene_reserve(mss_scene* s, int32_t particle_rows, int32_t spring_rows, int32_t obstacle_rows);
void mss__scene_free(mss_scene* s);
void mss__scene_copy(mss_scene* dst, const mss_scene* src);
bool mss__scene_equal(const mss_scene* a, const mss_scene* b);
void mss__scene_hash(mss__fnv* h, const mss_scene* s);
size_t mss__scene_bytes(int32_t particle_rows, int32_t spring_rows, int32_t obstacle_rows);
/* The first n particles and m springs of src (n, m <= its counts), and all its obstacles. */
void mss__scene_copy_prefix(mss_scene* dst, const mss_scene* src, int32_t n, int32_t m);
/* Rows [from, from + count) of every particle array (springs: of every
 * spring array) moved to [to, to + count), overlapping or not: the one place
 * a removal compacts the arrays, so none can be left behind. */
enum { MSS__ROWS_PARTICLES, MSS__ROWS_SPRINGS, MSS__ROWS_OBSTACLES };
void mss__scene_move_rows(mss_scene* s, int which, int32_t to, int32_t from, int32_t count);
/* Rows [from, from + count) of one kind of src copied to [to, to + count) of
 * dst (the same scene or another, which has the rows); and compared. */
void mss__scene_copy_rows(mss_scene* dst, int32_t to, const mss_scene* src, int32_t from, int32_t count,
                          int which);
bool mss__scene_rows_equal(const mss_scene* a, int32_t ia, const mss_scene* b, int32_t ib, int32_t count,
                           int which);

/* settings.c: the table's rows, and the settings of two defs compared and
 * hashed row by row (struct padding never counts). */
extern const mss_setting_info mss__settings[];
/* names.c: the names of each enumeration of the table, indexed by value. */
extern const char* const mss__integrator_names[MSS_INTEGRATOR_COUNT_];
extern const char* const mss__wall_contact_names[MSS_WALL_CONTACT_COUNT_];
extern const char* const mss__obstacle_kind_names[MSS_OBSTACLE_KIND_COUNT_]; /* the scene file's and the messages' */
bool mss__def_equal(const mss_world_def* a, const mss_world_def* b);
/* The shortest text that reads back as v ("%.17g" at most), for messages. */
void mss__format_number(char* buf, size_t size, double v);
void mss__def_hash(mss__fnv* h, const mss_world_def* d);


/* springs */
double mss__distance(const mss_scene* s, int32_t a, int32_t b);
void mss__refresh_derived(mss_world* w);

/* pair set */
mss_result mss__pairs_init(mss_pair_set* s, int32_t capacity);
void mss__pairs_free(mss_pair_set* s);
bool mss__pairs_has(const mss_pair_set* s, int32_t a, int32_t b);
void mss__pairs_add(mss_pair_set* s, int32_t a, int32_t b);
void mss__pairs_remove(mss_pair_set* s, int32_t a, int32_t b);
/* The pairs of ends[0 .. 2 m); the table must hold m (reserve first). */
void mss__pairs_rebuild(mss_pair_set* s, const int32_t* ends, int32_t m);
/* Room for `count` pairs, before an edit changes anything: NO_MEMORY leaves it as it was. */
mss_result mss__pairs_reserve(mss_pair_set* s, int32_t count);


/* Makes `scene` the world's scene (its capacities stay the world's); the
 * inverse masses, the pair set and the guard follow. Used by the initial
 * scene, the edit history and the scene reader, each after prepare, which
 * allocates what the scene needs (the integrator's scratch, the pair table)
 * and fails with NO_MEMORY before anything changed. */
mss_result mss__world_prepare_scene(mss_world* w, const mss_scene* scene);
void mss__world_set_scene(mss_world* w, const mss_scene* scene);
/* What follows any change of the scene's particles or springs in place
 * (set_scene, a removal): the inverse masses, the pair set and the force
 * plan rebuilt, the energy guards re-armed. O(n + m); the pair table must
 * hold the springs (it does when they only became fewer). */
void mss__world_scene_changed(mss_world* w);

#endif

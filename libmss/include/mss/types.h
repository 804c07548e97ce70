/* SPDX-License-Identifier: MIT */
/* libmss types: definition structs with defaults, enums and small value types.
 * Units are SI throughout: metres, kilograms, seconds, newtons. */
#ifndef MSS_TYPES_H
#define MSS_TYPES_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How a sub-step advances the state.
 * MSS_EULER:           explicit Euler, x += h v; v += h a, both from the old state.
 * MSS_SEMI_IMPLICIT:   semi-implicit ("modified", symplectic) Euler, v += h a; x += h v.
 * MSS_VERLET:          velocity Verlet (kick-drift-kick), second order with and
 *                      without damping: the last kick's damping is evaluated at the
 *                      predicted velocity v' + (h/2) a_n. One force evaluation per
 *                      sub-step undamped or with point damping alone, two with
 *                      spring damping; each sub-step depends
 *                      on (x, v) alone, so grouping sub-steps into calls changes no
 *                      bit (docs/physics.md, 2.3).
 * MSS_IMPLICIT:        backward Euler, one Newton step with the spring Jacobian solved
 *                      by matrix-free conjugate gradients (Baraff and Witkin 1998).
 * MSS_RK4:             classical fourth-order Runge-Kutta. */
typedef enum mss_integrator {
  MSS_EULER = 0,
  MSS_SEMI_IMPLICIT = 1,
  MSS_VERLET = 2,
  MSS_IMPLICIT = 3,
  MSS_RK4 = 4,
  MSS_INTEGRATOR_COUNT_
} mss_integrator;

/* How a particle meets a wall within a sub-step (docs/physics.md, 3).
 * MSS_WALL_CLAMP: the specification's rule: after the sub-step a particle past
 *                 a wall is put back on it and its normal speed reversed and
 *                 scaled by the restitution; first order in h on a bounce.
 * MSS_WALL_EXACT: the sub-step's motion of each particle is taken at its
 *                 mean acceleration; the impact time is found inside the
 *                 sub-step, the particle flies to the wall, reflects and flies
 *                 on for the rest of it (several impacts, two walls in a
 *                 corner); exact to rounding for a lone particle under gravity
 *                 with velocity Verlet or RK4. */
typedef enum mss_wall_contact {
  MSS_WALL_CLAMP = 0,
  MSS_WALL_EXACT = 1,
  MSS_WALL_CONTACT_COUNT_
} mss_wall_contact;

/* An axis-aligned box: the four walls. */
typedef struct mss_walls {
  double xmin, ymin, xmax, ymax;
} mss_walls;

/* ---- The world's settings ------------------------------------------------
 *
 * MSS_SETTINGS_TABLE lists every setting of a world once. Each row drives the
 * field of mss_world_def, its default (mss_default_world_def), its range
 * check, equality and hash, its line in a scene file (written and read), the
 * Python keyword and property of the same name, and the viewer's state dump:
 * adding a setting is one row here plus the physics that uses it.
 *
 * X(name, kind, ctype, default, min, max, flags, unit, names, doc)
 *   kind      MSS_SETTING_INT32, _BOOL, _DOUBLE, _VEC2 (two doubles), _BOX
 *             (mss_walls) or _ENUM (an enumeration, named in files and in
 *             Python by its names; min and max are 0 and its count - 1)
 *   ctype     the field's C type
 *   default   the course's value (an initializer; VEC2 and BOX take a macro)
 *   min, max  the range of every number of the setting (finite numbers only;
 *             max INFINITY for none)
 *   flags     MSS_SETTING_PLAIN, or an | of: MSS_SETTING_FIXED, set at
 *             creation only (the capacities); MSS_SETTING_RUNTIME, how a step
 *             runs, not what it computes (the thread count): left out of the
 *             state hash, so worlds that differ only in it hash alike;
 *             MSS_SETTING_MIN_OPEN, min itself is excluded;
 *             MSS_SETTING_HASH_IF_SET, in the state hash only when off its
 *             default (the rows added with contacts: a scene that does not
 *             use them hashes as it did before they existed);
 *             MSS_SETTING_FIXED_HASH_IF_SET, both (a row with a generated
 *             setter names one flag: mss.h)
 *   names     MSS_SETTING_NO_NAMES, or for an enumeration
 *             MSS_SETTING_NAMES(table, count, alias, alias_value): the
 *             library's table of its names (indexed by value), their count,
 *             and one more name read as alias_value (NULL for none)
 * The row order is the order of the hash, of the scene file and of the dump;
 * MSS_SETTING_ID_<name> is a row's index (mss_setting_at). */
#define MSS_DEFAULT_GRAVITY {0.0, -9.8}
#define MSS_DEFAULT_WALLS {-1.0, -1.0, 1.0, 1.0}
/* The one bound on a world's particle and spring capacities (2^24 each),
 * for mss_world_create, scene files of every version and Python: indices are
 * int32 with room to spare, and a world of this capacity reserves (but does
 * not commit) at most a few GiB, so a tiny file cannot ask for tens of GiB:
 * both capacities at 2^24 reserve about 5.6 GB of address space, and a
 * scene of 2 particles in it keeps 0.3-0.5 MB resident through its load and
 * its steps, collisions on (memory is committed as it is used). */
#define MSS_MAX_CAPACITY (1 << 24)
#define MSS_THREADS_MAX 256
#define MSS_MAX_SUBSTEPS 1000000 /* the most sub-steps one call takes (mss_world_step, _step_auto, _step_frame) */
#define MSS_SETTING_PLAIN 0
#define MSS_SETTING_FIXED 1
#define MSS_SETTING_RUNTIME 2
#define MSS_SETTING_MIN_OPEN 4
#define MSS_SETTING_HASH_IF_SET 8
#define MSS_SETTING_FIXED_HASH_IF_SET (MSS_SETTING_FIXED | MSS_SETTING_HASH_IF_SET)
/* The one bound on a world's obstacle capacity. */
#define MSS_MAX_OBSTACLES (1 << 16)
#define MSS_SETTING_NO_NAMES NULL, 0, NULL, 0
#define MSS_SETTING_NAMES(table, count, alias, alias_value) table, count, alias, alias_value

#define MSS_SETTINGS_TABLE(X) \
  X(particle_capacity, MSS_SETTING_INT32, int32_t, 1024, 1, MSS_MAX_CAPACITY, MSS_SETTING_FIXED, "", \
    MSS_SETTING_NO_NAMES, "particles the world can hold, fixed for its life (state pointers never move)") \
  X(spring_capacity, MSS_SETTING_INT32, int32_t, 4096, 0, MSS_MAX_CAPACITY, MSS_SETTING_FIXED, "", \
    MSS_SETTING_NO_NAMES, "springs the world can hold, fixed for its life") \
  X(gravity, MSS_SETTING_VEC2, mss_vec2, MSS_DEFAULT_GRAVITY, -INFINITY, INFINITY, MSS_SETTING_PLAIN, "m/s^2", \
    MSS_SETTING_NO_NAMES, "gravity (gx, gy)") \
  X(has_walls, MSS_SETTING_BOOL, bool, true, 0, 1, MSS_SETTING_PLAIN, "", \
    MSS_SETTING_NO_NAMES, "whether particles are kept inside the walls") \
  X(walls, MSS_SETTING_BOX, mss_walls, MSS_DEFAULT_WALLS, -INFINITY, INFINITY, MSS_SETTING_PLAIN, "m", \
    MSS_SETTING_NO_NAMES, "the walls (xmin, ymin, xmax, ymax), xmin < xmax and ymin < ymax; kept while has_walls is off") \
  X(restitution, MSS_SETTING_DOUBLE, double, 0.75, 0.0, 1.0, MSS_SETTING_PLAIN, "", \
    MSS_SETTING_NO_NAMES, "share of the normal speed a wall contact gives back, reversed") \
  X(contact_epsilon, MSS_SETTING_DOUBLE, double, 1e-6, 0.0, INFINITY, MSS_SETTING_PLAIN, "m", \
    MSS_SETTING_NO_NAMES, "extra gap kept between a particle's radius and a wall") \
  X(friction, MSS_SETTING_DOUBLE, double, 0.0, 0.0, INFINITY, MSS_SETTING_PLAIN, "", \
    MSS_SETTING_NO_NAMES, "Coulomb friction coefficient of the walls: a contact takes mu |dv_n| from the tangent speed") \
  X(wall_contact, MSS_SETTING_ENUM, mss_wall_contact, MSS_WALL_CLAMP, 0, MSS_WALL_CONTACT_COUNT_ - 1, \
    MSS_SETTING_PLAIN, "", MSS_SETTING_NAMES(mss__wall_contact_names, MSS_WALL_CONTACT_COUNT_, NULL, 0), \
    "how a particle meets a wall within a sub-step: clamp (the specification's projection after it) or exact (at the impact time)") \
  X(integrator, MSS_SETTING_ENUM, mss_integrator, MSS_SEMI_IMPLICIT, 0, MSS_INTEGRATOR_COUNT_ - 1, \
    MSS_SETTING_PLAIN, "", \
    MSS_SETTING_NAMES(mss__integrator_names, MSS_INTEGRATOR_COUNT_, "modified_euler", MSS_SEMI_IMPLICIT), \
    "how a sub-step advances the state") \
  X(point_damping, MSS_SETTING_DOUBLE, double, 0.0, 0.0, INFINITY, MSS_SETTING_PLAIN, "N s/m", \
    MSS_SETTING_NO_NAMES, "c_p: force -c_p v on every particle") \
  X(spring_damping, MSS_SETTING_DOUBLE, double, 0.0, 0.0, INFINITY, MSS_SETTING_PLAIN, "N s/m", \
    MSS_SETTING_NO_NAMES, "c_s: damping force along each spring, c_s ((v_b - v_a) . u) u on a") \
  X(stiffness, MSS_SETTING_DOUBLE, double, 1.0, 0.0, INFINITY, MSS_SETTING_MIN_OPEN, "N", \
    MSS_SETTING_NO_NAMES, "the global K: a derived spring has k = K / rest_length") \
  X(drag_stiffness, MSS_SETTING_DOUBLE, double, 5.0, 0.0, INFINITY, MSS_SETTING_MIN_OPEN, "N/m", \
    MSS_SETTING_NO_NAMES, "k of the temporary drag spring: 5 N/m pulls a 0.01 kg particle along within about 0.1 s") \
  X(substeps, MSS_SETTING_INT32, int32_t, 1, 1, MSS_MAX_SUBSTEPS, MSS_SETTING_PLAIN, "", \
    MSS_SETTING_NO_NAMES, "sub-steps per frame of mss_world_step_frame (the viewer's N, Python's step(dt))") \
  X(auto_substeps, MSS_SETTING_BOOL, bool, false, 0, 1, MSS_SETTING_PLAIN, "", \
    MSS_SETTING_NO_NAMES, "mss_world_step_frame picks the count itself (mss_world_step_auto at its default safety and cap)") \
  X(threads, MSS_SETTING_INT32, int32_t, 1, 0, MSS_THREADS_MAX, MSS_SETTING_RUNTIME, "", \
    MSS_SETTING_NO_NAMES, "threads a step uses (0: one per core); every count gives the same bits, and a world of fewer than MSS_PARALLEL_MIN_SPRINGS springs steps on one") \
  X(flush_subnormals, MSS_SETTING_BOOL, bool, true, 0, 1, MSS_SETTING_PLAIN, "", \
    MSS_SETTING_NO_NAMES, "a step reads and makes numbers below 2.2e-308 in magnitude as 0 (x86's FTZ and DAZ; other CPUs keep their modes); off: IEEE subnormals") \
  X(collisions, MSS_SETTING_BOOL, bool, false, 0, 1, MSS_SETTING_HASH_IF_SET, "", \
    MSS_SETTING_NO_NAMES, "particles collide with each other (radius = contact radius), except pairs joined by a spring and pairs of one nonzero group") \
  X(contact_passes, MSS_SETTING_INT32, int32_t, 4, 1, 1000, MSS_SETTING_HASH_IF_SET, "", \
    MSS_SETTING_NO_NAMES, "passes of the particle-particle contact solve per sub-step (more: stiffer piles, less overlap)") \
  X(obstacle_capacity, MSS_SETTING_INT32, int32_t, 256, 0, MSS_MAX_OBSTACLES, MSS_SETTING_FIXED_HASH_IF_SET, "", \
    MSS_SETTING_NO_NAMES, "static obstacles (segments, circles, boxes) the world can hold, fixed for its life")

/* Each row's index: MSS_SETTING_ID_particle_capacity, ... */
typedef enum mss_setting_id {
#define MSS_SETTING_ID_(name, kind, ctype, def, lo, hi, flags, unit, names, doc) MSS_SETTING_ID_##name,
  MSS_SETTINGS_TABLE(MSS_SETTING_ID_)
#undef MSS_SETTING_ID_
  MSS_SETTING_ID_COUNT_
} mss_setting_id;

typedef enum mss_setting_kind {
  MSS_SETTING_INT32 = 0,
  MSS_SETTING_BOOL = 1,
  MSS_SETTING_DOUBLE = 2,
  MSS_SETTING_VEC2 = 3,
  MSS_SETTING_BOX = 4,
  MSS_SETTING_ENUM = 5
} mss_setting_kind;

/* Two doubles: a vector, m or m/s^2. */
typedef double mss_vec2[2];

/* ---- Embedding: a game's job system (docs/c.md, "Embedding in a game engine")
 *
 * A run of the library's parallel work is cut into `parts` parts, numbered
 * from 0; each part writes only its own memory, so the parts may run in any
 * order, on any threads, one after the other or at once, and give the same
 * bits. The game's job system gets a run as one mss_task_fn to call over
 * [0, parts) (as a parallel-for, in as many ranges as it likes):
 *
 * mss_task_fn:         runs parts [start, end) of the run, 0 <= start <=
 *                      end <= parts; it sets the step's floating-point
 *                      modes on its thread and puts the thread's own back
 *                      before it returns. Never NULL.
 * mss_enqueue_task_fn: the game's: see that task(start, end, task_context)
 *                      is called for ranges that cover [0, parts) exactly
 *                      once, and return a handle for finish_task; or run them
 *                      all before returning and return NULL (then finish_task
 *                      is not called). user_context is the world def's (or
 *                      rollout def's) user_task_context.
 * mss_finish_task_fn:  the game's: return when every range of the run whose
 *                      handle this is has returned (and what they wrote is
 *                      visible to the caller, as any job system's wait
 *                      gives); it may run ranges itself meanwhile.
 * The library enqueues one run at a time per world (or rollout) and finishes
 * it before the next; it calls both on the thread that called the step. */
typedef void (*mss_task_fn)(int32_t start, int32_t end, void* task_context);
typedef void* (*mss_enqueue_task_fn)(mss_task_fn task, int32_t parts, void* task_context, void* user_context);
typedef void (*mss_finish_task_fn)(void* user_task, void* user_context);

/* Everything a world is created from: one field per row of
 * MSS_SETTINGS_TABLE, with the type of its kind, then the embedding fields,
 * which are not settings (no row, no scene-file line, no hash, no Python
 * keyword). Get one from mss_default_world_def() and change the fields you
 * need; zero is a real value for every coefficient. */
typedef struct mss_world_def {
#define MSS_SETTING_FIELD_(name, kind, ctype, def, lo, hi, flags, unit, names, doc) ctype name;
  MSS_SETTINGS_TABLE(MSS_SETTING_FIELD_)
#undef MSS_SETTING_FIELD_
  /* The embedding fields, read by mss_world_create only (mss_world_set_def
   * ignores them; mss_world_get_def gives the world's); default NULL.
   * enqueue_task, finish_task: the game's job system runs the world's
   * parallel work, cut into `threads` parts (0: one per core), instead of the
   * library's own threads; both or neither (MSS_ERR_NULL). NULL: the
   * library's own threads, as the setting threads says. The same bits
   * either way. user_task_context: passed to both. A copy of the world
   * (mss_world_copy, mss_world_copy_scene) uses the same three; a loaded
   * world (mss_world_load) has none; mss_world_load_into keeps the world's.
   * user_data: the game's own pointer, never read by the library
   * (mss_world_user_data); a copy and a loaded world start with NULL,
   * mss_world_load_into keeps it. */
  mss_enqueue_task_fn enqueue_task;
  mss_finish_task_fn finish_task;
  void* user_task_context;
  void* user_data;
} mss_world_def;

/* What the table says about one setting, for code that handles every
 * setting alike (the bindings, the viewer's dump, the scene file). */
typedef struct mss_setting_info {
  int32_t id;             /* its index, MSS_SETTING_ID_<name> */
  const char* name;       /* the field, the scene-file keyword and the Python name */
  mss_setting_kind kind;
  int32_t count;          /* numbers it holds: 1, 2 (VEC2) or 4 (BOX) */
  double min, max;        /* range of each number; max INFINITY for none */
  bool min_open;          /* min itself is excluded */
  bool fixed;             /* set at creation only */
  bool runtime;           /* not in the state hash (MSS_SETTING_RUNTIME) */
  bool hash_if_set;       /* in the state hash only off its default (MSS_SETTING_HASH_IF_SET) */
  const char* unit;       /* "" for none */
  const char* doc;        /* one line */
  size_t offset;          /* offsetof(mss_world_def, name) */
  const char* const* names; /* an enumeration's names, indexed by its value; NULL for other kinds */
  int32_t name_count;     /* how many (0 for other kinds) */
  const char* alias;      /* one more name of an enumeration's value alias_value, or NULL */
  int32_t alias_value;
} mss_setting_info;

/* One particle. Get one from mss_default_particle_def(). */
typedef struct mss_particle_def {
  double x, y;     /* position, m */
  double vx, vy;   /* velocity, m/s */
  double mass;     /* kg, > 0. Default 0.01. */
  double radius;   /* m, >= 0: its contact radius with the walls, obstacles and (collisions on) other particles. Default 0.02. */
  bool nailed;     /* the particle never moves. Default false. */
  int32_t group;   /* collision group: two particles of one nonzero group never collide; 0 (default) collides with all */
} mss_particle_def;

/* A static obstacle's shape (docs/physics.md, 3.2). Its geometry is five
 * numbers, m (the angle in radians, counter-clockwise):
 * MSS_OBSTACLE_SEGMENT: x0, y0, x1, y1, radius: a capsule around the segment
 *                       (radius 0: a thin line; a zero-length segment needs a
 *                       radius > 0, and is a disc);
 * MSS_OBSTACLE_CIRCLE:  x, y, radius (> 0), 0, 0 (the last two unused: kept as given);
 * MSS_OBSTACLE_BOX:     cx, cy, half_width (> 0), half_height (> 0), angle. */
typedef enum mss_obstacle_kind {
  MSS_OBSTACLE_SEGMENT = 0,
  MSS_OBSTACLE_CIRCLE = 1,
  MSS_OBSTACLE_BOX = 2,
  MSS_OBSTACLE_KIND_COUNT_
} mss_obstacle_kind;
#define MSS_OBSTACLE_GEOMETRY 5 /* numbers of an obstacle's geometry */

/* One spring. Get one from mss_default_spring_def(). */
typedef struct mss_spring_def {
  int32_t a, b;              /* the two particle indices, different */
  bool rest_from_distance;   /* true (default): rest length = current distance of a and b */
  double rest_length;        /* m, >= 0; used when rest_from_distance is false */
  bool derived_stiffness;    /* true (default): k = K / rest_length, recomputed when K changes */
  double stiffness;          /* N/m, >= 0; used when derived_stiffness is false */
} mss_spring_def;

/* Energies of the current state, J. Gravity potential is -m g.x summed over
 * free particles; spring potential 1/2 k (L - l)^2 summed over springs. */
typedef struct mss_energy {
  double kinetic, gravity, spring, total;
} mss_energy;

#ifdef __cplusplus
}
#endif

#endif /* MSS_TYPES_H */

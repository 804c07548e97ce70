/* Private layout of a world, shared by the libmss sources. Not installed. */
#ifndef MSS_WORLD_INTERNAL_H
#define MSS_WORLD_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include "fp_modes.h"
#include "mss/mss.h"
#include "pool.h"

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
  X(nailed, uint8_t, 1)
#define MSS__SPRING_ARRAYS(X) \
  X(ends, int32_t, 2)  /* a, b */ \
  X(rest, double, 1)   /* rest length */ \
  X(k, double, 1)      /* stiffness */ \
  X(derived, uint8_t, 1) /* 1 when k = K / rest */

typedef struct mss_scene {
  int32_t n_particles, n_springs;     /* rows in use */
  int32_t particle_rows, spring_rows; /* rows allocated */
#define MSS__ARRAY_FIELD_(name, type, per_row) type* name;
  MSS__PARTICLE_ARRAYS(MSS__ARRAY_FIELD_)
  MSS__SPRING_ARRAYS(MSS__ARRAY_FIELD_)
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

/* scene.c. alloc: rows for particle_rows particles and spring_rows springs,
 * zeroed, counts 0, default settings. reserve: at least that many rows,
 * keeping the content (NO_MEMORY leaves it as it was). copy: counts,
 * settings and the rows in use of src into dst, which has the rows. equal:
 * the same counts, settings and rows in use, bit for bit. bytes: the memory
 * a scene of that many rows takes, or 0 when it would not fit a size_t. */
mss_result mss__scene_alloc(mss_scene* s, int32_t particle_rows, int32_t spring_rows);
mss_result mss__scene_reserve(mss_scene* s, int32_t particle_rows, int32_t spring_rows);
void mss__scene_free(mss_scene* s);
void mss__scene_copy(mss_scene* dst, const mss_scene* src);
bool mss__scene_equal(const mss_scene* a, const mss_scene* b);
void mss__scene_hash(mss__fnv* h, const mss_scene* s);
size_t mss__scene_bytes(int32_t particle_rows, int32_t spring_rows);
/* The first n particles and m springs of src (n, m <= its counts). */
void mss__scene_copy_prefix(mss_scene* dst, const mss_scene* src, int32_t n, int32_t m);
/* Rows [from, from + count) of every particle array (springs: of every
 * spring array) moved to [to, to + count), overlapping or not: the one place
 * a removal compacts the arrays, so none can be left behind. */
void mss__scene_move_rows(mss_scene* s, bool springs, int32_t to, int32_t from, int32_t count);

/* settings.c: the table's rows, and the settings of two defs compared and
 * hashed row by row (struct padding never counts). */
extern const mss_setting_info mss__settings[];
/* names.c: the names of each enumeration of the table, indexed by value. */
extern const char* const mss__integrator_names[MSS_INTEGRATOR_COUNT_];
extern const char* const mss__wall_contact_names[MSS_WALL_CONTACT_COUNT_];
bool mss__def_equal(const mss_world_def* a, const mss_world_def* b);
/* The shortest text that reads back as v ("%.17g" at most), for messages. */
void mss__format_number(char* buf, size_t size, double v);
void mss__def_hash(mss__fnv* h, const mss_world_def* d);

/* The edit history (history.c): whole-scene snapshots in two bounded stacks. */
typedef struct mss__snap mss__snap;
typedef struct mss_history {
  mss__snap** undo;      /* oldest first; max_levels slots, allocated at the first record */
  mss__snap** redo;      /* the next redo last */
  int32_t undo_n, redo_n;
  int32_t max_levels;    /* 0: off */
  size_t max_bytes;
  size_t bytes;          /* snapshots plus the two index arrays */
  bool recording;        /* false: edits are not recorded, the stacks are kept */
  int depth;             /* nesting of mss__history_begin (batches call other edits) */
  mss__snap* pending;    /* the scene before the outermost edit in progress */
  bool pending_skipped;  /* an edit is in progress but too large to snapshot */
  uint64_t pending_hash; /* the world's hash when a skipped edit began */
} mss_history;

/* The plan of the force passes (plan.c): the springs cut into parts (one
 * per thread) and blocks, the interior particles each block completes, and,
 * with several parts, where each spring's force goes. */
#define MSS__BLOCK 256
#define MSS__RUN 16    /* the shortest run written as contiguous rows (shorter ones cost more than they save) */
typedef struct mss__plan {
  bool valid;
  bool values_valid;            /* k and rest below are the world's (an edit clears it) */
  int32_t n, m, parts;          /* what it was built for */
  int32_t chunk;                /* particles whose springs are ordered together (plan.c) */
  int32_t part_j[MSS_THREADS_MAX + 1]; /* part r: plan springs [part_j[r], part_j[r + 1]) */
  /* the plan's order of the springs: perm[j] is the world's index of plan
   * spring j; its ends (lower first), stiffness and rest length */
  int32_t* perm;
  int32_t* ends;
  double* k;
  double* rest;
  /* block g's segments are [block_seg[g], block_seg[g + 1]); segment s
   * covers springs [seg_j[s], seg_j[s + 1]), a run when seg_run[s]: 2
   * when every spring of the run has the same stiffness and rest length
   * (bit for bit, set by mss__plan_refresh), which the run's loop then
   * holds in registers instead of reading them spring by spring, else 1 */
  int32_t* block_seg;
  int32_t* seg_j;
  uint8_t* seg_run;
  /* part r's blocks are [part_block[r], part_block[r + 1]); block g covers
   * springs [block_j[g], block_j[g + 1]) and then completes the particle
   * intervals [block_iv[g], block_iv[g + 1]), each [iv[2 k], iv[2 k + 1]) */
  int32_t part_block[MSS_THREADS_MAX + 1];
  int32_t* block_j;
  int32_t* block_iv;
  /* one part: block g of a sub-step may run once the sub-step before has
   * run its blocks [0, block_need[g]) (every end of its springs integrated;
   * step.c's waves) */
  int32_t* block_need;
  int32_t* iv;
  int32_t* first;               /* each particle's first and last spring (-1: none) */
  int32_t* last;
  int32_t* scratch;             /* 2 (particle_rows + 1) */
  /* several parts: the row each spring end's force goes to (the particle,
   * or a slot, row n + s), the slots of part r [part_slot[r],
   * part_slot[r + 1]), and the boundary particles, k-th with its slots
   * slots[slot_off[k] .. slot_off[k + 1]) in spring order */
  int32_t part_slot[MSS_THREADS_MAX + 1];
  int32_t n_slots, n_boundary;
  int32_t* targets;
  int32_t* slots;
  int32_t* slot_off;
  int32_t* boundary;
} mss__plan;

struct mss_world {
  mss_scene s;             /* particles, springs and the current settings; one
                              row more than asked of each, for the drag anchor */
  mss_world_def created;   /* settings at creation, for restore_initial() with no initial scene */
  double* inv_mass;        /* particle_rows; 0 for nailed: refreshed by the state check of every step */
  mss_pair_set pairs;

  /* scratch, all 2 particle_rows: forces, the state before a step, and extra
   * buffers for the higher integrators (allocated when one is first selected) */
  double* f;
  double* x0;
  double* v0;
  double* scratch;       /* 8 * 2 particle_rows + 4 spring_rows doubles, or NULL */
  double* wall_xs;       /* the sub-step's start, for the exact wall contact (walls.c) */
  double* wall_vs;

  /* the plan of the force passes (plan.c) */
  mss__plan plan;
  size_t f_rows;         /* rows of f: particle_rows, more when a plan of several parts needs slots */

  /* the implicit solves of the last step (implicit.c) */
  mss_solver_info solver;

  /* threads (parallel.c): the pool, made at the first step that uses it */
  mss__pool* pool;
  int32_t step_threads;  /* parts of the current step's passes: 1, or the pool's */

  /* drag */
  int32_t drag_target;   /* -1: none */
  int32_t drag_anchor;
  int32_t drag_spring;

  /* backup (positions and velocities only) */
  int32_t backup_n;      /* -1: none */
  double* bx;
  double* bv;

  /* initial scene */
  bool has_initial;
  mss_scene initial;

  /* energy guard */
  bool guard_on;
  double guard_factor;
  bool walls_touched;  /* the last step ran the wall rule: the next goes sub-step by sub-step (step.c) */
  bool guard_armed;    /* false: the next step takes a new reference */
  double guard_ref;    /* available energy at the reference */
  double guard_floor;  /* lowest gravity potential of the reference */
  bool auto_armed;     /* the automatic step's own reference (step.c), re-taken after edits too */
  double auto_ref;
  mss_auto_info auto_last; /* the last automatic step (mss_world_auto_info) */

  /* edit history (history.c) */
  mss_history history;

  /* mss_world_set_interrupt: asked every interrupt_every sub-steps */
  mss_interrupt_fn interrupt_fn;
  void* interrupt_user;
  int32_t interrupt_every;
  /* the floating-point modes of the caller of the step under way and the
   * step's own (fp_modes.c), and how many step calls are under way (the
   * automatic step calls step) */
  unsigned fp_caller;
  unsigned fp_step;
  int32_t fp_depth;

  /* the message of the last call on this world that failed (errors.c) */
  char last_error[MSS_ERROR_MESSAGE_MAX];
};

/* A step's floating-point modes (fp_modes.h) around a step call, the
 * caller's kept for the interrupt callback. */
static inline unsigned mss__step_modes_enter(mss_world* w) {
  const unsigned caller = mss__fp_modes_set(w->s.def.flush_subnormals);
  if (w->fp_depth++ == 0) w->fp_caller = caller;
  w->fp_step = mss__fp_modes_get();
  return caller;
}
static inline void mss__step_modes_leave(mss_world* w, unsigned caller) {
  w->fp_depth--;
  mss__fp_modes_restore(caller);
}

/* The sub-step loops of step.c: true when the interrupt callback, asked
 * before sub-step s whenever s is a positive multiple of interrupt_every,
 * says stop. The callback is the caller's code: it runs under the caller's
 * floating-point modes. */
static inline bool mss__interrupted(const mss_world* w, int32_t s) {
  bool stop;
  if (!w->interrupt_fn || s <= 0 || s % w->interrupt_every != 0) return false;
  mss__fp_modes_restore(w->fp_caller);
  stop = w->interrupt_fn(w->interrupt_user) != 0;
  mss__fp_modes_restore(w->fp_step);
  return stop;
}

/* Any edit changes the energy the sources can give: the guard re-arms. */
void mss__guard_reset(mss_world* w);

/* The particle loops in clones for AVX-512 and AVX2 as well as plain
 * x86-64, the one this CPU runs chosen when the library loads (GCC on
 * Linux; clang 14 drops the clones of functions other files call). The
 * compiler vectorises them wider; no clone fuses multiplies and adds or
 * reorders a sum (ISO C mode: no contraction, no fast math), so every clone
 * computes the same bits. */
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(MSS_NO_SIMD) && !defined(__SANITIZE_THREAD__)
/* (not under ThreadSanitizer: it instruments the clones' resolver, which runs before its runtime) */
#define MSS__CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define MSS__CLONES
#endif

/* errors.c: every refusal. mss__refuse words it once, "<mss_result_string
 * (code)> (<fmt ...>)" (fmt NULL: the sentence alone), into the thread's
 * message and, when w is not NULL, the world's; it returns code. Calls that
 * only read a world pass NULL (they may run on several threads at once).
 * mss__refused copies the thread's message, written by a check that has no
 * world, into w's, for a failed code (OK passes through). mss__num: v as the
 * shortest text that reads back, in buf. */
#if defined(__GNUC__) || defined(__clang__)
#define MSS__PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define MSS__PRINTF(f, a)
#endif
mss_result mss__refuse(mss_world* w, mss_result code, const char* fmt, ...) MSS__PRINTF(3, 4);
mss_result mss__refused(mss_world* w, mss_result code);
/* "particle 7: the world has 5, numbered from 0" (what: "particle", "spring"). */
mss_result mss__refuse_index(mss_world* w, const char* what, long long i, long long count);
const char* mss__num(char* buf, size_t size, double v);
/* FULL: "<count> <what> would not fit: the capacity is <capacity>". */
mss_result mss__refuse_full(mss_world* w, const char* what, long long count, long long capacity);
/* The detail (the part in parentheses) of the thread's last refusal. */
const char* mss__last_detail(void);
/* A step's refusal: BAD_STEP names dt and substeps and the bound,
 * UNSTABLE and NOT_CONVERGED the step (and the solve). */
mss_result mss__refuse_step(mss_world* w, mss_result code, double dt, long substeps);
/* INTERRUPTED after `done` of `substeps` sub-steps of a step of dt. */
mss_result mss__refuse_interrupted(mss_world* w, double dt, long done, long substeps);
/* mss_world_step_auto's: SUBSTEP_CAP names dt, the sub-step it needs
 * (hmax) and the cap; any other code its arguments. */
mss_result mss__refuse_auto(mss_world* w, mss_result code, double dt, double safety, long max_substeps, double hmax);
/* BAD_STATE: the first particle of w whose values (written through a state
 * array) are invalid, named as mss__check_particle names them; into
 * target's message (NULL: the thread's only). */
mss_result mss__refuse_bad_state(const mss_world* w, mss_world* target);
/* A refusal whose detail `why` a function wrote itself (the files, the
 * settings): why into err (may be NULL, err_size bytes) and the messages.
 * MSS_OK passes through, err untouched. MSS__FILE_ERROR_MAX: the bytes of
 * a file function's own text (paths can be long; the messages keep the
 * first MSS_ERROR_MESSAGE_MAX). */
mss_result mss__refuse_text(mss_world* w, mss_result code, const char* why, char* err, size_t err_size);
#define MSS__FILE_ERROR_MAX 8192
/* BAD_VALUE for a batch of n < 0 items. */
mss_result mss__refuse_batch(mss_world* w, const char* what, long long n);
/* A spring (the drag's: spring -1) whose energy in the box overflows (mss__spring_fits). */
mss_result mss__refuse_spring_energy(mss_world* w, long spring, double k);
/* The names of an enumerated row, ", "-separated, into buf: for a refusal's message. */
const char* mss__choices(const mss_setting_info* row, char* buf, size_t size);
#define MSS__NUM(buf, v) mss__num(buf, sizeof buf, v)

/* validation helpers */
bool mss__finite(double v);
/* min and max without libm's NaN rules, so they inline (and vectorise) */
static inline double mss__dmin(double a, double b) { return b < a ? b : a; }
static inline double mss__dmax(double a, double b) { return b > a ? b : a; }
static inline int32_t mss__imin(int32_t a, int32_t b) { return b < a ? b : a; }
static inline int32_t mss__imax(int32_t a, int32_t b) { return b > a ? b : a; }

/* A usable mass: finite, > 0, and with a finite inverse (no subnormals). */
bool mss__mass_ok(double m);
mss_result mss__check_walls(const mss_walls* walls);

/* What a world of settings d can simulate, beyond each value's own range:
 * the one rule of add_particle(s), add_spring(s), set_spring, set_def, the
 * scene reader and the step's state check (docs/physics.md, 1.8).
 *  - a particle's weight m g is finite (each of m |g_x|, m |g_y|);
 *  - with walls, a particle's contact lines leave room: 2 (r + eps) is less
 *    than the box's width and its height;
 *  - with walls, a spring's energy is bounded: k (D + l)^2 is finite, D the
 *    box's diagonal (1/2 k (L - l)^2 <= 1/2 k (D + l)^2 for L <= D).
 * Then, with walls, the energy is finite while the velocities are; the
 * step reports a state whose kinetic or gravity energy overflows as UNSTABLE. */
typedef struct mss__limits {
  double gmax;  /* max(|g_x|, |g_y|) */
  double room;  /* the box's smaller side less 2 eps; INFINITY without walls */
  double diag;  /* the box's diagonal; INFINITY without walls (no spring bound) */
} mss__limits;

static inline mss__limits mss__limits_of(const mss_world_def* d) {
  mss__limits l;
  const double gx = d->gravity[0] < 0.0 ? -d->gravity[0] : d->gravity[0];
  const double gy = d->gravity[1] < 0.0 ? -d->gravity[1] : d->gravity[1];
  const double wx = d->walls.xmax - d->walls.xmin, wy = d->walls.ymax - d->walls.ymin;
  l.gmax = gx > gy ? gx : gy;
  l.room = d->has_walls ? (wx < wy ? wx : wy) - 2.0 * d->contact_epsilon : INFINITY;
  l.diag = d->has_walls ? sqrt(wx * wx + wy * wy) : INFINITY;
  return l;
}
/* DBL_MAX, spelled so that this header needs no float.h */
#define MSS__DBL_MAX 1.7976931348623157e308
static inline bool mss__weight_ok(const mss__limits* l, double m) { return m * l->gmax <= MSS__DBL_MAX; }
static inline bool mss__radius_fits(const mss__limits* l, double r) { return 2.0 * r < l->room; }
static inline bool mss__spring_fits(const mss__limits* l, double k, double rest) {
  return l->diag == INFINITY || k * ((l->diag + rest) * (l->diag + rest)) <= MSS__DBL_MAX;
}
/* The particle's values, as add_particle checks them in a world of settings
 * d: NOT_FINITE, BAD_MASS (also a weight that overflows), BAD_RADIUS (also
 * one that does not fit the walls); the thread's message names the particle
 * `index` and the value refused. */
mss_result mss__check_particle(const mss_world_def* d, const mss_particle_def* p, long index);
/* A spring definition against a scene (its particle count, positions and
 * K): its rest length and stiffness, or why it is invalid; duplicates are
 * not looked at. Used by add_spring, set_spring and the scene reader. */
mss_result mss__resolve_spring(const mss_scene* s, const mss_spring_def* d, long index, double* rest, double* k);
bool mss__index_ok(const mss_world* w, int32_t i);
bool mss__spring_index_ok(const mss_world* w, int32_t j);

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

/* forces: f = gravity + point damping + springs (+ spring damping), for
 * state (x, v), on the step's threads by the plan (parallel.c); f is w->f,
 * which has the rows of the plan's slots. */
void mss__forces(mss_world* w, const double* x, const double* v, double* f);
/* The one-thread force: external forces, then every spring scattered in order. */
void mss__forces_one_thread(const mss_world* w, const double* x, const double* v, double* f);
/* The external forces alone of particles [i0, i1): m g - c_p v. */
void mss__external_forces(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1);

/* parallel.c: the threads of a step. prepare sets w->step_threads for this
 * step (making the pool the first time) and the plan for them; run runs
 * task on them; range is part `part` of `parts` of [0, count). */
void mss__threads_prepare(mss_world* w);
/* The external forces of every particle into f, on the step's threads. */
void mss__external_forces_threads(mss_world* w, const double* v, double* f);
void mss__threads_run(mss_world* w, mss__task task, void* context);
void mss__part_range(int32_t count, int32_t part, int32_t parts, int32_t* lo, int32_t* hi);
void mss__threads_free(mss_world* w);
/* plan.c. The springs changed (added, removed, replaced): the plan is
 * rebuilt before the next step. update builds it for `parts` parts if
 * needed and returns the parts it has (1 when a plan of several cannot get
 * its memory, or with fewer springs than parts). alloc and free: its arrays
 * sized by the world's rows, at creation. */
void mss__plan_changed(mss_world* w);
int32_t mss__plan_update(mss_world* w, int32_t parts);
bool mss__plan_alloc(mss_world* w);
void mss__plan_free(mss_world* w);
/* The plan's stiffnesses and rest lengths of plan springs [j0, j1) copied
 * from the world's arrays; update does it for all after any edit
 * (mss__guard_reset, which every edit calls, marks them stale). */
void mss__plan_refresh(mss_world* w, int32_t j0, int32_t j1);
/* The widest loops the CPU runs are used (AVX-512, else AVX2, else SSE2);
 * tests cap them with level 2 (AVX2) or 1 (SSE2) and restore the CPU's
 * choice with 0. */
void mss__set_simd_level(int level);
/* true where the AVX-512 loops run (the CPU has them, no test cap below 3) */
bool mss__simd_wide(void);
bool mss__simd_avx2(void); /* AVX2 at least (and not capped below) */
/* The forces of plan springs [j0, j1) added into f, in the plan's order: at
 * both ends (targets NULL), or at the rows targets gives (the plan's). */
void mss__spring_scatter(const mss_world* w, const double* x, const double* v, double* f, const int32_t* targets,
                         int32_t j0, int32_t j1);
/* Plan segments [s0, s1): the runs on the runs' loop where the CPU has it,
 * the other springs by mss__spring_scatter (with targets). */
void mss__spring_segments(const mss_world* w, const double* x, const double* v, double* f, const int32_t* targets,
                          int32_t s0, int32_t s1);
/* Part `part` of the plan's force pass: its slots set to -0, its springs
 * scattered into f (external forces already there); then, when every part
 * is done, boundary particle k adds its slots (mss__forces_boundary). */
void mss__forces_part(const mss_world* w, const double* x, const double* v, double* f, int32_t part);
void mss__slots_clear(const mss_world* w, double* f, int32_t part);
void mss__forces_boundary(const mss_world* w, double* f, int32_t k);

/* The particle pass's external force, chosen once per pass: with point
 * damping m g - c_p v, else m g (a world without gravity gets +0 exactly). */
typedef struct mss__external {
  double gx, gy, cp;
  bool damped;
} mss__external;

static inline mss__external mss__external_of(const mss_world* w) {
  mss__external e;
  const double* g = w->s.def.gravity;
  const bool none = g[0] == 0.0 && g[1] == 0.0;
  e.cp = w->s.def.point_damping;
  e.damped = e.cp > 0.0;
  e.gx = !e.damped && none ? 0.0 : g[0];
  e.gy = !e.damped && none ? 0.0 : g[1];
  return e;
}

/* The wall rule applied to (x, v) in place after a sub-step of h seconds,
 * where some particle needs it. v is the integrator's velocity at that point:
 * v - v_s is vscale h times the sub-step's mean acceleration (1, or 0.5 for
 * velocity Verlet's half-step velocity); only the exact contact reads it and
 * the sub-step's start, kept by mss__walls_keep before the sub-step. */
void mss__walls_enforce(const mss_world* w, double* x, double* v, double h, double vscale);
/* The contact rule of the world's wall_contact for every particle (the
 * semi-implicit loop's call once a clearance says a wall is reached, or at
 * once for the exact contact). */
void mss__walls_contact(const mss_world* w, double* x, double* v, double h, double vscale);
/* Keeps x and v as the sub-step's start, for the exact contact. */
void mss__walls_keep(mss_world* w);
/* The walls in two parts, for loops that track the particles' clearances as
 * they go: untouched is true when the smallest clearances to the four walls'
 * contact lines, min over particles of x - (xmin + r + eps), y - (ymin + r +
 * eps), (xmax - r - eps) - x and (ymax - r - eps) - y, are all >= 0, which is
 * exactly when the rule would touch no particle (the sign of a difference is
 * exact), or there are no walls; push_out is the rule for every particle. */
bool mss__walls_untouched(const mss_world* w, double lox, double loy, double hix, double hiy);
void mss__walls_push_out(const mss_world* w, double* x, double* v, double h);

/* The largest stable sub-step, with `rows` (2 n doubles) as working memory. */
double mss__max_stable_dt(const mss_world* w, double* rows);

/* one implicit-Euler sub-step */
void mss__implicit_substep(mss_world* w, double h);

/* scratch for the higher integrators */
mss_result mss__ensure_scratch(mss_world* w, mss_integrator integrator);

/* edit history: every edit calls begin after its checks pass and before it
 * changes anything, and end once it is done (also on a later failure: end
 * sees that nothing changed and records nothing). Nested pairs count once. */
void mss__history_init(mss_world* w);
void mss__history_free(mss_world* w);
void mss__history_begin(mss_world* w);
void mss__history_end(mss_world* w);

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

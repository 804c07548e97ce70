/* Private layout of a world, shared by the libmss sources. Not installed. */
#ifndef MSS_WORLD_INTERNAL_H
#define MSS_WORLD_INTERNAL_H

#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"

/* Open-addressing set of unordered particle pairs, to refuse duplicate springs
 * in O(1). Sized at creation for the spring capacity; never grows. */
typedef struct mss_pair_set {
  uint64_t* keys;   /* 0: empty, else (lo + 1) << 32 | (hi + 1) */
  size_t mask;      /* table size - 1 (a power of two) */
} mss_pair_set;

/* Everything one copy of the scene needs, for the initial-scene snapshot. */
typedef struct mss_scene_copy {
  int32_t n, m;
  double *x, *v, *mass, *radius;
  uint8_t* nailed;
  int32_t* ends;
  double *rest, *k;
  uint8_t* derived;
  mss_world_def def;
} mss_scene_copy;

/* The edit history (history.c): whole-scene snapshots in two bounded stacks. */
typedef struct mss__snap mss__snap;
typedef struct mss_history {
  mss__snap** undo;      /* oldest first; max_levels slots, allocated at the first record */
  mss__snap** redo;      /* the next redo last */
  int32_t undo_n, redo_n;
  int32_t max_levels;    /* 0: off */
  size_t max_bytes;
  size_t bytes;          /* snapshots plus the two index arrays */
  int recording;         /* 0: edits are not recorded, the stacks are kept */
  int depth;             /* nesting of mss__history_begin (batches call other edits) */
  mss__snap* pending;    /* the scene before the outermost edit in progress */
  int pending_skipped;   /* an edit is in progress but too large to snapshot */
  uint64_t pending_hash; /* the world's hash when a skipped edit began */
} mss_history;

struct mss_world {
  mss_world_def def;       /* current settings; capacities as the user asked */
  mss_world_def created;   /* settings at creation, for initialize() with no initial scene */
  int32_t pcap, scap;      /* allocated: one more than asked, for the drag anchor */

  /* particles */
  int32_t n;
  double* x;        /* 2 pcap, interleaved */
  double* v;        /* 2 pcap */
  double* mass;     /* pcap */
  double* radius;   /* pcap */
  uint8_t* nailed;  /* pcap */
  double* inv_mass; /* pcap; 0 for nailed: refreshed by the state check of every step */

  /* springs */
  int32_t m;
  int32_t* ends;    /* 2 scap */
  double* rest;     /* scap */
  double* k;        /* scap */
  uint8_t* derived; /* scap: 1 when k = K / rest */
  mss_pair_set pairs;

  /* scratch, all 2 pcap: forces, the state before a step, and extra buffers
   * for the higher integrators (allocated when one is first selected) */
  double* f;
  double* x0;
  double* v0;
  double* scratch;       /* 8 * 2 pcap doubles, or NULL */

  /* drag */
  int32_t drag_target;   /* -1: none */
  int32_t drag_anchor;
  int32_t drag_spring;

  /* backup (positions and velocities only) */
  int32_t backup_n;      /* -1: none */
  double* bx;
  double* bv;

  /* initial scene */
  int has_initial;
  mss_scene_copy initial;

  /* energy guard */
  int guard_on;
  double guard_factor;
  int guard_armed;     /* 0: the next step takes a new reference */
  double guard_ref;    /* available energy at the reference */
  double guard_floor;  /* lowest gravity potential of the reference */

  /* edit history (history.c) */
  mss_history history;
};

/* Any edit changes the energy the sources can give: the guard re-arms. */
void mss__guard_reset(mss_world* w);

/* validation helpers */
int mss__finite(double v);
/* min and max without libm's NaN rules, so they inline (and vectorise) */
static inline double mss__dmin(double a, double b) { return b < a ? b : a; }
static inline double mss__dmax(double a, double b) { return b > a ? b : a; }

/* A usable mass: finite, > 0, and with a finite inverse (no subnormals). */
int mss__mass_ok(double m);
mss_result mss__check_def(const mss_world_def* def);
mss_result mss__check_walls(const mss_walls* walls);
mss_result mss__check_particle(const mss_particle_def* p);
int mss__index_ok(const mss_world* w, int32_t i);

/* springs */
double mss__distance(const mss_world* w, int32_t a, int32_t b);
void mss__refresh_derived(mss_world* w);

/* pair set */
mss_result mss__pairs_init(mss_pair_set* s, int32_t capacity);
void mss__pairs_free(mss_pair_set* s);
int mss__pairs_has(const mss_pair_set* s, int32_t a, int32_t b);
void mss__pairs_add(mss_pair_set* s, int32_t a, int32_t b);
void mss__pairs_remove(mss_pair_set* s, int32_t a, int32_t b);
void mss__pairs_rebuild(mss_pair_set* s, const int32_t* ends, int32_t m);

/* forces: f = gravity + point damping + springs (+ spring damping), for state (x, v) */
void mss__forces(const mss_world* w, const double* x, const double* v, double* f);

/* walls applied to (x, v) in place */
void mss__walls(const mss_world* w, double* x, double* v);
/* The walls in two parts, for loops that track the particles' clearances as
 * they go: 1 when the smallest clearances to the four walls' contact lines,
 * min over particles of x - (xmin + r + eps), y - (ymin + r + eps),
 * (xmax - r - eps) - x and (ymax - r - eps) - y, are all >= 0, which is
 * exactly when the rule would touch no particle (the sign of a difference is
 * exact), or there are no walls; and the rule itself for every particle. */
int mss__walls_clear(const mss_world* w, double lox, double loy, double hix, double hiy);
void mss__walls_apply(const mss_world* w, double* x, double* v);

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

/* scene copies */
mss_result mss__scene_alloc(mss_scene_copy* c, int32_t pcap, int32_t scap);
void mss__scene_free(mss_scene_copy* c);
/* Copies the first n particles and m springs of w, and its settings, into c;
 * and puts a copy back into w (inverse masses, pair set and guard follow).
 * Used by the initial scene and by the edit history. */
void mss__scene_save(const mss_world* w, mss_scene_copy* c, int32_t n, int32_t m);
void mss__scene_load(mss_world* w, const mss_scene_copy* c);

#endif

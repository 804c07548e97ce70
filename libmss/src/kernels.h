/* SPDX-License-Identifier: MIT */
/* The hot kernels: the spring forces, the state check and the semi-implicit
 * integration, each written once (kernels.c) over the vector type of
 * simd.h and compiled once per target; a table of each target's kernels,
 * and the choice of the table at run time (kernels_dispatch.c). The
 * kernels read and write plain arrays only; forces.c and step.c hand them
 * the world's. Every target computes the bits of the scalar one: the same
 * expression per lane, forces scattered in spring order. */
#ifndef MSS_KERNELS_H
#define MSS_KERNELS_H

#include <stdbool.h>
#include <stdint.h>
#include "mss/types.h"

/* The targets, for kernels_dispatch.c and the tests; the numbers are simd.h's. */
enum {
  MSS__TARGET_CPU = 0, /* the widest the CPU runs */
  MSS__TARGET_SCALAR = 1,
  MSS__TARGET_SSE2 = 2,
  MSS__TARGET_AVX2 = 3,
  MSS__TARGET_AVX512 = 4,
  MSS__TARGET_NEON = 5,
  MSS__TARGET_EMU4 = 6, /* plain arrays of 4 lanes, AVX2's lane order */
  MSS__TARGET_EMU8 = 7, /* plain arrays of 8 lanes, AVX-512's lane order */
  MSS__TARGET_COUNT = 8
};

/* The springs' inputs: plan springs j with ends ends[2 j], ends[2 j + 1],
 * stiffness k[j] and rest length rest[j]; forces added into out at rows
 * to[2 j] (+) and to[2 j + 1] (-) (to is ends for the one-thread sum);
 * cs the spring damping. */
typedef struct mss__spring_args {
  const double* x;
  const double* v;
  double* out;
  const int32_t* ends;
  const int32_t* to;
  const double* k;
  const double* rest;
  double cs;
} mss__spring_args;

/* Springs [j0, j1) in groups of the target's width; returns the first spring
 * it left (fewer than a group), for the scalar target's kernel. The run
 * kernel takes a run: ends a0 + t and a0 + d + t for spring j0 + t, so its
 * rows are contiguous; it adds a chain's last carried force before it
 * returns, so the springs it left start on complete rows. */
typedef int32_t mss__spring_kernel(const mss__spring_args* a, int32_t j0, int32_t j1);

/* The smallest clearances of free particles to the four walls' contact
 * lines (mss__walls_untouched); a nailed particle's is +infinity. */
typedef struct mss__clearance {
  double lox, loy, hix, hiy;
} mss__clearance;

struct mss__kernels;

/* The particles' inputs for the check and the integration. */
typedef struct mss__particle_args {
  const struct mss__kernels* kernels; /* the target in use (mss__kernels_now), taken once a pass */
  double* x;
  double* v;
  double* f;
  const double* mass;
  const double* radius;
  const uint8_t* nailed;
  double* inv_mass;  /* the check writes it, the integration reads it */
  double* x0;        /* the check's copy of the state */
  double* v0;
  double gx, gy, cp; /* the external force m g - c_p v (mss__external) */
  double gmax, room; /* the limits (mss__limits) */
  double h;          /* the sub-step */
  double eps;        /* contact_epsilon */
  double grav[2];    /* the settings' gravity, for the finite probe */
  mss_walls walls;
} mss__particle_args;

/* The state check of particles [i0, i1) (step.c): bad and moving get a 1
 * for an invalid value and for a nailed particle with a velocity other than
 * +0; returns the first particle it left. */
typedef int32_t mss__check_kernel(const mss__particle_args* a, int32_t i0, int32_t i1, uint64_t* bad,
                                  uint64_t* moving);
/* Semi-implicit Euler for particles [i0, i1) (step.c), the clearances into
 * c, the finite probe into *bad; returns the first particle it left. */
typedef int32_t mss__integrate_kernel(const mss__particle_args* a, int32_t i0, int32_t i1, mss__clearance* c,
                                      uint64_t* bad);

typedef struct mss__kernels {
  int target; /* MSS__TARGET_... (its name: mss__target_name) */
  int lanes;
  mss__spring_kernel* gather[2][2];          /* [damped][to the rows of `to`, not the ends] */
  mss__spring_kernel* run[2][2];             /* [damped][uniform] */
  mss__check_kernel* check[2][2][2];         /* [keep][damped][stream] */
  mss__integrate_kernel* integrate[2][2][2]; /* [walls][probe][damped] */
} mss__kernels;

/* The kernels of the target in use (the CPU's widest unless a test chose
 * another), and the next narrower target's, which take what a group of k's
 * leaves (AVX-512's AVX2, AVX2's SSE2, then the scalar target's; NULL after
 * the scalar target). */
const mss__kernels* mss__kernels_now(void);
extern const mss__kernels* const mss__narrower_of[MSS__TARGET_COUNT];
static inline const mss__kernels* mss__kernels_narrower(const mss__kernels* k) { return mss__narrower_of[k->target]; }
/* Tests: use `target` (MSS__TARGET_CPU: the CPU's widest again); false, and
 * nothing changed, where this build or this CPU has no such target. Not
 * safe while a step runs on another thread. */
bool mss__kernels_select(int target);
/* The name of a target ("scalar", "sse2", ...), NULL for an unknown one. */
const char* mss__target_name(int target);

#endif

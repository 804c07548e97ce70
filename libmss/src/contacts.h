/* SPDX-License-Identifier: MIT */
/* Contacts between particles (contacts.c) and with the static obstacles
 * (obstacles.c): what the step and the editing calls use. Private; not
 * installed. */
#ifndef MSS_CONTACTS_H
#define MSS_CONTACTS_H

#include <stdbool.h>
#include <stdint.h>
#include "mss/mss.h"

/* The scene asks for contacts: collisions on with two particles or more,
 * or an obstacle. A step then keeps each sub-step's start (the sweep reads
 * it) and never runs in waves. */
bool mss__contacts_active(const mss_world* w);
/* The broad phase's grid for the particle capacity, made once, before the
 * first sub-step that needs it: NO_MEMORY changes nothing. */
mss_result mss__contacts_prepare(mss_world* w);
void mss__contacts_free(mss_world* w);
/* The contact rule after a sub-step of h seconds, once the walls' rule has
 * run: the particle pairs and the obstacles, contact_passes times, each
 * pass ending with the walls' clamp, so no particle ends outside the box.
 * xs: the sub-step's start positions (for the sweep against obstacles).
 * Returns whether it moved or changed anything. */
bool mss__contacts_enforce(mss_world* w, double* x, double* v, const double* xs, double h);
/* The walls' rule (mss__walls_enforce), then the contacts where the scene
 * has them, with the sub-step's start kept by mss__walls_keep: what every
 * integrator but semi-implicit Euler calls after its sub-step. */
void mss__boundaries_enforce(mss_world* w, double* x, double* v, double h, double vscale);
/* The largest sub-step of mss_world_step_auto that keeps each particle's
 * displacement below the smallest contact radius at the current speeds
 * (INFINITY when nothing collides or nothing moves). */
double mss__contacts_max_dt(const mss_world* w);

/* obstacle_grid.c: the obstacles' broad phase. alloc: for `capacity`
 * obstacles (NO_MEMORY leaves *g empty). build: the grid of the world's
 * obstacles now. query: marks the obstacles whose bounding boxes meet the
 * box q = {x0, y0, x1, y1} and returns whether any, with the mark words
 * touched in [*w0, *w1). next: the marked obstacle after `after` (-1: the
 * first), or -1. clear: unmarks the words [w0, w1). */
typedef struct mss__obstacle_grid {
  int32_t* start;   /* cells + 1: each cell's entries */
  int32_t* items;   /* the obstacles of each cell, rising */
  double* box;      /* 4 a capacity's obstacle: its bounding box */
  double* sc;       /* 2 a capacity's obstacle: a box's sine and cosine (mss__sincos of its angle) */
  uint64_t* marks;  /* a bit an obstacle: a query's */
  int32_t item_cap;
  int32_t gx, gy;   /* cells this sub-step */
  double ox, oy, inv;
  double bounds[4]; /* every obstacle's box */
} mss__obstacle_grid;
mss_result mss__obstacle_grid_alloc(mss__obstacle_grid* g, int32_t capacity);
void mss__obstacle_grid_free(mss__obstacle_grid* g);
void mss__obstacle_grid_build(const mss_world* w, mss__obstacle_grid* g);
bool mss__obstacle_grid_query(mss__obstacle_grid* g, const double* q, int32_t* w0, int32_t* w1);
int32_t mss__obstacle_grid_next(mss__obstacle_grid* g, int32_t after, int32_t w1);
void mss__obstacle_grid_clear(mss__obstacle_grid* g, int32_t w0, int32_t w1);

/* obstacles.c: the signed distance of p from obstacle k's surface (negative
 * inside) and the outward unit normal there; the same bits on every CPU
 * (the box's sine and cosine are the library's own, not libm's). */
double mss__obstacle_distance(const mss_world* w, int32_t k, double px, double py, double* nx, double* ny);
/* The same with a box's sine and cosine given (sc = {sin, cos} of its
 * angle, as mss__sincos gives them: the same bits), or NULL to compute them. */
double mss__obstacle_distance_sc(const mss_world* w, int32_t k, const double* sc, double px, double py, double* nx,
                                  double* ny);
/* sin and cos of a from + - * / alone (the same bits on every CPU and libm). */
void mss__sincos(double a, double* s_out, double* c_out);
/* The obstacle geometry check of the add and set calls (BAD_VALUE, ...),
 * naming obstacle `index`. */
mss_result mss__check_obstacle(mss_obstacle_kind kind, const double* g, long index);

#endif

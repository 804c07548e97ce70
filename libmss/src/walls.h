/* SPDX-License-Identifier: MIT */
/* The walls (walls.c). Private; not installed. */
#ifndef MSS_WALLS_H
#define MSS_WALLS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"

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
/* push_out with no restitution: what the contacts' passes end with. A
 * particle the pairs pushed into a wall is a support giving way, not an
 * impact (the wall rule already ran on the sub-step's own motion), so the
 * wall takes out its normal speed and nothing bounces. */
void mss__walls_hold(const mss_world* w, double* x, double* v, double h);
/* A particle resting on a wall line after a kick of h seconds that gravity
 * alone turned into the wall (its normal speed no more than g_n h) is held
 * there: that speed becomes 0, as the wall's normal force would make it.
 * Velocity Verlet's last half-kick, after the walls saw the drift, and
 * explicit Euler's step, whose position moved with the old velocity. */
void mss__walls_settle(const mss_world* w, const double* x, double* v, double h);

#endif

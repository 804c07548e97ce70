/* libmss: the public functions.
 *
 * A world holds particles and springs in flat arrays whose capacity is fixed
 * when the world is created, so every pointer returned below stays valid until
 * mss_world_destroy(). Every function that can fail returns an mss_result;
 * on any error the world is left exactly as it was. Units are SI.
 *
 * Writable state: positions, velocities, masses, radii and nailed flags may be
 * written through their arrays; mss_world_step() checks them before it
 * integrates (MSS_ERR_BAD_STATE) so a NaN written by a user never spreads.
 * Spring arrays are read-only; change springs through the functions.
 */
#ifndef MSS_MSS_H
#define MSS_MSS_H

#include <stdint.h>
#include "mss/base.h"
#include "mss/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mss_world mss_world;

/* ---- Definitions with defaults ------------------------------------------ */

/* The defaults listed in types.h: the course's values. */
MSS_API mss_world_def mss_default_world_def(void);
MSS_API mss_particle_def mss_default_particle_def(void);
MSS_API mss_spring_def mss_default_spring_def(void);

/* ---- World --------------------------------------------------------------- */

/* Creates a world from `def` into *out. Errors: NULL, BAD_VALUE (capacity < 1
 * or too large, restitution outside [0, 1], negative damping or epsilon,
 * stiffness <= 0), NOT_FINITE, BAD_WALLS, BAD_INTEGRATOR, NO_MEMORY.
 * All memory the world will ever use is allocated here (scratch for the
 * implicit and RK4 integrators when they are first selected). */
MSS_API mss_result mss_world_create(const mss_world_def* def, mss_world** out);

/* Frees the world and all its arrays. NULL is allowed. */
MSS_API void mss_world_destroy(mss_world* w);

/* The world's current settings (capacities and every parameter) into *out. */
MSS_API mss_result mss_world_get_def(const mss_world* w, mss_world_def* out);

MSS_API int32_t mss_world_particle_count(const mss_world* w);
MSS_API int32_t mss_world_spring_count(const mss_world* w);
MSS_API int32_t mss_world_particle_capacity(const mss_world* w);
MSS_API int32_t mss_world_spring_capacity(const mss_world* w);

/* ---- Parameters (each validated; on error nothing changes) ---------------- */

/* Global spring constant K > 0 (N); every derived spring gets k = K / l at once. */
MSS_API mss_result mss_world_set_stiffness(mss_world* w, double K);
MSS_API mss_result mss_world_set_point_damping(mss_world* w, double c_p);   /* >= 0, N s/m */
MSS_API mss_result mss_world_set_spring_damping(mss_world* w, double c_s);  /* >= 0, N s/m */
MSS_API mss_result mss_world_set_gravity(mss_world* w, double gx, double gy);
MSS_API mss_result mss_world_set_integrator(mss_world* w, mss_integrator integrator);
/* Walls: `walls` NULL removes them; otherwise xmin < xmax, ymin < ymax. */
MSS_API mss_result mss_world_set_walls(mss_world* w, const mss_walls* walls);
MSS_API mss_result mss_world_set_restitution(mss_world* w, double e);       /* [0, 1] */
MSS_API mss_result mss_world_set_contact_epsilon(mss_world* w, double eps); /* >= 0, m */
MSS_API mss_result mss_world_set_drag_stiffness(mss_world* w, double k);    /* > 0, N/m */

/* ---- Particles ------------------------------------------------------------ */

/* Adds one particle; its index (0, 1, 2, ...) goes to *out_index (may be NULL).
 * Errors: NULL, NOT_FINITE, BAD_MASS, BAD_RADIUS, FULL, DRAG_ACTIVE. */
MSS_API mss_result mss_world_add_particle(mss_world* w, const mss_particle_def* p, int32_t* out_index);

/* Adds n particles at once, all or none. xy: 2n positions; vxy: 2n velocities
 * or NULL (zero); mass, radius: n values or NULL (the particle defaults);
 * nailed: n flags or NULL (free). The first new index goes to *out_first. */
MSS_API mss_result mss_world_add_particles(mss_world* w, int32_t n, const double* xy, const double* vxy,
                                           const double* mass, const double* radius,
                                           const uint8_t* nailed, int32_t* out_first);

/* State arrays, each `particle_capacity` long, the first particle_count valid.
 * positions and velocities interleave x and y: p[2 i], p[2 i + 1]. */
MSS_API double* mss_world_positions(mss_world* w);
MSS_API double* mss_world_velocities(mss_world* w);
MSS_API double* mss_world_masses(mss_world* w);
MSS_API double* mss_world_radii(mss_world* w);
MSS_API uint8_t* mss_world_nailed(mss_world* w);
MSS_API const double* mss_world_positions_const(const mss_world* w);
MSS_API const double* mss_world_velocities_const(const mss_world* w);
MSS_API const double* mss_world_masses_const(const mss_world* w);
MSS_API const double* mss_world_radii_const(const mss_world* w);
MSS_API const uint8_t* mss_world_nailed_const(const mss_world* w);

/* ---- Springs -------------------------------------------------------------- */

/* Adds one spring; index to *out_index (may be NULL). Errors: NULL, BAD_INDEX,
 * SELF_SPRING, DUPLICATE (either order), NOT_FINITE, BAD_VALUE (negative rest
 * length or stiffness), ZERO_LENGTH (derived stiffness with rest length 0),
 * FULL, DRAG_ACTIVE. */
MSS_API mss_result mss_world_add_spring(mss_world* w, const mss_spring_def* s, int32_t* out_index);

/* Adds n springs at once, all or none. ends: 2n indices; rest_lengths: n
 * values or NULL (current distances); stiffnesses: n values or NULL (derived,
 * K / l). Duplicates inside the batch are errors too. */
MSS_API mss_result mss_world_add_springs(mss_world* w, int32_t n, const int32_t* ends,
                                         const double* rest_lengths, const double* stiffnesses,
                                         int32_t* out_first);

/* Spring arrays, `spring_capacity` long, the first spring_count valid:
 * ends (2 per spring), rest lengths (m), stiffnesses (N/m), derived flags. */
MSS_API const int32_t* mss_world_spring_ends(const mss_world* w);
MSS_API const double* mss_world_rest_lengths(const mss_world* w);
MSS_API const double* mss_world_stiffnesses(const mss_world* w);
MSS_API const uint8_t* mss_world_derived(const mss_world* w);

/* Changes one spring: rest length >= 0 and an explicit stiffness >= 0, or
 * (derived = 1) k = K / rest_length. Errors as mss_world_add_spring. */
MSS_API mss_result mss_world_set_spring(mss_world* w, int32_t s, double rest_length, int derived, double stiffness);

/* ---- Stepping ------------------------------------------------------------- */

/* Advances the world by dt seconds in `substeps` equal sub-steps of the
 * world's integrator, applying the walls after every sub-step.
 * Errors: NULL, BAD_STEP, BAD_STATE (a value written through a state array is
 * invalid; nothing moved), UNSTABLE (a value went non-finite, or the energy
 * ran away while the energy guard is on: the state before the call is restored). */
MSS_API mss_result mss_world_step(mss_world* w, double dt, int32_t substeps);

/* Steps dt with the fewest sub-steps n <= max_substeps that keep dt / n at or
 * below safety * mss_world_max_stable_dt(); n goes to *out_substeps (may be
 * NULL). safety in (0, 1]. Errors: those of mss_world_step, BAD_VALUE, and
 * SUBSTEP_CAP (no n <= max_substeps suffices; nothing moved). */
MSS_API mss_result mss_world_step_auto(mss_world* w, double dt, double safety, int32_t max_substeps,
                                       int32_t* out_substeps);

/* The largest stable sub-step (s) of the world's integrator for the current
 * scene, from the Gershgorin bound on omega_max with damping included. It
 * depends on the current state too: a spring compressed below half its rest
 * length is stiffer sideways (k (l / L - 1)) than along itself and counts so.
 * INFINITY for a scene with nothing that limits the step (or an integrator
 * that is unconditionally stable); 0 when no step is stable (explicit Euler
 * on an undamped spring) or a mass written through the array is invalid.
 * Cost: one pass over springs and particles. It uses the world's force
 * scratch, so it must not run concurrently with a step of the same world. */
MSS_API double mss_world_max_stable_dt(const mss_world* w);

/* The Gershgorin bound on the highest angular frequency, rad/s (0 for no springs). */
MSS_API double mss_world_omega_max(const mss_world* w);

/* Energy guard: when on, a step is reported UNSTABLE and undone when the
 * energy the scene holds above its lowest reachable gravity potential
 * (kinetic + spring + gravity - floor; walls and damping only lower it)
 * exceeds `factor` times its value at the reference. The reference is taken
 * at the first step after the guard is set and again after every edit made
 * through the API (writes through the state arrays are not seen: set the guard
 * again after them). The floor puts every free particle at the box corner
 * furthest along gravity, or with no walls at the lowest particle of the
 * reference. Off by default, and then it costs nothing. factor > 1. */
MSS_API mss_result mss_world_set_energy_guard(mss_world* w, int on, double factor);

/* ---- Editing -------------------------------------------------------------- */

/* The index of the particle nearest (x, y) within `radius` (distance <=
 * radius) into *out_index, or -1 when none is. The drag anchor is never picked. */
MSS_API mss_result mss_world_pick(const mss_world* w, double x, double y, double radius, int32_t* out_index);

/* Nail (fix), unnail, toggle one particle; a nailed particle keeps its
 * position and zero velocity. Errors: NULL, BAD_INDEX, DRAG_ANCHOR. */
MSS_API mss_result mss_world_nail(mss_world* w, int32_t i);
MSS_API mss_result mss_world_unnail(mss_world* w, int32_t i);
MSS_API mss_result mss_world_toggle_nail(mss_world* w, int32_t i);
/* Unnails every particle (but the drag anchor). */
MSS_API mss_result mss_world_remove_all_nails(mss_world* w);

/* Drag, as the specification has it: begin adds a temporary nailed particle
 * (the anchor) at (x, y) joined to particle i by a spring of rest length 0
 * and the drag stiffness; drag_to moves the anchor; end removes the anchor
 * and its spring. Indices the user holds stay valid: the anchor is always the
 * last particle, and adding particles or springs during a drag is refused
 * (DRAG_ACTIVE). The world keeps a slot free for the anchor, so a full world
 * can still be dragged. Errors: NULL, BAD_INDEX, NOT_FINITE, DRAG_ACTIVE
 * (begin while dragging), NO_DRAG (move or end with none). */
MSS_API mss_result mss_world_begin_drag(mss_world* w, int32_t i, double x, double y);
MSS_API mss_result mss_world_drag_to(mss_world* w, double x, double y);
MSS_API mss_result mss_world_end_drag(mss_world* w);
/* The particle being dragged, or -1. */
MSS_API int32_t mss_world_drag_target(const mss_world* w);

/* Backup: copies every particle's position and velocity (not nails, not
 * springs). Undo: restores them for the particles that existed at the backup
 * (a nailed particle keeps zero velocity); the backup stays for another undo.
 * Errors: NULL, DRAG_ACTIVE, NO_BACKUP (undo before any backup). */
MSS_API mss_result mss_world_backup(mss_world* w);
MSS_API mss_result mss_world_undo(mss_world* w);
MSS_API int mss_world_has_backup(const mss_world* w);

/* The initial scene: mss_world_mark_initial() records the whole scene
 * (particles, springs, nails and every parameter); the first mss_world_step()
 * records it by itself if it was never marked. mss_world_initialize() brings
 * it back; with none recorded it empties the world and restores the
 * parameters the world was created with. The backup is kept. During a drag,
 * mark_initial leaves the anchor and its spring out; initialize is refused.
 * Errors: NULL, DRAG_ACTIVE (initialize only). */
MSS_API mss_result mss_world_mark_initial(mss_world* w);
MSS_API mss_result mss_world_initialize(mss_world* w);

/* ---- The default scene ---------------------------------------------------- */

/* The specification's default scene, the same in C, Python and the viewer:
 * a nailed particle at (MSS_DEFAULT_CHAIN_NAIL_X, MSS_DEFAULT_CHAIN_NAIL_Y)
 * and MSS_DEFAULT_CHAIN_FREE free particles MSS_DEFAULT_CHAIN_SPACING m apart
 * to its right (held out horizontally, so it swings and bounces), each of the
 * default mass and radius, joined in a chain by springs with k = K / l. Use it
 * in a world with the default settings and walls (-aspect, -1, aspect, 1).
 * The first index goes to *out_first (may be NULL). Errors: NULL, FULL,
 * DRAG_ACTIVE; all or nothing. */
#define MSS_DEFAULT_CHAIN_FREE 4
#define MSS_DEFAULT_CHAIN_SPACING 0.15
#define MSS_DEFAULT_CHAIN_NAIL_X (-0.3)
#define MSS_DEFAULT_CHAIN_NAIL_Y 0.6
MSS_API mss_result mss_world_add_default_chain(mss_world* w, int32_t* out_first);

/* ---- Observing ------------------------------------------------------------ */

MSS_API mss_result mss_world_energy(const mss_world* w, mss_energy* out);

/* A 64-bit FNV-1a hash of the whole world: counts, every state and spring
 * array, every parameter, the drag and the backup. Equal worlds hash equal. */
MSS_API uint64_t mss_world_hash(const mss_world* w);

/* 1 when every particle is inside the walls by at least its radius (always 1
 * with no walls). */
MSS_API int mss_world_inside_walls(const mss_world* w);

#ifdef __cplusplus
}
#endif

#endif /* MSS_MSS_H */

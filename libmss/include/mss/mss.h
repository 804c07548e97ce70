/* SPDX-License-Identifier: MIT */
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
 *
 * Threads: a function that takes a `const mss_world*` only reads the world,
 * so any number of threads may call such functions on one world at the same
 * time, as long as no thread is inside a function taking a non-const
 * `mss_world*` of that world meanwhile (a step, an edit, a setter). Different
 * worlds share nothing: each may be used by its own thread. The functions
 * without a world (defaults, names, the settings table, messages) read only
 * constant data and are safe from any thread.
 */
#ifndef MSS_MSS_H
#define MSS_MSS_H

#include <stddef.h>
#include <stdint.h>
#include "mss/base.h"
#include "mss/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Marks a name kept for one release after it was renamed. */
#if defined(__GNUC__) || defined(__clang__)
#  define MSS_DEPRECATED(msg) __attribute__((deprecated(msg)))
#elif defined(_MSC_VER)
#  define MSS_DEPRECATED(msg) __declspec(deprecated(msg))
#else
#  define MSS_DEPRECATED(msg)
#endif

typedef struct mss_world mss_world;

/* ---- The allocator ------------------------------------------------------- */

/* A game's allocator: alloc returns `size` bytes aligned as malloc's (for
 * any type), or NULL when it has none (the call that wanted them returns
 * MSS_ERR_NO_MEMORY and changes nothing); free gets back a block of alloc,
 * with the size alloc was asked for. `user` is mss_set_allocator's. */
typedef void* (*mss_alloc_fn)(size_t size, void* user);
typedef void (*mss_free_fn)(void* block, size_t size, void* user);

/* Every allocation of the library from now on goes to alloc and free (both
 * NULL: the C library's malloc and free, the default). Each block keeps the
 * functions that made it: it is freed by them even after a later call
 * changes the allocator, so this may be called while worlds exist (their
 * older blocks go back to the old allocator, which must then stay usable
 * until those worlds are destroyed). Not covered: the C library's own
 * memory (a FILE of mss_world_save and mss_world_load, thread stacks).
 * Process-wide, not thread safe: call it when no other thread is inside the
 * library (at start-up, before the first world). alloc and free themselves
 * must be safe to call from several threads at once: worlds used by
 * different threads allocate on them, a rollout's worlds on the threads
 * that step them, and the library's own threads free their start-up blocks. The C library's calloc
 * leaves a large world's unused rows uncommitted; a hook's memory is
 * zeroed by the library, so a world commits its whole capacity at creation.
 * Errors: NULL (one of alloc and free NULL, the other not; nothing changes). */
MSS_API mss_result mss_set_allocator(mss_alloc_fn alloc, mss_free_fn free, void* user);

/* ---- Definitions with defaults ------------------------------------------ */

/* The defaults: for the world, the rows of MSS_SETTINGS_TABLE (types.h);
 * for particles 0.01 kg and 0.02 m; for springs the rest length from the
 * current distance and k = K / l. The course's values. */
MSS_API mss_world_def mss_default_world_def(void);
MSS_API mss_particle_def mss_default_particle_def(void);
MSS_API mss_spring_def mss_default_spring_def(void);

/* ---- Names ----------------------------------------------------------------- */

/* The C name of a status code ("MSS_ERR_FULL"), or "MSS_UNKNOWN". */
MSS_API const char* mss_result_name(mss_result code);

/* The name of an integrator as scene files and Python spell it ("euler",
 * "semi_implicit", "verlet", "implicit", "rk4"), or NULL for a value that is
 * not one. */
MSS_API const char* mss_integrator_name(mss_integrator integrator);

/* The integrator called `name` into *out: one of the names above, or
 * "modified_euler", the specification's name for semi_implicit. Errors:
 * NULL, BAD_INTEGRATOR (no such name; *out unchanged). */
MSS_API mss_result mss_integrator_from_name(const char* name, mss_integrator* out);

/* ---- The settings table (MSS_SETTINGS_TABLE in types.h) --------------------- */

/* Rows are numbered by their MSS_SETTING_ID_<name> (types.h). */

/* The name of value `value` of an enumerated row (row->names: the
 * integrator, wall_contact), as scene files and Python spell it, or NULL for
 * a row that is no enumeration or a value outside it. Thread safe. */
MSS_API const char* mss_setting_value_name(const mss_setting_info* row, int32_t value);

/* The value of an enumerated row called `name` into *out (or its row's
 * alias: for the integrator "modified_euler", as mss_integrator_from_name). Errors:
 * NULL; BAD_INTEGRATOR (the integrator row) or BAD_VALUE (any other) for no
 * such name or a row that is no enumeration; *out unchanged on error.
 * Thread safe. */
MSS_API mss_result mss_setting_value_from_name(const mss_setting_info* row, const char* name, int32_t* out);

/* Number of settings, and row i (NULL outside [0, count)). */
MSS_API int32_t mss_setting_count(void);
MSS_API const mss_setting_info* mss_setting_at(int32_t i);
/* The row called `name`, or NULL. */
MSS_API const mss_setting_info* mss_setting_find(const char* name);

/* Setting i of *def as `count` doubles into `values` (a bool or an
 * integrator as 0 / 1 or its enum value). Errors: NULL, BAD_VALUE (no row i). */
MSS_API mss_result mss_def_get_setting(const mss_world_def* def, int32_t i, double* values);

/* Sets setting i of *def from `count` doubles, after checking them against
 * the row's range and kind (whole numbers for INT32, BOOL and INTEGRATOR).
 * err (err_size bytes, may be NULL) receives a sentence naming the setting
 * and the value, such as "restitution 2 is outside [0, 1]". On error *def is
 * unchanged. Errors: NULL, NOT_FINITE, BAD_VALUE, BAD_WALLS, BAD_INTEGRATOR. */
MSS_API mss_result mss_def_set_setting(mss_world_def* def, int32_t i, const double* values, char* err,
                                       size_t err_size);

/* Checks every setting of *def as mss_world_create() does; err as above. */
MSS_API mss_result mss_def_check(const mss_world_def* def, char* err, size_t err_size);

/* ---- World --------------------------------------------------------------- */

/* Creates a world from `def` into *out. Errors: NULL, BAD_VALUE (capacity < 1
 * or too large, restitution outside [0, 1], negative damping or epsilon,
 * stiffness <= 0; with walls, a drag stiffness whose energy k D^2 in the
 * box overflows, D its diagonal), NOT_FINITE, BAD_WALLS, BAD_INTEGRATOR,
 * NULL (enqueue_task without finish_task or the other way round), NO_MEMORY.
 * The embedding fields of *def (the job system and the user data, types.h)
 * are the world's from here on.
 * All memory the world will ever use is allocated here (scratch for the
 * implicit and RK4 integrators when they are first selected, and the edit
 * history's snapshots, within its bound: see "Edit history" below), for
 * the capacities: address space, committed by the system page by page as
 * the scene uses it (MSS_MAX_CAPACITY in types.h gives the numbers). */
MSS_API mss_result mss_world_create(const mss_world_def* def, mss_world** out);

/* Frees the world and all its arrays. NULL is allowed. */
MSS_API void mss_world_destroy(mss_world* w);

/* The message (base.h: mss_last_error) of the last call on w that failed
 * among the calls that take a non-const `mss_world*` w (those that change
 * it: setters, edits, steps, loads into it); a successful call leaves it as
 * it was, and it is "" until the first failure. Calls that only read w
 * (`const mss_world*`) write only the thread's mss_last_error(), since
 * several threads may run them at once. Never NULL; valid until w is
 * destroyed, and overwritten by w's next failure. NULL w: mss_last_error().
 * Threads: it reads w; call it as the other reading calls (not while
 * another thread changes w). */
MSS_API const char* mss_world_last_error(const mss_world* w);

/* The world's current settings (capacities and every parameter) into *out,
 * with the embedding fields it was created with (its user data as set last). */
MSS_API mss_result mss_world_get_def(const mss_world* w, mss_world_def* out);

/* The game's pointer of the world (mss_world_def.user_data, then
 * mss_world_set_user_data), never read by the library; NULL for a NULL
 * world. Not part of the world's state: not saved, not hashed, not undone;
 * a copy (mss_world_copy, mss_world_copy_scene) and a loaded world
 * (mss_world_load) start with NULL; mss_world_load_into keeps it. Thread
 * safety: a read. */
MSS_API void* mss_world_user_data(const mss_world* w);
/* Sets it. Errors: NULL (w). Thread safety: an edit (not while another
 * thread uses w). */
MSS_API mss_result mss_world_set_user_data(mss_world* w, void* user_data);

MSS_API int32_t mss_world_particle_count(const mss_world* w);
MSS_API int32_t mss_world_spring_count(const mss_world* w);
MSS_API int32_t mss_world_particle_capacity(const mss_world* w);
MSS_API int32_t mss_world_spring_capacity(const mss_world* w);

/* ---- Parameters (each validated; on error nothing changes) ---------------- */

/* Replaces every setting at once by *def, as one edit, checked as at
 * creation; its capacities must equal the world's (BAD_VALUE otherwise).
 * Derived springs follow a new K. The setters below are this call for one
 * field. Errors: those of mss_world_create, BAD_VALUE (K / l of a derived
 * spring would overflow; the new gravity times a particle's mass would
 * overflow; with walls, a spring's k (D + l)^2 would, D the box's diagonal,
 * the drag stiffness's k D^2 too; a new contact_epsilon that leaves a
 * particle no room), BAD_WALLS (with walls, new walls or has_walls: a
 * particle's radius would not fit the box: 2 (r + eps) >= its width or
 * height),
 * NO_MEMORY (the scratch of a new integrator). The embedding fields of *def
 * are ignored: the job system is fixed at creation, the user data has
 * mss_world_set_user_data. Thread safety: an edit. */
MSS_API mss_result mss_world_set_def(mss_world* w, const mss_world_def* def);

/* Setting `id` (MSS_SETTING_ID_<name>) from its row's `count` doubles, as
 * mss_def_set_setting reads them, then mss_world_set_def: the one setter of
 * every row that can change (a FIXED row is refused with BAD_VALUE, as is an
 * id outside the table). On error nothing changes, and the message names the
 * setting and the value. Thread safety: an edit.
 * mss_world_set_<name> below are shorthands of this call for one row each. */
MSS_API mss_result mss_world_set_setting(mss_world* w, int32_t id, const double* values);

/* One setter per row that can change, generated from MSS_SETTINGS_TABLE:
 * mss_world_set_<name>(w, value) is mss_world_set_setting for that row, with
 * the value in its row's C type (INT32, BOOL, DOUBLE, ENUM), as two doubles
 * (VEC2: x, y) or through a pointer (BOX, never NULL). The rows, their units
 * and ranges are the table's:
 *   mss_world_set_gravity(w, gx, gy)         m/s^2
 *   mss_world_set_has_walls(w, on)           walls on or off (the box is kept)
 *   mss_world_set_walls(w, &box)             m; sets the box only
 *   mss_world_set_restitution(w, e)          [0, 1]
 *   mss_world_set_contact_epsilon(w, eps)    >= 0, m
 *   mss_world_set_friction(w, mu)            >= 0
 *   mss_world_set_wall_contact(w, rule)      an mss_wall_contact
 *   mss_world_set_integrator(w, integrator)  an mss_integrator
 *   mss_world_set_point_damping(w, c_p)      >= 0, N s/m
 *   mss_world_set_spring_damping(w, c_s)     >= 0, N s/m
 *   mss_world_set_stiffness(w, K)            > 0, N: every derived spring
 *                                            gets k = K / l at once
 *   mss_world_set_drag_stiffness(w, k)       > 0, N/m
 *   mss_world_set_substeps(w, n)             [1, MSS_MAX_SUBSTEPS]
 *   mss_world_set_auto_substeps(w, on)
 *   mss_world_set_threads(w, n)              [0, MSS_THREADS_MAX]
 *   mss_world_set_flush_subnormals(w, on)
 *   mss_world_set_collisions(w, on)          particle-particle contact
 *   mss_world_set_contact_passes(w, n)       [1, 1000]
 * Errors: NULL (w, or a BOX pointer), and those of mss_world_set_setting; on
 * error nothing changes. Thread safety: an edit. (A FIXED row, a capacity,
 * has none.) */
#define MSS_SETTER_IF_MSS_SETTING_PLAIN(decl) decl
#define MSS_SETTER_IF_MSS_SETTING_RUNTIME(decl) decl
#define MSS_SETTER_IF_MSS_SETTING_MIN_OPEN(decl) decl
#define MSS_SETTER_IF_MSS_SETTING_HASH_IF_SET(decl) decl
#define MSS_SETTER_IF_MSS_SETTING_FIXED(decl)
#define MSS_SETTER_IF_MSS_SETTING_FIXED_HASH_IF_SET(decl)
#define MSS_SETTER_ARGS_MSS_SETTING_INT32(ctype) ctype value
#define MSS_SETTER_ARGS_MSS_SETTING_BOOL(ctype) ctype value
#define MSS_SETTER_ARGS_MSS_SETTING_DOUBLE(ctype) ctype value
#define MSS_SETTER_ARGS_MSS_SETTING_ENUM(ctype) ctype value
#define MSS_SETTER_ARGS_MSS_SETTING_VEC2(ctype) double x, double y
#define MSS_SETTER_ARGS_MSS_SETTING_BOX(ctype) const ctype* value
/* The flags of a row with a setter are one of the names above (a table row
 * whose flags are an expression fails to compile here, by design). */
#define MSS_SETTER_DECLARE_(name, kind, ctype, def, lo, hi, flags, unit, names, doc) \
  MSS_SETTER_IF_##flags(MSS_API mss_result mss_world_set_##name(mss_world* w, MSS_SETTER_ARGS_##kind(ctype));)
MSS_SETTINGS_TABLE(MSS_SETTER_DECLARE_)
#undef MSS_SETTER_DECLARE_

/* ---- Particles ------------------------------------------------------------ */

/* Adds one particle; its index (0, 1, 2, ...) goes to *out_index (may be NULL).
 * Errors: NULL, NOT_FINITE, BAD_MASS (also a mass whose weight m g would
 * overflow under the world's gravity), BAD_RADIUS (also, with walls, one that
 * does not fit the box: 2 (r + eps) >= its width or height), FULL,
 * DRAG_ACTIVE.
 * Each add is one edit of the history, which copies the scene (O(n + m)):
 * build large scenes with the batch calls below, or switch the history off
 * while building (mss_world_set_history_limits(w, 0, 0)). */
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
 * length or stiffness; with walls, a k whose energy bound k (D + l)^2 in the
 * box overflows, D its diagonal), ZERO_LENGTH (derived stiffness with rest length 0),
 * FULL, DRAG_ACTIVE, NO_MEMORY (the duplicate table, which grows with the
 * springs, could not grow). */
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
MSS_API const uint8_t* mss_world_derived_flags(const mss_world* w);
MSS_DEPRECATED("renamed mss_world_derived_flags")
MSS_API const uint8_t* mss_world_derived(const mss_world* w);

/* Changes spring s: a rest length >= 0 (m) and an explicit stiffness k >= 0
 * (N/m), or, with _derived, k = K / rest_length (which must then be > 0).
 * Errors as mss_world_add_spring, and DRAG_ANCHOR (the drag spring). */
MSS_API mss_result mss_world_set_spring_stiffness(mss_world* w, int32_t s, double rest_length, double stiffness);
MSS_API mss_result mss_world_set_spring_derived(mss_world* w, int32_t s, double rest_length);
MSS_DEPRECATED("use mss_world_set_spring_stiffness or mss_world_set_spring_derived")
MSS_API mss_result mss_world_set_spring(mss_world* w, int32_t s, double rest_length, int derived, double stiffness);

/* ---- Removing particles and springs -------------------------------------- */

/* The index rule: a removal compacts the arrays and what stays keeps its
 * order. Removing particle i moves every particle above i down by one
 * (new = old - 1 for old > i) and removes every spring attached to i; each
 * spring that stays moves down by the number of removed springs before it,
 * and its ends are renumbered by the particle rule, its rest length,
 * stiffness and derived flag carried along. Removing spring j moves the
 * springs above j down by one; particles do not move. Indices held from
 * before a removal are stale: translate them through the maps.
 *
 * The maps are optional outputs (NULL: not wanted): map[old] = new index, or
 * -1 for a removed item, for every index before the call, so particle_map
 * needs particle_map_len >= mss_world_particle_count() and spring_map
 * spring_map_len >= mss_world_spring_count(), both as they were before the
 * call (BAD_VALUE otherwise; the needed length is that count). They are
 * written only when the call succeeds.
 *
 * Each removal is one edit of the history (mss_world_undo_edit brings the
 * scene back bit for bit, redo removes again). It is refused during a drag
 * (DRAG_ACTIVE, as undo is), so neither the drag anchor nor its spring can
 * be removed, and the dragged particle cannot go while held. Removing the
 * last particle leaves an empty world. The backup (B / U) and the initial
 * scene are not changed: the backup holds rows by index, so after a removal
 * restore_backup puts them on the particles now at those indices; take a
 * new backup. Cost O(n + m), no allocation (the duplicate-spring table may
 * shrink). Errors: NULL (w), DRAG_ACTIVE, BAD_INDEX (i outside [0,
 * particle_count) or j outside [0, spring_count)), BAD_VALUE (a map shorter
 * than its count); on error nothing changed. Not thread-safe: an edit (see
 * "Threads" above). */
MSS_API mss_result mss_world_remove_particle(mss_world* w, int32_t i, int32_t* particle_map,
                                             int32_t particle_map_len, int32_t* spring_map,
                                             int32_t spring_map_len);
MSS_API mss_result mss_world_remove_spring(mss_world* w, int32_t j, int32_t* spring_map, int32_t spring_map_len);

/* ---- Stepping ------------------------------------------------------------- */

/* Advances the world by dt seconds in `substeps` equal sub-steps of the
 * world's integrator, applying the walls after every sub-step.
 * Errors: NULL, BAD_STEP (dt not finite or <= 0, substeps outside [1,
 * MSS_MAX_SUBSTEPS]: one call does at most a million sub-steps, so a call
 * has a bound on its time; call again for more), BAD_STATE (a value written
 * through a state array is invalid, or one the settings cannot simulate, as
 * add_particle refuses it; nothing moved), UNSTABLE (a value went
 * non-finite, a particle's kinetic or gravity energy overflowed, or the
 * energy ran away while the energy guard is on: the state before the call is
 * restored), NOT_CONVERGED (implicit Euler's solve did not reach its
 * tolerance: restored too; see mss_world_solver_info), NO_MEMORY (the
 * first step with contacts makes their grid, and the first step after edits
 * the history keeps as deltas takes its one snapshot of the scene, "Edit
 * history" below: when either cannot be allocated, nothing changed). */
MSS_API mss_result mss_world_step(mss_world* w, double dt, int32_t substeps);

/* Interrupting a long step: fn(user) is called from within mss_world_step
 * (and so mss_world_step_auto and mss_world_step_frame), on the stepping
 * thread, before every sub-step whose number is a positive multiple of
 * `every` (every >= 1); when it returns true the step stops there and
 * returns INTERRUPTED, the one error that does not leave the world as it
 * was: it holds the state of the last whole sub-step (as if the call had
 * asked for that many sub-steps of the same length dt / substeps), unless
 * that state is not finite (then UNSTABLE, the state before the call
 * restored). The message names the sub-steps done. fn NULL (the default)
 * turns it off and costs nothing. An application uses it to honour Ctrl+C
 * (the Python bindings check for signals); fn must not call into w.
 * Asked more often than every MSS_WAVE_SUBSTEPS sub-steps, it cuts the
 * step's waves shorter (below). Errors: NULL (w), BAD_VALUE (fn with
 * every < 1). Not thread-safe: a setter (see "Threads" above). */
typedef bool (*mss_interrupt_fn)(void* user);
MSS_API mss_result mss_world_set_interrupt(mss_world* w, mss_interrupt_fn fn, void* user, int32_t every);

/* Threads: with the setting `threads` above 1 (0: one per core) a step cuts
 * the springs into that many parts, one per thread, which the world creates
 * at its first such step and keeps until it is destroyed (none is made per
 * step). The result is the same, bit for bit, for every thread count and on
 * every SIMD width: each particle's force is its external force plus its
 * springs' forces summed in one order, fixed by the springs alone (the
 * step's own order of them, docs/physics.md 2.0), whatever the cut. A world
 * of fewer springs than MSS_PARALLEL_MIN_SPRINGS steps on one thread, where
 * it is faster; so does one whose threads could not be made, or whose plan
 * for them could not get its memory, and one in a process forked from the
 * one that made them. */
#define MSS_PARALLEL_MIN_SPRINGS 4096

/* Semi-implicit Euler on one thread runs up to this many sub-steps of a
 * call in one sweep over the springs (a wave: each sub-step right behind
 * the one before, the same bits as one by one, docs/physics.md 2.0); a
 * wave ends where the interrupt callback is asked, and with walls a step
 * goes in waves only while no particle reaches a wall. */
#define MSS_WAVE_SUBSTEPS 4

/* Steps dt with the fewest sub-steps n <= max_substeps that keep dt / n at or
 * below safety * mss_world_max_stable_dt(), and checks the frame: the energy
 * the scene holds above its lowest reachable gravity potential cannot rise
 * within a frame, so a frame that raises it by more than 5% (of itself, or
 * of its value after the last edit if larger), or above twice that value,
 * is taken back and run with twice the sub-steps, up to max_substeps. The
 * estimate is linear; it is taken at the frame's start and again at the
 * state the frame reached, and when that one asks for a finer step (springs
 * compressed within the frame) the frame is taken back and run with the
 * count it asks for. So a kept frame ends at a state its sub-step is stable
 * for, and never heats the scene past the check. n goes to *out_substeps
 * (may be NULL). safety in (0, 1]. Costs two energy passes and one more
 * estimate per frame on top of the steps (mss_world_auto_info reports the
 * reruns). Errors: those of mss_world_step, BAD_VALUE (safety, or
 * max_substeps outside [1, MSS_MAX_SUBSTEPS]), SUBSTEP_CAP (no
 * n <= max_substeps is below the estimate; nothing moved), UNSTABLE (even
 * max_substeps heated the frame; the state before it was restored). */
MSS_API mss_result mss_world_step_auto(mss_world* w, double dt, double safety, int32_t max_substeps,
                                       int32_t* out_substeps);
/* The safety the bindings and the viewer use unless told otherwise, and the
 * bindings' cap on the sub-step count. */
#define MSS_AUTO_SAFETY_DEFAULT 0.9
#define MSS_AUTO_MAX_SUBSTEPS_DEFAULT 1000

/* Steps one frame of dt seconds the way the world's settings say:
 * mss_world_step_auto(w, dt, MSS_AUTO_SAFETY_DEFAULT,
 * MSS_AUTO_MAX_SUBSTEPS_DEFAULT, out_substeps) when auto_substeps is on, else
 * mss_world_step(w, dt, substeps). This is how the viewer and Python's
 * World.step(dt) step, so a scene file that holds the settings reopens
 * stepping as it was saved. The count used goes to *out_substeps (may be
 * NULL). Errors: those of the call it makes. */
MSS_API mss_result mss_world_step_frame(mss_world* w, double dt, int32_t* out_substeps);

/* The largest stable sub-step (s) of the world's integrator for the current
 * scene, from the Gershgorin bound on omega_max with damping included. It
 * depends on the current state too: a spring compressed below half its rest
 * length is stiffer sideways (k (l / L - 1)) than along itself and counts so.
 * INFINITY for a scene with nothing that limits the step (or an integrator
 * that is unconditionally stable); 0 when no step is stable (explicit Euler
 * on an undamped spring) or a mass written through the array is invalid.
 * Cost: one pass over springs and particles; no allocation (its working
 * memory, 2 doubles per particle of capacity, is the world's, allocated at
 * creation). Thread safety: as every const function, it may run on several
 * threads at once; they take that memory one at a time. What it
 * promises: a sub-step at or below it does not grow the small oscillations
 * about the current state; not that a run at it
 * stays stable, since a scene that moves leaves that linear range (springs
 * compressed under gravity, contacts): the energy guard (on by default) and
 * mss_world_step_auto check what it cannot. */
MSS_API double mss_world_max_stable_dt(const mss_world* w);

/* The implicit integrator's last step: how its Newton iterations and their
 * conjugate-gradient solves went (the worst of its sub-steps), and the
 * energy it changed. A sub-step minimises backward Euler's incremental
 * potential Phi (docs/physics.md 2.4): Newton's iterations end when
 * |grad Phi| is below 1e-9 of its value at the sub-step's start, or when no
 * step along a solved direction lowers Phi (its minimum to rounding); each
 * solve ends when its residual is below min(0.1, (|grad Phi| / start)^(1/2))
 * of |grad Phi|, or at its cap. A sub-step that reaches neither end within
 * 50 Newton iterations, or whose solve hits its cap, is not converged: the
 * step is undone and returns NOT_CONVERGED. Zero before any implicit step. */
typedef struct mss_solver_info {
  int32_t iterations;            /* conjugate-gradient iterations of the sub-step that took the most (all its Newton iterations) */
  int32_t max_iterations;        /* the cap of one solve: twice the free particles' unknowns, at least 400 */
  int32_t newton_iterations;     /* Newton iterations of the sub-step that took the most */
  int32_t max_newton_iterations; /* their cap */
  double residual;               /* the largest |grad Phi| at a sub-step's end relative to its start */
  double energy_change;          /* J: kinetic + spring + gravity after the step less before it */
  bool converged;                /* every sub-step reached the tolerance (or Phi's minimum to rounding) */
} mss_solver_info;
MSS_API mss_result mss_world_solver_info(const mss_world* w, mss_solver_info* out);

/* How the last mss_world_step_auto call went (also through
 * mss_world_step_frame with auto_substeps on): the count the estimate picked
 * at the frame's start, the reruns with twice the sub-steps after a frame
 * heated the scene, the reruns because the estimate taken again at the state
 * the frame reached asked for more sub-steps (springs compressed within the
 * frame), the count the frame finally used, and the ratio of the
 * scene's energy above its lowest reachable gravity potential after the
 * frame to before it. A damped scene with no drag is held to losing
 * energy: a kept frame's ratio is at most 1 plus rounding (1e-12 of the
 * energy and its reference), and held_to_loss says so; an undamped one may
 * rise within the 5% the check allows (its energy swings within a period
 * under any explicit step). Zero before any automatic step; a refused call
 * (BAD_VALUE, SUBSTEP_CAP before stepping) leaves it as it was. */
typedef struct mss_auto_info {
  int32_t estimated;  /* sub-steps from the stable-step estimate at the frame's start */
  int32_t retries;    /* reruns with twice the sub-steps after the frame heated the scene */
  int32_t reestimates; /* reruns because the estimate at the frame's end asked for a finer step */
  int32_t substeps;   /* sub-steps the frame used (0 when it ended UNSTABLE) */
  double energy_ratio; /* energy after / before the frame, of the run that was kept */
  bool held_to_loss;   /* damped and not dragged: no kept frame gains energy beyond rounding */
} mss_auto_info;
MSS_API mss_result mss_world_auto_info(const mss_world* w, mss_auto_info* out);

/* The Gershgorin bound on the highest angular frequency, rad/s (0 for no
 * springs). No allocation: the working memory of mss_world_max_stable_dt. */
MSS_API double mss_world_omega_max(const mss_world* w);

/* Energy guard: when on, a step is reported UNSTABLE and undone when the
 * energy the scene holds above its lowest reachable gravity potential
 * (kinetic + spring + gravity - floor; walls and damping only lower it)
 * exceeds `factor` times its value at the reference. The reference is taken
 * at the first step after the guard is set and again after every edit made
 * through the API (writes through the state arrays are not seen: set the guard
 * again after them). The floor puts every free particle at the box corner
 * furthest along gravity (or where it is, if lower); with no walls it is the
 * lowest particle of the reference. The reference also adds the work gravity
 * does over the scene's size (its bounding-box diagonal, at least 1 m), so a
 * scene at rest still has a scale. factor > 1. On by default
 * (MSS_ENERGY_GUARD_DEFAULT_ON: a blow-up stops with UNSTABLE rather than
 * running on silently); it costs one energy pass over the particles and
 * springs per call, O(n + m), whatever the sub-step count
 * (docs/benchmarks.md measures it), and nothing when off. It only observes:
 * a step it lets through has the bits it would have with the guard off. The
 * UNSTABLE message names the energy ratio, the sub-step, the largest stable
 * sub-step (mss_world_max_stable_dt) and a cure (mss_world_step_auto, or a
 * sub-step count). */
#define MSS_ENERGY_GUARD_DEFAULT_ON 1        /* a new world's guard, and a loaded scene's without the line */
#define MSS_ENERGY_GUARD_DEFAULT_FACTOR 10.0 /* the factor of a world that never set one */
MSS_API mss_result mss_world_set_energy_guard(mss_world* w, bool on, double factor);

/* ---- Editing -------------------------------------------------------------- */

/* The index of the particle nearest (x, y) within `radius` (distance <=
 * radius) into *out_index, or -1 when none is. The drag anchor is never picked. */
MSS_API mss_result mss_world_pick(const mss_world* w, double x, double y, double radius, int32_t* out_index);
#define MSS_PICK_RADIUS_DEFAULT 0.25 /* m: the course's pick radius (eps) */

/* The index of the spring whose segment (between its two ends' current
 * positions) is nearest (x, y) within `radius` m (distance <= radius) into
 * *out_index, ties to the lower index, or -1 when none is. The drag spring
 * is never picked. Errors (both picks): NULL (w, out_index), NOT_FINITE (x,
 * y, radius), BAD_VALUE (radius < 0); *out_index is unchanged on error.
 * Reads only: safe from several threads (see "Threads" above). O(m). */
MSS_API mss_result mss_world_pick_spring(const mss_world* w, double x, double y, double radius,
                                         int32_t* out_index);

/* Adds particle p and a spring from every particle whose centre is within
 * `radius` m of p's (distance <= radius, nailed ones too) to it, as ONE edit
 * of the history (one undo removes the particle and all its springs). Each
 * spring's rest length is that distance and its stiffness derived, K / l
 * (as mss_world_add_spring's defaults); they are added in the order of the
 * particles' indices, as the last *out_springs springs. The new particle's
 * index goes to *out_index, the number of springs to *out_springs (either
 * may be NULL). All or none: errors as mss_world_add_particle (NULL, p's
 * values, FULL, DRAG_ACTIVE), NOT_FINITE or BAD_VALUE (radius not finite or
 * < 0), and for a spring as mss_world_add_spring: ZERO_LENGTH (a particle at
 * p's very position), BAD_VALUE (K / l overflows, or its energy in the
 * box), FULL (the springs), NO_MEMORY; the world is then unchanged. O(n).
 * Not thread-safe with other calls on w (an edit). */
MSS_API mss_result mss_world_add_linked_particle(mss_world* w, const mss_particle_def* p, double radius,
                                                 int32_t* out_index, int32_t* out_springs);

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
 * last particle, and adding or removing particles or springs during a drag
 * is refused (DRAG_ACTIVE). The world keeps a slot free for the anchor, so a full world
 * can still be dragged. Errors: NULL, BAD_INDEX, NOT_FINITE, DRAG_ACTIVE
 * (begin while dragging), NO_DRAG (move or end with none), NO_MEMORY. */
MSS_API mss_result mss_world_begin_drag(mss_world* w, int32_t i, double x, double y);
MSS_API mss_result mss_world_drag_to(mss_world* w, double x, double y);
MSS_API mss_result mss_world_end_drag(mss_world* w);
/* The particle being dragged, or -1. */
MSS_API int32_t mss_world_drag_target(const mss_world* w);

/* Backup (the specification's B): copies every particle's position and
 * velocity (not nails, not springs). Restore (its U): puts them back for the
 * particles that existed at the backup (a nailed particle keeps zero
 * velocity); the backup stays for another restore. Not to be confused with
 * the edit history's mss_world_undo_edit. Errors: NULL, DRAG_ACTIVE,
 * NO_BACKUP (restore before any backup). */
MSS_API mss_result mss_world_backup(mss_world* w);
MSS_API mss_result mss_world_restore_backup(mss_world* w);
MSS_API bool mss_world_has_backup(const mss_world* w);
MSS_DEPRECATED("renamed mss_world_restore_backup")
MSS_API mss_result mss_world_undo(mss_world* w);

/* The initial scene: mss_world_mark_initial() records the whole scene
 * (particles, springs, nails and every parameter); the first mss_world_step()
 * records it by itself if it was never marked. mss_world_restore_initial()
 * (the specification's I, "initialize") brings it back; with none recorded it
 * empties the world and restores the parameters the world was created with.
 * The backup is kept. During a drag, mark_initial leaves the anchor and its
 * spring out; restore_initial is refused. Errors: NULL, DRAG_ACTIVE
 * (restore_initial only), NO_MEMORY (restore_initial: the scratch of its
 * integrator or the duplicate table; nothing changed). */
MSS_API mss_result mss_world_mark_initial(mss_world* w);
MSS_API mss_result mss_world_restore_initial(mss_world* w);
MSS_DEPRECATED("renamed mss_world_restore_initial")
MSS_API mss_result mss_world_initialize(mss_world* w);

/* true once an initial scene is recorded (mark_initial, or the first step). */
MSS_API bool mss_world_has_initial(const mss_world* w);

/* The backup, for saving it: its particle count into *out_n and its
 * positions and velocities (2 n doubles each, interleaved x, y; m and m/s)
 * into *out_x and *out_v, pointers into the world that stay valid until
 * mss_world_destroy (the next backup or set_backup changes what they hold).
 * The count is that of the particles at the backup, which may exceed the
 * particle count now (removals do not change the backup). Reads only: safe
 * from several threads. Errors: NULL, NO_BACKUP (none was taken); the
 * outputs are unchanged on error. */
MSS_API mss_result mss_world_get_backup(const mss_world* w, int32_t* out_n, const double** out_x,
                                        const double** out_v);

/* Makes the backup the positions x and velocities v (2 n doubles each, as
 * above) of n particles, as if mss_world_backup had taken them; what
 * mss_world_get_backup gave of another world gives it back bit for bit. x and
 * v may be NULL when n is 0. Not an edit. Errors: NULL, BAD_VALUE (n outside
 * [0, particle capacity]), NOT_FINITE (a value that is NaN or infinite; the
 * message names the particle and the value); on error the backup is as it
 * was. */
MSS_API mss_result mss_world_set_backup(mss_world* w, int32_t n, const double* x, const double* v);

/* The scene mss_world_restore_initial would restore, as scene file text
 * written as mss_world_save_text writes it (its energy_guard line is the
 * world's): the initial scene when one is recorded, else the creation
 * settings with no particles and no springs (mss_world_has_initial tells
 * which). Reads only: safe from several threads. Errors: NULL, BAD_STATE
 * (the initial scene holds a value the loader would refuse: one written
 * through a state array before it was marked), BAD_VALUE (a capacity over
 * MSS_SCENE_MAX_CAPACITY), FULL (buf too small; *out_len still set). */
MSS_API mss_result mss_world_save_initial_text(const mss_world* w, char* buf, size_t size, size_t* out_len);

/* Reads scene file text as what mss_world_restore_initial restores, leaving
 * the scene, the backup, the energy guard and the history as they are (the
 * text's capacity and energy_guard lines are not used): with marked, the
 * text's scene becomes the initial scene (mss_world_has_initial true); without,
 * the text's settings become the creation settings restore_initial restores
 * when no initial scene is recorded (has_initial false; the text must hold no
 * particles or springs). With mss_world_save_initial_text and has_initial of
 * another world it gives that world's initial scene back bit for bit. The
 * text is checked completely first; on error the world is as it was and err
 * (as for the scene files) names the line. Errors: those of
 * mss_world_load_text_into; BAD_VALUE also for particles or springs in a text
 * read unmarked. */
MSS_API mss_result mss_world_load_initial_text(mss_world* w, const char* text, size_t len, bool marked, char* err,
                                               size_t err_size);

/* A complete, independent copy of src into *out (NULL on error): a new world
 * of src's capacities with its settings and creation settings, its scene
 * (positions, velocities, masses, radii, nails, springs), its backup, its
 * initial scene, its energy guard (on, factor and the reference it took),
 * the automatic step's reference and last report (mss_world_auto_info) and
 * the last step's solver report: stepping the copy gives the bits stepping
 * src gives, and mss_world_hash of the copy equals src's. A drag in progress
 * is copied as it is (the copy is dragging the same particle, with the same
 * anchor and spring; end it there on its own). Not copied: the edit history
 * (the copy's starts empty, with src's limits and recording switch), the
 * interrupt callback (none is set), the worker threads (the copy makes
 * its own at its first step that uses them) and the user data (NULL in the
 * copy). The job system (mss_world_def.enqueue_task, types.h) is src's.
 * Apart from that job system the two worlds share nothing.
 * Reads only src: safe from several threads, as the other const calls.
 * Errors: NULL, NO_MEMORY. O(n + m) time and src's memory again. */
MSS_API mss_result mss_world_copy(const mss_world* src, mss_world** out);

/* A new world holding only src's scene and settings, with capacities of
 * exactly its particles (at least 1) and springs, into *out (NULL on
 * error): the world a load of src's scene text gives, bit for bit, without
 * the text. No backup, no initial scene, the edit history off, the energy
 * guard as src's (on, factor) with its reference and the automatic step's
 * taken again at the first step; a drag's anchor and spring are left out, as
 * a save leaves them. Stepping it gives src's bits (the bindings' rollouts
 * step such copies: a sweep of ten thousand worlds holds ten thousand scenes,
 * not ten thousand capacities). Reads only src, as the other const calls.
 * Errors: NULL, NO_MEMORY. */
MSS_API mss_result mss_world_copy_scene(const mss_world* src, mss_world** out);

/* ---- The default scene ---------------------------------------------------- */

/* The specification's default scene, the same in C, Python and the viewer:
 * a nailed particle at (MSS_DEFAULT_CHAIN_NAIL_X, MSS_DEFAULT_CHAIN_NAIL_Y)
 * and MSS_DEFAULT_CHAIN_FREE free particles MSS_DEFAULT_CHAIN_SPACING m apart
 * to its right (held out horizontally, so it swings and bounces), each of the
 * default mass and radius, joined in a chain by springs with k = K / l. Use it
 * in a world with the default settings and walls (-aspect, -1, aspect, 1).
 * The first index goes to *out_first (may be NULL). Errors: NULL, FULL,
 * BAD_VALUE (K / l would overflow), DRAG_ACTIVE; all or nothing. */
#define MSS_DEFAULT_CHAIN_FREE 4
#define MSS_DEFAULT_CHAIN_SPACING 0.15
#define MSS_DEFAULT_CHAIN_NAIL_X (-0.3)
#define MSS_DEFAULT_CHAIN_NAIL_Y 0.6
MSS_API mss_result mss_world_add_default_chain(mss_world* w, int32_t* out_first);

/* ---- Observing ------------------------------------------------------------ */

MSS_API mss_result mss_world_energy(const mss_world* w, mss_energy* out);

/* A 64-bit FNV-1a hash of the whole world: counts, every state and spring
 * array, every parameter (but the thread count, which changes no result),
 * the drag and the backup. Equal worlds hash equal. */
MSS_API uint64_t mss_world_hash(const mss_world* w);

/* true when every free particle is inside the walls by at least its radius
 * (always true with no walls). */
MSS_API bool mss_world_inside_walls(const mss_world* w);

/* ---- Scene files (docs/scene-format.md) ---------------------------------- */

/* A scene file is UTF-8 text: a version line "mss-scene 3", one line per
 * setting of MSS_SETTINGS_TABLE, then every particle (with its collision
 * group) and spring, then every obstacle, then "end" (version 1 and 2
 * files, which have no groups and no obstacles, load too). Doubles are written
 * as C99 hex floats (%a), so a save and a load give back every value bit for
 * bit; a saved file ends with a checksum line that the loader verifies
 * (docs/scene-format.md). The functions below never change a world when they fail; `err`
 * (err_size bytes, may be NULL with err_size 0) then receives a full sentence
 * such as "scene.mss:12: particle 3: mass -1 must be > 0". */
#define MSS_SCENE_VERSION 3
/* Largest capacity a scene file may ask for (particles and springs each):
 * the settings' own bound, MSS_MAX_CAPACITY, for every version of the file
 * (obstacles: the obstacle_capacity row's, MSS_MAX_OBSTACLES). */
#define MSS_SCENE_MAX_CAPACITY MSS_MAX_CAPACITY
/* Longest line a scene file may have, in bytes, without its line break. */
#define MSS_SCENE_MAX_LINE 4096

/* Writes the scene of `w` (settings, particles, springs, obstacles; during a
 * drag the anchor and its spring are left out) to `path`. On POSIX systems the text
 * goes to a temporary file of its own beside `path` ("<path>.tmp.XXXXXX",
 * the name cut to fit the file system's name limit when `path`'s is long;
 * created exclusively, never through a link), which is synced, given the
 * permissions of the file it replaces (less setuid, setgid and sticky),
 * renamed over `path`, and the directory synced: a crash, a kill, a full
 * disk or another process saving the same path never leaves a torn file
 * (each published file is whole; the last rename wins). A kill mid-save can
 * leave that temporary file behind. Errors: NULL, BAD_STATE (a value written
 * through a state array is invalid, or one the settings cannot simulate: a
 * weight m g that overflows, a radius that does not fit the walls, an
 * obstacle mss_world_add_obstacle would refuse; the file would not load, so
 * nothing is written; err names the particle or obstacle and the value),
 * BAD_VALUE (a capacity over MSS_SCENE_MAX_CAPACITY), FILE_IO (err
 * says what failed and why, from errno; a `path` that exists and is not a
 * regular file, such as a device, a FIFO, a socket or a directory, is
 * refused and left as it is), NO_MEMORY. */
MSS_API mss_result mss_world_save(const mss_world* w, const char* path, char* err, size_t err_size);

/* The same text into `buf` (size bytes, NUL-terminated when it fits). The
 * length of the whole text (without the NUL) goes to *out_len, so a first
 * call with size 0 tells how much to allocate. buf may be NULL when size is
 * 0. Errors: NULL, BAD_STATE, FULL (buf too small; *out_len still set). */
MSS_API mss_result mss_world_save_text(const mss_world* w, char* buf, size_t size, size_t* out_len);

/* Reads a scene file into a new world of the file's capacities, to *out
 * (set to NULL on error). The whole file is checked before the world is
 * created. Errors: NULL, FILE_IO, FILE_FORMAT (syntax, truncation, unknown
 * version, absurd sizes), NOT_FINITE, BAD_MASS, BAD_RADIUS, BAD_VALUE,
 * BAD_INDEX, SELF_SPRING, DUPLICATE, ZERO_LENGTH, BAD_WALLS, BAD_INTEGRATOR,
 * FULL (more particles, springs or obstacles than the file's capacity),
 * NO_MEMORY. A file holds no embedding fields (types.h): the new world has
 * no job system and no user data; a load into a world keeps its own. */
MSS_API mss_result mss_world_load(const char* path, mss_world** out, char* err, size_t err_size);
MSS_API mss_result mss_world_load_text(const char* text, size_t len, mss_world** out, char* err,
                                       size_t err_size);

/* Replaces the scene and settings of an existing world by the file's,
 * keeping the world's capacities (the file's capacity lines are not used),
 * its backup, its initial scene and its energy guard setting (the file's
 * `energy_guard` line is used by mss_world_load only). The file is parsed and checked completely first: on any
 * error the world is exactly as it was. The replacement is one edit in the
 * edit history. Errors: those of mss_world_load, FULL (the file has more
 * particles, springs or obstacles than the world can hold), DRAG_ACTIVE. */
MSS_API mss_result mss_world_load_into(mss_world* w, const char* path, char* err, size_t err_size);
MSS_API mss_result mss_world_load_text_into(mss_world* w, const char* text, size_t len, char* err,
                                            size_t err_size);

/* ---- Edit history (undo / redo of edits) ---------------------------------- */

/* Every successful call that changes the scene is an edit and is recorded:
 * adding or removing particles or springs, mss_world_set_spring_*, nail / unnail / toggle /
 * remove all nails, a whole drag (begin to end is one edit), every parameter
 * setter (K, damping, gravity, integrator, walls, restitution, contact
 * epsilon, drag stiffness), mss_world_restore_backup (U), mss_world_restore_initial and
 * mss_world_load_into. A call that changes nothing (nailing a nailed
 * particle, setting K to its value) records nothing. Stepping is not an edit,
 * nor are writes through the state arrays, backup, mark_initial or the energy
 * guard. Edits made during a drag belong to the drag's edit.
 *
 * Each recorded edit keeps what brings back the scene as it was just before
 * it: particles (positions and velocities included), springs, obstacles and
 * parameters. mss_world_undo_edit() brings that scene back bit for bit (the
 * motion since the edit is undone too) and keeps the scene it replaced for
 * mss_world_redo_edit(), which brings it back bit for bit; undo and redo are
 * exact inverses, and stepping between them changes nothing about that. A
 * new edit clears the redo steps. The backup (B / U), the initial scene and
 * the energy guard setting are not part of the history.
 *
 * What a level holds is the edit's size, not the scene's: adding particles,
 * springs or obstacles keeps their counts (O(1); its undo keeps the rows it
 * takes away, for the redo), a nail, unnail, toggle or collision group keeps
 * that particle's row, and a parameter setter keeps the settings before it
 * (the derived stiffness k = K / l is rebuilt from them; the setter's own
 * check is O(m)). Every other edit keeps a snapshot of the whole scene, O(n +
 * m). Those small levels are deltas from the scene as it is now, so the
 * first step, drag move or unrecorded edit after them takes one snapshot of
 * the scene for all of them: building a scene by single calls with the
 * history on costs O(1) a call and one snapshot at the first step.
 * Writes through the state arrays are not edits and are not recorded: an
 * undo of an add, nail or setter made before them, with no step or other
 * edit between, keeps what they wrote.
 *
 * Memory is bounded: at most `max_levels` levels (undo plus redo) using at
 * most `max_bytes` in all (levels, snapshots and their index); a snapshot
 * takes 53 bytes per particle, 25 per spring and 41 per obstacle, plus a
 * small header, and a level a few hundred bytes besides. When a new level
 * does not fit, the oldest ones are dropped. An edit too large for even one
 * level is not recorded and clears the redo steps, and the snapshot a step
 * would take for the levels before it, when it does not fit, drops them; an
 * undo or redo that would have to drop the current scene because it does not
 * fit is refused (HISTORY_BOUND), so nothing is ever lost to the bound but
 * what could not be kept at all.
 * Defaults: MSS_HISTORY_DEFAULT_LEVELS levels, MSS_HISTORY_DEFAULT_BYTES. */
#define MSS_HISTORY_DEFAULT_LEVELS 256
#define MSS_HISTORY_DEFAULT_BYTES ((size_t)64 << 20) /* 64 MiB */
#define MSS_HISTORY_MAX_LEVELS (1 << 20)

typedef struct mss_history_info {
  int32_t undo_levels;   /* edits that mss_world_undo_edit can undo now */
  int32_t redo_levels;   /* undone edits that mss_world_redo_edit can redo now */
  int32_t max_levels;
  bool recording;        /* false while recording is switched off */
  size_t bytes;          /* memory the history holds now, <= max_bytes */
  size_t max_bytes;
} mss_history_info;

/* Undo / redo one edit. Errors: NULL, DRAG_ACTIVE, NO_UNDO / NO_REDO,
 * HISTORY_BOUND (the current scene is too large to keep for the way back),
 * NO_MEMORY (its snapshot could not be allocated). On error nothing changed. */
MSS_API mss_result mss_world_undo_edit(mss_world* w);
MSS_API mss_result mss_world_redo_edit(mss_world* w);

/* Sets the bounds; snapshots beyond them are dropped at once, oldest first.
 * max_levels 0 turns the history off and frees it. Errors: NULL, BAD_VALUE
 * (max_levels outside [0, MSS_HISTORY_MAX_LEVELS], or max_bytes smaller than
 * the index of max_levels levels, 2 * max_levels * sizeof(void*)). */
MSS_API mss_result mss_world_set_history_limits(mss_world* w, int32_t max_levels, size_t max_bytes);

/* Recording on (true, the default) or off. While off, edits are applied but
 * not recorded and the recorded steps are kept as they are: an application
 * uses it for changes that are not the user's (the viewer's walls following
 * its window). Errors: NULL. */
MSS_API mss_result mss_world_set_history_recording(mss_world* w, bool on);

/* Forgets every undo and redo step. Errors: NULL. */
MSS_API mss_result mss_world_clear_history(mss_world* w);

MSS_API mss_result mss_world_history_info(const mss_world* w, mss_history_info* out);

/* ---- Contacts and obstacles (docs/physics.md, 3.2) ----------------------
 *
 * A particle's radius is its contact radius. With the setting `collisions`
 * on, particles collide with each other, except two joined by a spring and
 * two of one nonzero collision group. Static obstacles (segments, circles,
 * boxes: mss_obstacle_kind in types.h) collide with every free particle
 * whatever `collisions` says. Both use the world's restitution and
 * friction: after each sub-step (and after the walls' rule) overlapping
 * pairs are pushed apart to touching, split by inverse mass, and a pair
 * moving together gets a normal impulse reversing the approach speed times
 * the restitution (0 for an approach no faster than twice what the
 * sub-step's own forces, gravity at least, gave it: a resting contact),
 * less Coulomb friction on the tangent speed; `contact_passes` sweeps of
 * the pairs per sub-step, in height order, so every thread count and CPU
 * gives the same bits. A
 * particle's path within the sub-step is swept against every obstacle: none
 * passes through one at any speed. Two particles never pass through each
 * other while their relative displacement in a sub-step stays below the sum
 * of their radii; mss_world_step_auto keeps it there. The scene's edits
 * below are edits of the history (undo, redo) and refuse during a drag
 * (DRAG_ACTIVE); every one checks its arguments first and changes nothing
 * when it refuses. Thread safety: edits; the const reads are reads. */

/* The collision groups, `particle_capacity` long (the first particle_count
 * valid), writable like the other state arrays. */
MSS_API int32_t* mss_world_groups(mss_world* w);
MSS_API const int32_t* mss_world_groups_const(const mss_world* w);
/* Particle i's group (an edit). Errors: NULL, BAD_INDEX, DRAG_ACTIVE. */
MSS_API mss_result mss_world_set_group(mss_world* w, int32_t i, int32_t group);

/* Adds an obstacle of `kind` with MSS_OBSTACLE_GEOMETRY numbers (types.h);
 * its index (0, 1, ...) to *out_index (may be NULL). Errors: NULL,
 * NOT_FINITE (a number of the geometry), BAD_RADIUS (a negative radius, or
 * a circle's that is not > 0), BAD_VALUE (an unknown kind, a segment of
 * zero length and zero radius, a box's half size not > 0), FULL (the
 * world's obstacle_capacity), DRAG_ACTIVE. */
MSS_API mss_result mss_world_add_obstacle(mss_world* w, mss_obstacle_kind kind, const double* geometry,
                                          int32_t* out_index);
/* The same, per kind: a capsule of `radius` around (x0, y0)-(x1, y1); a
 * circle; a box of half sizes hw, hh about (cx, cy), turned by `angle`
 * radians counter-clockwise. */
MSS_API mss_result mss_world_add_segment(mss_world* w, double x0, double y0, double x1, double y1, double radius,
                                         int32_t* out_index);
MSS_API mss_result mss_world_add_circle(mss_world* w, double x, double y, double radius, int32_t* out_index);
MSS_API mss_result mss_world_add_box(mss_world* w, double cx, double cy, double hw, double hh, double angle,
                                     int32_t* out_index);
/* Obstacle i takes a new kind and geometry (a move is one): the errors of
 * add, and BAD_INDEX. */
MSS_API mss_result mss_world_set_obstacle(mss_world* w, int32_t i, mss_obstacle_kind kind, const double* geometry);
/* Removes obstacle i; the ones after it move down by one. Errors: NULL,
 * BAD_INDEX, DRAG_ACTIVE. */
MSS_API mss_result mss_world_remove_obstacle(mss_world* w, int32_t i);
MSS_API int32_t mss_world_obstacle_count(const mss_world* w);
MSS_API int32_t mss_world_obstacle_capacity(const mss_world* w);
/* The obstacles' kinds (an mss_obstacle_kind each) and geometry
 * (MSS_OBSTACLE_GEOMETRY doubles each), obstacle_capacity long, the first
 * obstacle_count valid; change them through the calls above only. */
MSS_API const uint8_t* mss_world_obstacle_kinds(const mss_world* w);
MSS_API const double* mss_world_obstacle_geometry(const mss_world* w);
/* The signed distance of (x, y) from obstacle i's surface (negative
 * inside), m, into *out_distance, and its outward normal there into
 * out_normal (2 doubles; may be NULL). Errors: NULL, BAD_INDEX, NOT_FINITE. */
MSS_API mss_result mss_world_obstacle_distance(const mss_world* w, int32_t i, double x, double y,
                                               double* out_distance, double* out_normal);
/* The obstacle nearest to (x, y) among those whose surface is within
 * `radius` of it, or -1 (*out_index). Errors: NULL, NOT_FINITE, BAD_VALUE
 * (radius < 0). */
MSS_API mss_result mss_world_pick_obstacle(const mss_world* w, double x, double y, double radius,
                                           int32_t* out_index);

/* The contacts of the last sub-step of the last step. */
typedef struct mss_contact_info {
  int64_t particle_pairs;  /* particle pairs that touched (found in the first pass) */
  int64_t obstacle_hits;   /* particle-obstacle contacts, swept ones included */
  int64_t swept;           /* of those, found by the sweep alone (the end was clear) */
  double max_overlap;      /* largest overlap of a particle pair the last pass met (0: it met none), m */
} mss_contact_info;
MSS_API mss_result mss_world_contact_info(const mss_world* w, mss_contact_info* out);
/* The contact list: with a capacity > 0 the step keeps up to that many
 * contacts of its last sub-step (the first pass's pairs in the order they
 * were met, then the obstacle contacts), as index pairs (i, j) with j >= 0
 * a particle and j = -1 - k obstacle k, and the normal impulse of each, N s
 * (>= 0). 0 frees it. Errors: NULL, BAD_VALUE (capacity < 0 or above
 * MSS_MAX_CAPACITY), NO_MEMORY (the old list kept). */
MSS_API mss_result mss_world_set_contact_log(mss_world* w, int32_t capacity);
/* The list: *out_n entries (at most the capacity; *out_total, may be NULL,
 * how many there were), pairs 2 n int32, impulses n doubles; valid until
 * the next step or mss_world_set_contact_log. Errors: NULL. */
MSS_API mss_result mss_world_contact_log(const mss_world* w, int32_t* out_n, int64_t* out_total,
                                         const int32_t** out_pairs, const double** out_impulses);

/* ---- Rollouts: many worlds at once ---------------------------------------- */

/* The frame length (s) a caller that names none steps with: the bindings'
 * World.run and libmss.rollout, 60 frames a second. */
#define MSS_FRAME_DT_DEFAULT (1.0 / 60.0)

/* What mss_rollout records of each world, OR-ed into mss_rollout_def.record. */
#define MSS_RECORD_POSITIONS 1u  /* positions: 2 doubles a particle, m */
#define MSS_RECORD_VELOCITIES 2u /* velocities: 2 doubles a particle, m/s */
#define MSS_RECORD_ENERGY 4u     /* mss_world_energy: kinetic, gravity, spring, total, J */
#define MSS_RECORD_SUBSTEPS 8u   /* the sub-steps the recorded frame used (0 for the start) */

/* Called by mss_rollout on the calling thread (with a job system, see
 * mss_rollout), about every
 * MSS_ROLLOUT_MONITOR_MS milliseconds while it runs, with the frames stepped
 * so far over all worlds and their total (count * frames); returning true
 * stops the rollout: every world stops at its next frame boundary. The
 * bindings check Ctrl+C and move a progress bar here. It must not call into
 * the rollout's worlds. */
typedef bool (*mss_rollout_monitor_fn)(void* user, int64_t frames_done, int64_t frames_total);
#define MSS_ROLLOUT_MONITOR_MS 50

/* A rollout's frames, what it records and where (mss_default_rollout_def
 * gives 0 frames, every 1, MSS_FRAME_DT_DEFAULT, threads 0, no arrays).
 * The record arrays are laid out [world][record][particle]: a world b's
 * record r starts at (b * records + r) * stride particles (records =
 * mss_rollout_records(frames, every)); energy at (b * records + r) * 4
 * doubles, substeps at b * records + r. Record 0 is the state before the
 * first frame, record r the state after r * every frames. The caller sizes
 * them (count * records * stride * 2 doubles for positions and
 * velocities); the library cannot check a pointer's size. */
typedef struct mss_rollout_def {
  int32_t frames;      /* frames each world steps, >= 0 */
  int32_t every;       /* a record every `every` frames, >= 1 */
  double dt;           /* the frame length, s: each frame is mss_world_step_frame(w, dt) */
  const double* dts;   /* NULL, or count frame lengths, one per world, in place of dt (then unused): a sweep over dt */
  int32_t threads;     /* threads the worlds are spread over, [0, MSS_THREADS_MAX]; 0: one per core */
  int32_t stride;      /* particles per record in positions and velocities, >= every world's count */
  uint32_t record;     /* MSS_RECORD_* bits: which of the arrays below are written (each then non-NULL) */
  double* positions;   /* particles past a world's count, and the records after a world stopped, are NaN */
  double* velocities;
  double* energy;
  int32_t* substeps;   /* -1 in the records after a world stopped */
  mss_result* status;  /* count results, required: MSS_OK, or why that world stopped */
  int32_t* frames_done; /* count frames stepped by each world (may be NULL) */
  mss_rollout_monitor_fn monitor; /* may be NULL */
  void* monitor_user;
  /* NULL, or the game's job system (types.h: mss_world_def's fields of the
   * same names, both or neither): it runs the rollout's `threads` parts
   * (0: one per core) instead of the library's own threads; the same bits */
  mss_enqueue_task_fn enqueue_task;
  mss_finish_task_fn finish_task;
  void* user_task_context;
} mss_rollout_def;
MSS_API mss_rollout_def mss_default_rollout_def(void);

/* The records a rollout keeps of each world: frames / every + 1 (record 0,
 * the start, then one every `every` frames); 0 for frames < 0 or every < 1. */
MSS_API int32_t mss_rollout_records(int32_t frames, int32_t every);

/* Steps each of the `count` worlds `frames` frames of dt, each with its own
 * settings (mss_world_step_frame: its sub-steps, or the automatic step), and
 * records them as *def asks. The worlds are spread over `threads` threads
 * (the calling thread one of them), each world stepped whole on one thread
 * (its own threads setting then unused: the same bits on any count), so
 * every world's result is bit for bit the result of stepping it alone with
 * mss_world_step_frame, whatever the thread count and the order the worlds
 * are taken in. A world that fails (BAD_STATE, UNSTABLE, NOT_CONVERGED, ...)
 * stops there with the status its step returned, its message in
 * mss_world_last_error(world) and its state that of its last whole frame;
 * the others go on. When the monitor says stop, each world stops at its next
 * frame (status INTERRUPTED). The worlds are changed (stepped); each world
 * must be a different one, and no other thread may touch one while the
 * rollout runs. A world's interrupt callback (mss_world_set_interrupt) is
 * called on the thread stepping it. With a job system (enqueue_task), the
 * monitor is called by the thread running part 0 while it steps worlds,
 * and once on the calling thread at the end.
 * Returns MSS_OK when every world stepped all its frames, else the status of
 * the first world (by index) that did not, with a message naming it
 * (mss_last_error). Errors before anything is stepped, with nothing written:
 * NULL (worlds, def, status, a world, a record array asked for,
 * enqueue_task without finish_task or the other way round),
 * BAD_VALUE (count < 1, frames < 0, every < 1, threads, stride below a
 * world's particle count, the same world twice), BAD_STEP (dt, or a world's
 * dts, not finite or <= 0), NO_MEMORY. Threads: the worlds are written; see above. */
MSS_API mss_result mss_rollout(mss_world* const* worlds, int32_t count, const mss_rollout_def* def);

#ifdef __cplusplus
}
#endif

#endif /* MSS_MSS_H */

/* SPDX-License-Identifier: MIT */
/* The refusals (errors.c): every failed call's message. Private; not installed. */
#ifndef MSS_ERRORS_H
#define MSS_ERRORS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mss/mss.h"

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
/* UNSTABLE of mss_world_step, with the state before the step already put
 * back: what went wrong (ratio: the energy guard's, the available energy
 * over its reference; a negative ratio: the state went non-finite), the
 * sub-step and the largest stable one at the restored state
 * (mss_world_max_stable_dt), and the cure: the automatic step, or the
 * sub-step count mss__unstable_cure gives. */
mss_result mss__refuse_unstable(mss_world* w, double dt, long substeps, double ratio);
/* The sub-step count an UNSTABLE message advises for a step of dt in
 * `substeps` whose largest stable sub-step is hmax: at least twice the
 * count, and enough to keep dt / n below MSS_AUTO_SAFETY_DEFAULT * hmax;
 * 0 when no count is stable (hmax 0). */
long mss__unstable_cure(double dt, long substeps, double hmax);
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

#endif

/* SPDX-License-Identifier: MIT */
/* The floating-point modes of a step (fp_modes.c). */
#ifndef MSS_FP_MODES_H
#define MSS_FP_MODES_H

#include <stdbool.h>

/* Sets the step's modes (flush: subnormal numbers flushed to zero) and
 * returns the ones it replaced. */
unsigned mss__fp_modes_set(bool flush);
/* The modes in force, as mss__fp_modes_restore takes them. */
unsigned mss__fp_modes_get(void);
/* Puts back modes that mss__fp_modes_set or mss__fp_modes_get returned. */
void mss__fp_modes_restore(unsigned modes);

#endif

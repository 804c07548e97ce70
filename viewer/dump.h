/* SPDX-License-Identifier: MIT */
/* dump: the viewer's state as JSON, for tests and for scripted runs.
 * Doubles are written with 17 significant digits so they read back
 * bit-exactly; a non-finite value (e.g. an infinite stable step) is null.
 * The fields are listed in docs/viewer.md. */
#ifndef MSS_VIEWER_DUMP_H
#define MSS_VIEWER_DUMP_H

#include "app.h"

/* Writes the dump to `path` through out_file (whole or not at all). Returns
 * 0, or -1 with err saying why ("PATH: No space left on device"). */
int dump_state(const app* a, const char* path, char* err, size_t err_size);

#endif

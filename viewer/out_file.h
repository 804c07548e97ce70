/* SPDX-License-Identifier: MIT */
/* out_file: the viewer's own files (screenshots, state dumps) published as
 * scene files are, by the library's one atomic writer
 * (libmss/src/atomic_file.h): written to a temporary file of their own
 * beside the target (PATH.tmp.XXXXXX, created exclusively), synced and
 * renamed over it, so a failed or killed write never leaves a torn file at
 * the target; a target that is not a regular file (a device, a FIFO, a
 * socket, a directory) is refused and left as it is. */
#ifndef MSS_VIEWER_OUT_FILE_H
#define MSS_VIEWER_OUT_FILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct out_file {
  char* tmp; /* the temporary file's name (malloc'ed) */
  FILE* f;   /* open for writing */
} out_file;

/* Opens a temporary file for `path`. Returns 0, or -1 with err set
 * ("PATH: it is a FIFO, not a regular file", errno's text). */
int out_file_open(out_file* o, const char* path, char* err, size_t err_size);

/* Flushes, syncs and closes the file and renames it over `path`; `failed`
 * non-zero (the caller's writing failed, errno says why) removes it instead.
 * Returns 0, or -1 with err holding errno's text; the target is then as it
 * was. */
int out_file_commit(out_file* o, const char* path, int failed, char* err, size_t err_size);

#endif

/* SPDX-License-Identifier: MIT */
/* Files published whole (atomic_file.c): the one writer behind scene files
 * (scene_write.c) and the viewer's screenshots and dumps
 * (viewer/out_file.c). A file is written to a temporary file of its own
 * beside the target and renamed over it only once it is synced, so a reader
 * never opens a torn file and a failed or killed write leaves the target as
 * it was. On POSIX systems the temporary file is PATH.tmp.XXXXXX (mkstemp:
 * a fresh name, created exclusively, never through a link; the name cut to
 * fit the directory's name limit), locked while written; the new file gets
 * the target's permissions without setuid, setgid and sticky (or 0666 less
 * the umask for a new target); a target that is not a regular file (a
 * device, a FIFO, a socket, a directory) is refused and left as it is; the
 * directory is synced after the rename, and temporary files of dead writers
 * of the same target are removed (atomic_file.c). Elsewhere, PATH.tmp,
 * stdio and rename(). Internal: the viewer links the static library and
 * includes this header from libmss/src. Not thread-safe on one
 * mss__atomic_file; distinct ones are independent. */
#ifndef MSS_ATOMIC_FILE_H
#define MSS_ATOMIC_FILE_H

#include <stdio.h>

/* Where a write stopped; the caller words the message (its own prefix),
 * from `error` (errno's value) and, for NOT_REGULAR, `kind`. */
typedef enum mss__atomic_stage {
  MSS__ATOMIC_OK = 0,
  MSS__ATOMIC_NOT_REGULAR, /* the target exists and is not a regular file: nothing was created */
  MSS__ATOMIC_NO_MEMORY,   /* the temporary file's name could not be allocated */
  MSS__ATOMIC_CREATE,      /* the temporary file could not be created (error) */
  MSS__ATOMIC_WRITE,       /* writing, flushing, syncing or closing it failed (error); it was removed */
  MSS__ATOMIC_RENAME       /* renaming it over the target failed (error); it was removed */
} mss__atomic_stage;

typedef struct mss__atomic_file {
  FILE* f;          /* open for writing after a successful open, NULL after commit */
  char* tmp;        /* the temporary file's name (allocated), kept for messages until release */
  int error;        /* errno of the stage that failed, else 0 */
  const char* kind; /* NOT_REGULAR: what the target is ("a FIFO", "a directory", ...) */
} mss__atomic_file;

/* Opens a temporary file for `path`. On any stage but OK nothing is left
 * behind and a->f is NULL (a->tmp too, but after CREATE, until release). */
mss__atomic_stage mss__atomic_open(mss__atomic_file* a, const char* path);

/* Flushes, syncs and closes a->f and renames the temporary file over
 * `path`. write_error non-zero (errno of the caller's own writing, which
 * failed) removes it instead and returns WRITE with that error. On any
 * stage but OK the target is as it was. Call release after it. */
mss__atomic_stage mss__atomic_commit(mss__atomic_file* a, const char* path, int write_error);

/* Frees what open allocated (a->tmp). */
void mss__atomic_release(mss__atomic_file* a);

#endif

/* SPDX-License-Identifier: MIT */
/* out_file: the viewer's own files through the library's one atomic writer
 * (libmss/src/atomic_file.h), worded for the viewer's messages. */
#include "out_file.h"

#include <errno.h>
#include <string.h>
#include "atomic_file.h"

int out_file_open(out_file* o, const char* path, char* err, size_t err_size) {
  mss__atomic_file a;
  const mss__atomic_stage stage = mss__atomic_open(&a, path);
  o->tmp = a.tmp;
  o->f = a.f;
  if (stage == MSS__ATOMIC_OK) return 0;
  if (stage == MSS__ATOMIC_NOT_REGULAR) {
    snprintf(err, err_size, "%s: it is %s, not a regular file; it was not touched", path, a.kind);
  } else {
    snprintf(err, err_size, "%s: cannot create a temporary file beside it: %s", path,
             strerror(stage == MSS__ATOMIC_NO_MEMORY ? ENOMEM : a.error));
  }
  mss__atomic_release(&a);
  o->tmp = NULL;
  return -1;
}

int out_file_commit(out_file* o, const char* path, int failed, char* err, size_t err_size) {
  mss__atomic_file a;
  mss__atomic_stage stage;
  a.f = o->f;
  a.tmp = o->tmp;
  a.error = 0;
  a.kind = NULL;
  stage = mss__atomic_commit(&a, path, failed ? (errno ? errno : EIO) : 0);
  if (stage != MSS__ATOMIC_OK) snprintf(err, err_size, "%s: %s; it was not touched", path, strerror(a.error));
  mss__atomic_release(&a);
  o->tmp = NULL;
  o->f = NULL;
  return stage == MSS__ATOMIC_OK ? 0 : -1;
}

/* SPDX-License-Identifier: MIT */
/* out_file: atomic publication of the viewer's own files (out_file.h). */
#define _POSIX_C_SOURCE 200809L
#include "out_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define OUT_FILE_SUFFIX ".tmp.XXXXXX"

/* What a target that is not a regular file is, for the message (the
 * library's save words it the same way). */
static const char* file_kind(mode_t m) {
  return S_ISDIR(m) ? "a directory" : S_ISCHR(m) ? "a character device" : S_ISBLK(m) ? "a block device"
         : S_ISFIFO(m) ? "a FIFO" : S_ISSOCK(m) ? "a socket" : "a special file";
}

int out_file_open(out_file* o, const char* path, char* err, size_t err_size) {
  const size_t n = strlen(path);
  struct stat st;
  int fd;
  o->tmp = NULL;
  o->f = NULL;
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
    snprintf(err, err_size, "%s: it is %s, not a regular file; it was not touched", path, file_kind(st.st_mode));
    return -1;
  }
  o->tmp = malloc(n + sizeof OUT_FILE_SUFFIX);
  if (!o->tmp) {
    snprintf(err, err_size, "%s: %s", path, strerror(ENOMEM));
    return -1;
  }
  memcpy(o->tmp, path, n);
  memcpy(o->tmp + n, OUT_FILE_SUFFIX, sizeof OUT_FILE_SUFFIX);
  fd = mkstemp(o->tmp);
  if (fd >= 0) {
    /* mkstemp makes 0600; the viewer's files are for reading: 0666 less the umask */
    const mode_t mask = umask(022);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    o->f = fdopen(fd, "wb");
    if (!o->f) close(fd);
  }
  if (!o->f) {
    snprintf(err, err_size, "%s: cannot create a temporary file beside it: %s", path, strerror(errno));
    if (fd >= 0) unlink(o->tmp);
    free(o->tmp);
    o->tmp = NULL;
    return -1;
  }
  return 0;
}

int out_file_commit(out_file* o, const char* path, int failed, char* err, size_t err_size) {
  int e = failed ? errno : 0;
  if (!e && fflush(o->f) != 0) e = errno;
  if (!e && fsync(fileno(o->f)) != 0) e = errno; /* on disk before the rename makes it the file */
  if (fclose(o->f) != 0 && !e) e = errno;
  if (!e && rename(o->tmp, path) != 0) e = errno;
  if (e || failed) {
    unlink(o->tmp);
    snprintf(err, err_size, "%s: %s; it was not touched", path, strerror(e ? e : EIO));
  }
  free(o->tmp);
  o->tmp = NULL;
  o->f = NULL;
  return e || failed ? -1 : 0;
}

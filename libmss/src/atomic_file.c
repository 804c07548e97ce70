/* SPDX-License-Identifier: MIT */
/* Files published whole (atomic_file.h): a temporary file of its own
 * beside the target, synced, renamed over it. A writer holds a write lock
 * on its temporary file while it writes; a writer that was killed (SIGKILL,
 * a power cut) leaves its temporary file behind, and the next successful
 * commit to the same target removes each such file that nobody holds and
 * that has not changed for MSS__STALE_TMP_S seconds. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#define MSS__POSIX_SAVE 1
#endif

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "alloc.h"
#include "atomic_file.h"

#ifdef MSS__POSIX_SAVE

/* The permissions a new file gets here: 0666 less the process's umask, read
 * from /proc where there is one (umask() itself would change it for every
 * thread for a moment), else 0644. */
static mode_t mss__new_file_mode(void) {
  FILE* f = fopen("/proc/self/status", "r");
  char line[128];
  mode_t mode = 0644;
  if (!f) return mode;
  while (fgets(line, sizeof line, f)) {
    unsigned int mask = 0;
    if (sscanf(line, "Umask: %o", &mask) == 1) {
      mode = (mode_t)(0666 & ~mask);
      break;
    }
  }
  fclose(f);
  return mode;
}

/* The directory part of path ("." for none), into buf; false when too long. */
static bool mss__dir_of(const char* path, char* buf, size_t size) {
  const char* slash = strrchr(path, '/');
  size_t n;
  if (!slash) {
    if (size < 2) return false;
    memcpy(buf, ".", 2);
    return true;
  }
  n = slash == path ? 1 : (size_t)(slash - path);
  if (n + 1 > size) return false;
  memcpy(buf, path, n);
  buf[n] = '\0';
  return true;
}

#define MSS__TMP_SUFFIX ".tmp.XXXXXX" /* mkstemp's template, after the target's name */
#define MSS__STALE_TMP_S 60           /* a temporary file unchanged this long, unlocked, is a dead save's */

/* What a file that is not a regular one is, for a message. */
static const char* mss__file_kind(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "a special file";
}

/* Whole-file write lock on fd, or false when another process holds one. */
static bool mss__lock(int fd) {
  struct flock l;
  memset(&l, 0, sizeof l);
  l.l_type = F_WRLCK;
  l.l_whence = SEEK_SET;
  return fcntl(fd, F_SETLK, &l) == 0;
}

/* The target's file name (after the last '/') and how many of its bytes
 * the temporary file's name keeps: all, unless NAME.tmp.XXXXXX would be
 * longer than the directory's name limit (pathconf, 255 where it says
 * nothing), when the name is cut so that the temporary name fits: a name
 * that fits the file system saves, however long. */
static const char* mss__tmp_base(const char* path, const char* dirname, size_t* keep) {
  const char* slash = strrchr(path, '/');
  const char* base = slash ? slash + 1 : path;
  const size_t suffix = sizeof MSS__TMP_SUFFIX - 1;
  long name_max = pathconf(dirname, _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  *keep = strlen(base);
  if (*keep + suffix > (size_t)name_max && (size_t)name_max > suffix) *keep = (size_t)name_max - suffix;
  return base;
}

/* Removes the temporary files of dead saves of `path`: PATH.tmp.XXXXXX (its
 * name cut as mss__tmp_base cuts it), regular files (never a link),
 * unchanged for MSS__STALE_TMP_S and not locked by a live saver. Best
 * effort: a file that cannot be examined stays. */
static void mss__sweep_dead_saves(const char* path, const char* dirname) {
  size_t blen = 0;
  const char* base = mss__tmp_base(path, dirname, &blen);
  const size_t nlen = blen + sizeof MSS__TMP_SUFFIX - 1;
  const time_t now = time(NULL);
  DIR* d = opendir(dirname);
  struct dirent* e;
  char full[4096];
  if (!d) return;
  while ((e = readdir(d)) != NULL) {
    struct stat st;
    int fd;
    if (strlen(e->d_name) != nlen || strncmp(e->d_name, base, blen) != 0 ||
        strncmp(e->d_name + blen, MSS__TMP_SUFFIX, 5) != 0) {
      continue;
    }
    if ((size_t)snprintf(full, sizeof full, "%s/%s", dirname, e->d_name) >= sizeof full) continue;
    if (lstat(full, &st) != 0 || !S_ISREG(st.st_mode) || now - st.st_mtime < MSS__STALE_TMP_S) continue;
    fd = open(full, O_RDWR | O_NOFOLLOW);
    if (fd < 0) continue;
    if (mss__lock(fd)) unlink(full);
    close(fd);
  }
  closedir(d);
}

mss__atomic_stage mss__atomic_open(mss__atomic_file* a, const char* path) {
  char dirname[4096];
  size_t plen, keep = 0;
  struct stat st;
  mode_t mode;
  int fd;
  a->f = NULL;
  a->tmp = NULL;
  a->error = 0;
  a->kind = NULL;
  /* PATH.tmp.XXXXXX, the name cut to fit */
  plen = (size_t)(mss__tmp_base(path, mss__dir_of(path, dirname, sizeof dirname) ? dirname : ".", &keep) - path) +
         keep;
  /* the target keeps its permissions but setuid, setgid and sticky (a file
   * published here is no program); a new one gets the usual ones. A target
   * that is not a regular file (a device, a FIFO, a socket, a directory) is
   * never replaced. */
  if (stat(path, &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      a->kind = mss__file_kind(st.st_mode);
      return MSS__ATOMIC_NOT_REGULAR;
    }
    mode = st.st_mode & 0777;
  } else {
    mode = mss__new_file_mode();
  }
  a->tmp = mss__malloc(plen + sizeof MSS__TMP_SUFFIX);
  if (!a->tmp) return MSS__ATOMIC_NO_MEMORY;
  memcpy(a->tmp, path, plen);
  memcpy(a->tmp + plen, MSS__TMP_SUFFIX, sizeof MSS__TMP_SUFFIX);
  fd = mkstemp(a->tmp);
  if (fd < 0) {
    a->error = errno;
    return MSS__ATOMIC_CREATE;
  }
  /* held until the file is closed: a sweep never takes a live writer's file */
  mss__lock(fd);
  if (fchmod(fd, mode) != 0 || (a->f = fdopen(fd, "wb")) == NULL) {
    a->error = errno;
    close(fd);
    unlink(a->tmp);
    return MSS__ATOMIC_CREATE;
  }
  return MSS__ATOMIC_OK;
}

mss__atomic_stage mss__atomic_commit(mss__atomic_file* a, const char* path, int write_error) {
  char dirname[4096];
  int e = write_error;
  int dir;
  if (!e && fflush(a->f) != 0) e = errno;
  /* the data must be on disk before the rename makes it the file */
  if (!e && fsync(fileno(a->f)) != 0) e = errno;
  if (fclose(a->f) != 0 && !e) e = errno;
  a->f = NULL;
  if (e) {
    unlink(a->tmp);
    a->error = e;
    return MSS__ATOMIC_WRITE;
  }
  if (rename(a->tmp, path) != 0) {
    a->error = errno;
    unlink(a->tmp);
    return MSS__ATOMIC_RENAME;
  }
  /* the rename itself must reach the disk too */
  if (mss__dir_of(path, dirname, sizeof dirname)) {
    dir = open(dirname, O_RDONLY);
    if (dir >= 0) {
      fsync(dir);
      close(dir);
    }
    mss__sweep_dead_saves(path, dirname);
  }
  return MSS__ATOMIC_OK;
}

#else

mss__atomic_stage mss__atomic_open(mss__atomic_file* a, const char* path) {
  const size_t plen = strlen(path);
  a->f = NULL;
  a->error = 0;
  a->kind = NULL;
  a->tmp = mss__malloc(plen + 5);
  if (!a->tmp) return MSS__ATOMIC_NO_MEMORY;
  memcpy(a->tmp, path, plen);
  memcpy(a->tmp + plen, ".tmp", 5);
  errno = 0;
  a->f = fopen(a->tmp, "wb");
  if (!a->f) {
    a->error = errno ? errno : EIO;
    return MSS__ATOMIC_CREATE;
  }
  return MSS__ATOMIC_OK;
}

mss__atomic_stage mss__atomic_commit(mss__atomic_file* a, const char* path, int write_error) {
  int e = write_error;
  errno = 0;
  if (!e && (fflush(a->f) != 0 || ferror(a->f))) e = errno ? errno : EIO;
#ifdef MSS__HAVE_FSYNC
  /* the data must be on disk before the rename makes it the file */
  if (!e && fsync(fileno(a->f)) != 0) e = errno;
#endif
  if (fclose(a->f) != 0 && !e) e = errno ? errno : EIO;
  a->f = NULL;
  if (e) {
    remove(a->tmp);
    a->error = e;
    return MSS__ATOMIC_WRITE;
  }
  errno = 0;
  if (rename(a->tmp, path) != 0) {
    a->error = errno ? errno : EIO;
    remove(a->tmp);
    return MSS__ATOMIC_RENAME;
  }
  return MSS__ATOMIC_OK;
}

#endif

void mss__atomic_release(mss__atomic_file* a) {
  mss__free(a->tmp);
  a->tmp = NULL;
}

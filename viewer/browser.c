/* SPDX-License-Identifier: MIT */
/* browser: the scene browser's list (see browser.h). */
#include "browser.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int browser_entries(const browser* b) { return SCENE_COUNT_ + b->count; }

static int by_name(const void* x, const void* y) { return strcmp((const char*)x, (const char*)y); }

/* "x.mss": a name with something before the extension. */
static int is_scene_file(const char* name) {
  const size_t n = strlen(name);
  return n > 4 && n < BROWSER_NAME_LEN && strcmp(name + n - 4, ".mss") == 0 && name[0] != '.';
}

int browser_scan(browser* b, const char* dir, char* err, size_t err_size) {
  DIR* d;
  struct dirent* e;
  free(b->names);
  b->names = NULL;
  b->count = 0;
  b->truncated = 0;
  if (b->selected >= SCENE_COUNT_) b->selected = -1;
  snprintf(b->dir, sizeof b->dir, "%s", dir && dir[0] ? dir : ".");
  d = opendir(b->dir);
  if (!d) {
    snprintf(err, err_size, "scene browser: cannot read %s: %s", b->dir, strerror(errno));
    return -1;
  }
  b->names = (char(*)[BROWSER_NAME_LEN])malloc(sizeof *b->names * BROWSER_MAX_FILES);
  if (!b->names) {
    closedir(d);
    snprintf(err, err_size, "scene browser: out of memory");
    return -1;
  }
  while ((e = readdir(d)) != NULL) {
    if (!is_scene_file(e->d_name)) continue;
    if (b->count == BROWSER_MAX_FILES) {
      b->truncated = 1;
      break;
    }
    snprintf(b->names[b->count++], BROWSER_NAME_LEN, "%s", e->d_name);
  }
  closedir(d);
  qsort(b->names, (size_t)b->count, sizeof *b->names, by_name);
  return 0;
}

void browser_free(browser* b) {
  free(b->names);
  b->names = NULL;
  b->count = 0;
}

const char* browser_label(const browser* b, int entry) {
  return entry < SCENE_COUNT_ ? scene_name((scene_kind)entry) : b->names[entry - SCENE_COUNT_];
}

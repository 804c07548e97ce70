/* SPDX-License-Identifier: MIT */
/* browser: the scenes the panel's scene browser lists: the built-in ones
 * (scene.h) first, then the .mss files of one folder, sorted by name (byte
 * order, as `LC_ALL=C ls`). Reading the folder is the only thing here: the
 * app opens an entry (app_open_entry). */
#ifndef MSS_VIEWER_BROWSER_H
#define MSS_VIEWER_BROWSER_H

#include "scene.h"

#ifdef __cplusplus
extern "C" { /* panel.cpp */
#endif

#define BROWSER_MAX_FILES 256  /* the .mss files listed; of a bigger folder, the first 256 it yields */
#define BROWSER_NAME_LEN 256   /* a file name longer than this is left out */
#define BROWSER_DIR_LEN 1024

typedef struct browser {
  char dir[BROWSER_DIR_LEN];             /* the folder read ("." for the working directory) */
  char (*names)[BROWSER_NAME_LEN];       /* its .mss files, sorted (malloc'ed) */
  int count;
  int truncated;                         /* the folder holds more than BROWSER_MAX_FILES */
  int selected;                          /* the entry opened last: -1 none (see browser_entry) */
} browser;

/* Entries: 0 .. SCENE_COUNT_ - 1 are the built-in scenes, SCENE_COUNT_ + k
 * the k-th file. */
int browser_entries(const browser* b);

/* Reads (again) the .mss files of dir into b (the selection is kept when
 * it is a built-in scene, dropped otherwise). Returns 0, or -1 when the
 * folder cannot be read (b then lists the built-in scenes only; err says
 * why). */
int browser_scan(browser* b, const char* dir, char* err, size_t err_size);
void browser_free(browser* b);

/* An entry's label: a built-in scene's name, or the file's name in dir. */
const char* browser_label(const browser* b, int entry);

#ifdef __cplusplus
}
#endif

#endif

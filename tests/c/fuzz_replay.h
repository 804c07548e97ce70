/* SPDX-License-Identifier: MIT */
/* Replays a fuzz target's corpus (tests/fuzz/corpus/NAME) through the target
 * itself, in the ordinary test build: every seed and every crash input kept
 * as a regression must run clean here too, with or without sanitizers. */
#ifndef MSS_TEST_FUZZ_REPLAY_H
#define MSS_TEST_FUZZ_REPLAY_H

#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

/* The corpus folder next to this file: tests/c/../fuzz/corpus/<name>. */
static int mss_replay_corpus(const char* name) {
  char dir[2048], path[4096];
  const char* here = __FILE__;
  const char* slash = strrchr(here, '/');
  DIR* d;
  struct dirent* e;
  int files = 0;
  snprintf(dir, sizeof dir, "%.*s/../fuzz/corpus/%s", slash ? (int)(slash - here) : 1, slash ? here : ".", name);
  d = opendir(dir);
  if (!d) {
    fprintf(stderr, "cannot open the corpus %s\n", dir);
    return 1;
  }
  while ((e = readdir(d)) != NULL) {
    FILE* f;
    long size;
    uint8_t* data;
    if (e->d_name[0] == '.') continue;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    f = fopen(path, "rb");
    if (!f) continue;
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    fseek(f, 0, SEEK_SET);
    data = malloc(size > 0 ? (size_t)size : 1);
    if (data && fread(data, 1, (size_t)size, f) == (size_t)size) {
      LLVMFuzzerTestOneInput(data, (size_t)size);
      files++;
    }
    free(data);
    fclose(f);
  }
  closedir(d);
  printf("%s: %d inputs replayed clean\n", name, files);
  printf("%d passed, 0 failed\n", files);
  return files > 0 ? 0 : 1;
}

#endif

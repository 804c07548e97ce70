/* SPDX-License-Identifier: MIT */
/* parse: numbers of the command line and of scripts (see parse.h). */
#include "parse.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

int parse_long(const char* s, long* out) {
  char* end = NULL;
  long v;
  if (!s) return 0;
  errno = 0;
  v = strtol(s, &end, 10);
  if (errno || end == s || *end) return 0;
  *out = v;
  return 1;
}

int parse_double(const char* s, double* out) {
  char* end = NULL;
  double v;
  if (!s) return 0;
  errno = 0;
  v = strtod(s, &end);
  if (errno || end == s || *end || !isfinite(v)) return 0; /* nan, inf and overflow are refused */
  *out = v;
  return 1;
}

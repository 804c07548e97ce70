/* SPDX-License-Identifier: MIT */
/* parse: the numbers of the command line and of scripts, read one way.
 * A whole number or a finite double, the whole string, nothing else (no
 * trailing text, no overflow, no nan or inf). */
#ifndef MSS_VIEWER_PARSE_H
#define MSS_VIEWER_PARSE_H

/* Returns 1 and sets *out when s is a whole number; else 0. */
int parse_long(const char* s, long* out);

/* Returns 1 and sets *out when s is a finite number; else 0. */
int parse_double(const char* s, double* out);

#endif

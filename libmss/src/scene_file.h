/* SPDX-License-Identifier: MIT */
/* Private to the scene files (scene_write.c, scene_read.c): the text
 * conventions both sides share. Not installed. */
#ifndef MSS_SCENE_FILE_H
#define MSS_SCENE_FILE_H

#include <stddef.h>
#include "contacts.h"
#include "world_internal.h"

/* The oldest version the reader still reads: version 1 wrote the two
 * capacities on one "capacity P S" line and the walls as "walls off ..." or
 * "walls none" instead of the has_walls line. */
#define MSS__SCENE_OLDEST_VERSION 1

/* The first version whose particle lines end in the collision group and
 * that may have an obstacles section after the springs: versions 1 and 2
 * have neither (their particles are in group 0, their worlds hold no
 * obstacle). */
#define MSS__SCENE_CONTACTS_VERSION 3

/* The names of each obstacle kind's numbers (scene_write.c), in the order
 * of its geometry (a circle has three; its last two are 0); the kinds' own
 * names are mss__obstacle_kind_names (names.c). */
extern const char* const mss__scene_obstacle_numbers[MSS_OBSTACLE_KIND_COUNT_][MSS_OBSTACLE_GEOMETRY];
/* How many numbers an obstacle line of that kind has: 5, or 3 for a circle
 * (a circle whose two unused numbers are not +0 is written with all five,
 * so nothing is lost; the reader takes either). */
#define MSS__CIRCLE_NUMBERS 3

/* printf into err (size bytes; nothing when err is NULL or size 0). */
void mss__set_err(char* err, size_t size, const char* fmt, ...);

/* The decimal point of the current locale when it is not '.': printf and
 * strtod follow LC_NUMERIC, the file format does not. */
char mss__locale_point(void);

/* The keyword of the energy guard's line: the guard is the world's own
 * safety switch, not a setting of the scene (mss_world_set_energy_guard), but
 * a file keeps it. */
#define MSS__ENERGY_GUARD_KEY "energy_guard"

/* The line before "end" that saves write: "checksum H", H the 64-bit FNV-1a
 * of every byte of the file before that line, in 16 hex digits. The reader
 * refuses a file whose checksum does not match; a file without the line
 * (written by hand) loads as before. */
#define MSS__CHECKSUM_KEY "checksum"
#define MSS__FNV_BASIS 0xcbf29ce484222325ull
#define MSS__FNV_PRIME 0x100000001b3ull

#endif

/* SPDX-License-Identifier: MIT */
/* scene: the scenes the viewer can open, built through the public libmss API
 * only (no SDL), so a test or a benchmark can build exactly the same world. */
#ifndef MSS_VIEWER_SCENE_H
#define MSS_VIEWER_SCENE_H

#include "mss/mss.h"

#ifdef __cplusplus
extern "C" { /* panel.cpp */
#endif

typedef enum scene_kind {
  SCENE_CHAIN = 0, /* the specification's default: a short chain hanging from a nail */
  SCENE_CLOTH100,  /* a 100 x 100 cloth for the frame-rate benchmark */
  SCENE_EMPTY,     /* nothing: build your own with C / A / N */
  SCENE_COUNT_
} scene_kind;

/* Default-scene geometry, exposed so tests and docs can quote it. */
#define SCENE_CHAIN_FREE MSS_DEFAULT_CHAIN_FREE /* free particles of the default chain */
#define SCENE_CHAIN_SPACING MSS_DEFAULT_CHAIN_SPACING /* m, rest length of every spring */
#define SCENE_CHAIN_NAIL_X MSS_DEFAULT_CHAIN_NAIL_X /* m */
#define SCENE_CHAIN_NAIL_Y MSS_DEFAULT_CHAIN_NAIL_Y /* m */

#define SCENE_CLOTH_MASS 0.001       /* kg per cloth particle */
#define SCENE_CLOTH_K 10.0           /* N: the cloth opens at K = 10, with automatic sub-steps */

/* Parses "chain", "cloth100", "empty"; returns -1 for anything else. */
int scene_from_name(const char* name);
const char* scene_name(scene_kind kind);

/* The settings `kind` opens with, over the library's defaults in *def: the
 * capacities it needs plus room for editing, and the cloth's K and
 * automatic sub-steps. */
void scene_settings(scene_kind kind, mss_world_def* def);

/* Adds the scene's particles and springs to an empty world `w` (whose walls
 * the caller has already set). */
mss_result scene_build(scene_kind kind, mss_world* w);

#ifdef __cplusplus
}
#endif

#endif

/* scene: the scenes the viewer can open, built through the public libmss API
 * only (no SDL), so a test or a benchmark can build exactly the same world. */
#ifndef MSS_VIEWER_SCENE_H
#define MSS_VIEWER_SCENE_H

#include "mss/mss.h"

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
#define SCENE_CLOTH_K_TENTHS 100     /* the cloth opens at K = 10 */

/* Parses "chain", "cloth100", "empty"; returns -1 for anything else. */
int scene_from_name(const char* name);
const char* scene_name(scene_kind kind);

/* Capacities a world needs to hold `kind` plus room for editing. */
void scene_capacity(scene_kind kind, int32_t* particles, int32_t* springs);

/* Adds the scene's particles and springs to an empty world `w` (whose walls
 * the caller has already set). */
mss_result scene_build(scene_kind kind, mss_world* w);

#endif

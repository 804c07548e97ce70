/* SPDX-License-Identifier: MIT */
/* The scene-loader fuzz target's corpus, replayed (see fuzz_replay.h). */
#include "../fuzz/fuzz_scene_load.c"
#include "fuzz_replay.h"

int main(void) { return mss_replay_corpus("scene"); }

/* SPDX-License-Identifier: MIT */
/* The API-sequence fuzz target's corpus, replayed (see fuzz_replay.h). An
 * input that breaks an invariant aborts with a message. */
#include "../fuzz/fuzz_api.c"
#include "fuzz_replay.h"

int main(void) { return mss_replay_corpus("api"); }

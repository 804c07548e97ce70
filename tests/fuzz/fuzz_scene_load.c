/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the scene loader on arbitrary bytes.
 *
 * Checks: a refused file leaves the world exactly as it was (hash) and says
 * which line was wrong; an accepted file gives a valid world, saves to a text
 * that loads back to the same arrays bit for bit, and the load is one edit
 * that undo takes back. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check_world.h"

static mss_world* fuzz_world(void) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  d.particle_capacity = 64;
  d.spring_capacity = 128;
  MSS_FUZZ_REQUIRE(mss_world_create(&d, &w) == MSS_OK, "create");
  MSS_FUZZ_REQUIRE(mss_world_add_default_chain(w, NULL) == MSS_OK, "default chain");
  MSS_FUZZ_REQUIRE(mss_world_clear_history(w) == MSS_OK, "clear history");
  return w;
}

static char* save_text(const mss_world* w, size_t* len) {
  char* buf;
  size_t need = 0;
  MSS_FUZZ_REQUIRE(mss_world_save_text(w, NULL, 0, &need) == MSS_ERR_FULL, "save_text size");
  buf = malloc(need + 1);
  MSS_FUZZ_REQUIRE(buf && mss_world_save_text(w, buf, need + 1, len) == MSS_OK, "save_text");
  return buf;
}

static void same_arrays(const mss_world* a, const mss_world* b) {
  const size_t n = (size_t)mss_world_particle_count(a), m = (size_t)mss_world_spring_count(a);
  MSS_FUZZ_REQUIRE(mss_world_particle_count(b) == (int32_t)n && mss_world_spring_count(b) == (int32_t)m, "counts");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_positions_const(a), mss_world_positions_const(b), 2 * n * sizeof(double)), "x");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_velocities_const(a), mss_world_velocities_const(b), 2 * n * sizeof(double)),
                   "v");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_masses_const(a), mss_world_masses_const(b), n * sizeof(double)), "mass");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_radii_const(a), mss_world_radii_const(b), n * sizeof(double)), "radius");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_nailed_const(a), mss_world_nailed_const(b), n), "nailed");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_spring_ends(a), mss_world_spring_ends(b), 2 * m * sizeof(int32_t)), "ends");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_rest_lengths(a), mss_world_rest_lengths(b), m * sizeof(double)), "rest");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_stiffnesses(a), mss_world_stiffnesses(b), m * sizeof(double)), "k");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_derived_flags(a), mss_world_derived_flags(b), m), "derived");
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mss_world* w = fuzz_world();
  const uint64_t before = mss_world_hash(w);
  char err[1024];
  mss_result r;
  err[0] = 'X';
  err[1] = '\0';
  r = mss_world_load_text_into(w, (const char*)data, size, err, sizeof err);
  mss_fuzz_check_world(w);
  if (r != MSS_OK) {
    MSS_FUZZ_REQUIRE(mss_world_hash(w) == before, "a refused load changed the world (%s)", err);
    MSS_FUZZ_REQUIRE(r == MSS_ERR_NO_MEMORY || strncmp(err, "scene text:", 11) == 0, "error text '%s'", err);
  } else {
    size_t len = 0, len2 = 0;
    char* text = save_text(w, &len);
    char* text2;
    mss_world* back = NULL;
    r = mss_world_load_text(text, len, &back, err, sizeof err);
    MSS_FUZZ_REQUIRE(r == MSS_OK, "a saved scene does not load: %s", err);
    mss_fuzz_check_world(back);
    same_arrays(w, back);
    text2 = save_text(back, &len2);
    /* the capacity line differs (the world's against the file's): compare the rest */
    MSS_FUZZ_REQUIRE(strcmp(strstr(text, "\ngravity"), strstr(text2, "\ngravity")) == 0, "save is not stable");
    free(text);
    free(text2);
    mss_world_destroy(back);
    /* one edit (none when the file held the same scene): undo gives the
     * world from before the load */
    r = mss_world_undo_edit(w);
    MSS_FUZZ_REQUIRE(r == MSS_OK || r == MSS_ERR_NO_UNDO, "undo of a load: %s", mss_result_string(r));
    MSS_FUZZ_REQUIRE(mss_world_hash(w) == before, "undo of a load is not exact");
    mss_fuzz_check_world(w);
  }
  mss_world_destroy(w);
  return 0;
}

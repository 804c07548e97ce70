/* SPDX-License-Identifier: MIT */
/* Removing particles and springs (mss_world_remove_particle,
 * mss_world_remove_spring) and picking a spring (mss_world_pick_spring):
 * the index rule of mss.h, the maps, the edit history, the refusals, and
 * that a world after a removal steps exactly like one built without the
 * removed items. */
#include <stdlib.h>
#include <string.h>
#include "support.h"

#define UNTOUCHED 77 /* what a map holds where the call must not write */

static void fill(int32_t* map, int32_t n) {
  int32_t k;
  for (k = 0; k < n; k++) map[k] = UNTOUCHED;
}

static int32_t undo_levels(const mss_world* w) {
  mss_history_info h;
  if (mss_world_history_info(w, &h) != MSS_OK) return -1;
  return h.undo_levels;
}

/* The default chain 0-1-2-3-4 (springs j = (j, j + 1)), with spring 3 given
 * its own rest length and stiffness so that carrying it along shows. */
static mss_world* chain_with_a_distinct_last_spring(void) {
  mss_world* w = mss_test_default_scene();
  if (w && mss_world_set_spring_stiffness(w, 3, 0.2, 7.0) != MSS_OK) {
    mss_world_destroy(w);
    return NULL;
  }
  return w;
}

/* Removing particle 2 of the chain removes springs 1 (1-2) and 2 (2-3).
 * Expected, from the index rule: particles 3 and 4 move to 2 and 3, spring 3
 * (3-4) moves to 1 and becomes 2-3, spring 0 stays; every moved row keeps
 * its values (the arrays read before the call). */
static void remove_middle_particle_of_the_chain(void** state) {
  mss_world* w = chain_with_a_distinct_last_spring();
  const int32_t expect_pmap[MSS_TEST_CHAIN] = {0, 1, -1, 2, 3};
  const int32_t expect_smap[MSS_TEST_CHAIN - 1] = {0, -1, -1, 1};
  int32_t pmap[MSS_TEST_CHAIN], smap[MSS_TEST_CHAIN - 1];
  double x[2 * MSS_TEST_CHAIN], v[2 * MSS_TEST_CHAIN], rest[MSS_TEST_CHAIN - 1], k[MSS_TEST_CHAIN - 1];
  uint8_t nailed[MSS_TEST_CHAIN];
  const int32_t* ends;
  uint64_t before, after;
  int f;
  (void)state;
  assert_non_null(w);
  for (f = 0; f < 10; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1)); /* moving, so v counts too */
  memcpy(x, mss_world_positions(w), sizeof x);
  memcpy(v, mss_world_velocities(w), sizeof v);
  memcpy(rest, mss_world_rest_lengths(w), sizeof rest);
  memcpy(k, mss_world_stiffnesses(w), sizeof k);
  memcpy(nailed, mss_world_nailed(w), sizeof nailed);
  before = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_remove_particle(w, 2, pmap, MSS_TEST_CHAIN, smap, MSS_TEST_CHAIN - 1));
  after = mss_world_hash(w);
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN - 1);
  assert_int_equal(mss_world_spring_count(w), 2);
  assert_memory_equal(pmap, expect_pmap, sizeof pmap);
  assert_memory_equal(smap, expect_smap, sizeof smap);
  ends = mss_world_spring_ends(w);
  assert_int_equal(ends[0], 0);
  assert_int_equal(ends[1], 1);
  assert_int_equal(ends[2], 2);
  assert_int_equal(ends[3], 3);
  assert_memory_equal(&mss_world_rest_lengths(w)[0], &rest[0], sizeof(double));
  assert_memory_equal(&mss_world_stiffnesses(w)[0], &k[0], sizeof(double));
  assert_memory_equal(&mss_world_rest_lengths(w)[1], &rest[3], sizeof(double));
  assert_memory_equal(&mss_world_stiffnesses(w)[1], &k[3], sizeof(double));
  assert_int_equal(mss_world_derived_flags(w)[0], 1);
  assert_int_equal(mss_world_derived_flags(w)[1], 0);
  /* particles 0, 1 in place; 3, 4 now at 2, 3, each with its own values */
  assert_memory_equal(mss_world_positions(w), x, 4 * sizeof(double));
  assert_memory_equal(mss_world_positions(w) + 4, x + 6, 4 * sizeof(double));
  assert_memory_equal(mss_world_velocities(w), v, 4 * sizeof(double));
  assert_memory_equal(mss_world_velocities(w) + 4, v + 6, 4 * sizeof(double));
  assert_int_equal(mss_world_nailed(w)[0], nailed[0]);
  assert_int_equal(mss_world_nailed(w)[2], nailed[3]);
  /* the duplicate table follows the renumbering: old 3-4 is now 2-3, and
   * 1-2 (old 1-3) was never a spring */
  assert_int_equal(mss_test_spring(w, 3, 2, -1.0), -1);
  assert_true(mss_world_hash(w) == after);
  assert_int_equal(mss_test_spring(w, 1, 2, -1.0), 2);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == after);
  /* one edit: undo gives the scene before bit for bit, redo the one after */
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == before);
  MSS_ASSERT_OK(mss_world_redo_edit(w));
  assert_true(mss_world_hash(w) == after);
  mss_world_destroy(w);
}

/* Removing spring 1 (1-2): springs 2 and 3 move down by one, particles stay
 * bit for bit, the pair 1-2 can be joined again, undo / redo are exact. */
static void remove_one_spring(void** state) {
  mss_world* w = chain_with_a_distinct_last_spring();
  const int32_t expect_smap[MSS_TEST_CHAIN - 1] = {0, -1, 1, 2};
  int32_t smap[MSS_TEST_CHAIN - 1];
  double x[2 * MSS_TEST_CHAIN], rest3, k3;
  uint64_t before, after;
  (void)state;
  assert_non_null(w);
  memcpy(x, mss_world_positions(w), sizeof x);
  rest3 = mss_world_rest_lengths(w)[3];
  k3 = mss_world_stiffnesses(w)[3];
  before = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_remove_spring(w, 1, smap, MSS_TEST_CHAIN - 1));
  after = mss_world_hash(w);
  assert_memory_equal(smap, expect_smap, sizeof smap);
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN);
  assert_int_equal(mss_world_spring_count(w), MSS_TEST_CHAIN - 2);
  assert_memory_equal(mss_world_positions(w), x, sizeof x);
  assert_int_equal(mss_world_spring_ends(w)[2], 2);
  assert_int_equal(mss_world_spring_ends(w)[3], 3);
  assert_int_equal(mss_world_spring_ends(w)[4], 3);
  assert_int_equal(mss_world_spring_ends(w)[5], 4);
  assert_memory_equal(&mss_world_rest_lengths(w)[2], &rest3, sizeof rest3);
  assert_memory_equal(&mss_world_stiffnesses(w)[2], &k3, sizeof k3);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == before);
  MSS_ASSERT_OK(mss_world_redo_edit(w));
  assert_true(mss_world_hash(w) == after);
  /* NULL map: the same removal without the output */
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  MSS_ASSERT_OK(mss_world_remove_spring(w, 1, NULL, 0));
  assert_true(mss_world_hash(w) == after);
  assert_int_equal(mss_test_spring(w, 2, 1, -1.0), MSS_TEST_CHAIN - 2);
  mss_world_destroy(w);
}

/* Every refusal returns its code, leaves the hash (EXPECT_REFUSED), the maps
 * and the history as they were. */
static void refusals_change_nothing(void** state) {
  mss_world* w = mss_test_default_scene();
  const int32_t n = MSS_TEST_CHAIN, m = MSS_TEST_CHAIN - 1;
  int32_t pmap[MSS_TEST_CHAIN], smap[MSS_TEST_CHAIN - 1], untouched[MSS_TEST_CHAIN], picked = UNTOUCHED;
  int32_t levels;
  (void)state;
  assert_non_null(w);
  levels = undo_levels(w);
  fill(pmap, n);
  fill(smap, m);
  fill(untouched, n);
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_remove_particle(NULL, 0, pmap, n, smap, m));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_particle(w, -1, pmap, n, smap, m));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_particle(w, n, pmap, n, smap, m));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_particle(w, INT32_MAX, NULL, 0, NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_remove_particle(w, 1, pmap, n - 1, smap, m));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_remove_particle(w, 1, pmap, n, smap, m - 1));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_remove_particle(w, 1, NULL, 0, smap, -1));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_remove_spring(NULL, 0, smap, m));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_spring(w, -1, smap, m));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_spring(w, m, smap, m));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_remove_spring(w, 0, smap, m - 1));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_pick_spring(NULL, 0.0, 0.6, 0.25, &picked));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_pick_spring(w, 0.0, 0.6, 0.25, NULL));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_pick_spring(w, NAN, 0.6, 0.25, &picked));
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_pick_spring(w, 0.0, 0.6, INFINITY, &picked));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_pick_spring(w, 0.0, 0.6, -0.1, &picked));
  assert_memory_equal(pmap, untouched, sizeof pmap);
  assert_memory_equal(smap, untouched, sizeof smap);
  assert_int_equal(picked, UNTOUCHED);
  assert_int_equal(undo_levels(w), levels);
  /* a map longer than needed is fine, and only its first rows are written */
  {
    int32_t longer[MSS_TEST_CHAIN + 3];
    fill(longer, MSS_TEST_CHAIN + 3);
    MSS_ASSERT_OK(mss_world_remove_particle(w, 4, longer, MSS_TEST_CHAIN + 3, NULL, 0));
    assert_int_equal(longer[4], -1);
    assert_int_equal(longer[MSS_TEST_CHAIN], UNTOUCHED);
    assert_int_equal(undo_levels(w), levels + 1);
  }
  mss_world_destroy(w);
}

/* During a drag every removal is refused (DRAG_ACTIVE), the anchor (the last
 * particle) and its spring included; after end_drag the same call works. */
static void removals_refused_during_a_drag(void** state) {
  mss_world* w = mss_test_default_scene();
  (void)state;
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_begin_drag(w, 2, 0.0, 0.0));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_remove_particle(w, 2, NULL, 0, NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_remove_particle(w, 0, NULL, 0, NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_remove_particle(w, MSS_TEST_CHAIN, NULL, 0, NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_remove_spring(w, MSS_TEST_CHAIN - 1, NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_remove_spring(w, 0, NULL, 0));
  MSS_ASSERT_OK(mss_world_end_drag(w));
  MSS_ASSERT_OK(mss_world_remove_particle(w, 2, NULL, 0, NULL, 0));
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN - 1);
  mss_world_destroy(w);
}

/* Removing every particle, from the middle each time, ends in a valid empty
 * world (no springs left, it steps); undoing every removal gives the chain
 * back bit for bit. Expected counts: each removal takes one particle and the
 * springs attached to it (counted from the ends before the call), and every
 * end left names a live particle. */
static void remove_every_particle(void** state) {
  mss_world* w = mss_test_default_scene();
  uint64_t chain;
  int32_t removed = 0;
  (void)state;
  assert_non_null(w);
  /* marked now, so that the step below (which marks an unmarked world) changes no hash */
  MSS_ASSERT_OK(mss_world_mark_initial(w));
  chain = mss_world_hash(w);
  while (mss_world_particle_count(w) > 0) {
    const int32_t n = mss_world_particle_count(w), m = mss_world_spring_count(w), i = n / 2;
    const int32_t* ends = mss_world_spring_ends(w);
    int32_t j, attached = 0;
    for (j = 0; j < m; j++) attached += ends[2 * j] == i || ends[2 * j + 1] == i;
    MSS_ASSERT_OK(mss_world_remove_particle(w, i, NULL, 0, NULL, 0));
    assert_int_equal(mss_world_particle_count(w), n - 1);
    assert_int_equal(mss_world_spring_count(w), m - attached);
    for (j = 0; j < 2 * (m - attached); j++) assert_true(ends[j] >= 0 && ends[j] < n - 1);
    removed++;
  }
  assert_int_equal(removed, MSS_TEST_CHAIN);
  assert_int_equal(mss_world_spring_count(w), 0);
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_particle(w, 0, NULL, 0, NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_BAD_INDEX, mss_world_remove_spring(w, 0, NULL, 0));
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  while (removed-- > 0) MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == chain);
  mss_world_destroy(w);
}

/* pick_spring on segments whose distances are exact in binary: springs 0
 * (0,0)-(2,0) and 1 (0,1)-(2,1). Expected values are the geometry's. */
static void pick_spring_nearest_ties_and_none(void** state) {
  mss_world* w = mss_test_empty(0.0, 0);
  int32_t j = UNTOUCHED;
  (void)state;
  assert_non_null(w);
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 2.0, 0.0, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 0.0, 1.0, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 2.0, 1.0, 0.0, 0.0, 1.0, 0);
  assert_int_equal(mss_test_spring(w, 0, 1, 1.0), 0);
  assert_int_equal(mss_test_spring(w, 2, 3, 1.0), 1);
  /* nearer to spring 1 (0.25 against 0.75) */
  MSS_ASSERT_OK(mss_world_pick_spring(w, 1.0, 0.75, 0.5, &j));
  assert_int_equal(j, 1);
  /* 0.5 from both: the lower index */
  MSS_ASSERT_OK(mss_world_pick_spring(w, 1.0, 0.5, 0.5, &j));
  assert_int_equal(j, 0);
  /* distance equal to the radius counts; just outside it does not */
  MSS_ASSERT_OK(mss_world_pick_spring(w, 1.0, 1.5, 0.5, &j));
  assert_int_equal(j, 1);
  MSS_ASSERT_OK(mss_world_pick_spring(w, 1.0, 1.5, 0.25, &j));
  assert_int_equal(j, -1);
  /* a segment, not a line: (3, 0) is 1 from the end of spring 0 */
  MSS_ASSERT_OK(mss_world_pick_spring(w, 3.0, 0.0, 0.5, &j));
  assert_int_equal(j, -1);
  MSS_ASSERT_OK(mss_world_pick_spring(w, 3.0, 0.0, 1.0, &j));
  assert_int_equal(j, 0);
  /* the drag spring is never picked, even with the cursor on it */
  MSS_ASSERT_OK(mss_world_begin_drag(w, 0, 0.0, -1.0));
  MSS_ASSERT_OK(mss_world_pick_spring(w, 0.0, -0.5, 0.1, &j));
  assert_int_equal(j, -1);
  MSS_ASSERT_OK(mss_world_end_drag(w));
  mss_world_destroy(w);
}

/* After removing particle 2 of the moving chain, the world is the one built
 * directly from the kept particles' state (positions, velocities) and the
 * kept springs' rest lengths (derived k): the same hash, and the same bits
 * after 200 frames. The expected value is that directly built world. */
static void stepping_after_removal_matches_a_direct_build(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* direct = NULL;
  mss_world_def def;
  double xy[2 * 4], vxy[2 * 4], rest[2];
  const uint8_t nailed[4] = {1, 0, 0, 0};
  const int32_t kept[4] = {0, 1, 3, 4};
  const int32_t ends[4] = {0, 1, 2, 3};
  int32_t k;
  int f;
  (void)state;
  assert_non_null(w);
  for (f = 0; f < 30; f++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  for (k = 0; k < 4; k++) {
    memcpy(xy + 2 * k, mss_world_positions(w) + 2 * kept[k], 2 * sizeof(double));
    memcpy(vxy + 2 * k, mss_world_velocities(w) + 2 * kept[k], 2 * sizeof(double));
  }
  rest[0] = mss_world_rest_lengths(w)[0];
  rest[1] = mss_world_rest_lengths(w)[3];
  MSS_ASSERT_OK(mss_world_get_def(w, &def));
  MSS_ASSERT_OK(mss_world_create(&def, &direct));
  MSS_ASSERT_OK(mss_world_add_particles(direct, 4, xy, vxy, NULL, NULL, nailed, NULL));
  MSS_ASSERT_OK(mss_world_add_springs(direct, 2, ends, rest, NULL, NULL));
  MSS_ASSERT_OK(mss_world_mark_initial(direct)); /* w recorded its initial scene at its first step */
  MSS_ASSERT_OK(mss_world_remove_particle(w, 2, NULL, 0, NULL, 0));
  assert_true(mss_world_hash(w) == mss_world_hash(direct));
  for (f = 0; f < 200; f++) {
    MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 2));
    MSS_ASSERT_OK(mss_world_step(direct, 1.0 / 60.0, 2));
  }
  assert_memory_equal(mss_world_positions(w), mss_world_positions(direct), 2 * 4 * sizeof(double));
  assert_memory_equal(mss_world_velocities(w), mss_world_velocities(direct), 2 * 4 * sizeof(double));
  mss_world_destroy(direct);
  mss_world_destroy(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(remove_middle_particle_of_the_chain),
    cmocka_unit_test(remove_one_spring),
    cmocka_unit_test(refusals_change_nothing),
    cmocka_unit_test(removals_refused_during_a_drag),
    cmocka_unit_test(remove_every_particle),
    cmocka_unit_test(pick_spring_nearest_ties_and_none),
    cmocka_unit_test(stepping_after_removal_matches_a_direct_build),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

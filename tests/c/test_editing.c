/* SPDX-License-Identifier: MIT */
/* Editing behaviours of the specification: attach, nail, drag, backup/undo,
 * initialize, pick. */
#include <stdlib.h>
#include <string.h>
#include "support.h"

/* Item 2: a spring from a particle to itself, or a second spring between the
 * same pair (in either order), is refused and the world is unchanged. */
static void attach_rejects_self_and_duplicate(void** state) {
  mss_world* w = mss_test_default_scene();
  uint64_t h = mss_world_hash(w);
  mss_spring_def s = mss_default_spring_def();
  (void)state;
  s.a = 3;
  s.b = 3;
  assert_int_equal(mss_world_add_spring(w, &s, NULL), MSS_ERR_SELF_SPRING);
  s.a = 4;
  s.b = 3;
  assert_int_equal(mss_world_add_spring(w, &s, NULL), MSS_ERR_DUPLICATE);
  s.a = 3;
  s.b = 4;
  assert_int_equal(mss_world_add_spring(w, &s, NULL), MSS_ERR_DUPLICATE);
  assert_true(mss_world_hash(w) == h);
  assert_int_equal(mss_world_spring_count(w), MSS_TEST_CHAIN - 1);
  /* a new pair is accepted, rest length = current distance, k = K / l */
  s.a = 0;
  s.b = 4;
  MSS_ASSERT_OK(mss_world_add_spring(w, &s, NULL));
  assert_close(mss_world_rest_lengths(w)[MSS_TEST_CHAIN - 1], 0.6, 1e-12);
  assert_close(mss_world_stiffnesses(w)[MSS_TEST_CHAIN - 1], 1.0 / 0.6, 1e-11);
  mss_world_destroy(w);
}

/* Batch adds are all or none: a duplicate inside the batch refuses it whole,
 * and afterwards the same pairs can still be added (the pair set was undone). */
static void batch_springs_all_or_none(void** state) {
  mss_world* w = mss_test_default_scene();
  const uint64_t h = mss_world_hash(w);
  const int32_t bad[] = {0, 2, 1, 3, 2, 0};
  const int32_t good[] = {0, 2, 1, 3};
  (void)state;
  assert_int_equal(mss_world_add_springs(w, 3, bad, NULL, NULL, NULL), MSS_ERR_DUPLICATE);
  assert_true(mss_world_hash(w) == h);
  MSS_ASSERT_OK(mss_world_add_springs(w, 2, good, NULL, NULL, NULL));
  assert_int_equal(mss_world_spring_count(w), MSS_TEST_CHAIN + 1);
  mss_world_destroy(w);
}

/* Item 3: a nail toggles; the nailed particle stays put while the rest move. */
static void nail_toggle_holds_particle(void** state) {
  mss_world* w = mss_test_default_scene();
  double x2[2];
  int s;
  (void)state;
  MSS_ASSERT_OK(mss_world_toggle_nail(w, 2));
  assert_int_equal(mss_world_nailed(w)[2], 1);
  memcpy(x2, &mss_world_positions(w)[4], sizeof x2);
  for (s = 0; s < 300; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  assert_memory_equal(&mss_world_positions(w)[4], x2, sizeof x2);
  assert_true(fabs(mss_world_positions(w)[9] - 0.6) > 0.05); /* the end swung */
  MSS_ASSERT_OK(mss_world_toggle_nail(w, 2));
  assert_int_equal(mss_world_nailed(w)[2], 0);
  MSS_ASSERT_OK(mss_world_remove_all_nails(w));
  assert_int_equal(mss_world_nailed(w)[0], 0);
  mss_world_destroy(w);
}

/* Item 4: drag adds a temporary nailed particle joined by a zero-length
 * spring; pressing exactly on the particle is well defined (no NaN); moving
 * the cursor pulls the particle toward it; release removes both, indices and
 * the other particles stay valid; the world can be dragged when full. */
static void drag_begin_move_end(void** state) {
  mss_world* w = mss_test_default_scene();
  const int32_t n = mss_world_particle_count(w), m = mss_world_spring_count(w);
  const double px = mss_world_positions(w)[6], py = mss_world_positions(w)[7];
  double d0, d1;
  int s;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_drag_stiffness(w, 5.0));
  MSS_ASSERT_OK(mss_world_begin_drag(w, 3, px, py));
  assert_int_equal(mss_world_particle_count(w), n + 1);
  assert_int_equal(mss_world_spring_count(w), m + 1);
  assert_int_equal(mss_world_drag_target(w), 3);
  assert_int_equal(mss_world_nailed(w)[n], 1);
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  MSS_ASSERT_OK(mss_world_drag_to(w, -0.5, 0.5));
  /* undamped, the particle swings about the cursor: within 30 frames it
   * comes closer than half its starting distance */
  d0 = hypot(mss_world_positions(w)[6] + 0.5, mss_world_positions(w)[7] - 0.5);
  d1 = d0;
  for (s = 0; s < 30; s++) {
    MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
    d1 = fmin(d1, hypot(mss_world_positions(w)[6] + 0.5, mss_world_positions(w)[7] - 0.5));
  }
  assert_true(d1 < 0.5 * d0);
  /* editing during the drag is refused */
  assert_int_equal(mss_world_add_particle(w, &(mss_particle_def){0, 0, 0, 0, 1, 0, 0, 0}, NULL),
                   MSS_ERR_DRAG_ACTIVE);
  assert_int_equal(mss_world_toggle_nail(w, n), MSS_ERR_DRAG_ANCHOR);
  assert_int_equal(mss_world_begin_drag(w, 2, 0, 0), MSS_ERR_DRAG_ACTIVE);
  MSS_ASSERT_OK(mss_world_end_drag(w));
  assert_int_equal(mss_world_particle_count(w), n);
  assert_int_equal(mss_world_spring_count(w), m);
  assert_int_equal(mss_world_drag_target(w), -1);
  assert_int_equal(mss_world_end_drag(w), MSS_ERR_NO_DRAG);
  assert_int_equal(mss_world_drag_to(w, 0, 0), MSS_ERR_NO_DRAG);
  /* the pair set forgot the drag spring: the same pair can be dragged again */
  for (s = 0; s < 50; s++) {
    MSS_ASSERT_OK(mss_world_begin_drag(w, s % n, 0.0, 0.0));
    MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
    MSS_ASSERT_OK(mss_world_end_drag(w));
  }
  mss_world_destroy(w);
}

static void drag_works_in_a_full_world(void** state) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  (void)state;
  def.particle_capacity = 2;
  def.spring_capacity = 1;
  MSS_ASSERT_OK(mss_world_create(&def, &w));
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 0);
  mss_test_particle(w, 0.1, 0.0, 0.0, 0.0, 1.0, 0);
  assert_int_equal(mss_test_particle(w, 0.2, 0.0, 0.0, 0.0, 1.0, 0), -1);
  mss_test_spring(w, 0, 1, -1.0);
  MSS_ASSERT_OK(mss_world_begin_drag(w, 1, 0.5, 0.5));
  MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  MSS_ASSERT_OK(mss_world_end_drag(w));
  mss_world_destroy(w);
}

/* B / U: undo restores every position and velocity of the backup bit-exactly;
 * nails and springs stay as they are now; undo before any backup is an error. */
static void backup_undo_bit_exact(void** state) {
  mss_world* w = mss_test_default_scene();
  double xs[2 * MSS_TEST_CHAIN], vs[2 * MSS_TEST_CHAIN];
  int s;
  (void)state;
  assert_int_equal(mss_world_restore_backup(w), MSS_ERR_NO_BACKUP);
  for (s = 0; s < 40; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  MSS_ASSERT_OK(mss_world_backup(w));
  memcpy(xs, mss_world_positions(w), sizeof xs);
  memcpy(vs, mss_world_velocities(w), sizeof vs);
  for (s = 0; s < 100; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  MSS_ASSERT_OK(mss_world_nail(w, 3));
  assert_int_equal(mss_test_spring(w, 1, 3, -1.0), MSS_TEST_CHAIN - 1);
  MSS_ASSERT_OK(mss_world_restore_backup(w));
  assert_memory_equal(mss_world_positions(w), xs, sizeof xs);
  /* particle 3 is nailed now: it keeps zero velocity, the rest are restored */
  vs[6] = vs[7] = 0.0;
  assert_memory_equal(mss_world_velocities(w), vs, sizeof vs);
  assert_int_equal(mss_world_nailed(w)[3], 1);
  assert_int_equal(mss_world_spring_count(w), MSS_TEST_CHAIN);
  mss_world_destroy(w);
}

/* I: initialize returns to the scene as it was built (recorded by the first
 * step), parameters included; with no scene recorded it empties the world. */
static void initialize_restores_built_scene(void** state) {
  mss_world* w = mss_test_default_scene();
  const uint64_t built = mss_world_hash(w);
  mss_world_def d;
  int s;
  (void)state;
  for (s = 0; s < 100; s++) MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 1));
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 5.0));
  MSS_ASSERT_OK(mss_world_remove_all_nails(w));
  mss_test_particle(w, 0.0, 0.0, 0.0, 0.0, 1.0, 0);
  MSS_ASSERT_OK(mss_world_restore_initial(w));
  /* the hash differs only by the has-initial flag: compare the parts */
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN);
  assert_int_equal(mss_world_spring_count(w), MSS_TEST_CHAIN - 1);
  assert_close(mss_world_positions(w)[8], MSS_DEFAULT_CHAIN_NAIL_X + MSS_DEFAULT_CHAIN_SPACING * 4, 0.0);
  assert_int_equal(mss_world_nailed(w)[0], 1);
  assert_close(mss_world_stiffnesses(w)[0], 1.0 / MSS_DEFAULT_CHAIN_SPACING, 1e-12);
  MSS_ASSERT_OK(mss_world_get_def(w, &d));
  assert_close(d.stiffness, 1.0, 0.0);
  mss_world_destroy(w);

  w = mss_test_default_scene();
  assert_true(mss_world_hash(w) == built);
  MSS_ASSERT_OK(mss_world_restore_initial(w));
  assert_int_equal(mss_world_particle_count(w), 0);
  assert_int_equal(mss_world_spring_count(w), 0);
  mss_world_destroy(w);
}

/* Issue 29 (the viewer's auto-attach): mss_world_add_linked_particle adds a
 * particle and a spring to every particle within the radius as one edit.
 * The chain's particles 1, 2, 3 sit at (-0.15, 0.6), (0, 0.6), (0.15, 0.6)
 * (support.h); a particle at (0, 0.5) with radius 0.2 m is 0.1 m from 2 and
 * sqrt(0.15^2 + 0.1^2) = 0.1803 m from 1 and 3, but 0.316 m from the nail 0
 * and from 4: three springs (1, 2, 3 in that order), rest lengths those
 * distances, k = K / l (K = 1). One undo brings back the chain's hash; the
 * refused calls (NULL, a radius of -1 or NaN, a particle on top of one, a
 * full spring table) change nothing. */
static void linked_particle_is_one_edit(void** state) {
  mss_world* w = mss_test_default_scene();
  const uint64_t h = mss_world_hash(w);
  mss_particle_def p = mss_default_particle_def();
  mss_history_info before, after;
  int32_t index = -1, springs = -1;
  const int32_t m = mss_world_spring_count(w);
  (void)state;
  p.x = 0.0;
  p.y = 0.5;
  MSS_ASSERT_OK(mss_world_history_info(w, &before));
  /* refusals: the world and its history unchanged */
  assert_int_equal(mss_world_add_linked_particle(NULL, &p, 0.2, &index, &springs), MSS_ERR_NULL);
  assert_int_equal(mss_world_add_linked_particle(w, NULL, 0.2, &index, &springs), MSS_ERR_NULL);
  assert_int_equal(mss_world_add_linked_particle(w, &p, -1.0, &index, &springs), MSS_ERR_BAD_VALUE);
  assert_non_null(strstr(mss_world_last_error(w), "-1"));
  assert_int_equal(mss_world_add_linked_particle(w, &p, NAN, &index, &springs), MSS_ERR_NOT_FINITE);
  {
    mss_particle_def on_top = p;
    on_top.x = 0.0;
    on_top.y = 0.6; /* particle 2's very place: a spring of length 0 */
    assert_int_equal(mss_world_add_linked_particle(w, &on_top, 0.2, &index, &springs), MSS_ERR_ZERO_LENGTH);
  }
  assert_int_equal(index, -1);
  assert_int_equal(springs, -1);
  assert_true(mss_world_hash(w) == h);
  MSS_ASSERT_OK(mss_world_history_info(w, &after));
  assert_int_equal(after.undo_levels, before.undo_levels);
  /* the add */
  MSS_ASSERT_OK(mss_world_add_linked_particle(w, &p, 0.2, &index, &springs));
  assert_int_equal(index, MSS_TEST_CHAIN);
  assert_int_equal(springs, 3);
  assert_int_equal(mss_world_spring_count(w), m + 3);
  {
    const int32_t* ends = mss_world_spring_ends(w);
    const double* rest = mss_world_rest_lengths(w);
    const double* k = mss_world_stiffnesses(w);
    const double d13 = sqrt(0.15 * 0.15 + 0.1 * 0.1);
    const double want[3] = {d13, 0.1, d13};
    int32_t s;
    for (s = 0; s < 3; s++) {
      assert_int_equal(ends[2 * (m + s)], 1 + s);
      assert_int_equal(ends[2 * (m + s) + 1], index);
      assert_close(rest[m + s], want[s], 1e-12);
      assert_close(k[m + s], 1.0 / want[s], 1e-10);
    }
  }
  MSS_ASSERT_OK(mss_world_history_info(w, &after));
  assert_int_equal(after.undo_levels, before.undo_levels + 1);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == h);
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN);
  assert_int_equal(mss_world_spring_count(w), m);
  /* a radius of 0 links nothing: a plain add */
  MSS_ASSERT_OK(mss_world_add_linked_particle(w, &p, 0.0, &index, &springs));
  assert_int_equal(springs, 0);
  assert_int_equal(mss_world_spring_count(w), m);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  mss_world_destroy(w);
}

/* A spring table without room for all the links refuses the whole add. */
static void linked_particle_all_or_none_when_full(void** state) {
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  mss_particle_def p = mss_default_particle_def();
  uint64_t h;
  int32_t i;
  (void)state;
  def.particle_capacity = 8;
  def.spring_capacity = 2;
  MSS_ASSERT_OK(mss_world_create(&def, &w));
  for (i = 0; i < 3; i++) {
    p.x = 0.1 * i;
    MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  }
  h = mss_world_hash(w);
  p.x = 0.1;
  p.y = 0.1; /* within 0.5 m of all three: three springs, room for two */
  assert_int_equal(mss_world_add_linked_particle(w, &p, 0.5, NULL, NULL), MSS_ERR_FULL);
  assert_true(mss_world_hash(w) == h);
  assert_int_equal(mss_world_particle_count(w), 3);
  assert_int_equal(mss_world_spring_count(w), 0);
  mss_world_destroy(w);
}

/* Pick: the nearest particle within the radius, or -1. */
static void pick_nearest_within_radius(void** state) {
  mss_world* w = mss_test_default_scene();
  int32_t i = 99;
  (void)state;
  /* particle 3 is at (0.15, 0.6), particle 4 at (0.3, 0.6) */
  MSS_ASSERT_OK(mss_world_pick(w, 0.16, 0.59, 0.25, &i));
  assert_int_equal(i, 3);
  MSS_ASSERT_OK(mss_world_pick(w, 0.0, -0.5, 0.25, &i));
  assert_int_equal(i, -1);
  MSS_ASSERT_OK(mss_world_pick(w, 0.28, 0.6, 0.05, &i));
  assert_int_equal(i, 4);
  MSS_ASSERT_OK(mss_world_pick(w, 0.225, 0.6, 0.05, &i));
  assert_int_equal(i, -1);
  mss_world_destroy(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(attach_rejects_self_and_duplicate),
    cmocka_unit_test(batch_springs_all_or_none),
    cmocka_unit_test(nail_toggle_holds_particle),
    cmocka_unit_test(drag_begin_move_end),
    cmocka_unit_test(drag_works_in_a_full_world),
    cmocka_unit_test(backup_undo_bit_exact),
    cmocka_unit_test(initialize_restores_built_scene),
    cmocka_unit_test(pick_nearest_within_radius),
    cmocka_unit_test(linked_particle_is_one_edit),
    cmocka_unit_test(linked_particle_all_or_none_when_full),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* SPDX-License-Identifier: MIT */
/* Edit history: every kind of edit is undone and redone bit for bit (the
 * whole-state hash comes back), many levels deep and interleaved with
 * stepping; a new edit clears the redo steps; memory stays within its bound. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "support.h"

#define DT (1.0 / 60.0)

static mss_history_info info(const mss_world* w) {
  mss_history_info h;
  MSS_ASSERT_OK(mss_world_history_info(w, &h));
  return h;
}

/* Runs `edit` (a statement) on w after a few steps, then checks: the edit
 * changed the world and made one undo level; undo gives the hash before it,
 * redo the hash after it; undo and redo again, with steps in between that are
 * undone by the travel. */
#define CHECK_EDIT(w, edit)                                                            \
  do {                                                                                 \
    uint64_t before_, after_;                                                          \
    int32_t levels_;                                                                   \
    MSS_ASSERT_OK(mss_world_step(w, DT, 2));                                           \
    before_ = mss_world_hash(w);                                                       \
    levels_ = info(w).undo_levels;                                                     \
    edit;                                                                              \
    after_ = mss_world_hash(w);                                                        \
    if (after_ == before_) fail_msg("%s changed nothing", #edit);                      \
    assert_int_equal(info(w).undo_levels, levels_ + 1);                                \
    assert_int_equal(info(w).redo_levels, 0);                                          \
    MSS_ASSERT_OK(mss_world_undo_edit(w));                                             \
    if (mss_world_hash(w) != before_) fail_msg("undo of %s is not exact", #edit);      \
    MSS_ASSERT_OK(mss_world_redo_edit(w));                                             \
    if (mss_world_hash(w) != after_) fail_msg("redo of %s is not exact", #edit);       \
    /* undo after stepping goes back to before the edit; redo comes back to  \
     * the scene as it was at the undo, steps included */                    \
    MSS_ASSERT_OK(mss_world_step(w, DT, 1));                                           \
    after_ = mss_world_hash(w);                                                        \
    MSS_ASSERT_OK(mss_world_undo_edit(w));                                             \
    if (mss_world_hash(w) != before_) fail_msg("undo after a step of %s", #edit);      \
    MSS_ASSERT_OK(mss_world_step(w, DT, 1));                                           \
    MSS_ASSERT_OK(mss_world_redo_edit(w));                                             \
    if (mss_world_hash(w) != after_) fail_msg("redo after a step of %s", #edit);       \
  } while (0)

static void every_edit_kind_is_undone_and_redone_exactly(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_particle_def p = mss_default_particle_def();
  mss_spring_def s = mss_default_spring_def();
  const mss_walls box = {-2.0, -1.0, 2.0, 1.5};
  (void)state;
  /* the first step marks the initial scene; do it before comparing hashes */
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  p.x = 0.4;
  p.y = 0.2;
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL)));
  {
    const double xy[4] = {0.1, 0.1, 0.2, 0.1};
    CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_add_particles(w, 2, xy, NULL, NULL, NULL, NULL, NULL)));
  }
  s.a = 5;
  s.b = 6;
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_add_spring(w, &s, NULL)));
  {
    const int32_t ends[4] = {6, 7, 5, 7};
    CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_add_springs(w, 2, ends, NULL, NULL, NULL)));
  }
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_spring_stiffness(w, 0, 0.3, 2.5)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_nail(w, 2)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_unnail(w, 2)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_toggle_nail(w, 3)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_remove_all_nails(w)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_stiffness(w, 3.5)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_point_damping(w, 0.01)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_spring_damping(w, 0.01)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_gravity(w, 0.0, 0.0)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_integrator(w, MSS_RK4)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_walls(w, &box)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_has_walls(w, false)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_restitution(w, 0.5)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_contact_epsilon(w, 1e-3)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_set_drag_stiffness(w, 7.0)));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_add_default_chain(w, NULL)));
  /* a whole drag is one edit: begin, moves and steps, end */
  CHECK_EDIT(w, {
    MSS_ASSERT_OK(mss_world_begin_drag(w, 4, 0.5, 0.5));
    MSS_ASSERT_OK(mss_world_step(w, DT, 1));
    MSS_ASSERT_OK(mss_world_drag_to(w, 0.6, 0.2));
    MSS_ASSERT_OK(mss_world_step(w, DT, 1));
    MSS_ASSERT_OK(mss_world_end_drag(w));
  });
  MSS_ASSERT_OK(mss_world_backup(w));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_restore_backup(w)));       /* the specification's U */
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_restore_initial(w))); /* and I */
  mss_world_destroy(w);
}

static void loading_a_file_into_a_world_is_one_undoable_edit(void** state) {
  mss_world* w = mss_test_default_scene();
  const char* text = "mss-scene 1\nparticles 1\np 0 0 0 0 1 0 0\nsprings 0\nend\n";
  (void)state;
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  CHECK_EDIT(w, MSS_ASSERT_OK(mss_world_load_text_into(w, text, strlen(text), NULL, 0)));
  assert_int_equal(mss_world_particle_count(w), 1);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN);
  mss_world_destroy(w);
}

static void many_levels_interleaved_with_steps(void** state) {
  enum { EDITS = 200 };
  uint64_t before[EDITS], after[EDITS], now;
  mss_world* w = mss_test_default_scene();
  int k;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 1000, (size_t)64 << 20));
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  MSS_ASSERT_OK(mss_world_clear_history(w)); /* building the scene was an edit too */
  for (k = 0; k < EDITS; k++) {
    MSS_ASSERT_OK(mss_world_step(w, DT, 1 + k % 3));
    before[k] = mss_world_hash(w);
    switch (k % 4) {
      case 0: MSS_ASSERT_OK(mss_world_toggle_nail(w, 1 + k % 4)); break;
      case 1: MSS_ASSERT_OK(mss_world_set_stiffness(w, 1.0 + 0.01 * k)); break;
      case 2: {
        mss_particle_def p = mss_default_particle_def();
        p.x = -0.5 + 0.004 * k;
        MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
        break;
      }
      default: MSS_ASSERT_OK(mss_world_set_point_damping(w, 0.001 * k)); break;
    }
    after[k] = mss_world_hash(w);
  }
  assert_int_equal(info(w).undo_levels, EDITS);
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  now = mss_world_hash(w);
  for (k = EDITS - 1; k >= 0; k--) {
    MSS_ASSERT_OK(mss_world_undo_edit(w));
    assert_true(mss_world_hash(w) == before[k]);
  }
  EXPECT_REFUSED(w, MSS_ERR_NO_UNDO, mss_world_undo_edit(w));
  /* redo k comes back to where undo k started: the scene before edit k + 1
   * (edit k and the steps after it), and at last to now */
  for (k = 0; k < EDITS; k++) {
    MSS_ASSERT_OK(mss_world_redo_edit(w));
    assert_true(mss_world_hash(w) == (k + 1 < EDITS ? before[k + 1] : now));
  }
  /* without steps between the edits, redo gives each edit's result */
  MSS_ASSERT_OK(mss_world_clear_history(w));
  for (k = 0; k < 20; k++) {
    before[k] = mss_world_hash(w);
    MSS_ASSERT_OK(mss_world_set_gravity(w, 0.0, -1.0 - k));
    after[k] = mss_world_hash(w);
  }
  for (k = 19; k >= 0; k--) MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == before[0]);
  for (k = 0; k < 20; k++) {
    MSS_ASSERT_OK(mss_world_redo_edit(w));
    assert_true(mss_world_hash(w) == after[k]);
  }
  EXPECT_REFUSED(w, MSS_ERR_NO_REDO, mss_world_redo_edit(w));
  assert_true(info(w).bytes <= info(w).max_bytes);
  mss_world_destroy(w);
}

static void a_new_edit_clears_the_redo_steps(void** state) {
  mss_world* w = mss_test_default_scene();
  (void)state;
  MSS_ASSERT_OK(mss_world_nail(w, 1));
  MSS_ASSERT_OK(mss_world_nail(w, 2));
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_int_equal(info(w).redo_levels, 1);
  MSS_ASSERT_OK(mss_world_nail(w, 3));
  assert_int_equal(info(w).redo_levels, 0);
  EXPECT_REFUSED(w, MSS_ERR_NO_REDO, mss_world_redo_edit(w));
  assert_int_equal(mss_world_nailed(w)[2], 0);
  assert_int_equal(mss_world_nailed(w)[3], 1);
  /* stepping is not an edit: the redo step survives it */
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  assert_int_equal(info(w).redo_levels, 1);
  mss_world_destroy(w);
}

static void edits_that_change_nothing_or_fail_record_nothing(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_spring_def s = mss_default_spring_def();
  int32_t levels;
  (void)state;
  MSS_ASSERT_OK(mss_world_clear_history(w));
  MSS_ASSERT_OK(mss_world_nail(w, 0)); /* already nailed */
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 1.0));
  MSS_ASSERT_OK(mss_world_unnail(w, 2));
  assert_int_equal(info(w).undo_levels, 0);
  s.a = 0;
  s.b = 1;
  EXPECT_REFUSED(w, MSS_ERR_DUPLICATE, mss_world_add_spring(w, &s, NULL));
  {
    const int32_t ends[4] = {0, 2, 1, 3};
    const int32_t dup[4] = {0, 2, 2, 0};
    EXPECT_REFUSED(w, MSS_ERR_DUPLICATE, mss_world_add_springs(w, 2, dup, NULL, NULL, NULL));
    assert_int_equal(info(w).undo_levels, 0);
    MSS_ASSERT_OK(mss_world_add_springs(w, 2, ends, NULL, NULL, NULL));
  }
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_stiffness(w, -1.0));
  levels = info(w).undo_levels;
  assert_int_equal(levels, 1);
  /* stepping, backup, mark_initial and the energy guard are not edits */
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  MSS_ASSERT_OK(mss_world_backup(w));
  MSS_ASSERT_OK(mss_world_mark_initial(w));
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 5.0));
  assert_int_equal(info(w).undo_levels, levels);
  mss_world_destroy(w);
}

/* Found in review: when the scene is too large to snapshot, a refused call
 * or one that changes nothing still keeps the redo steps (only an edit that
 * changes the scene makes them stale). */
static void refused_calls_keep_redo_when_the_scene_is_too_large(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_spring_def s = mss_default_spring_def();
  const size_t index = 2 * 256 * sizeof(void*);
  (void)state;
  MSS_ASSERT_OK(mss_world_clear_history(w));
  MSS_ASSERT_OK(mss_world_restore_initial(w)); /* empties it: one edit */
  MSS_ASSERT_OK(mss_world_undo_edit(w));  /* the chain again; redo holds the empty scene */
  assert_int_equal(info(w).redo_levels, 1);
  /* room for what is held now (the index and the empty scene's snapshot) and a
   * little more, so the chain's snapshot no longer fits */
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 256, info(w).bytes + 64));
  assert_true(info(w).bytes > index);
  assert_int_equal(info(w).redo_levels, 1);
  s.a = 0;
  s.b = 1;
  EXPECT_REFUSED(w, MSS_ERR_DUPLICATE, mss_world_add_spring(w, &s, NULL));
  MSS_ASSERT_OK(mss_world_nail(w, 0)); /* already nailed: changes nothing */
  assert_int_equal(info(w).redo_levels, 1);
  MSS_ASSERT_OK(mss_world_unnail(w, 0)); /* a real change: redo is stale now */
  assert_int_equal(info(w).redo_levels, 0);
  mss_world_destroy(w);
}

static void edits_during_a_drag_belong_to_the_drag(void** state) {
  mss_world* w = mss_test_default_scene();
  uint64_t before;
  (void)state;
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  MSS_ASSERT_OK(mss_world_clear_history(w));
  before = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_begin_drag(w, 3, 0.0, 0.0));
  MSS_ASSERT_OK(mss_world_nail(w, 1));
  MSS_ASSERT_OK(mss_world_set_stiffness(w, 2.0));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_undo_edit(w));
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_redo_edit(w));
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  MSS_ASSERT_OK(mss_world_end_drag(w));
  assert_int_equal(info(w).undo_levels, 1);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == before);
  mss_world_destroy(w);
}

static void the_backup_is_not_part_of_the_history(void** state) {
  mss_world* w = mss_test_default_scene();
  double bx;
  (void)state;
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  MSS_ASSERT_OK(mss_world_nail(w, 2));
  MSS_ASSERT_OK(mss_world_step(w, DT, 5));
  MSS_ASSERT_OK(mss_world_backup(w));
  bx = mss_world_positions(w)[8];
  MSS_ASSERT_OK(mss_world_undo_edit(w)); /* before the nail */
  assert_true(mss_world_has_backup(w));
  MSS_ASSERT_OK(mss_world_step(w, DT, 3));
  MSS_ASSERT_OK(mss_world_restore_backup(w)); /* U: the positions of the backup */
  assert_true(mss_world_positions(w)[8] == bx);
  mss_world_destroy(w);
}

static void memory_stays_within_the_bound_and_the_oldest_go_first(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_history_info h;
  const size_t budget = 8192;
  uint64_t hashes[40];
  int k;
  (void)state;
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 5, (size_t)1 << 20));
  for (k = 0; k < 20; k++) {
    hashes[k] = mss_world_hash(w);
    MSS_ASSERT_OK(mss_world_set_stiffness(w, 1.0 + 0.1 * k));
    assert_true(info(w).undo_levels <= 5);
  }
  /* the five newest remain */
  for (k = 19; k >= 15; k--) {
    MSS_ASSERT_OK(mss_world_undo_edit(w));
    assert_true(mss_world_hash(w) == hashes[k]);
  }
  EXPECT_REFUSED(w, MSS_ERR_NO_UNDO, mss_world_undo_edit(w));
  /* a byte budget: many edits, the bound holds after every call */
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 100, budget));
  for (k = 0; k < 40; k++) {
    mss_particle_def p = mss_default_particle_def();
    p.x = 0.01 * k;
    MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
    h = info(w);
    assert_true(h.bytes <= budget);
    assert_true(h.undo_levels >= 1);
  }
  /* two 45-particle snapshots (2.5 KB each) fit in 8 KiB beside the index */
  while (mss_world_undo_edit(w) == MSS_OK) {
    h = info(w);
    assert_true(h.bytes <= budget);
  }
  assert_true(info(w).redo_levels >= 1);
  /* shrinking the bound drops snapshots at once */
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 2, budget));
  h = info(w);
  assert_true(h.undo_levels + h.redo_levels <= 2);
  /* off: nothing is kept, nothing is recorded */
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 0, 0));
  h = info(w);
  assert_int_equal(h.undo_levels + h.redo_levels, 0);
  assert_true(h.bytes == 0);
  MSS_ASSERT_OK(mss_world_nail(w, 3));
  EXPECT_REFUSED(w, MSS_ERR_NO_UNDO, mss_world_undo_edit(w));
  /* and on again */
  MSS_ASSERT_OK(mss_world_set_history_limits(w, MSS_HISTORY_DEFAULT_LEVELS, MSS_HISTORY_DEFAULT_BYTES));
  MSS_ASSERT_OK(mss_world_unnail(w, 3));
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_int_equal(mss_world_nailed(w)[3], 1);
  mss_world_destroy(w);
}

static void a_scene_too_large_for_the_budget_is_not_recorded(void** state) {
  mss_world* w = mss_test_default_scene();
  (void)state;
  /* room for the index and a tiny snapshot only */
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 4, 4 * 2 * sizeof(void*) + 100));
  MSS_ASSERT_OK(mss_world_nail(w, 2));
  assert_int_equal(info(w).undo_levels, 0);
  assert_true(info(w).bytes <= info(w).max_bytes);
  /* a scene that fits, then one that does not: the undo that would lose the
   * large scene (no room to keep it for redo) is refused */
  {
    mss_world* tiny = mss_test_empty(0.0, 0);
    const size_t index = 4 * 2 * sizeof(void*);
    mss_particle_def p = mss_default_particle_def();
    int k;
    MSS_ASSERT_OK(mss_world_set_history_limits(tiny, 4, index + 600));
    MSS_ASSERT_OK(mss_world_add_particle(tiny, &p, NULL)); /* records the empty scene */
    for (k = 0; k < 20; k++) MSS_ASSERT_OK(mss_world_add_particle(tiny, &p, NULL));
    assert_true(info(tiny).undo_levels >= 1);
    EXPECT_REFUSED(tiny, MSS_ERR_HISTORY_BOUND, mss_world_undo_edit(tiny));
    assert_int_equal(mss_world_particle_count(tiny), 21);
    mss_world_destroy(tiny);
  }
  mss_world_destroy(w);
}

/* A delta level (here a nail's row) is kept after a step only with a
 * snapshot of the scene it applies to. When that snapshot fits the byte
 * bound alone but not beside the level, both go: the documented invariant
 * is bytes <= max_bytes after every call (mss.h, mss_history_info). The
 * sizes are measured through mss_world_history_info: I the index, C a cut
 * level (a level without data), F a full level of the scene (C plus the
 * scene's snapshot). The bound I + F - 1 holds the snapshot (F - C) alone
 * but not with the row level (C plus one particle's row; 40 particles make
 * the snapshot larger than that row, so the row level fits alone). Found by tests/fuzz/fuzz_api. */
static void a_delta_whose_base_does_not_fit_beside_it_is_dropped(void** state) {
  mss_world* w = mss_test_empty(0.0, 0);
  mss_particle_def p = mss_default_particle_def();
  size_t index, cut, full;
  int k;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 2, 1u << 20));
  for (k = 0; k < 39; k++) {
    p.x = 0.01 * k;
    MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
  }
  MSS_ASSERT_OK(mss_world_clear_history(w));
  index = info(w).bytes;
  p.x = 0.5;
  MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL)); /* a cut level */
  cut = info(w).bytes - index;
  MSS_ASSERT_OK(mss_world_nail(w, 0));
  MSS_ASSERT_OK(mss_world_clear_history(w));
  MSS_ASSERT_OK(mss_world_remove_all_nails(w)); /* a full level of the 40-particle scene */
  assert_int_equal(info(w).undo_levels, 1);
  full = info(w).bytes - index;
  MSS_ASSERT_OK(mss_world_clear_history(w));
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 2, index + full - 1));
  MSS_ASSERT_OK(mss_world_nail(w, 1)); /* a row level: a delta, no snapshot yet */
  assert_int_equal(info(w).undo_levels, 1);
  assert_true(info(w).bytes - index > cut);
  MSS_ASSERT_OK(mss_world_step(w, DT, 1)); /* gives the row level its base */
  assert_true(info(w).bytes <= info(w).max_bytes);
  assert_int_equal(info(w).undo_levels, 0);
  assert_int_equal(info(w).bytes, index);
  mss_world_destroy(w);
}

static void recording_off_keeps_the_steps_as_they_are(void** state) {
  mss_world* w = mss_test_default_scene();
  uint64_t before;
  (void)state;
  MSS_ASSERT_OK(mss_world_clear_history(w));
  before = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_nail(w, 2));
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  MSS_ASSERT_OK(mss_world_set_history_recording(w, false));
  assert_int_equal(info(w).recording, 0);
  MSS_ASSERT_OK(mss_world_set_gravity(w, 0.0, -1.0)); /* not recorded, redo kept */
  assert_int_equal(info(w).redo_levels, 1);
  assert_int_equal(info(w).undo_levels, 0);
  MSS_ASSERT_OK(mss_world_set_history_recording(w, true));
  MSS_ASSERT_OK(mss_world_redo_edit(w));
  assert_int_equal(mss_world_nailed(w)[2], 1);
  /* the change made while recording was off is in the scene that redo
   * replaced, so undo brings it back too: nothing is lost */
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_int_equal(mss_world_nailed(w)[2], 0);
  {
    mss_world_def d;
    MSS_ASSERT_OK(mss_world_get_def(w, &d));
    assert_true(d.gravity[1] == -1.0);
  }
  assert_true(mss_world_hash(w) != before);
  mss_world_destroy(w);
}

/* A small deterministic generator for the random walk below. */
static uint32_t next_random(uint32_t* state) {
  *state = *state * 1664525u + 1013904223u;
  return *state >> 8;
}

/* Edits of every kind (the delta kinds: adds, nails, groups, setters; and
 * whole-scene ones: removals, spring changes, a drag, a load), steps,
 * recording switched off and on, undos and redos, at random: after every
 * undo and redo the world's hash is the one the snapshot model gives (each
 * recorded edit keeps the whole scene before it; undo swaps it with the
 * scene now), and the level counts are the model's. The expected hashes are
 * the world's own, taken as the walk goes (the model), so the deltas must
 * give back exactly what snapshots would. */
static void random_edits_undo_and_redo_as_snapshots_would(void** state) {
  enum { OPS = 3000, MODEL = 3000 };
  static uint64_t undo_model[MODEL], redo_model[MODEL];
  int32_t undo_n = 0, redo_n = 0;
  uint32_t seed = 12345u;
  mss_world* w = mss_test_default_scene();
  bool recording = true;
  int op;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_history_limits(w, MODEL, (size_t)256 << 20));
  MSS_ASSERT_OK(mss_world_clear_history(w));
  for (op = 0; op < OPS; op++) {
    const uint32_t r = next_random(&seed);
    const int32_t n = mss_world_particle_count(w);
    const uint64_t before = mss_world_hash(w);
    mss_result res = MSS_OK;
    bool edit = true;
    switch (r % 16) {
      case 0: case 1: {
        mss_particle_def p = mss_default_particle_def();
        p.x = -0.9 + 1.8 * (double)(next_random(&seed) % 1000) / 1000.0;
        p.y = -0.5 + (double)(next_random(&seed) % 1000) / 1000.0;
        res = mss_world_add_particle(w, &p, NULL);
        break;
      }
      case 2: {
        mss_spring_def sp = mss_default_spring_def();
        sp.a = n > 0 ? (int32_t)(next_random(&seed) % (uint32_t)n) : 0;
        sp.b = n > 0 ? (int32_t)(next_random(&seed) % (uint32_t)n) : 0;
        res = mss_world_add_spring(w, &sp, NULL); /* often refused: a duplicate, or both ends one particle */
        break;
      }
      case 3: res = n > 0 ? mss_world_toggle_nail(w, (int32_t)(next_random(&seed) % (uint32_t)n)) : MSS_OK; break;
      case 4: res = mss_world_set_stiffness(w, 0.5 + (double)(next_random(&seed) % 8) * 0.25); break;
      case 5: res = mss_world_set_gravity(w, 0.0, -(double)(next_random(&seed) % 3)); break;
      case 6: res = mss_world_add_circle(w, 0.0, -0.5, 0.05 + 0.01 * (double)(next_random(&seed) % 5), NULL); break;
      case 7: res = n > 0 ? mss_world_set_group(w, (int32_t)(next_random(&seed) % (uint32_t)n), (int32_t)(next_random(&seed) % 3)) : MSS_OK; break;
      case 8: res = n > 3 ? mss_world_remove_particle(w, (int32_t)(next_random(&seed) % (uint32_t)n), NULL, 0, NULL, 0) : MSS_OK; break;
      case 9:
        edit = false;
        MSS_ASSERT_OK(mss_world_step(w, DT, 1 + (int32_t)(next_random(&seed) % 3)));
        break;
      case 10:
        edit = false;
        recording = !recording;
        MSS_ASSERT_OK(mss_world_set_history_recording(w, recording));
        break;
      case 11:
        if (n > 0) {
          res = mss_world_begin_drag(w, (int32_t)(next_random(&seed) % (uint32_t)n), 0.1, 0.2);
          if (res == MSS_OK) {
            MSS_ASSERT_OK(mss_world_step(w, DT, 1));
            MSS_ASSERT_OK(mss_world_drag_to(w, 0.3, 0.1));
            MSS_ASSERT_OK(mss_world_end_drag(w));
          }
        }
        break;
      case 12: case 13: {
        edit = false;
        if (undo_n == 0) {
          EXPECT_REFUSED(w, MSS_ERR_NO_UNDO, mss_world_undo_edit(w));
        } else {
          MSS_ASSERT_OK(mss_world_undo_edit(w));
          redo_model[redo_n++] = before;
          if (mss_world_hash(w) != undo_model[--undo_n]) fail_msg("undo at op %d is not what a snapshot gives", op);
        }
        break;
      }
      default: {
        edit = false;
        if (redo_n == 0) {
          EXPECT_REFUSED(w, MSS_ERR_NO_REDO, mss_world_redo_edit(w));
        } else {
          MSS_ASSERT_OK(mss_world_redo_edit(w));
          undo_model[undo_n++] = before;
          if (mss_world_hash(w) != redo_model[--redo_n]) fail_msg("redo at op %d is not what a snapshot gives", op);
        }
        break;
      }
    }
    if (edit && res == MSS_OK && recording && mss_world_hash(w) != before) {
      /* a recorded edit that changed the scene: the model keeps the scene before it */
      undo_model[undo_n++] = before;
      redo_n = 0;
    }
    if (info(w).undo_levels != undo_n || info(w).redo_levels != redo_n) {
      fail_msg("op %d: %d undo and %d redo levels, the model has %d and %d", op, info(w).undo_levels,
               info(w).redo_levels, undo_n, redo_n);
    }
  }
  mss_world_destroy(w);
}

/* The build loop: a cloth built by single calls with the history on
 * records each add as a delta, so what the history holds is proportional to
 * the edits (here the default 256 levels of a few hundred bytes each), not to
 * the scene times the levels (before: 256 snapshots of up to 10^4 particles,
 * 64 MiB at the bound). The first step takes one snapshot for all of them,
 * and every level still undoes and redoes exactly. */
static void building_by_single_calls_records_deltas(void** state) {
  enum { SIDE = 100, LEVELS = MSS_HISTORY_DEFAULT_LEVELS };
  mss_world_def def = mss_default_world_def();
  mss_world* w = NULL;
  enum { EDITS = SIDE * SIDE + 2 * SIDE * (SIDE - 1) };
  uint64_t before[LEVELS];
  int32_t edits = 0, i, j;
  uint64_t stepped;
  size_t scene_bytes;
  (void)state;
  def.particle_capacity = SIDE * SIDE;
  def.spring_capacity = 2 * SIDE * SIDE;
  def.gravity[1] = 0.0;
  MSS_ASSERT_OK(mss_world_create(&def, &w));
  MSS_ASSERT_OK(mss_world_mark_initial(w)); /* the first step would mark it, changing the hash */
  for (i = 0; i < SIDE; i++) {
    for (j = 0; j < SIDE; j++) {
      mss_particle_def p = mss_default_particle_def();
      mss_spring_def s = mss_default_spring_def();
      p.x = -0.99 + 0.0198 * j;
      p.y = -0.99 + 0.0198 * i;
      p.radius = 0.005;
      if (edits++ >= EDITS - LEVELS) before[edits - 1 - (EDITS - LEVELS)] = mss_world_hash(w);
      MSS_ASSERT_OK(mss_world_add_particle(w, &p, NULL));
      s.b = i * SIDE + j;
      if (j > 0) {
        s.a = s.b - 1;
        if (edits++ >= EDITS - LEVELS) before[edits - 1 - (EDITS - LEVELS)] = mss_world_hash(w);
        MSS_ASSERT_OK(mss_world_add_spring(w, &s, NULL));
      }
      if (i > 0) {
        s.a = s.b - SIDE;
        if (edits++ >= EDITS - LEVELS) before[edits - 1 - (EDITS - LEVELS)] = mss_world_hash(w);
        MSS_ASSERT_OK(mss_world_add_spring(w, &s, NULL));
      }
    }
  }
  assert_int_equal(edits, EDITS);
  assert_int_equal(info(w).undo_levels, LEVELS);
  /* a level of an add holds no rows: far below one snapshot of the scene */
  scene_bytes = 53u * SIDE * SIDE;
  if (info(w).bytes > scene_bytes / 4) fail_msg("the history holds %lu bytes", (unsigned long)info(w).bytes);
  MSS_ASSERT_OK(mss_world_step(w, DT, 1));
  stepped = mss_world_hash(w);
  /* one snapshot now, for the motion */
  assert_true(info(w).bytes > scene_bytes && info(w).bytes < 2 * scene_bytes + 256 * 1024);
  for (i = 0; i < LEVELS; i++) {
    MSS_ASSERT_OK(mss_world_undo_edit(w));
    if (mss_world_hash(w) != before[LEVELS - 1 - i]) fail_msg("undo %d", i);
  }
  for (i = 0; i < LEVELS; i++) MSS_ASSERT_OK(mss_world_redo_edit(w));
  assert_true(mss_world_hash(w) == stepped);
  mss_world_destroy(w);
}

static void history_functions_refuse_bad_arguments(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_history_info h;
  (void)state;
  MSS_ASSERT_OK(mss_world_clear_history(w));
  EXPECT_REFUSED(w, MSS_ERR_NO_UNDO, mss_world_undo_edit(w));
  EXPECT_REFUSED(w, MSS_ERR_NO_REDO, mss_world_redo_edit(w));
  assert_int_equal(mss_world_undo_edit(NULL), MSS_ERR_NULL);
  assert_int_equal(mss_world_redo_edit(NULL), MSS_ERR_NULL);
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_history_limits(w, -1, 1 << 20));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_history_limits(w, MSS_HISTORY_MAX_LEVELS + 1, (size_t)1 << 30));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_history_limits(w, 100, 10)); /* smaller than its index */
  assert_int_equal(mss_world_set_history_limits(NULL, 1, 1 << 20), MSS_ERR_NULL);
  assert_int_equal(mss_world_set_history_recording(NULL, true), MSS_ERR_NULL);
  assert_int_equal(mss_world_clear_history(NULL), MSS_ERR_NULL);
  assert_int_equal(mss_world_history_info(NULL, &h), MSS_ERR_NULL);
  assert_int_equal(mss_world_history_info(w, NULL), MSS_ERR_NULL);
  h = info(w);
  assert_int_equal(h.max_levels, MSS_HISTORY_DEFAULT_LEVELS);
  assert_true(h.max_bytes == MSS_HISTORY_DEFAULT_BYTES);
  assert_int_equal(h.recording, 1);
  mss_world_destroy(w);
}

/* Found in review: mss_world_set_def checked the particle and spring
 * capacities against the world's but not the obstacles', so a def with a
 * larger obstacle_capacity was taken (the settings level of that edit then
 * held the old one to put back) and adds wrote past the obstacle rows
 * allocated at creation. A world of obstacle_capacity 1 (expected, mss.h:
 * "its capacities must equal the world's (BAD_VALUE otherwise)"): set_def
 * with obstacle_capacity 8 is refused with BAD_VALUE naming the capacities,
 * the hash and the undo levels unchanged, the capacity still 1, and a second
 * obstacle is refused with FULL. */
static void set_def_keeps_the_obstacle_capacity(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  uint64_t before;
  int32_t levels;
  (void)state;
  d.obstacle_capacity = 1;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_add_circle(w, 0.0, 0.0, 0.1, NULL));
  before = mss_world_hash(w);
  levels = info(w).undo_levels;
  MSS_ASSERT_OK(mss_world_get_def(w, &d));
  d.obstacle_capacity = 8;
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_def(w, &d));
  assert_non_null(strstr(mss_world_last_error(w), "fixed at creation"));
  assert_true(mss_world_hash(w) == before);
  assert_int_equal(info(w).undo_levels, levels);
  assert_int_equal(mss_world_obstacle_capacity(w), 1);
  EXPECT_REFUSED(w, MSS_ERR_FULL, mss_world_add_circle(w, 0.5, 0.0, 0.1, NULL));
  mss_world_destroy(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_edit_kind_is_undone_and_redone_exactly),
      cmocka_unit_test(loading_a_file_into_a_world_is_one_undoable_edit),
      cmocka_unit_test(many_levels_interleaved_with_steps),
      cmocka_unit_test(a_new_edit_clears_the_redo_steps),
      cmocka_unit_test(edits_that_change_nothing_or_fail_record_nothing),
      cmocka_unit_test(refused_calls_keep_redo_when_the_scene_is_too_large),
      cmocka_unit_test(edits_during_a_drag_belong_to_the_drag),
      cmocka_unit_test(the_backup_is_not_part_of_the_history),
      cmocka_unit_test(memory_stays_within_the_bound_and_the_oldest_go_first),
      cmocka_unit_test(a_scene_too_large_for_the_budget_is_not_recorded),
      cmocka_unit_test(recording_off_keeps_the_steps_as_they_are),
      cmocka_unit_test(random_edits_undo_and_redo_as_snapshots_would),
      cmocka_unit_test(building_by_single_calls_records_deltas),
      cmocka_unit_test(history_functions_refuse_bad_arguments),
      cmocka_unit_test(a_delta_whose_base_does_not_fit_beside_it_is_dropped),
      cmocka_unit_test(set_def_keeps_the_obstacle_capacity),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

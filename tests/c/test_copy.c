/* SPDX-License-Identifier: MIT */
/* mss_world_copy: a copy hashes, steps, restores its initial scene and its
 * backup as the original does, bit for bit, and shares nothing with it; and
 * the backup's and the initial scene's saving functions
 * (mss_world_get_backup / set_backup, save_initial_text / load_initial_text)
 * give them back, and refuse bad input leaving the world as it was. */
#include <stdlib.h>
#include <string.h>
#include "cloth.h"
#include "support.h"

#define DT (1.0 / 60.0)

static mss_world* copy_of(const mss_world* w) {
  mss_world* c = NULL;
  MSS_ASSERT_OK(mss_world_copy(w, &c));
  assert_non_null(c);
  return c;
}

/* The positions and velocities of a and b are the same bits. */
static void assert_same_state(const mss_world* a, const mss_world* b) {
  const size_t n = (size_t)mss_world_particle_count(a);
  assert_int_equal(mss_world_particle_count(b), (int32_t)n);
  assert_memory_equal(mss_world_positions_const(a), mss_world_positions_const(b), 2 * n * sizeof(double));
  assert_memory_equal(mss_world_velocities_const(a), mss_world_velocities_const(b), 2 * n * sizeof(double));
}

/* restore_backup, then restore_initial, on a and b: the same hash after each. */
static void assert_same_restores(mss_world* a, mss_world* b) {
  MSS_ASSERT_OK(mss_world_restore_backup(a));
  MSS_ASSERT_OK(mss_world_restore_backup(b));
  assert_true(mss_world_hash(b) == mss_world_hash(a));
  MSS_ASSERT_OK(mss_world_restore_initial(a));
  MSS_ASSERT_OK(mss_world_restore_initial(b));
  assert_true(mss_world_hash(b) == mss_world_hash(a));
}

/* The default scene with everything a copy must carry: a few steps taken
 * (the first marks the initial scene and arms the energy guard), a backup,
 * then more steps, so the scene, the backup and the initial scene all differ. */
static mss_world* busy_world(mss_integrator integrator) {
  mss_world* w = mss_test_default_scene();
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_set_integrator(w, integrator));
  MSS_ASSERT_OK(mss_world_set_point_damping(w, 0.01));
  MSS_ASSERT_OK(mss_world_step(w, DT, 4));
  MSS_ASSERT_OK(mss_world_backup(w));
  MSS_ASSERT_OK(mss_world_step(w, DT, 4));
  return w;
}

/* For each integrator: the copy's mss_world_hash equals the original's
 * (mss.h: the copy "hashes equal"), and 30 frames of stepping, fixed and
 * automatic, give both the same positions and velocities bit for bit and the
 * same hash after every frame (mss.h: "stepping the copy gives the bits
 * stepping src gives"), with the same automatic-step report. */
static void a_copy_hashes_and_steps_as_the_original(void** state) {
  static const mss_integrator all[] = {MSS_EULER, MSS_SEMI_IMPLICIT, MSS_VERLET, MSS_IMPLICIT, MSS_RK4};
  size_t k;
  int f;
  (void)state;
  for (k = 0; k < sizeof all / sizeof all[0]; k++) {
    mss_world* w = busy_world(all[k]);
    mss_world* c = copy_of(w);
    assert_true(mss_world_hash(c) == mss_world_hash(w));
    for (f = 0; f < 30; f++) {
      int32_t nw = 0, nc = 0;
      if (f % 2 == 0) {
        MSS_ASSERT_OK(mss_world_step(w, DT, 3));
        MSS_ASSERT_OK(mss_world_step(c, DT, 3));
      } else {
        MSS_ASSERT_OK(mss_world_step_auto(w, DT, MSS_AUTO_SAFETY_DEFAULT, MSS_AUTO_MAX_SUBSTEPS_DEFAULT, &nw));
        MSS_ASSERT_OK(mss_world_step_auto(c, DT, MSS_AUTO_SAFETY_DEFAULT, MSS_AUTO_MAX_SUBSTEPS_DEFAULT, &nc));
        assert_int_equal(nc, nw);
      }
      assert_same_state(w, c);
      if (mss_world_hash(c) != mss_world_hash(w)) fail_msg("integrator %d: the hashes part at frame %d", all[k], f);
    }
    {
      mss_auto_info a, b;
      MSS_ASSERT_OK(mss_world_auto_info(w, &a));
      MSS_ASSERT_OK(mss_world_auto_info(c, &b));
      assert_int_equal(b.substeps, a.substeps);
      assert_memory_equal(&b.energy_ratio, &a.energy_ratio, sizeof a.energy_ratio);
    }
    mss_world_destroy(c);
    mss_world_destroy(w);
  }
}

/* The 64 x 64 cloth (tests/c/cloth.h) on two threads with walls of the
 * exact contact: the copy's 10 frames have the original's bits (mss.h:
 * mss_world_copy; the copy makes its own worker threads). */
static void a_copy_of_a_threaded_cloth_steps_as_the_original(void** state) {
  mss_world* w = mss_test_cloth(MSS_SEMI_IMPLICIT, 2, MSS_WALL_EXACT);
  mss_world* c;
  int f;
  (void)state;
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_step(w, DT, 3));
  c = copy_of(w);
  for (f = 0; f < 10; f++) {
    MSS_ASSERT_OK(mss_world_step(w, DT, 3));
    MSS_ASSERT_OK(mss_world_step(c, DT, 3));
  }
  assert_same_state(w, c);
  assert_true(mss_world_hash(c) == mss_world_hash(w));
  mss_world_destroy(c);
  mss_world_destroy(w);
}

/* restore_initial and restore_backup on a copy give the hash they give on
 * the original (mss.h: the copy holds src's initial scene and backup), and
 * the copy's backup reads back as the original's (mss_world_get_backup: the
 * same count and the same 2 n doubles of each). */
static void a_copy_restores_the_initial_scene_and_the_backup(void** state) {
  mss_world* w = busy_world(MSS_SEMI_IMPLICIT);
  mss_world* c = copy_of(w);
  int32_t nw = -1, nc = -1;
  const double *xw = NULL, *vw = NULL, *xc = NULL, *vc = NULL;
  (void)state;
  assert_true(mss_world_has_initial(c));
  MSS_ASSERT_OK(mss_world_get_backup(w, &nw, &xw, &vw));
  MSS_ASSERT_OK(mss_world_get_backup(c, &nc, &xc, &vc));
  assert_int_equal(nc, nw);
  assert_int_equal(nw, MSS_TEST_CHAIN);
  assert_memory_equal(xc, xw, 2 * (size_t)nw * sizeof(double));
  assert_memory_equal(vc, vw, 2 * (size_t)nw * sizeof(double));
  assert_same_restores(w, c);
  assert_same_state(w, c);
  mss_world_destroy(c);
  mss_world_destroy(w);
}

/* A world never stepped has no initial scene: restore_initial empties it and
 * restores the creation settings (mss.h: mss_world_restore_initial). On a
 * copy it does the same: gravity changed after creation comes back to the
 * creation value, -9.8 (MSS_SETTINGS_TABLE's default), and the hashes agree. */
static void a_copy_keeps_the_creation_settings(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* c;
  mss_world_def d;
  (void)state;
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_set_gravity(w, 0.0, -1.0));
  c = copy_of(w);
  assert_false(mss_world_has_initial(c));
  MSS_ASSERT_OK(mss_world_restore_initial(w));
  MSS_ASSERT_OK(mss_world_restore_initial(c));
  MSS_ASSERT_OK(mss_world_get_def(c, &d));
  assert_true(d.gravity[1] == mss_default_world_def().gravity[1]);
  assert_int_equal(mss_world_particle_count(c), 0);
  assert_true(mss_world_hash(c) == mss_world_hash(w));
  mss_world_destroy(c);
  mss_world_destroy(w);
}

/* One frame of w: an automatic one (auto) or 4 sub-steps. */
static mss_result frame(mss_world* w, bool automatic) {
  return automatic ? mss_world_step_auto(w, DT, MSS_AUTO_SAFETY_DEFAULT, MSS_AUTO_MAX_SUBSTEPS_DEFAULT, NULL)
                   : mss_world_step(w, DT, 4);
}

/* The references a step compares with are copied, not taken again. After a
 * frame (the reference: the energy then, well under 1 J), a velocity written
 * through the state array (not an edit: the references stay, mss.h "writes
 * through the state arrays are not seen") makes the next frame UNSTABLE on
 * the original, and on the copy too; a reference re-taken at the copy would
 * let it through. The energy guard's: 50 m/s, kinetic energy 12.5 J over 10
 * times the reference. The automatic step's, with the guard off: 20 m/s,
 * 2 J over MSS__AUTO_CEILING = 2 times its reference (step.c), so every
 * rerun is refused up to the sub-step cap. */
static void a_copy_keeps_the_references_of_the_guard_and_the_automatic_step(void** state) {
  int automatic;
  (void)state;
  for (automatic = 0; automatic < 2; automatic++) {
    mss_world* w = mss_test_default_scene();
    mss_world* c;
    assert_non_null(w);
    if (automatic) MSS_ASSERT_OK(mss_world_set_energy_guard(w, false, MSS_ENERGY_GUARD_DEFAULT_FACTOR));
    MSS_ASSERT_OK(frame(w, automatic));
    mss_world_velocities(w)[2 * 2] = automatic ? 20.0 : 50.0;
    c = copy_of(w);
    assert_int_equal(frame(w, automatic), MSS_ERR_UNSTABLE);
    assert_int_equal(frame(c, automatic), MSS_ERR_UNSTABLE);
    assert_true(mss_world_hash(c) == mss_world_hash(w));
    mss_world_destroy(c);
    mss_world_destroy(w);
  }
}

/* The copy shares nothing: editing and stepping it leaves the original's
 * hash as it was, and the copy steps on after the original is destroyed
 * (mss.h: "The two worlds share nothing"). Its edit history starts empty
 * with the original's limits (mss.h: "the copy's starts empty, with src's
 * limits"): 0 undo levels, max_levels 7 as set. */
static void a_copy_is_independent(void** state) {
  mss_world* w = busy_world(MSS_SEMI_IMPLICIT);
  mss_world* c;
  mss_history_info h;
  uint64_t before;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_history_limits(w, 7, MSS_HISTORY_DEFAULT_BYTES));
  MSS_ASSERT_OK(mss_world_nail(w, 3));
  c = copy_of(w);
  MSS_ASSERT_OK(mss_world_history_info(c, &h));
  assert_int_equal(h.undo_levels, 0);
  assert_int_equal(h.max_levels, 7);
  assert_int_equal(mss_world_undo_edit(c), MSS_ERR_NO_UNDO);
  before = mss_world_hash(w);
  assert_true(mss_test_particle(c, 0.5, 0.5, 0.0, 0.0, 0.02, 0) >= 0);
  MSS_ASSERT_OK(mss_world_backup(c));
  MSS_ASSERT_OK(mss_world_mark_initial(c));
  MSS_ASSERT_OK(mss_world_set_energy_guard(c, false, 3.0));
  MSS_ASSERT_OK(mss_world_step(c, DT, 4));
  mss_world_positions(c)[0] = 1.0;
  assert_true(mss_world_hash(w) == before);
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN);
  mss_world_destroy(w);
  MSS_ASSERT_OK(mss_world_step(c, DT, 4));
  MSS_ASSERT_OK(mss_world_restore_initial(c));
  assert_int_equal(mss_world_particle_count(c), MSS_TEST_CHAIN + 1);
  mss_world_destroy(c);
}

/* A drag in progress is copied as it is (mss.h: "the copy is dragging the
 * same particle"): the same drag target, hash and steps; ending the copy's
 * drag leaves the original dragging, with MSS_TEST_CHAIN + 1 particles (the
 * anchor) against the copy's MSS_TEST_CHAIN. */
static void a_drag_is_copied_as_it_is(void** state) {
  mss_world* w = busy_world(MSS_SEMI_IMPLICIT);
  mss_world* c;
  (void)state;
  MSS_ASSERT_OK(mss_world_begin_drag(w, 4, 0.5, 0.2));
  c = copy_of(w);
  assert_int_equal(mss_world_drag_target(c), 4);
  assert_true(mss_world_hash(c) == mss_world_hash(w));
  MSS_ASSERT_OK(mss_world_drag_to(w, 0.4, 0.1));
  MSS_ASSERT_OK(mss_world_drag_to(c, 0.4, 0.1));
  MSS_ASSERT_OK(mss_world_step(w, DT, 4));
  MSS_ASSERT_OK(mss_world_step(c, DT, 4));
  assert_same_state(w, c);
  MSS_ASSERT_OK(mss_world_end_drag(c));
  assert_int_equal(mss_world_drag_target(w), 4);
  assert_int_equal(mss_world_particle_count(w), MSS_TEST_CHAIN + 1);
  assert_int_equal(mss_world_particle_count(c), MSS_TEST_CHAIN);
  MSS_ASSERT_OK(mss_world_end_drag(w));
  MSS_ASSERT_OK(mss_world_step(w, DT, 4));
  MSS_ASSERT_OK(mss_world_step(c, DT, 4));
  assert_true(mss_world_hash(c) == mss_world_hash(w));
  mss_world_destroy(c);
  mss_world_destroy(w);
}

/* NULL arguments: MSS_ERR_NULL, and *out left NULL (mss.h: "*out (NULL on
 * error)"), even when it held a pointer before. */
static void copy_refuses_null(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* out = w;
  (void)state;
  assert_int_equal(mss_world_copy(NULL, &out), MSS_ERR_NULL);
  assert_null(out);
  assert_int_equal(mss_world_copy(w, NULL), MSS_ERR_NULL);
  mss_world_destroy(w);
}

/* The text of what restore_initial restores (mss_world_save_initial_text). */
static char* initial_text(const mss_world* w, size_t* len) {
  size_t need = 0;
  char* buf;
  assert_int_equal(mss_world_save_initial_text(w, NULL, 0, &need), MSS_ERR_FULL);
  buf = malloc(need + 1);
  assert_non_null(buf);
  MSS_ASSERT_OK(mss_world_save_initial_text(w, buf, need + 1, len));
  assert_int_equal(*len, need);
  return buf;
}

/* The saving functions give another world of the same capacities the
 * original's initial scene and backup: with the scene through its text too,
 * the hash equals the original's, and so do the hashes after restore_initial
 * and after restore_backup (mss.h: mss_world_load_initial_text, "gives that
 * world's initial scene back bit for bit"; mss_world_set_backup, "gives it
 * back bit for bit"). Also for a world with no initial scene: its creation
 * settings come back (gravity -9.8, the default, after a change to -1). */
static void the_initial_scene_and_the_backup_go_through_their_saving_functions(void** state) {
  int marked;
  (void)state;
  for (marked = 0; marked < 2; marked++) {
    mss_world* w = marked ? busy_world(MSS_RK4) : mss_test_default_scene();
    mss_world* o = mss_test_default_scene();
    char scene[16384];
    size_t len = 0, ilen = 0;
    char* text;
    assert_non_null(w);
    assert_non_null(o);
    if (!marked) {
      MSS_ASSERT_OK(mss_world_set_gravity(w, 0.0, -1.0));
      MSS_ASSERT_OK(mss_world_backup(w));
    }
    text = initial_text(w, &ilen);
    MSS_ASSERT_OK(mss_world_save_text(w, scene, sizeof scene, &len));
    MSS_ASSERT_OK(mss_world_load_text_into(o, scene, len, NULL, 0));
    MSS_ASSERT_OK(mss_world_load_initial_text(o, text, ilen, mss_world_has_initial(w), NULL, 0));
    {
      int32_t n = 0;
      const double *x = NULL, *v = NULL;
      MSS_ASSERT_OK(mss_world_get_backup(w, &n, &x, &v));
      MSS_ASSERT_OK(mss_world_set_backup(o, n, x, v));
    }
    assert_true(mss_world_hash(o) == mss_world_hash(w));
    assert_same_restores(w, o);
    if (!marked) {
      mss_world_def d;
      MSS_ASSERT_OK(mss_world_get_def(o, &d));
      assert_true(d.gravity[1] == mss_default_world_def().gravity[1]);
    }
    free(text);
    mss_world_destroy(o);
    mss_world_destroy(w);
  }
}

/* set_backup refuses, changing nothing (EXPECT_REFUSED: the hash stays): a
 * count of -1 or over the capacity 64 (BAD_VALUE, the message naming the
 * count), a NaN position or an infinite velocity (NOT_FINITE, the message
 * naming the particle and the value), NULL arrays for n > 0 (NULL).
 * get_backup before any backup: NO_BACKUP, its outputs untouched. */
static void the_backup_functions_refuse_bad_input(void** state) {
  mss_world* w = mss_test_default_scene();
  double x[4] = {0.0, 0.0, 0.1, 0.2}, v[4] = {0.0, 0.0, 0.0, 0.0};
  int32_t n = 99;
  const double* p = x;
  const double* q = v;
  (void)state;
  assert_int_equal(mss_world_get_backup(w, &n, &p, &q), MSS_ERR_NO_BACKUP);
  assert_int_equal(n, 99);
  assert_ptr_equal(p, x);
  assert_int_equal(mss_world_get_backup(NULL, &n, &p, &q), MSS_ERR_NULL);
  assert_int_equal(mss_world_get_backup(w, NULL, &p, &q), MSS_ERR_NULL);
  MSS_ASSERT_OK(mss_world_backup(w));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_backup(w, -1, x, v));
  assert_non_null(strstr(mss_world_last_error(w), "-1 particles"));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_set_backup(w, 65, x, v));
  assert_non_null(strstr(mss_world_last_error(w), "capacity 64"));
  x[3] = NAN;
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_backup(w, 2, x, v));
  assert_non_null(strstr(mss_world_last_error(w), "particle 1: its position (0.1, nan)"));
  x[3] = 0.2;
  v[0] = INFINITY;
  EXPECT_REFUSED(w, MSS_ERR_NOT_FINITE, mss_world_set_backup(w, 2, x, v));
  assert_non_null(strstr(mss_world_last_error(w), "particle 0: its velocity (inf, 0)"));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_set_backup(w, 2, NULL, v));
  assert_int_equal(mss_world_set_backup(NULL, 0, NULL, NULL), MSS_ERR_NULL);
  /* n = 0: an empty backup, which restores nothing */
  MSS_ASSERT_OK(mss_world_set_backup(w, 0, NULL, NULL));
  MSS_ASSERT_OK(mss_world_get_backup(w, &n, &p, &q));
  assert_int_equal(n, 0);
  mss_world_destroy(w);
}

/* load_initial_text refuses, changing nothing (EXPECT_REFUSED; and
 * has_initial stays false): text that is no scene (FILE_FORMAT, err naming
 * "scene text:1"), a scene of 5 particles read unmarked (BAD_VALUE: the
 * creation settings hold no scene), a scene of 5 particles into a world of
 * capacity 2 (FULL). save_initial_text: NULL arguments (NULL) and a buffer
 * too small (FULL with *out_len the whole length). */
static void the_initial_text_functions_refuse_bad_input(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* small = NULL;
  mss_world_def d = mss_default_world_def();
  char err[512] = "";
  char tiny[8];
  size_t len = 0, need = 0;
  char* text;
  (void)state;
  MSS_ASSERT_OK(mss_world_mark_initial(w));
  text = initial_text(w, &len);
  d.particle_capacity = 2;
  MSS_ASSERT_OK(mss_world_create(&d, &small));
  EXPECT_REFUSED(small, MSS_ERR_FILE_FORMAT, mss_world_load_initial_text(small, "hello\n", 6, true, err, sizeof err));
  assert_non_null(strstr(err, "scene text:1"));
  EXPECT_REFUSED(small, MSS_ERR_FULL, mss_world_load_initial_text(small, text, len, true, err, sizeof err));
  EXPECT_REFUSED(w, MSS_ERR_BAD_VALUE, mss_world_load_initial_text(w, text, len, false, err, sizeof err));
  assert_non_null(strstr(err, "5 particles and 4 springs"));
  assert_true(mss_world_has_initial(w));
  assert_false(mss_world_has_initial(small));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_load_initial_text(w, NULL, 3, true, err, sizeof err));
  assert_int_equal(mss_world_load_initial_text(NULL, text, len, true, err, sizeof err), MSS_ERR_NULL);
  assert_int_equal(mss_world_save_initial_text(NULL, tiny, sizeof tiny, &need), MSS_ERR_NULL);
  assert_int_equal(mss_world_save_initial_text(w, tiny, sizeof tiny, NULL), MSS_ERR_NULL);
  assert_int_equal(mss_world_save_initial_text(w, NULL, 4, &need), MSS_ERR_NULL);
  assert_int_equal(mss_world_save_initial_text(w, tiny, sizeof tiny, &need), MSS_ERR_FULL);
  assert_int_equal(need, len);
  free(text);
  mss_world_destroy(small);
  mss_world_destroy(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(a_copy_hashes_and_steps_as_the_original),
      cmocka_unit_test(a_copy_of_a_threaded_cloth_steps_as_the_original),
      cmocka_unit_test(a_copy_restores_the_initial_scene_and_the_backup),
      cmocka_unit_test(a_copy_keeps_the_creation_settings),
      cmocka_unit_test(a_copy_keeps_the_references_of_the_guard_and_the_automatic_step),
      cmocka_unit_test(a_copy_is_independent),
      cmocka_unit_test(a_drag_is_copied_as_it_is),
      cmocka_unit_test(copy_refuses_null),
      cmocka_unit_test(the_initial_scene_and_the_backup_go_through_their_saving_functions),
      cmocka_unit_test(the_backup_functions_refuse_bad_input),
      cmocka_unit_test(the_initial_text_functions_refuse_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

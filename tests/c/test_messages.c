/* SPDX-License-Identifier: MIT */
/* Messages that name the value: after every kind of refusal,
 * mss_world_last_error (for calls that change a world) and mss_last_error
 * (every call, per thread) hold the code's sentence (mss_result_string)
 * followed by what was refused with its value, and the world is unchanged.
 * The expected texts come from the call's arguments and the default scene
 * of support.h (5 particles, 4 springs, capacities 64), written out in
 * full so that a change of wording shows here. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "support.h"

/* The sentence of `code`, then " (detail)". */
static const char* expected(mss_result code, const char* detail) {
  static char text[MSS_ERROR_MESSAGE_MAX];
  snprintf(text, sizeof text, "%s (%s)", mss_result_string(code), detail);
  return text;
}

/* `call` returns `code`, changes nothing, and leaves the message "<sentence
 * of code> (detail)" in w and in the thread. */
#define EXPECT_MESSAGE(w, code, call, detail)                      \
  do {                                                             \
    EXPECT_REFUSED(w, code, call);                                 \
    assert_string_equal(mss_world_last_error(w), expected(code, detail)); \
    assert_string_equal(mss_last_error(), expected(code, detail)); \
  } while (0)

static void indices_name_the_index_and_the_count(void** state) {
  mss_world* w = mss_test_default_scene();
  int32_t map[8];
  (void)state;
  assert_string_equal(mss_world_last_error(w), ""); /* no failure yet */
  EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_nail(w, 7), "particle 7: the world has 5, numbered from 0");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_toggle_nail(w, -1), "particle -1: the world has 5, numbered from 0");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_begin_drag(w, 5, 0.0, 0.0),
                 "particle 5: the world has 5, numbered from 0");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_set_spring_stiffness(w, 9, 0.1, 1.0),
                 "spring 9: the world has 4, numbered from 0");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_remove_particle(w, 5, NULL, 0, NULL, 0),
                 "particle 5: the world has 5, numbered from 0");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_remove_spring(w, 4, NULL, 0),
                 "spring 4: the world has 4, numbered from 0");
  {
    mss_spring_def s = mss_default_spring_def();
    s.a = 1;
    s.b = 12;
    EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_add_spring(w, &s, NULL),
                   "spring 4: end particle 12: the world has 5, numbered from 0");
  }
  /* the maps of a removal: their lengths and the counts they must reach */
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_remove_particle(w, 0, map, 3, NULL, 0),
                 "particle_map_len 3 is shorter than the 5 particles");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_remove_particle(w, 0, NULL, 0, map, 2),
                 "spring_map_len 2 is shorter than the 4 springs");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_remove_spring(w, 0, map, 3),
                 "spring_map_len 3 is shorter than the 4 springs");
  mss_world_destroy(w);
}

static void settings_name_the_setting_and_the_value(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* none = NULL;
  mss_world_def d = mss_default_world_def();
  (void)state;
  /* the settings table's own sentences (mss_def_set_setting's err) */
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_set_restitution(w, 2.0), "restitution 2 is outside [0, 1]");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_set_stiffness(w, -1.0), "stiffness -1 must be > 0");
  EXPECT_MESSAGE(w, MSS_ERR_NOT_FINITE, mss_world_set_point_damping(w, NAN), "point_damping: NaN is not a finite number");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_set_energy_guard(w, true, 0.5),
                 "energy guard factor 0.5 must be finite and > 1");
  /* creation has no world: the thread's message */
  d.restitution = 2.0;
  assert_int_equal(mss_world_create(&d, &none), MSS_ERR_BAD_VALUE);
  assert_string_equal(mss_last_error(), expected(MSS_ERR_BAD_VALUE, "restitution 2 is outside [0, 1]"));
  /* and the world's message is the world's last failure, not the thread's */
  assert_string_equal(mss_world_last_error(w),
                      expected(MSS_ERR_BAD_VALUE, "energy guard factor 0.5 must be finite and > 1"));
  mss_world_destroy(w);
}

static void steps_name_dt_and_substeps(void** state) {
  mss_world* w = mss_test_default_scene();
  char detail[128];
  (void)state;
  EXPECT_MESSAGE(w, MSS_ERR_BAD_STEP, mss_world_step(w, 0.0, 1), "dt 0, substeps 1; MSS_MAX_SUBSTEPS is 1000000");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_STEP, mss_world_step(w, 0.5, 0), "dt 0.5, substeps 0; MSS_MAX_SUBSTEPS is 1000000");
  /* the bound on sub-steps per call */
  snprintf(detail, sizeof detail, "dt 0.5, substeps %d; MSS_MAX_SUBSTEPS is %d", MSS_MAX_SUBSTEPS + 1, MSS_MAX_SUBSTEPS);
  EXPECT_MESSAGE(w, MSS_ERR_BAD_STEP, mss_world_step(w, 0.5, MSS_MAX_SUBSTEPS + 1), detail);
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_step_auto(w, 0.5, 2.0, 10, NULL),
                 "dt 0.5, safety 2, max_substeps 10: dt finite and > 0, safety in (0, 1], max_substeps in [1, 1000000]");
  /* a mass written through the state array: the particle and the value */
  mss_world_masses(w)[2] = -1.0;
  EXPECT_MESSAGE(w, MSS_ERR_BAD_STATE, mss_world_step(w, 0.01, 1), "particle 2: mass -1, written through a state array");
  mss_world_masses(w)[2] = 0.01;
  mss_world_destroy(w);
}

static void edits_name_the_value(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_particle_def p = mss_default_particle_def();
  mss_spring_def s = mss_default_spring_def();
  double xy[2 * 60] = {0.0};
  (void)state;
  p.mass = -1.0;
  EXPECT_MESSAGE(w, MSS_ERR_BAD_MASS, mss_world_add_particle(w, &p, NULL), "particle 5: mass -1");
  p.mass = 0.01;
  p.radius = -0.5;
  EXPECT_MESSAGE(w, MSS_ERR_BAD_RADIUS, mss_world_add_particle(w, &p, NULL), "particle 5: radius -0.5");
  EXPECT_MESSAGE(w, MSS_ERR_FULL, mss_world_add_particles(w, 60, xy, NULL, NULL, NULL, NULL, NULL),
                 "65 particles would not fit: the capacity is 64");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_add_particles(w, -3, xy, NULL, NULL, NULL, NULL, NULL),
                 "a batch of -3 particles: the count must be >= 0");
  s.a = 2;
  s.b = 2;
  EXPECT_MESSAGE(w, MSS_ERR_SELF_SPRING, mss_world_add_spring(w, &s, NULL), "spring 4 joins particle 2 to itself");
  s.a = 1;
  s.b = 0;
  EXPECT_MESSAGE(w, MSS_ERR_DUPLICATE, mss_world_add_spring(w, &s, NULL), "spring 4: particles 1 and 0 are joined already");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_set_spring_stiffness(w, 1, -2.0, 1.0),
                 "spring 1: rest length -2 must be finite and >= 0");
  EXPECT_MESSAGE(w, MSS_ERR_ZERO_LENGTH, mss_world_set_spring_derived(w, 1, 0.0), "spring 1: rest length 0");
  EXPECT_MESSAGE(w, MSS_ERR_NOT_FINITE, mss_world_begin_drag(w, 1, NAN, 0.0), "the drag point (nan, 0)");
  mss_world_destroy(w);
}

static void reading_calls_and_files_use_the_thread_message(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* loaded = NULL;
  int32_t index = 0;
  char err[256];
  char want[MSS_ERROR_MESSAGE_MAX];
  (void)state;
  EXPECT_MESSAGE(w, MSS_ERR_BAD_INDEX, mss_world_nail(w, 9), "particle 9: the world has 5, numbered from 0");
  /* a pick only reads w: it may run on several threads, so it writes only the thread's message */
  assert_int_equal(mss_world_pick(w, 0.0, 0.0, -1.0, &index), MSS_ERR_BAD_VALUE);
  assert_string_equal(mss_last_error(), expected(MSS_ERR_BAD_VALUE, "pick at (0, 0) within radius -1: finite numbers, radius >= 0"));
  assert_string_equal(mss_world_last_error(w), expected(MSS_ERR_BAD_INDEX, "particle 9: the world has 5, numbered from 0"));
  /* a success leaves both messages as they were (as errno) */
  MSS_ASSERT_OK(mss_world_nail(w, 1));
  assert_string_equal(mss_world_last_error(w), expected(MSS_ERR_BAD_INDEX, "particle 9: the world has 5, numbered from 0"));
  /* a load: the err buffer's sentence is the detail */
  assert_int_equal(mss_world_load_text("hello\n", 6, &loaded, err, sizeof err), MSS_ERR_FILE_FORMAT);
  assert_null(loaded);
  snprintf(want, sizeof want, "%s (%s)", mss_result_string(MSS_ERR_FILE_FORMAT), err);
  assert_string_equal(mss_last_error(), want);
  assert_non_null(strstr(err, "scene text:1:"));
  /* a load into w names it in w too, and leaves w as it was */
  EXPECT_REFUSED(w, MSS_ERR_FILE_FORMAT, mss_world_load_text_into(w, "hello\n", 6, NULL, 0));
  assert_string_equal(mss_world_last_error(w), want);
  /* NULL has no world: the thread's message */
  assert_int_equal(mss_world_nail(NULL, 0), MSS_ERR_NULL);
  assert_string_equal(mss_last_error(), mss_result_string(MSS_ERR_NULL));
  assert_ptr_equal(mss_world_last_error(NULL), mss_last_error());
  mss_world_destroy(w);
}

/* Found in review (issue 26): a refusal names the rule that refuses.
 * - A scene spring of stiffness 1e308 is finite and >= 0; what refuses it is
 *   its energy in the box, k (D + l)^2 with D the diagonal (mss__spring_fits:
 *   1e308 x (3.33 + 0.15)^2 > DBL_MAX), so the file's message says that, not
 *   "must be >= 0" (what 0038018 said).
 * - contact_epsilon 1 leaves the first particle's radius 0.02 no room
 *   between walls 2 m high (2 (0.02 + 1) >= 2): a value out of range
 *   (BAD_VALUE) named first, not the walls' rule (0038018: BAD_WALLS, "walls
 *   need finite bounds with xmin < xmax ... (walls: particle 0's radius
 *   ..."); new walls 0.03125 m high that leave no room are still BAD_WALLS. */
static void refusals_name_the_rule_that_refuses(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* loaded = NULL;
  mss_walls low = {-4.0 / 3.0, -1.0, 4.0 / 3.0, -0.96875};
  static char text[8192];
  char edited[8192], err[512];
  size_t len = 0;
  long line = 1;
  char *spring, *end, *c;
  (void)state;
  MSS_ASSERT_OK(mss_world_save_text(w, text, sizeof text, &len));
  spring = strstr(text, "\ns 0 1 ");
  assert_non_null(spring);
  for (c = text; c <= spring; c++) line += *c == '\n';
  end = strchr(spring + 1, '\n');
  snprintf(edited, sizeof edited, "%.*s\ns 0 1 0x1.3333333333333p-3 1e308%s", (int)(spring - text), text, end);
  assert_int_equal(mss_world_load_text(edited, strlen(edited), &loaded, err, sizeof err), MSS_ERR_BAD_VALUE);
  assert_null(loaded);
  snprintf(text, sizeof text,
           "scene text:%ld: spring 0: stiffness 1e308: its energy in the box, k (D + l)^2 with D the box's diagonal, "
           "overflows",
           line);
  assert_string_equal(err, text);
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_set_contact_epsilon(w, 1.0),
                 "contact_epsilon 1: particle 0's radius 0.02 does not fit the walls (2 (r + contact_epsilon) must be "
                 "below 2)");
  EXPECT_MESSAGE(w, MSS_ERR_BAD_WALLS, mss_world_set_walls(w, &low),
                 "walls: particle 0's radius 0.02 does not fit the walls (2 (r + contact_epsilon) must be below "
                 "0.03125)");
  mss_world_destroy(w);
}

/* An interrupt callback that says stop at its third call. */
static bool stop_at_third_call(void* user) {
  int* calls = (int*)user;
  return ++*calls == 3;
}

static void an_interrupted_step_keeps_the_last_whole_sub_step(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* same = mss_test_default_scene();
  const double h = 1.0 / 1024.0; /* dt / 100 and 12 h are exact, so both worlds step by the same h */
  int calls = 0;
  (void)state;
  EXPECT_MESSAGE(w, MSS_ERR_BAD_VALUE, mss_world_set_interrupt(w, stop_at_third_call, &calls, 0),
                 "interrupt every 0 sub-steps: must be >= 1");
  MSS_ASSERT_OK(mss_world_set_interrupt(w, stop_at_third_call, &calls, 4));
  /* asked before sub-steps 4, 8 and 12: the third says stop, so 12 sub-steps were done */
  assert_int_equal(mss_world_step(w, 100.0 * h, 100), MSS_ERR_INTERRUPTED);
  assert_int_equal(calls, 3);
  assert_string_equal(mss_world_last_error(w),
                      expected(MSS_ERR_INTERRUPTED, "after sub-step 12 of 100 of a step of dt 0.09765625"));
  MSS_ASSERT_OK(mss_world_step(same, 12.0 * h, 12));
  assert_true(mss_world_hash(w) == mss_world_hash(same));
  /* off again: a whole step */
  MSS_ASSERT_OK(mss_world_set_interrupt(w, NULL, NULL, 0));
  MSS_ASSERT_OK(mss_world_step(w, 100.0 * h, 100));
  assert_int_equal(calls, 3);
  mss_world_destroy(w);
  mss_world_destroy(same);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(indices_name_the_index_and_the_count),
    cmocka_unit_test(settings_name_the_setting_and_the_value),
    cmocka_unit_test(steps_name_dt_and_substeps),
    cmocka_unit_test(edits_name_the_value),
    cmocka_unit_test(reading_calls_and_files_use_the_thread_message),
    cmocka_unit_test(refusals_name_the_rule_that_refuses),
    cmocka_unit_test(an_interrupted_step_keeps_the_last_whole_sub_step),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* SPDX-License-Identifier: MIT */
/* Scene files: a save and a load give back every array bit for bit; every
 * kind of bad file is refused with an error that names its line, and the
 * world the user had stays exactly as it was; a failed save leaves the old
 * file on disk as it was. Files live in the test's working directory (ctest
 * runs it in the build tree). */
#include <stdio.h>
#include <errno.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>
#include "support.h"

/* A scene that uses every field: odd doubles (a subnormal, -0, 1/3, large
 * and tiny values), velocities, nails, explicit and derived springs, and
 * settings away from their defaults. */
#define DT_SCENE (1.0 / 60.0)

static mss_world* varied_world_with(int32_t obstacle_capacity) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  mss_particle_def p = mss_default_particle_def();
  mss_spring_def s = mss_default_spring_def();
  int32_t i;
  d.obstacle_capacity = obstacle_capacity;
  d.particle_capacity = 40;
  d.spring_capacity = 50;
  d.gravity[0] = 0.1;
  d.gravity[1] = -9.81;
  d.walls.xmin = -4.0 / 3.0;
  d.walls.xmax = 4.0 / 3.0;
  d.restitution = 1.0 / 3.0;
  d.contact_epsilon = 1e-7;
  d.integrator = MSS_RK4;
  d.point_damping = 0.01;
  d.spring_damping = 0.02;
  d.stiffness = 1.7;
  d.drag_stiffness = 5.0;
  if (mss_world_create(&d, &w) != MSS_OK) return NULL;
  for (i = 0; i < 12; i++) {
    p.x = -1.0 + 0.17 * i + 1e-13 * i;
    p.y = 0.5 - 0.3 / (i + 1);
    p.vx = i == 3 ? -0.0 : 0.1 * i;
    p.vy = i == 4 ? 4.9406564584124654e-324 : -1.0 / (i + 3);
    p.mass = 0.01 * (1 + i % 3) + 1e-17;
    p.radius = i == 5 ? 0.0 : 0.02 + 0.001 * i;
    p.nailed = i % 5 == 0;
    if (mss_world_add_particle(w, &p, NULL) != MSS_OK) return NULL;
  }
  for (i = 0; i + 1 < 12; i++) {
    s.a = i;
    s.b = i + 1;
    s.derived_stiffness = i % 2;
    s.stiffness = 3.0 + 1.0 / 7.0 * i;
    s.rest_from_distance = i % 3 != 0;
    s.rest_length = i == 9 ? 0.0 : 0.1 + 0.01 * i;
    if (i == 9) s.derived_stiffness = 0;
    if (mss_world_add_spring(w, &s, NULL) != MSS_OK) return NULL;
  }
  s.a = 0;
  s.b = 11;
  s.rest_from_distance = 1;
  s.derived_stiffness = 1;
  if (mss_world_add_spring(w, &s, NULL) != MSS_OK) return NULL;
  return w;
}

static mss_world* varied_world(void) { return varied_world_with(mss_default_world_def().obstacle_capacity); }

static void assert_same_def(const mss_world* a, const mss_world* b, int capacities) {
  mss_world_def da, db;
  MSS_ASSERT_OK(mss_world_get_def(a, &da));
  MSS_ASSERT_OK(mss_world_get_def(b, &db));
  if (capacities) {
    assert_int_equal(da.particle_capacity, db.particle_capacity);
    assert_int_equal(da.spring_capacity, db.spring_capacity);
  }
  assert_memory_equal(da.gravity, db.gravity, sizeof da.gravity);
  assert_int_equal(da.has_walls, db.has_walls);
  assert_memory_equal(&da.walls, &db.walls, sizeof da.walls);
  assert_memory_equal(&da.restitution, &db.restitution, sizeof(double));
  assert_memory_equal(&da.contact_epsilon, &db.contact_epsilon, sizeof(double));
  assert_int_equal(da.integrator, db.integrator);
  assert_memory_equal(&da.point_damping, &db.point_damping, sizeof(double));
  assert_memory_equal(&da.spring_damping, &db.spring_damping, sizeof(double));
  assert_memory_equal(&da.stiffness, &db.stiffness, sizeof(double));
  assert_memory_equal(&da.drag_stiffness, &db.drag_stiffness, sizeof(double));
}

/* Every particle and spring array, compared as bytes. */
static void assert_same_scene(const mss_world* a, const mss_world* b) {
  const int32_t n = mss_world_particle_count(a), m = mss_world_spring_count(a);
  assert_int_equal(n, mss_world_particle_count(b));
  assert_int_equal(m, mss_world_spring_count(b));
  assert_memory_equal(mss_world_positions_const(a), mss_world_positions_const(b), 2 * (size_t)n * sizeof(double));
  assert_memory_equal(mss_world_velocities_const(a), mss_world_velocities_const(b), 2 * (size_t)n * sizeof(double));
  assert_memory_equal(mss_world_masses_const(a), mss_world_masses_const(b), (size_t)n * sizeof(double));
  assert_memory_equal(mss_world_radii_const(a), mss_world_radii_const(b), (size_t)n * sizeof(double));
  assert_memory_equal(mss_world_nailed_const(a), mss_world_nailed_const(b), (size_t)n);
  if (m > 0) {
    assert_memory_equal(mss_world_spring_ends(a), mss_world_spring_ends(b), 2 * (size_t)m * sizeof(int32_t));
    assert_memory_equal(mss_world_rest_lengths(a), mss_world_rest_lengths(b), (size_t)m * sizeof(double));
    assert_memory_equal(mss_world_stiffnesses(a), mss_world_stiffnesses(b), (size_t)m * sizeof(double));
    assert_memory_equal(mss_world_derived_flags(a), mss_world_derived_flags(b), (size_t)m);
  }
  assert_same_def(a, b, 0);
}

static char* read_file(const char* path, size_t* len) {
  FILE* f = fopen(path, "rb");
  char* buf;
  long size;
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  size = ftell(f);
  fseek(f, 0, SEEK_SET);
  buf = malloc((size_t)size + 1);
  if (fread(buf, 1, (size_t)size, f) != (size_t)size) size = 0;
  buf[size] = '\0';
  fclose(f);
  if (len) *len = (size_t)size;
  return buf;
}

static void write_file(const char* path, const char* text) {
  FILE* f = fopen(path, "wb");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static int file_exists(const char* path) {
  FILE* f = fopen(path, "rb");
  if (f) fclose(f);
  return f != NULL;
}

/* The text of the world's scene, from mss_world_save_text. */
static char* scene_text(const mss_world* w) {
  size_t len = 0, len2 = 0;
  char* buf;
  assert_int_equal(mss_world_save_text(w, NULL, 0, &len), MSS_ERR_FULL);
  buf = malloc(len + 1);
  MSS_ASSERT_OK(mss_world_save_text(w, buf, len + 1, &len2));
  assert_int_equal(len, len2);
  assert_int_equal(strlen(buf), len);
  return buf;
}

static void save_then_load_gives_every_array_back_bit_for_bit(void** state) {
  mss_world* w = varied_world();
  mss_world* back = NULL;
  char err[256] = "";
  int k;
  (void)state;
  assert_non_null(w);
  MSS_ASSERT_OK(mss_world_set_energy_guard(w, true, 12.5));
  MSS_ASSERT_OK(mss_world_save(w, "roundtrip.mss", err, sizeof err));
  assert_string_equal(err, "");
  assert_false(file_exists("roundtrip.mss.tmp")); /* renamed, not left behind */
  MSS_ASSERT_OK(mss_world_load("roundtrip.mss", &back, err, sizeof err));
  assert_same_scene(w, back);
  assert_same_def(w, back, 1);
  /* the hash covers every array and setting, the energy guard included */
  assert_true(mss_world_hash(back) == mss_world_hash(w));
  /* and both step to the same states */
  for (k = 0; k < 30; k++) {
    MSS_ASSERT_OK(mss_world_step(w, 1.0 / 60.0, 4));
    MSS_ASSERT_OK(mss_world_step(back, 1.0 / 60.0, 4));
  }
  assert_true(mss_world_hash(back) == mss_world_hash(w));
  mss_world_destroy(back);
  /* moving state too: save after stepping, load, compare */
  MSS_ASSERT_OK(mss_world_save(w, "roundtrip.mss", err, sizeof err));
  MSS_ASSERT_OK(mss_world_load("roundtrip.mss", &back, err, sizeof err));
  assert_same_scene(w, back);
  mss_world_destroy(back);
  mss_world_destroy(w);
  remove("roundtrip.mss");
}

static void text_round_trip_and_a_second_save_is_identical(void** state) {
  mss_world* w = varied_world();
  mss_world* back = NULL;
  char* a;
  char* b;
  (void)state;
  MSS_ASSERT_OK(mss_world_set_has_walls(w, false));
  MSS_ASSERT_OK(mss_world_set_integrator(w, MSS_VERLET));
  a = scene_text(w);
  assert_non_null(strstr(a, "mss-scene 3\n")); /* MSS_SCENE_VERSION */
  assert_non_null(strstr(a, "has_walls 0\n")); /* the box is kept for when walls come back */
  assert_non_null(strstr(a, "integrator verlet\n"));
  MSS_ASSERT_OK(mss_world_load_text(a, strlen(a), &back, NULL, 0));
  assert_same_scene(w, back);
  b = scene_text(back);
  assert_string_equal(a, b);
  assert_true(mss_world_hash(back) == mss_world_hash(w));
  free(a);
  free(b);
  mss_world_destroy(back);
  mss_world_destroy(w);
}

static void a_file_with_decimal_numbers_and_comments_loads(void** state) {
  const char* text =
      "# written by hand\n"
      "mss-scene 1\n"
      "\n"
      "gravity 0 -9.8   # m/s^2\n"
      "stiffness 2\n"
      "particles 2\r\n"
      "p 0 0 0 0 0.01 0.02 1\n"
      "p 0.5 0 0 0 0.01 0.02 0\n"
      "springs 1\n"
      "s 0 1 0.5 derived\n"
      "end\n";
  mss_world* w = NULL;
  mss_world_def d;
  char err[256] = "";
  (void)state;
  MSS_ASSERT_OK(mss_world_load_text(text, strlen(text), &w, err, sizeof err));
  assert_int_equal(mss_world_particle_count(w), 2);
  assert_int_equal(mss_world_spring_count(w), 1);
  assert_true(mss_world_stiffnesses(w)[0] == 2.0 / 0.5);
  MSS_ASSERT_OK(mss_world_get_def(w, &d));
  /* missing settings keep their defaults; capacities too */
  assert_int_equal(d.particle_capacity, mss_default_world_def().particle_capacity);
  assert_true(d.restitution == mss_default_world_def().restitution);
  assert_true(d.gravity[1] == -9.8);
  mss_world_destroy(w);
}

/* Found in review: a nailed particle has no velocity however it comes in, so
 * a file that gives one a velocity loads it at rest, as mss_world_add_particle
 * would; and a world with no walls round-trips bit for bit (its kept box is
 * always a valid one, saved with it). */
static void nailed_particles_load_at_rest_and_no_walls_round_trip(void** state) {
  const char* text =
      "mss-scene 1\n"
      "particles 2\n"
      "p 0 0 5 -3 0.01 0.02 1\n"
      "p 0.5 0 5 -3 0.01 0.02 0\n"
      "springs 0\n"
      "end\n";
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  mss_world* back = NULL;
  char* saved;
  (void)state;
  MSS_ASSERT_OK(mss_world_load_text(text, strlen(text), &w, NULL, 0));
  assert_true(mss_world_velocities(w)[0] == 0.0 && mss_world_velocities(w)[1] == 0.0);
  assert_true(mss_world_velocities(w)[2] == 5.0 && mss_world_velocities(w)[3] == -3.0);
  mss_world_destroy(w);

  d.has_walls = 0;
  d.walls.xmin = d.walls.xmax = d.walls.ymin = d.walls.ymax = 0.0;
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  mss_test_particle(w, 0.25, 0.5, 1.0, 0.0, 0.01, 0);
  MSS_ASSERT_OK(mss_world_step(w, DT_SCENE, 1));
  saved = scene_text(w);
  MSS_ASSERT_OK(mss_world_load_text(saved, strlen(saved), &back, NULL, 0));
  MSS_ASSERT_OK(mss_world_step(w, DT_SCENE, 1));
  MSS_ASSERT_OK(mss_world_step(back, DT_SCENE, 1));
  assert_true(mss_world_hash(w) == mss_world_hash(back));
  free(saved);
  mss_world_destroy(back);
  mss_world_destroy(w);
}

static void load_into_replaces_the_scene_and_keeps_the_capacity(void** state) {
  mss_world* src = varied_world();
  mss_world* w = mss_test_default_scene();
  char* text = scene_text(src);
  (void)state;
  MSS_ASSERT_OK(mss_world_load_text_into(w, text, strlen(text), NULL, 0));
  assert_same_scene(src, w);
  assert_int_equal(mss_world_particle_capacity(w), 64); /* the world's, not the file's 40 */
  /* the pair set was rebuilt: a duplicate of a loaded spring is refused */
  {
    mss_spring_def s = mss_default_spring_def();
    s.a = 1;
    s.b = 0;
    EXPECT_REFUSED(w, MSS_ERR_DUPLICATE, mss_world_add_spring(w, &s, NULL));
  }
  free(text);
  mss_world_destroy(src);
  mss_world_destroy(w);
}

static void save_during_a_drag_leaves_the_anchor_out(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* back = NULL;
  char* text;
  (void)state;
  MSS_ASSERT_OK(mss_world_begin_drag(w, 4, 0.5, 0.5));
  text = scene_text(w);
  MSS_ASSERT_OK(mss_world_load_text(text, strlen(text), &back, NULL, 0));
  assert_int_equal(mss_world_particle_count(back), MSS_TEST_CHAIN);
  assert_int_equal(mss_world_spring_count(back), MSS_TEST_CHAIN - 1);
  EXPECT_REFUSED(w, MSS_ERR_DRAG_ACTIVE, mss_world_load_text_into(w, text, strlen(text), NULL, 0));
  free(text);
  mss_world_destroy(back);
  mss_world_destroy(w);
}

/* ---- bad files ------------------------------------------------------------ */

static const char* const k_good =
    "mss-scene 1\n"                        /* 1 */
    "capacity 8 8\n"                       /* 2 */
    "gravity 0x0p+0 -0x1.399999999999ap+3\n" /* 3 */
    "walls -1 -1 1 1\n"                    /* 4 */
    "stiffness 1\n"                        /* 5 */
    "particles 3\n"                        /* 6 */
    "p 0 0 0 0 0.01 0.02 1\n"              /* 7 */
    "p 0.1 0 0 0 0.01 0.02 0\n"            /* 8 */
    "p 0.2 0 0 0 0.01 0.02 0\n"            /* 9 */
    "springs 2\n"                          /* 10 */
    "s 0 1 0.1 derived\n"                  /* 11 */
    "s 1 2 0.1 5\n"                        /* 12 */
    "end\n";                               /* 13 */

/* base with line `line` (1-based) replaced by `with` (NULL: removed). */
static char* text_with(const char* base, int line, const char* with) {
  char* out = malloc(strlen(base) + (with ? strlen(with) : 0) + 2);
  const char* p = base;
  int l = 1;
  out[0] = '\0';
  while (*p) {
    const char* nl = strchr(p, '\n');
    size_t n = (size_t)(nl - p) + 1;
    if (l == line) {
      if (with) {
        strcat(out, with);
        strcat(out, "\n");
      }
    } else {
      strncat(out, p, n);
    }
    p += n;
    l++;
  }
  return out;
}

static char* good_with(int line, const char* with) { return text_with(k_good, line, with); }

/* Loads `text` into a world holding the default scene and as a new world:
 * both must fail with `code`, the error must name `line` and contain `what`,
 * the world must be unchanged and no new world returned. */
static void expect_bad(const char* text, size_t len, mss_result code, int line, const char* what) {
  mss_world* w = mss_test_default_scene();
  mss_world* fresh = (mss_world*)&fresh; /* must come back NULL */
  char err[512];
  char tag[32];
  snprintf(tag, sizeof tag, ":%d: ", line);
  EXPECT_REFUSED(w, code, mss_world_load_text_into(w, text, len, err, sizeof err));
  if (!strstr(err, tag)) fail_msg("error '%s' does not name line %d", err, line);
  if (what && !strstr(err, what)) fail_msg("error '%s' does not say '%s'", err, what);
  assert_int_equal(mss_world_load_text(text, len, &fresh, err, sizeof err), code);
  assert_null(fresh);
  if (!strstr(err, tag)) fail_msg("error '%s' does not name line %d", err, line);
  mss_world_destroy(w);
}

/* base with line `line` replaced by `with` must be refused (expect_bad). */
static void expect_bad_line_of(const char* base, int line, const char* with, mss_result code, const char* what) {
  char* text = text_with(base, line, with);
  expect_bad(text, strlen(text), code, line, what);
  free(text);
}

static void expect_bad_line(int line, const char* with, mss_result code, const char* what) {
  expect_bad_line_of(k_good, line, with, code, what);
}

static void the_good_file_loads(void** state) {
  mss_world* w = NULL;
  (void)state;
  MSS_ASSERT_OK(mss_world_load_text(k_good, strlen(k_good), &w, NULL, 0));
  assert_int_equal(mss_world_particle_count(w), 3);
  mss_world_destroy(w);
}

static void every_truncation_is_refused_and_names_a_line(void** state) {
  const size_t len = strlen(k_good);
  size_t cut;
  (void)state;
  /* every prefix but the whole file (with or without its last line break) */
  for (cut = 0; cut + 1 < len; cut++) {
    mss_world* w = mss_test_default_scene();
    const uint64_t before = mss_world_hash(w);
    char err[512] = "";
    mss_result r = mss_world_load_text_into(w, k_good, cut, err, sizeof err);
    if (r == MSS_OK) fail_msg("a file cut after %zu of %zu bytes was accepted", cut, len);
    assert_true(mss_world_hash(w) == before);
    assert_non_null(strstr(err, "scene text:"));
    mss_world_destroy(w);
  }
  /* a cut inside the particles is reported as a truncation, on the line after the last one */
  expect_bad(k_good, (size_t)(strstr(k_good, "p 0.1") - k_good), MSS_ERR_FILE_FORMAT, 8, "truncated");
}

static void unknown_version_and_not_a_scene_file(void** state) {
  (void)state;
  expect_bad_line(1, "mss-scene 4", MSS_ERR_FILE_FORMAT, "unknown scene file version 4");
  expect_bad_line(1, "mss-scene 0", MSS_ERR_FILE_FORMAT, "unknown scene file version 0");
  expect_bad_line(1, "mss-scene x", MSS_ERR_FILE_FORMAT, "version");
  expect_bad_line(1, "hello world", MSS_ERR_FILE_FORMAT, "not a libmss scene file");
  expect_bad("", 0, MSS_ERR_FILE_FORMAT, 1, "empty");
}

static void nan_and_infinite_numbers_are_refused(void** state) {
  (void)state;
  expect_bad_line(8, "p nan 0 0 0 0.01 0.02 0", MSS_ERR_NOT_FINITE, "particle 1: x");
  expect_bad_line(8, "p 0 0 inf 0 0.01 0.02 0", MSS_ERR_NOT_FINITE, "vx");
  expect_bad_line(8, "p 0 1e999 0 0 0.01 0.02 0", MSS_ERR_NOT_FINITE, "not a finite number");
  expect_bad_line(3, "gravity 0 -infinity", MSS_ERR_NOT_FINITE, "gravity y");
  expect_bad_line(11, "s 0 1 NAN derived", MSS_ERR_NOT_FINITE, "rest length");
  expect_bad_line(12, "s 1 2 0.1 inf", MSS_ERR_NOT_FINITE, "stiffness");
  expect_bad_line(4, "walls -1 -1 inf 1", MSS_ERR_NOT_FINITE, "walls");
}

static void negative_masses_and_bad_particle_values_are_refused(void** state) {
  (void)state;
  expect_bad_line(8, "p 0 0 0 0 -0.01 0.02 0", MSS_ERR_BAD_MASS, "mass -0.01 must be > 0");
  expect_bad_line(8, "p 0 0 0 0 0 0.02 0", MSS_ERR_BAD_MASS, "mass");
  expect_bad_line(8, "p 0 0 0 0 nan 0.02 0", MSS_ERR_BAD_MASS, "mass");
  expect_bad_line(8, "p 0 0 0 0 0.01 -1 0", MSS_ERR_BAD_RADIUS, "radius");
  expect_bad_line(8, "p 0 0 0 0 0.01 0.02 2", MSS_ERR_BAD_VALUE, "nailed");
  expect_bad_line(8, "p 0 0 0 0 0.01 0.02", MSS_ERR_FILE_FORMAT, "needs 7 fields");
  expect_bad_line(8, "p 0 0 0 0 0.01 0.02 0 9", MSS_ERR_FILE_FORMAT, "found 8");
  expect_bad_line(8, "p 0 0 zero 0 0.01 0.02 0", MSS_ERR_FILE_FORMAT, "not a number");
  expect_bad_line(8, "p 0 0 1.5.3 0 0.01 0.02 0", MSS_ERR_FILE_FORMAT, "not a number");
}

static void bad_spring_ends_are_refused(void** state) {
  (void)state;
  expect_bad_line(12, "s 1 3 0.1 5", MSS_ERR_BAD_INDEX, "end 3 is not a particle");
  expect_bad_line(12, "s -1 2 0.1 5", MSS_ERR_BAD_INDEX, "end -1 is not a particle");
  expect_bad_line(12, "s 1 99999999999999999999 0.1 5", MSS_ERR_BAD_INDEX, "spring 1: end b");
  expect_bad_line(12, "s 2 2 0.1 5", MSS_ERR_SELF_SPRING, "to itself");
  expect_bad_line(12, "s 1 2 -0.1 5", MSS_ERR_BAD_VALUE, "rest length");
  expect_bad_line(12, "s 1 2 0.1 -5", MSS_ERR_BAD_VALUE, "stiffness");
  expect_bad_line(12, "s 1 2 0 derived", MSS_ERR_ZERO_LENGTH, "rest length > 0");
}

static void duplicate_springs_are_refused_in_either_order(void** state) {
  (void)state;
  expect_bad_line(12, "s 1 0 0.1 5", MSS_ERR_DUPLICATE, "again (spring 0 on line 11");
  expect_bad_line(12, "s 0 1 0.2 derived", MSS_ERR_DUPLICATE, "joins particles 0 and 1 again");
}

static void counts_over_capacity_are_refused(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* small = NULL;
  char err[512];
  (void)state;
  /* a new world gets the file's capacity: the counts must fit in it (a load
   * into an existing world checks that world's capacity instead) */
  {
    char* text = good_with(2, "capacity 2 8");
    mss_world* fresh = NULL;
    assert_int_equal(mss_world_load_text(text, strlen(text), &fresh, err, sizeof err), MSS_ERR_FULL);
    assert_null(fresh);
    assert_non_null(strstr(err, ":6: 3 particles are more than the particle capacity 2 (line 2)"));
    free(text);
    text = good_with(2, "capacity 8 1");
    assert_int_equal(mss_world_load_text(text, strlen(text), &fresh, err, sizeof err), MSS_ERR_FULL);
    assert_non_null(strstr(err, ":10: 2 springs are more than the spring capacity 1"));
    free(text);
  }
  /* into a world that holds fewer particles than the file has */
  d.particle_capacity = 2;
  MSS_ASSERT_OK(mss_world_create(&d, &small));
  EXPECT_REFUSED(small, MSS_ERR_FULL, mss_world_load_text_into(small, k_good, strlen(k_good), err, sizeof err));
  assert_non_null(strstr(err, ":6: 3 particles do not fit in this world, which holds at most 2"));
  mss_world_destroy(small);
}

static void absurd_sizes_are_refused(void** state) {
  char* long_line;
  (void)state;
  expect_bad_line(2, "capacity 99999999999 8", MSS_ERR_FILE_FORMAT, "particle capacity");
  expect_bad_line(2, "capacity 8 -1", MSS_ERR_FILE_FORMAT, "spring capacity");
  expect_bad_line(6, "particles 4000000000", MSS_ERR_FILE_FORMAT, "particles");
  /* a count that promises far more lines than there are costs nothing */
  {
    char* text = good_with(2, "capacity 16000000 8");
    char* p = strstr(text, "particles 3");
    memcpy(p, "particles 9", 11);
    /* the 'springs' line arrives where particle 3 should be */
    expect_bad(text, strlen(text), MSS_ERR_FILE_FORMAT, 10, "promises more particles");
    free(text);
  }
  long_line = malloc(MSS_SCENE_MAX_LINE + 100);
  memset(long_line, ' ', MSS_SCENE_MAX_LINE + 50);
  memcpy(long_line, "stiffness 1", 11);
  long_line[MSS_SCENE_MAX_LINE + 50] = '\0';
  expect_bad_line(5, long_line, MSS_ERR_FILE_FORMAT, "longer than");
  free(long_line);
  expect_bad_line(5, "stiffness 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1", MSS_ERR_FILE_FORMAT, "more than 16 fields");
}

static void structure_errors_are_refused(void** state) {
  (void)state;
  expect_bad_line(5, "stiffnes 1", MSS_ERR_FILE_FORMAT, "unknown setting 'stiffnes'");
  expect_bad_line(5, "gravity 0 -1", MSS_ERR_FILE_FORMAT, "given twice (first on line 3)");
  expect_bad_line(5, "stiffness 0", MSS_ERR_BAD_VALUE, "stiffness 0 must be > 0");
  expect_bad_line(5, "restitution 1.5", MSS_ERR_BAD_VALUE, "outside");
  expect_bad_line(5, "integrator leapfrog", MSS_ERR_BAD_INTEGRATOR, "unknown integrator 'leapfrog'");
  expect_bad_line(5, "wall_contact bounce", MSS_ERR_BAD_VALUE, "unknown wall_contact 'bounce' (clamp, exact)");
  /* values in range that the settings cannot simulate (docs/physics.md, 1.8) */
  expect_bad_line(8, "p 0.1 0 0 0 1.7e308 0.02 0", MSS_ERR_BAD_MASS, "mass 1.7e308 times the gravity overflows");
  expect_bad_line(8, "p 0.1 0 0 0 0.01 1 0", MSS_ERR_BAD_RADIUS, "radius 1 does not fit the walls");
  expect_bad_line(4, "walls 1 -1 -1 1", MSS_ERR_BAD_WALLS, "xmin < xmax");
  expect_bad_line(5, "energy_guard 1 0.5", MSS_ERR_BAD_VALUE, "must be > 1");
  expect_bad_line(10, "springs 2 extra", MSS_ERR_FILE_FORMAT, "'springs' needs 1 field");
  expect_bad_line(13, "end now", MSS_ERR_FILE_FORMAT, "expected 'end'");
  expect_bad_line(13, "s 0 2 0.2 5", MSS_ERR_FILE_FORMAT, "more spring lines than the 2");
  {
    const char* more = "p 0.3 0 0 0 0.01 0.02 0\nsprings 0\nend\n";
    char* text = good_with(10, more);
    /* line 10 is now an extra particle where 'springs' should be */
    expect_bad(text, strlen(text), MSS_ERR_FILE_FORMAT, 10, "more particle lines than the 3");
    free(text);
  }
  {
    char* text = malloc(strlen(k_good) + 32);
    strcpy(text, k_good);
    strcat(text, "\n# fine\np 1 1 1 1 1 1 0\n");
    expect_bad(text, strlen(text), MSS_ERR_FILE_FORMAT, 16, "text after 'end'");
    free(text);
  }
  {
    /* a NUL byte: not text */
    char text[64] = "mss-scene 1\nstiff";
    size_t n = strlen(text);
    text[n] = '\0';
    memcpy(text + n + 1, "ness 1\n", 8);
    expect_bad(text, n + 8, MSS_ERR_FILE_FORMAT, 2, "NUL");
  }
}

static void a_missing_file_is_an_io_error_naming_it(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* fresh = NULL;
  char err[512];
  (void)state;
  EXPECT_REFUSED(w, MSS_ERR_FILE_IO, mss_world_load_into(w, "no/such/dir/scene.mss", err, sizeof err));
  assert_non_null(strstr(err, "no/such/dir/scene.mss"));
  assert_int_equal(mss_world_load("no-such-scene.mss", &fresh, err, sizeof err), MSS_ERR_FILE_IO);
  assert_null(fresh);
  assert_non_null(strstr(err, "cannot open no-such-scene.mss"));
  mss_world_destroy(w);
}

static void a_bad_file_on_disk_names_the_file_and_line(void** state) {
  mss_world* w = mss_test_default_scene();
  char* text = good_with(8, "p 0 0 0 0 -1 0.02 0");
  char err[512];
  (void)state;
  write_file("bad-mass.mss", text);
  EXPECT_REFUSED(w, MSS_ERR_BAD_MASS, mss_world_load_into(w, "bad-mass.mss", err, sizeof err));
  assert_non_null(strstr(err, "bad-mass.mss:8: particle 1: mass -1 must be > 0"));
  remove("bad-mass.mss");
  free(text);
  mss_world_destroy(w);
}

/* ---- saving --------------------------------------------------------------- */

static void a_failed_save_leaves_the_old_file_intact(void** state) {
  mss_world* w = mss_test_default_scene();
  char* before;
  char* after;
  char err[512];
  double saved;
  (void)state;
  assert_int_equal(system("rm -rf keep.mss.tmp*"), 0); /* what an interrupted earlier run left */
  write_file("keep.mss", "the old file\n");
  before = read_file("keep.mss", NULL);
  /* 1. an invalid state (NaN written through the array): nothing is written */
  saved = mss_world_positions(w)[3];
  mss_world_positions(w)[3] = NAN;
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_save(w, "keep.mss", err, sizeof err));
  assert_non_null(strstr(err, "particle 1"));
  mss_world_positions(w)[3] = saved;
  after = read_file("keep.mss", NULL);
  assert_string_equal(before, after);
  free(after);
  assert_int_not_equal(system("ls keep.mss.tmp* >/dev/null 2>&1"), 0); /* no temporary file left */
  /* 2. a symbolic link where the old saves put their temporary file is never
   * written through (issue: a save followed it and overwrote its target) */
  write_file("victim.txt", "not a scene\n");
  assert_int_equal(system("ln -sf victim.txt keep.mss.tmp"), 0);
  MSS_ASSERT_OK(mss_world_save(w, "keep.mss", err, sizeof err));
  after = read_file("victim.txt", NULL);
  assert_string_equal(after, "not a scene\n");
  free(after);
  assert_int_not_equal(system("test -L keep.mss"), 0); /* keep.mss is a file, not a link */
  remove("keep.mss.tmp");
  remove("victim.txt");
  write_file("keep.mss", "the old file\n");
  /* 3. a directory that does not exist, and one that is not a directory: the
   * message gives errno's own words */
  EXPECT_REFUSED(w, MSS_ERR_FILE_IO, mss_world_save(w, "no/such/dir/x.mss", err, sizeof err));
  assert_non_null(strstr(err, strerror(ENOENT)));
  assert_non_null(strstr(err, "was not touched"));
  EXPECT_REFUSED(w, MSS_ERR_FILE_IO, mss_world_save(w, "keep.mss/x.mss", err, sizeof err));
  assert_non_null(strstr(err, strerror(ENOTDIR)));
  after = read_file("keep.mss", NULL);
  assert_string_equal(before, after);
  free(after);
  /* 4. the target keeps its permissions */
  assert_int_equal(system("chmod 600 keep.mss"), 0);
  MSS_ASSERT_OK(mss_world_save(w, "keep.mss", err, sizeof err));
  assert_int_equal(system("test \"$(stat -c %a keep.mss)\" = 600"), 0);
  /* then a good save replaces the old file */
  MSS_ASSERT_OK(mss_world_save(w, "keep.mss", err, sizeof err));
  after = read_file("keep.mss", NULL);
  assert_non_null(strstr(after, "mss-scene 3"));
  assert_int_not_equal(system("ls keep.mss.tmp* >/dev/null 2>&1"), 0);
  free(after);
  free(before);
  remove("keep.mss");
  mss_world_destroy(w);
}

/* A state written through the arrays that each value's own range allows but
 * the world cannot simulate (issue 26: saved, then refused by the loader):
 * a mass whose weight overflows at the scene's gravity (1e308 x 9.81), a
 * radius of 1e308, and one of half the box's smaller side (the walls' rule:
 * 2 (r + contact_epsilon) below that side). Expected: the save and the
 * scene text refuse with BAD_STATE naming the particle and the value, the file
 * on disk keeps its bytes; with the value put back, the save loads. */
static void a_state_the_loader_would_refuse_is_never_saved(void** state) {
  char err[512];
  int k;
  (void)state;
  for (k = 0; k < 3; ++k) {
    mss_world* w = mss_test_default_scene();
    double* a = k == 0 ? mss_world_masses(w) : mss_world_radii(w);
    const double saved = a[1];
    size_t need = 0;
    char* before;
    char* after;
    char named[128];
    mss_world* back = NULL;
    mss_world_def d = mss_default_world_def();
    double value = 1e308;
    MSS_ASSERT_OK(mss_world_get_def(w, &d));
    assert_true(d.has_walls);
    if (k == 2) {
      const double wx = d.walls.xmax - d.walls.xmin, wy = d.walls.ymax - d.walls.ymin;
      value = 0.5 * (wx < wy ? wx : wy);
    }
    snprintf(named, sizeof named, "particle 1 is invalid (its %s %g: ", k == 0 ? "mass" : "radius", value);
    write_file("limits.mss", "the old file\n");
    before = read_file("limits.mss", NULL);
    a[1] = value;
    EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_save(w, "limits.mss", err, sizeof err));
    assert_non_null(strstr(err, named));
    assert_non_null(strstr(err, k == 0 ? "its weight m g overflows" : "must be below the box's smaller side"));
    EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_save_text(w, NULL, 0, &need));
    assert_non_null(strstr(mss_last_error(), named));
    after = read_file("limits.mss", NULL);
    assert_string_equal(before, after);
    free(after);
    free(before);
    a[1] = saved;
    MSS_ASSERT_OK(mss_world_save(w, "limits.mss", err, sizeof err));
    MSS_ASSERT_OK(mss_world_load("limits.mss", &back, err, sizeof err));
    mss_world_destroy(back);
    mss_world_destroy(w);
  }
  remove("limits.mss");
}

/* Where a save may write (issue 26): a file name as long as the file system
 * takes (NAME_MAX of the directory, 255 here) saves, its temporary name cut
 * to fit; a target that is not a regular file is refused by name and left as
 * it was (a FIFO, a directory; as root a rename would replace a device node);
 * a replaced file keeps its permissions but setuid and setgid. */
static void a_save_writes_only_regular_files_of_any_name_that_fits(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* back = NULL;
  char err[512];
  char name[512];
  long name_max = pathconf(".", _PC_NAME_MAX);
  struct stat st;
  (void)state;
  if (name_max <= 0 || name_max >= (long)sizeof name) name_max = 255;
  memset(name, 'n', (size_t)name_max);
  name[name_max] = '\0';
  MSS_ASSERT_OK(mss_world_save(w, name, err, sizeof err));
  MSS_ASSERT_OK(mss_world_save(w, name, err, sizeof err));
  MSS_ASSERT_OK(mss_world_load(name, &back, err, sizeof err));
  assert_int_equal(mss_world_hash(back) != 0, 1);
  mss_world_destroy(back);
  assert_int_equal(remove(name), 0);
  assert_int_not_equal(system("ls nnnnnnnnnn*.tmp.* >/dev/null 2>&1"), 0); /* no temporary file left */

  remove("fifo.mss");
  assert_int_equal(mkfifo("fifo.mss", 0644), 0);
  EXPECT_REFUSED(w, MSS_ERR_FILE_IO, mss_world_save(w, "fifo.mss", err, sizeof err));
  assert_non_null(strstr(err, "cannot save fifo.mss: it is a FIFO, not a regular file; it was not touched"));
  assert_int_equal(lstat("fifo.mss", &st), 0);
  assert_true(S_ISFIFO(st.st_mode));
  remove("fifo.mss");
  assert_int_equal(system("rm -rf dir.mss && mkdir dir.mss"), 0);
  EXPECT_REFUSED(w, MSS_ERR_FILE_IO, mss_world_save(w, "dir.mss", err, sizeof err));
  assert_non_null(strstr(err, "cannot save dir.mss: it is a directory, not a regular file"));
  assert_int_equal(rmdir("dir.mss"), 0);

  write_file("suid.mss", "old\n");
  assert_int_equal(chmod("suid.mss", 06750), 0);
  MSS_ASSERT_OK(mss_world_save(w, "suid.mss", err, sizeof err));
  assert_int_equal(stat("suid.mss", &st), 0);
  assert_int_equal(st.st_mode & 07777, 0750);
  remove("suid.mss");
  mss_world_destroy(w);
}

static void save_text_reports_the_length_it_needs(void** state) {
  mss_world* w = mss_test_default_scene();
  char small[16];
  size_t len = 0;
  (void)state;
  assert_int_equal(mss_world_save_text(w, small, sizeof small, &len), MSS_ERR_FULL);
  assert_true(len > sizeof small);
  mss_world_destroy(w);
}

static void new_functions_refuse_null_arguments(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* out = NULL;
  size_t len = 0;
  char buf[8];
  (void)state;
  assert_int_equal(mss_world_save(NULL, "x.mss", NULL, 0), MSS_ERR_NULL);
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_save(w, NULL, NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_FILE_IO, mss_world_save(w, "", NULL, 0));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_save_text(w, buf, sizeof buf, NULL));
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_save_text(w, NULL, 5, &len));
  assert_int_equal(mss_world_save_text(NULL, buf, sizeof buf, &len), MSS_ERR_NULL);
  assert_int_equal(mss_world_load(NULL, &out, NULL, 0), MSS_ERR_NULL);
  assert_int_equal(mss_world_load("x.mss", NULL, NULL, 0), MSS_ERR_NULL);
  assert_int_equal(mss_world_load_text(NULL, 3, &out, NULL, 0), MSS_ERR_NULL);
  assert_int_equal(mss_world_load_text("x", 1, NULL, NULL, 0), MSS_ERR_NULL);
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_load_into(w, NULL, NULL, 0));
  assert_int_equal(mss_world_load_into(NULL, "x.mss", NULL, 0), MSS_ERR_NULL);
  EXPECT_REFUSED(w, MSS_ERR_NULL, mss_world_load_text_into(w, NULL, 4, NULL, 0));
  assert_int_equal(mss_world_load_text_into(NULL, "x", 1, NULL, 0), MSS_ERR_NULL);
  /* a NULL error buffer is fine: only the code comes back */
  EXPECT_REFUSED(w, MSS_ERR_FILE_FORMAT, mss_world_load_text_into(w, "x", 1, NULL, 0));
  mss_world_destroy(w);
}

/* Every row of the settings table has its line in a saved file, and a
 * value other than the default in every row survives a save and a load
 * (expected: the same bits, as the format writes hex floats). */
static void every_setting_of_the_table_round_trips(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  mss_world* back = NULL;
  mss_world_def got;
  char text[8192], line[64], err[256] = "";
  size_t len = 0;
  int32_t i, k;
  (void)state;
  for (i = 0; i < mss_setting_count(); i++) {
    const mss_setting_info* s = mss_setting_at(i);
    double v[4];
    MSS_ASSERT_OK(mss_def_get_setting(&d, i, v));
    for (k = 0; k < s->count; k++) {
      /* a value inside the row's range that differs from the default */
      if (s->kind == MSS_SETTING_BOOL) v[k] = 1.0 - v[k];
      else if (s->names) v[k] = v[k] + 1 < s->name_count ? s->name_count - 1 : 0; /* the integrator: rk4 */
      else if (s->kind == MSS_SETTING_INT32) v[k] = v[k] + 3;
      else if (s->max < INFINITY) v[k] = 0.5 * (s->min + s->max) + 0.0625;
      else v[k] = v[k] * 1.5 + 0.125 * (k + 1);
    }
    MSS_ASSERT_OK(mss_def_set_setting(&d, i, v, err, sizeof err));
  }
  MSS_ASSERT_OK(mss_world_create(&d, &w));
  MSS_ASSERT_OK(mss_world_save_text(w, text, sizeof text, &len));
  for (i = 0; i < mss_setting_count(); i++) {
    snprintf(line, sizeof line, "\n%s ", mss_setting_at(i)->name);
    if (!strstr(text, line)) fail_msg("no line for setting '%s' in:\n%s", mss_setting_at(i)->name, text);
  }
  MSS_ASSERT_OK(mss_world_load_text(text, len, &back, err, sizeof err));
  MSS_ASSERT_OK(mss_world_get_def(back, &got));
  for (i = 0; i < mss_setting_count(); i++) {
    double a[4], b[4];
    mss_def_get_setting(&d, i, a);
    mss_def_get_setting(&got, i, b);
    if (memcmp(a, b, sizeof(double) * (size_t)mss_setting_at(i)->count) != 0)
      fail_msg("setting '%s' changed in a round trip", mss_setting_at(i)->name);
  }
  mss_world_destroy(back);
  mss_world_destroy(w);
}

/* A version 2 file, as the writers before version 3 wrote it (lines
 * numbered for the tests that change one). */
static const char* const k_version2 =
    "mss-scene 2\n"             /* 1 */
    "particle_capacity 8\n"     /* 2 */
    "spring_capacity 6\n"       /* 3 */
    "has_walls 0\n"             /* 4 */
    "walls -2 -1 2 1\n"         /* 5 */
    "restitution 0.5\n"         /* 6 */
    "particles 2\n"             /* 7 */
    "p 0 0 0 0 0.01 0.02 1\n"   /* 8 */
    "p 0.5 0 1 0 0.01 0.02 0\n" /* 9 */
    "springs 1\n"               /* 10 */
    "s 0 1 0.5 derived\n"       /* 11 */
    "end\n";                    /* 12 */

/* A version 1 file (one "capacity P S" line, "walls off BOX") loads as the
 * version 2 file of the same scene does. */
static void a_version_1_file_loads_as_its_version_2_twin(void** state) {
  const char* v1 =
      "mss-scene 1\n"
      "capacity 8 6\n"
      "walls off -2 -1 2 1\n"
      "restitution 0.5\n"
      "particles 2\n"
      "p 0 0 0 0 0.01 0.02 1\n"
      "p 0.5 0 1 0 0.01 0.02 0\n"
      "springs 1\n"
      "s 0 1 0.5 derived\n"
      "end\n";
  const char* const v2 = k_version2;
  mss_world* a = NULL;
  mss_world* b = NULL;
  char err[256] = "";
  (void)state;
  MSS_ASSERT_OK(mss_world_load_text(v1, strlen(v1), &a, err, sizeof err));
  MSS_ASSERT_OK(mss_world_load_text(v2, strlen(v2), &b, err, sizeof err));
  assert_true(mss_world_hash(a) == mss_world_hash(b));
  assert_int_equal(mss_world_particle_capacity(a), 8);
  assert_int_equal(mss_world_spring_capacity(a), 6);
  mss_world_destroy(a);
  mss_world_destroy(b);
}

/* A saved file ends with a checksum of every byte before it: one changed
 * byte is refused, naming the checksum's line; the same text without the
 * checksum line (a hand-edited file) loads. */
static void a_changed_byte_is_caught_by_the_checksum(void** state) {
  mss_world* w = mss_test_default_scene();
  mss_world* back = NULL;
  char text[8192], err[512];
  size_t len = 0;
  char* p;
  char* line;
  (void)state;
  MSS_ASSERT_OK(mss_world_save_text(w, text, sizeof text, &len));
  assert_non_null(strstr(text, "\nchecksum "));
  MSS_ASSERT_OK(mss_world_load_text(text, len, &back, err, sizeof err));
  mss_world_destroy(back);
  /* change one hex digit of the first particle's x: still a valid number */
  p = strstr(strstr(text, "\np "), "0x1.");
  assert_non_null(p);
  p[4] = p[4] == '1' ? '2' : '1';
  assert_int_equal(mss_world_load_text(text, len, &back, err, sizeof err), MSS_ERR_FILE_FORMAT);
  assert_null(back);
  assert_non_null(strstr(err, "checksum"));
  assert_non_null(strstr(err, "does not match"));
  /* without the checksum line the changed file loads: nothing checks it */
  line = strstr(text, "\nchecksum ");
  memmove(line + 1, strchr(line + 1, '\n') + 1, strlen(strchr(line + 1, '\n') + 1) + 1);
  MSS_ASSERT_OK(mss_world_load_text(text, strlen(text), &back, err, sizeof err));
  mss_world_destroy(back);
  mss_world_destroy(w);
}

/* A derived spring whose K / l overflows is BAD_VALUE in a file, as
 * mss_world_add_spring says (it was ZERO_LENGTH). */
static void an_overflowing_derived_spring_is_a_bad_value(void** state) {
  const char* text =
      "mss-scene 2\n"
      "stiffness 0x1p+1023\n"
      "particles 2\n"
      "p 0 0 0 0 0.01 0.02 1\n"
      "p 0x1p-10 0 0 0 0.01 0.02 0\n"
      "springs 1\n"
      "s 0 1 0x1p-10 derived\n"
      "end\n";
  (void)state;
  expect_bad(text, strlen(text), MSS_ERR_BAD_VALUE, 7, "overflows");
}

/* A write that fails half-way (here the file-size limit, RLIMIT_FSIZE, whose
 * writes fail with EFBIG, as a full disk's fail with ENOSPC): the save says
 * errno's own words, removes its temporary file and leaves the old file as
 * it was. Run in a child process, which alone gets the limit. */
static void a_write_that_fails_says_why_and_leaves_nothing(void** state) {
  pid_t child;
  int status = 0;
  (void)state;
  assert_int_equal(system("rm -rf big.mss big.mss.tmp*"), 0);
  write_file("big.mss", "the old file\n");
  child = fork();
  assert_true(child >= 0);
  if (child == 0) {
    struct rlimit small = {4096, 4096};
    mss_world_def d = mss_default_world_def();
    mss_world* w = NULL;
    char err[512] = "";
    int32_t i;
    signal(SIGXFSZ, SIG_IGN);
    d.particle_capacity = 2000;
    if (mss_world_create(&d, &w) != MSS_OK) _exit(10);
    for (i = 0; i < 2000; i++) {
      mss_particle_def p = mss_default_particle_def();
      p.x = 0.0001 * i;
      if (mss_world_add_particle(w, &p, NULL) != MSS_OK) _exit(11);
    }
    if (setrlimit(RLIMIT_FSIZE, &small) != 0) _exit(12);
    if (mss_world_save(w, "big.mss", err, sizeof err) != MSS_ERR_FILE_IO) _exit(13);
    if (!strstr(err, strerror(EFBIG)) || !strstr(err, "was not touched")) _exit(14);
    _exit(0);
  }
  assert_int_equal(waitpid(child, &status, 0), child);
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 0);
  {
    char* after = read_file("big.mss", NULL);
    assert_string_equal(after, "the old file\n");
    free(after);
  }
  assert_int_not_equal(system("ls big.mss.tmp* >/dev/null 2>&1"), 0);
  remove("big.mss");
}

/* ---- contacts: groups, obstacles and their settings (version 3) ----------- */

/* varied_world's scene with everything contacts added: collision groups (0,
 * positive, negative and the int32 extremes), every kind of obstacle (a
 * segment, a zero-length segment with a radius, a circle, a circle given
 * through mss_world_add_obstacle with nonzero unused numbers, a box turned
 * by an angle), collisions on, contact_passes 7 (default 4) and an obstacle
 * capacity of 6 (default 256). */
static mss_world* contacts_world(void) {
  const double odd_circle[MSS_OBSTACLE_GEOMETRY] = {-0.2, 0.1, 1.0 / 3.0, 7.0, -0.0};
  mss_world* w = varied_world_with(6);
  mss_world_def d;
  if (!w) return NULL;
  if (mss_world_set_group(w, 1, 3) != MSS_OK || mss_world_set_group(w, 2, 3) != MSS_OK ||
      mss_world_set_group(w, 4, -5) != MSS_OK || mss_world_set_group(w, 7, INT32_MAX) != MSS_OK ||
      mss_world_set_group(w, 8, INT32_MIN) != MSS_OK) {
    return NULL;
  }
  if (mss_world_get_def(w, &d) != MSS_OK) return NULL;
  d.collisions = true;
  d.contact_passes = 7;
  if (mss_world_set_def(w, &d) != MSS_OK) return NULL;
  if (mss_world_add_segment(w, -1.0, -0.9, 1.0, -0.8 + 1e-13, 0.01, NULL) != MSS_OK ||
      mss_world_add_segment(w, 0.5, 0.5, 0.5, 0.5, 0.05, NULL) != MSS_OK ||
      mss_world_add_circle(w, 0.3, -0.2, 0.1, NULL) != MSS_OK ||
      mss_world_add_obstacle(w, MSS_OBSTACLE_CIRCLE, odd_circle, NULL) != MSS_OK ||
      mss_world_add_box(w, -0.5, -0.4, 0.1, 0.05, -2.0 / 3.0, NULL) != MSS_OK) {
    return NULL;
  }
  return w;
}

/* The groups, the obstacles (kinds and geometry as bytes) and the three
 * contact settings of a and b are the same. */
static void assert_same_contacts(const mss_world* a, const mss_world* b) {
  const int32_t n = mss_world_particle_count(a), o = mss_world_obstacle_count(a);
  mss_world_def da, db;
  assert_int_equal(n, mss_world_particle_count(b));
  assert_int_equal(o, mss_world_obstacle_count(b));
  if (n > 0) assert_memory_equal(mss_world_groups_const(a), mss_world_groups_const(b), (size_t)n * sizeof(int32_t));
  if (o > 0) {
    assert_memory_equal(mss_world_obstacle_kinds(a), mss_world_obstacle_kinds(b), (size_t)o);
    assert_memory_equal(mss_world_obstacle_geometry(a), mss_world_obstacle_geometry(b),
                        (size_t)o * MSS_OBSTACLE_GEOMETRY * sizeof(double));
  }
  MSS_ASSERT_OK(mss_world_get_def(a, &da));
  MSS_ASSERT_OK(mss_world_get_def(b, &db));
  assert_int_equal(da.collisions, db.collisions);
  assert_int_equal(da.contact_passes, db.contact_passes);
}

/* A scene with groups, every obstacle kind, collisions on and contact_passes
 * 7 round-trips bit for bit, as text and through a file. Expected: the same
 * arrays and settings (the format writes hex floats and whole numbers
 * exactly), the same world hash (which covers the groups, the obstacles and
 * the contact rows off their defaults), the text saved again identical to
 * the first, and both worlds stepping to the same hash (contacts active).
 * The circle with nonzero unused numbers is written with all five; the
 * plain one with its three. */
static void a_scene_with_contacts_round_trips_bit_for_bit(void** state) {
  mss_world* w = contacts_world();
  mss_world* back = NULL;
  mss_world* disk = NULL;
  char err[512] = "";
  char* a;
  char* b;
  int k;
  (void)state;
  assert_non_null(w);
  a = scene_text(w);
  assert_non_null(strstr(a, "\ncollisions 1\ncontact_passes 7\nobstacle_capacity 6\n"));
  assert_non_null(strstr(a, "\nobstacles 5\n"));
  assert_non_null(strstr(a, "\no circle 0x1.3333333333333p-2 -0x1.999999999999ap-3 0x1.999999999999ap-4\n"));
  assert_non_null(strstr(a, "\no circle -0x1.999999999999ap-3 0x1.999999999999ap-4 0x1.5555555555555p-2 0x1.cp+2 -0x0p+0\n"));
  assert_non_null(strstr(a, " 0 2147483647\n"));  /* particle 7: not nailed, group INT32_MAX */
  assert_non_null(strstr(a, " 0 -2147483648\n")); /* particle 8 */
  MSS_ASSERT_OK(mss_world_load_text(a, strlen(a), &back, err, sizeof err));
  assert_same_scene(w, back);
  assert_same_contacts(w, back);
  assert_int_equal(mss_world_obstacle_capacity(back), 6);
  assert_true(mss_world_hash(back) == mss_world_hash(w));
  b = scene_text(back);
  assert_string_equal(a, b);
  MSS_ASSERT_OK(mss_world_save(w, "contacts.mss", err, sizeof err));
  MSS_ASSERT_OK(mss_world_load("contacts.mss", &disk, err, sizeof err));
  assert_true(mss_world_hash(disk) == mss_world_hash(w));
  for (k = 0; k < 30; k++) {
    MSS_ASSERT_OK(mss_world_step(w, DT_SCENE, 4));
    MSS_ASSERT_OK(mss_world_step(back, DT_SCENE, 4));
  }
  assert_true(mss_world_hash(back) == mss_world_hash(w));
  free(a);
  free(b);
  remove("contacts.mss");
  mss_world_destroy(disk);
  mss_world_destroy(back);
  mss_world_destroy(w);
}

/* A version 2 file, as the writer before contacts wrote it (no group on the
 * particle lines, no obstacles, no contact rows) and as the first writer
 * with contacts wrote it (the three rows at their defaults): both load with
 * every group 0, no obstacle, collisions off, contact_passes 4 and the
 * obstacle capacity 256 (mss_default_world_def), and to the hash of the same
 * scene built through the API (which, contacts unused, is the hash before
 * contacts existed). Saved again, they are version 3 files that load to
 * the same hash. */
static void a_version_2_file_loads_with_no_groups_no_obstacles_and_the_contact_defaults(void** state) {
  const char* const v2 = k_version2;
  const mss_world_def dflt = mss_default_world_def();
  mss_world_def d = mss_default_world_def(), got;
  mss_world* api = NULL;
  mss_world* old = NULL;
  mss_world* again = NULL;
  mss_spring_def sp = mss_default_spring_def();
  char err[512] = "";
  char* with_rows;
  char* saved;
  int pass;
  (void)state;
  d.particle_capacity = 8;
  d.spring_capacity = 6;
  d.has_walls = false;
  d.walls.xmin = -2.0;
  d.walls.xmax = 2.0;
  d.restitution = 0.5;
  MSS_ASSERT_OK(mss_world_create(&d, &api));
  mss_test_particle(api, 0.0, 0.0, 0.0, 0.0, 0.01, 1);
  mss_test_particle(api, 0.5, 0.0, 1.0, 0.0, 0.01, 0);
  sp.a = 0;
  sp.b = 1;
  sp.rest_from_distance = false;
  sp.rest_length = 0.5;
  MSS_ASSERT_OK(mss_world_add_spring(api, &sp, NULL));
  with_rows = text_with(v2, 6, "restitution 0.5\ncollisions 0\ncontact_passes 4\nobstacle_capacity 256");
  for (pass = 0; pass < 2; pass++) {
    const char* text = pass ? with_rows : v2;
    MSS_ASSERT_OK(mss_world_load_text(text, strlen(text), &old, err, sizeof err));
    assert_int_equal(mss_world_obstacle_count(old), 0);
    assert_int_equal(mss_world_groups_const(old)[0], 0);
    assert_int_equal(mss_world_groups_const(old)[1], 0);
    MSS_ASSERT_OK(mss_world_get_def(old, &got));
    assert_int_equal(got.collisions, dflt.collisions);
    assert_int_equal(got.contact_passes, dflt.contact_passes);
    assert_int_equal(got.obstacle_capacity, dflt.obstacle_capacity);
    assert_true(mss_world_hash(old) == mss_world_hash(api));
    saved = scene_text(old);
    assert_non_null(strstr(saved, "mss-scene 3\n"));
    assert_non_null(strstr(saved, "\nobstacles 0\n"));
    MSS_ASSERT_OK(mss_world_load_text(saved, strlen(saved), &again, err, sizeof err));
    assert_true(mss_world_hash(again) == mss_world_hash(api));
    free(saved);
    mss_world_destroy(again);
    mss_world_destroy(old);
  }
  /* a version 2 particle line has no group, and a version 2 file no obstacles */
  expect_bad_line_of(v2, 9, "p 0.5 0 1 0 0.01 0.02 0 4", MSS_ERR_FILE_FORMAT, "found 8");
  expect_bad_line_of(v2, 12, "obstacles 0\nend", MSS_ERR_FILE_FORMAT, "needs a version 3 file; this one is version 2");
  free(with_rows);
  mss_world_destroy(api);
}

static const char* const k_good3 =
    "mss-scene 3\n"                   /* 1 */
    "obstacle_capacity 4\n"           /* 2 */
    "collisions 1\n"                  /* 3 */
    "particles 2\n"                   /* 4 */
    "p 0 0 0 0 0.01 0.02 1 0\n"       /* 5 */
    "p 0.1 0 0 0 0.01 0.02 0 3\n"     /* 6 */
    "springs 0\n"                     /* 7 */
    "obstacles 3\n"                   /* 8 */
    "o segment -1 -0.5 1 -0.5 0\n"    /* 9 */
    "o circle 0.5 0.5 0.1\n"          /* 10 */
    "o box -0.5 0.5 0.1 0.2 0.25\n"   /* 11 */
    "end\n";                          /* 12 */

/* The version 3 file above loads; a version 3 file may leave its obstacles
 * section out (written by hand: no obstacles). */
static void the_good_version_3_file_loads(void** state) {
  mss_world* w = NULL;
  char* none = malloc(strlen(k_good3) + 1);
  char err[512] = "";
  (void)state;
  MSS_ASSERT_OK(mss_world_load_text(k_good3, strlen(k_good3), &w, err, sizeof err));
  assert_int_equal(mss_world_obstacle_count(w), 3);
  assert_int_equal(mss_world_obstacle_capacity(w), 4);
  assert_int_equal(mss_world_groups_const(w)[1], 3);
  assert_int_equal(mss_world_obstacle_kinds(w)[1], MSS_OBSTACLE_CIRCLE);
  assert_true(mss_world_obstacle_geometry(w)[MSS_OBSTACLE_GEOMETRY + 2] == 0.1);
  assert_true(mss_world_obstacle_geometry(w)[MSS_OBSTACLE_GEOMETRY + 3] == 0.0);
  mss_world_destroy(w);
  /* without the section: lines 8 to 11 gone */
  strcpy(none, k_good3);
  memmove(strstr(none, "obstacles 3\n"), strstr(none, "end\n"), strlen("end\n") + 1);
  MSS_ASSERT_OK(mss_world_load_text(none, strlen(none), &w, err, sizeof err));
  assert_int_equal(mss_world_obstacle_count(w), 0);
  mss_world_destroy(w);
  free(none);
}

static void expect_bad3(int line, const char* with, mss_result code, const char* what) {
  expect_bad_line_of(k_good3, line, with, code, what);
}

/* Every kind of bad obstacle line (and of bad version 3 particle line) is
 * refused with FILE_FORMAT or the value's own code, the code
 * mss_world_add_obstacle gives (contacts.h: mss__check_obstacle), naming the
 * line and the value; the world loaded into is unchanged (its hash) and no
 * new world is made (expect_bad). Obstacle 1 is the circle of line 10. */
static void each_bad_obstacle_line_is_refused_naming_its_line(void** state) {
  (void)state;
  /* the line's shape */
  expect_bad3(10, "o", MSS_ERR_FILE_FORMAT, "obstacle 1: 'o' needs a kind");
  expect_bad3(10, "o triangle 0 0 1", MSS_ERR_BAD_VALUE, "obstacle 1: unknown kind 'triangle'");
  expect_bad3(10, "o circle 0.5 0.5", MSS_ERR_FILE_FORMAT, "a circle needs 3 numbers (x y radius), found 2");
  expect_bad3(10, "o circle 0.5 0.5 0.1 0", MSS_ERR_FILE_FORMAT, "found 4");
  expect_bad3(10, "o box 0.5 0.5 0.1 0.1", MSS_ERR_FILE_FORMAT, "a box needs 5 numbers (cx cy half_width half_height angle), found 4");
  expect_bad3(10, "o segment 0 0 1 1 0 0", MSS_ERR_FILE_FORMAT, "a segment needs 5 numbers (x0 y0 x1 y1 radius), found 6");
  expect_bad3(10, "o circle 0.5 half 0.1", MSS_ERR_FILE_FORMAT, "obstacle 1 (a circle): y: 'half' is not a number");
  expect_bad3(10, "s 0 1 0.1 derived", MSS_ERR_FILE_FORMAT, "expected obstacle 1 of 3");
  /* numbers that are not finite */
  expect_bad3(10, "o circle nan 0.5 0.1", MSS_ERR_NOT_FINITE, "obstacle 1 (a circle): x: 'nan'");
  expect_bad3(10, "o box 0 0 1 1 1e999", MSS_ERR_NOT_FINITE, "obstacle 1 (a box): angle: '1e999'");
  expect_bad3(10, "o circle 0 0 0.1 inf 0", MSS_ERR_NOT_FINITE, "unused number 3");
  /* values the obstacle check refuses, in its words */
  expect_bad3(10, "o segment 0 0 1 0 -0.1", MSS_ERR_BAD_RADIUS, "obstacle 1 (a segment): radius -0.1 must be >= 0");
  expect_bad3(10, "o segment 0.5 0.5 0.5 0.5 0", MSS_ERR_BAD_VALUE, "has no extent");
  expect_bad3(10, "o circle 0.5 0.5 0", MSS_ERR_BAD_RADIUS, "obstacle 1 (a circle): radius 0 must be > 0");
  expect_bad3(10, "o circle 0.5 0.5 -1", MSS_ERR_BAD_RADIUS, "radius -1 must be > 0");
  expect_bad3(10, "o box 0.5 0.5 0 0.1 0", MSS_ERR_BAD_VALUE, "obstacle 1 (a box): half sizes 0 and 0.1 must be > 0");
  expect_bad3(10, "o box 0.5 0.5 0.1 -2 0", MSS_ERR_BAD_VALUE, "half sizes 0.1 and -2");
  expect_bad3(10, "o box 0.5 0.5 0.1 0.1 2e6", MSS_ERR_BAD_VALUE, "angle 2e+06 rad");
  /* the section's count */
  {
    /* a count that does not match the lines: refused on the line where that shows */
    char* fewer = text_with(k_good3, 8, "obstacles 2");
    char* more = text_with(k_good3, 8, "obstacles 4");
    expect_bad(fewer, strlen(fewer), MSS_ERR_FILE_FORMAT, 11, "more obstacle lines than the 2 the obstacles line announces");
    expect_bad(more, strlen(more), MSS_ERR_FILE_FORMAT, 12, "expected obstacle 3 of 4");
    free(fewer);
    free(more);
  }
  expect_bad3(8, "obstacles 3 more", MSS_ERR_FILE_FORMAT, "'obstacles' needs 1 field");
  expect_bad3(8, "obstacles -1", MSS_ERR_FILE_FORMAT, "obstacles: -1 is outside [0, 65536]");
  expect_bad3(8, "obstacles 65537", MSS_ERR_FILE_FORMAT, "outside [0, 65536]");
  expect_bad3(8, NULL, MSS_ERR_FILE_FORMAT, "an obstacle line before any 'obstacles N' line");
  {
    /* a new world gets the file's capacity, which the count must fit (a
     * load into a world checks that world's: the next test) */
    char* text = text_with(k_good3, 2, "obstacle_capacity 2");
    mss_world* fresh = NULL;
    char err[512];
    assert_int_equal(mss_world_load_text(text, strlen(text), &fresh, err, sizeof err), MSS_ERR_FULL);
    assert_null(fresh);
    assert_non_null(strstr(err, ":8: 3 obstacles are more than the obstacle capacity 2 (line 2)"));
    free(text);
  }
  expect_bad3(2, "obstacle_capacity 65537", MSS_ERR_BAD_VALUE, "obstacle_capacity");
  {
    /* cut short inside the section: a truncation, on the line after the last */
    const size_t cut = (size_t)(strstr(k_good3, "o box") - k_good3);
    expect_bad(k_good3, cut, MSS_ERR_FILE_FORMAT, 11, "truncated");
  }
  /* version 3 particle lines end in the group */
  expect_bad3(6, "p 0.1 0 0 0 0.01 0.02 0", MSS_ERR_FILE_FORMAT, "'p' needs 8 fields (x y vx vy mass radius nailed group), found 7");
  expect_bad3(6, "p 0.1 0 0 0 0.01 0.02 0 three", MSS_ERR_FILE_FORMAT, "particle 1: group: 'three' is not a whole number");
  expect_bad3(6, "p 0.1 0 0 0 0.01 0.02 0 2147483648", MSS_ERR_BAD_VALUE, "particle 1: group: 2147483648 is outside");
}

/* Loading into a world whose obstacle capacity is smaller than the file's
 * obstacles: refused (FULL), the message naming both numbers as for
 * particles, the world's hash unchanged, from text and from a file. A file
 * that fits loads and the world keeps its own obstacle capacity (1, not the
 * file's 4), as it keeps its particle capacity. A new world from a file
 * without an obstacle_capacity line gets the default, 256, or the count
 * when the file has more (300 here). */
static void loading_into_a_world_with_too_few_obstacle_slots_is_refused(void** state) {
  mss_world_def d = mss_default_world_def();
  mss_world* small = NULL;
  mss_world* fresh = NULL;
  char err[512] = "";
  char* one = text_with(k_good3, 8, "obstacles 1");
  char* many;
  size_t len;
  int32_t k;
  (void)state;
  d.obstacle_capacity = 1;
  MSS_ASSERT_OK(mss_world_create(&d, &small));
  MSS_ASSERT_OK(mss_world_add_default_chain(small, NULL));
  MSS_ASSERT_OK(mss_world_add_circle(small, 0.9, 0.9, 0.05, NULL));
  EXPECT_REFUSED(small, MSS_ERR_FULL, mss_world_load_text_into(small, k_good3, strlen(k_good3), err, sizeof err));
  assert_non_null(strstr(err, "scene text:8: 3 obstacles do not fit in this world, which holds at most 1"));
  write_file("obstacles.mss", k_good3);
  EXPECT_REFUSED(small, MSS_ERR_FULL, mss_world_load_into(small, "obstacles.mss", err, sizeof err));
  assert_non_null(strstr(err, "obstacles.mss:8: 3 obstacles do not fit in this world, which holds at most 1"));
  remove("obstacles.mss");
  /* one obstacle fits (lines 10 and 11 go with the count) */
  {
    char* fits = text_with(one, 10, NULL);
    char* fits2 = text_with(fits, 10, NULL);
    MSS_ASSERT_OK(mss_world_load_text_into(small, fits2, strlen(fits2), err, sizeof err));
    assert_int_equal(mss_world_obstacle_count(small), 1);
    assert_int_equal(mss_world_obstacle_capacity(small), 1);
    assert_int_equal(mss_world_obstacle_kinds(small)[0], MSS_OBSTACLE_SEGMENT);
    /* the world's capacity holds: a second obstacle is refused */
    EXPECT_REFUSED(small, MSS_ERR_FULL, mss_world_add_circle(small, 0.0, 0.5, 0.1, NULL));
    free(fits);
    free(fits2);
  }
  /* a new world: the default capacity, or the count when it is larger */
  many = malloc(300 * 32 + 256);
  len = (size_t)sprintf(many, "mss-scene 3\nparticles 0\nsprings 0\nobstacles 300\n");
  for (k = 0; k < 300; k++) len += (size_t)sprintf(many + len, "o circle %d 0 0.5\n", (int)k);
  strcpy(many + len, "end\n");
  MSS_ASSERT_OK(mss_world_load_text(many, strlen(many), &fresh, err, sizeof err));
  assert_int_equal(mss_world_obstacle_count(fresh), 300);
  assert_int_equal(mss_world_obstacle_capacity(fresh), 300);
  mss_world_destroy(fresh);
  {
    char* no_row = text_with(k_good3, 2, NULL);
    MSS_ASSERT_OK(mss_world_load_text(no_row, strlen(no_row), &fresh, err, sizeof err));
    assert_int_equal(mss_world_obstacle_capacity(fresh), mss_default_world_def().obstacle_capacity);
    mss_world_destroy(fresh);
    free(no_row);
  }
  free(many);
  free(one);
  mss_world_destroy(small);
}

/* A load into a world is one edit: undo brings back the obstacles, groups
 * and contact settings from before it (the world's hash before the load),
 * redo the loaded ones (the hash after it); a file without obstacles
 * removes them, and undo brings them back too. */
static void undo_after_a_load_brings_back_the_obstacles(void** state) {
  mss_world* w = contacts_world();
  mss_world* twin = contacts_world();
  const char* none = "mss-scene 3\nparticles 1\np 0 0 0 0 0.01 0.02 0 0\nsprings 0\nend\n";
  uint64_t before, after;
  char err[512] = "";
  (void)state;
  assert_non_null(w);
  before = mss_world_hash(w);
  MSS_ASSERT_OK(mss_world_load_text_into(w, k_good3, strlen(k_good3), err, sizeof err));
  after = mss_world_hash(w);
  assert_int_equal(mss_world_obstacle_count(w), 3);
  assert_true(after != before);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == before);
  assert_same_contacts(w, twin);
  assert_int_equal(mss_world_obstacle_capacity(w), 6);
  MSS_ASSERT_OK(mss_world_redo_edit(w));
  assert_true(mss_world_hash(w) == after);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  MSS_ASSERT_OK(mss_world_load_text_into(w, none, strlen(none), err, sizeof err));
  assert_int_equal(mss_world_obstacle_count(w), 0);
  MSS_ASSERT_OK(mss_world_undo_edit(w));
  assert_true(mss_world_hash(w) == before);
  assert_same_contacts(w, twin);
  mss_world_destroy(twin);
  mss_world_destroy(w);
}

/* A save checks the obstacles with the loader's rule (a caller may write
 * their arrays, which are const only by contract): a circle whose radius
 * was made -1 is refused with BAD_STATE naming the obstacle and the value,
 * and nothing is written; put back, the world saves. The initial scene's
 * text carries the obstacles too (a pickle's): loaded marked into a world
 * of enough obstacle capacity, restore_initial gives them back (the hash);
 * into one of too little, FULL. */
static void saves_check_the_obstacles_and_the_initial_text_carries_them(void** state) {
  mss_world* w = contacts_world();
  mss_world* other = NULL;
  mss_world* small = NULL;
  mss_world_def d = mss_default_world_def();
  double* g;
  char err[512] = "";
  size_t need = 0, len = 0;
  char* text;
  (void)state;
  assert_non_null(w);
  g = (double*)(uintptr_t)mss_world_obstacle_geometry(w);
  g[2 * MSS_OBSTACLE_GEOMETRY + 2] = -1.0; /* obstacle 2, the plain circle */
  write_file("obstacle-state.mss", "the old file\n");
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_save(w, "obstacle-state.mss", err, sizeof err));
  assert_non_null(strstr(err, "cannot save: obstacle 2 (a circle): radius -1 must be > 0; nothing was written"));
  EXPECT_REFUSED(w, MSS_ERR_BAD_STATE, mss_world_save_text(w, NULL, 0, &need));
  text = read_file("obstacle-state.mss", NULL);
  assert_string_equal(text, "the old file\n");
  free(text);
  g[2 * MSS_OBSTACLE_GEOMETRY + 2] = 0.1;
  MSS_ASSERT_OK(mss_world_save(w, "obstacle-state.mss", err, sizeof err));
  remove("obstacle-state.mss");

  MSS_ASSERT_OK(mss_world_mark_initial(w));
  assert_int_equal(mss_world_save_initial_text(w, NULL, 0, &need), MSS_ERR_FULL);
  text = malloc(need + 1);
  MSS_ASSERT_OK(mss_world_save_initial_text(w, text, need + 1, &len));
  d.particle_capacity = 40;
  d.spring_capacity = 50;
  d.obstacle_capacity = 6;
  MSS_ASSERT_OK(mss_world_create(&d, &other));
  MSS_ASSERT_OK(mss_world_load_initial_text(other, text, len, true, err, sizeof err));
  MSS_ASSERT_OK(mss_world_restore_initial(other));
  MSS_ASSERT_OK(mss_world_restore_initial(w));
  assert_same_contacts(w, other);
  assert_true(mss_world_hash(other) == mss_world_hash(w));
  d.obstacle_capacity = 4;
  MSS_ASSERT_OK(mss_world_create(&d, &small));
  EXPECT_REFUSED(small, MSS_ERR_FULL, mss_world_load_initial_text(small, text, len, true, err, sizeof err));
  assert_non_null(strstr(err, "5 obstacles do not fit in this world, which holds at most 4"));
  assert_false(mss_world_has_initial(small));
  free(text);
  mss_world_destroy(small);
  mss_world_destroy(other);
  mss_world_destroy(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(save_then_load_gives_every_array_back_bit_for_bit),
      cmocka_unit_test(text_round_trip_and_a_second_save_is_identical),
      cmocka_unit_test(a_file_with_decimal_numbers_and_comments_loads),
      cmocka_unit_test(nailed_particles_load_at_rest_and_no_walls_round_trip),
      cmocka_unit_test(load_into_replaces_the_scene_and_keeps_the_capacity),
      cmocka_unit_test(save_during_a_drag_leaves_the_anchor_out),
      cmocka_unit_test(the_good_file_loads),
      cmocka_unit_test(every_truncation_is_refused_and_names_a_line),
      cmocka_unit_test(unknown_version_and_not_a_scene_file),
      cmocka_unit_test(every_setting_of_the_table_round_trips),
      cmocka_unit_test(a_changed_byte_is_caught_by_the_checksum),
      cmocka_unit_test(a_write_that_fails_says_why_and_leaves_nothing),
      cmocka_unit_test(an_overflowing_derived_spring_is_a_bad_value),
      cmocka_unit_test(a_version_1_file_loads_as_its_version_2_twin),
      cmocka_unit_test(nan_and_infinite_numbers_are_refused),
      cmocka_unit_test(negative_masses_and_bad_particle_values_are_refused),
      cmocka_unit_test(bad_spring_ends_are_refused),
      cmocka_unit_test(duplicate_springs_are_refused_in_either_order),
      cmocka_unit_test(counts_over_capacity_are_refused),
      cmocka_unit_test(absurd_sizes_are_refused),
      cmocka_unit_test(structure_errors_are_refused),
      cmocka_unit_test(a_missing_file_is_an_io_error_naming_it),
      cmocka_unit_test(a_bad_file_on_disk_names_the_file_and_line),
      cmocka_unit_test(a_failed_save_leaves_the_old_file_intact),
      cmocka_unit_test(a_state_the_loader_would_refuse_is_never_saved),
      cmocka_unit_test(a_save_writes_only_regular_files_of_any_name_that_fits),
      cmocka_unit_test(save_text_reports_the_length_it_needs),
      cmocka_unit_test(new_functions_refuse_null_arguments),
      cmocka_unit_test(a_scene_with_contacts_round_trips_bit_for_bit),
      cmocka_unit_test(a_version_2_file_loads_with_no_groups_no_obstacles_and_the_contact_defaults),
      cmocka_unit_test(the_good_version_3_file_loads),
      cmocka_unit_test(each_bad_obstacle_line_is_refused_naming_its_line),
      cmocka_unit_test(loading_into_a_world_with_too_few_obstacle_slots_is_refused),
      cmocka_unit_test(undo_after_a_load_brings_back_the_obstacles),
      cmocka_unit_test(saves_check_the_obstacles_and_the_initial_text_carries_them),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

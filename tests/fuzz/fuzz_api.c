/* SPDX-License-Identifier: MIT */
/* libFuzzer target: random sequences of public API calls with random
 * arguments (NaN, infinities, huge and tiny values, bad indices included).
 *
 * After every call: the world is valid (check_world.h), a refused call left
 * it exactly as it was (hash), undo_edit followed by redo_edit comes back to
 * the same hash, and a save / load round trip of the scene is exact. */
#include <float.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check_world.h"

typedef struct bytes {
  const uint8_t* p;
  size_t n;
} bytes;

static uint8_t take_u8(bytes* b) {
  uint8_t v;
  if (b->n == 0) return 0;
  v = *b->p++;
  b->n--;
  return v;
}

static double take_double(bytes* b) {
  static const double special[12] = {0.0, -0.0, 1.0, -1.0, NAN, INFINITY, -INFINITY, 1e308, -1e308,
                                     4.9406564584124654e-324, DBL_MIN, 0.5};
  const uint8_t sel = take_u8(b);
  if (sel < 24) return special[sel % 12];
  if (sel < 40) {
    /* any bit pattern */
    double v;
    uint8_t raw[8];
    int i;
    for (i = 0; i < 8; i++) raw[i] = take_u8(b);
    memcpy(&v, raw, sizeof v);
    return v;
  }
  /* mostly ordinary values in [-2, 2) */
  return ((double)(int8_t)take_u8(b)) / 64.0 + (double)(sel - 40) / 512.0;
}

static int32_t take_index(bytes* b, int32_t n) {
  const uint8_t sel = take_u8(b);
  if (sel < 8) return (int32_t)sel - 4 + (sel & 1 ? n : 0); /* around 0 and around n */
  if (sel < 12) return sel == 8 ? INT32_MIN : INT32_MAX;
  return n > 0 ? (int32_t)(sel % (uint8_t)(n > 255 ? 255 : n)) : 0;
}

static mss_world* make_world(bytes* b) {
  mss_world_def d = mss_default_world_def();
  mss_world* w = NULL;
  d.particle_capacity = 1 + take_u8(b) % 24;
  d.spring_capacity = take_u8(b) % 40;
  d.integrator = (mss_integrator)(take_u8(b) % MSS_INTEGRATOR_COUNT_);
  {
    /* one byte: the walls, and which contact rule (the same bytes as before the rule existed) */
    const uint8_t walls = take_u8(b);
    d.has_walls = walls & 1;
    d.wall_contact = (mss_wall_contact)((walls >> 1) & 1);
  }
  MSS_FUZZ_REQUIRE(mss_world_create(&d, &w) == MSS_OK, "create");
  return w;
}

/* A removal's map (old index -> new, or -1) from `before` items to `after`:
 * the kept ones numbered 0, 1, 2, ... in their old order. */
static void check_map(const int32_t* map, int32_t before, int32_t after) {
  int32_t k, next = 0;
  for (k = 0; k < before; k++) {
    if (map[k] == -1) continue;
    MSS_FUZZ_REQUIRE(map[k] == next, "map[%d] = %d, expected %d", (int)k, (int)map[k], (int)next);
    next++;
  }
  MSS_FUZZ_REQUIRE(next == after, "the map keeps %d of %d, the world %d", (int)next, (int)before, (int)after);
}

/* A removal: particle (remove_particle) or spring `index`, with the maps
 * (unless op & 32) one row short, exact or one longer; the maps are checked
 * after a success. */
static mss_result remove_call(mss_world* w, bool particle, int32_t index, uint8_t op, int32_t slack) {
  int32_t pmap[32], smap[48];
  const int32_t n = mss_world_particle_count(w), m = mss_world_spring_count(w);
  const bool maps = (op & 32) == 0;
  const mss_result r =
      particle ? mss_world_remove_particle(w, index, maps ? pmap : NULL, n + slack, maps ? smap : NULL, m + slack)
               : mss_world_remove_spring(w, index, maps ? smap : NULL, m + slack);
  if (r == MSS_OK && maps) {
    if (particle) check_map(pmap, n, mss_world_particle_count(w));
    check_map(smap, m, mss_world_spring_count(w));
  }
  return r;
}

/* One call chosen by the next byte; returns its status. `edit_like` is set for
 * calls after which undo/redo is tried. */
static mss_result one_call(mss_world* w, bytes* b) {
  const int32_t n = mss_world_particle_count(w);
  const int32_t m = mss_world_spring_count(w);
  const uint8_t op = take_u8(b);
  switch (op % 36) {
    case 0:
    case 1: {
      mss_particle_def p = mss_default_particle_def();
      p.x = take_double(b);
      p.y = take_double(b);
      if (op & 32) {
        p.vx = take_double(b);
        p.vy = take_double(b);
        p.mass = take_double(b);
        p.radius = take_double(b);
        p.nailed = take_u8(b) % 3;
      }
      return mss_world_add_particle(w, &p, NULL);
    }
    case 2: {
      double xy[8], vxy[8], mass[4];
      uint8_t nailed[4];
      int32_t k, count = take_u8(b) % 5;
      for (k = 0; k < 2 * count; k++) {
        xy[k] = take_double(b);
        vxy[k] = take_double(b);
      }
      for (k = 0; k < count; k++) {
        mass[k] = take_double(b);
        nailed[k] = take_u8(b) % 2;
      }
      if (op & 64) count = -count;
      return mss_world_add_particles(w, count, xy, (op & 32) ? vxy : NULL, (op & 128) ? mass : NULL, NULL, nailed,
                                     NULL);
    }
    case 3:
    case 4: {
      mss_spring_def s = mss_default_spring_def();
      s.a = take_index(b, n);
      s.b = take_index(b, n);
      if (op & 32) {
        s.rest_from_distance = take_u8(b) % 3;
        s.rest_length = take_double(b);
      }
      if (op & 64) {
        s.derived_stiffness = take_u8(b) % 3;
        s.stiffness = take_double(b);
      }
      return mss_world_add_spring(w, &s, NULL);
    }
    case 5: {
      int32_t ends[8];
      double rest[4], k[4];
      int32_t i, count = take_u8(b) % 5;
      for (i = 0; i < count; i++) {
        ends[2 * i] = take_index(b, n);
        ends[2 * i + 1] = take_index(b, n);
        rest[i] = take_double(b);
        k[i] = take_double(b);
      }
      return mss_world_add_springs(w, count, ends, (op & 32) ? rest : NULL, (op & 64) ? k : NULL, NULL);
    }
    case 6: {
      const int32_t s = take_index(b, m);
      const double rest = take_double(b);
      const double k = take_double(b);
      return (take_u8(b) & 1) ? mss_world_set_spring_derived(w, s, rest) : mss_world_set_spring_stiffness(w, s, rest, k);
    }
    case 7:
      if (op & 32) {
        /* every setting at once, the capacities (fixed at creation) among them */
        mss_world_def d;
        MSS_FUZZ_REQUIRE(mss_world_get_def(w, &d) == MSS_OK, "get_def");
        d.obstacle_capacity += (int32_t)(take_u8(b) % 3) - 1;
        d.particle_capacity += (int32_t)(take_u8(b) % 3) - 1;
        d.stiffness = take_double(b);
        d.integrator = (mss_integrator)(take_u8(b) % MSS_INTEGRATOR_COUNT_);
        return mss_world_set_def(w, &d);
      }
      return mss_world_set_stiffness(w, take_double(b));
    case 8: return mss_world_set_point_damping(w, take_double(b));
    case 9: return mss_world_set_spring_damping(w, take_double(b));
    case 10: {
      const double gx = take_double(b);
      return mss_world_set_gravity(w, gx, take_double(b));
    }
    case 11: return mss_world_set_integrator(w, (mss_integrator)((int)take_u8(b) % 7 - 1));
    case 12: {
      mss_walls walls;
      walls.xmin = take_double(b);
      walls.ymin = take_double(b);
      walls.xmax = take_double(b);
      walls.ymax = take_double(b);
      return (op & 32) ? mss_world_set_has_walls(w, false) : mss_world_set_walls(w, &walls);
    }
    case 13: return mss_world_set_restitution(w, take_double(b));
    case 14: return mss_world_set_contact_epsilon(w, take_double(b));
    case 15: return mss_world_set_drag_stiffness(w, take_double(b));
    case 16: return mss_world_nail(w, take_index(b, n));
    case 17: return mss_world_unnail(w, take_index(b, n));
    case 18: return mss_world_toggle_nail(w, take_index(b, n));
    case 19:
      /* the edits the history keeps as rows and counts beside the nails:
       * a collision group, an obstacle, a particle linked to its neighbours */
      if (op & 32) {
        const int32_t i = take_index(b, n);
        return mss_world_set_group(w, i, (int32_t)(take_u8(b) % 3));
      }
      if (op & 64) {
        /* ordinary circles, in [-2, 2) with radius up to 0.5 m: this target
         * is after the history (extreme obstacles are the contacts' to test) */
        const double x = (double)(int8_t)take_u8(b) / 64.0;
        const double y = (double)(int8_t)take_u8(b) / 64.0;
        return mss_world_add_circle(w, x, y, (double)(1 + take_u8(b)) / 512.0, NULL);
      }
      if (op & 128) {
        mss_particle_def p = mss_default_particle_def();
        p.x = take_double(b);
        p.y = take_double(b);
        return mss_world_add_linked_particle(w, &p, take_double(b), NULL, NULL);
      }
      return mss_world_remove_all_nails(w);
    case 20: {
      const int32_t i = take_index(b, n);
      const double x = take_double(b);
      return mss_world_begin_drag(w, i, x, take_double(b));
    }
    case 21: {
      const double x = take_double(b);
      return mss_world_drag_to(w, x, take_double(b));
    }
    case 22: return mss_world_end_drag(w);
    case 23: return mss_world_backup(w);
    case 24: return mss_world_restore_backup(w);
    case 25: return (op & 32) ? mss_world_mark_initial(w) : mss_world_restore_initial(w);
    case 26:
    case 27: {
      static const double dts[4] = {1.0 / 60.0, 1.0 / 240.0, 0.05, 1e-3};
      const double dt = (op & 64) ? take_double(b) : dts[take_u8(b) % 4];
      return mss_world_step(w, dt, (int32_t)(take_u8(b) % 8) - 1 + 1);
    }
    case 28: {
      const double dt = 1.0 / 60.0;
      const double safety = (op & 32) ? take_double(b) : 0.9;
      int32_t used = 0;
      return mss_world_step_auto(w, dt, safety, take_u8(b) % 17, &used);
    }
    case 29: {
      const double factor = take_double(b);
      return mss_world_set_energy_guard(w, take_u8(b) & 1, factor);
    }
    case 30: return mss_world_undo_edit(w);
    case 31: return mss_world_redo_edit(w);
    case 32: {
      const int32_t levels = (int32_t)(take_u8(b) % 12) - 1;
      const size_t budget = (size_t)take_u8(b) * 64;
      mss_result r;
      if ((op & 96) == 96) return mss_world_set_history_recording(w, (op & 128) != 0);
      r = (op & 32) ? mss_world_clear_history(w) : mss_world_set_history_limits(w, levels, budget);
      if (r == MSS_OK) {
        /* no level left after a clear or with the history off: the bytes
         * are the index's alone (2 max_levels pointers, mss.h), or none
         * before the first record, so no level's bytes drifted */
        mss_history_info h;
        MSS_FUZZ_REQUIRE(mss_world_history_info(w, &h) == MSS_OK, "history info");
        if ((op & 32) || levels == 0) {
          const size_t index = 2 * (size_t)h.max_levels * sizeof(void*);
          MSS_FUZZ_REQUIRE(h.undo_levels == 0 && h.redo_levels == 0, "levels left");
          MSS_FUZZ_REQUIRE(h.bytes == 0 || h.bytes == index, "an empty history holds %zu bytes (index %zu)",
                           h.bytes, index);
        }
      }
      return r;
    }
    case 33:
    case 34: {
      const int32_t index = take_index(b, op % 36 == 33 ? n : m);
      return remove_call(w, op % 36 == 33, index, op, (int32_t)(take_u8(b) % 3) - 1);
    }
    default: {
      int32_t found = -1;
      const double x = take_double(b);
      const double y = take_double(b);
      const double radius = take_double(b);
      return (op & 32) ? mss_world_pick_spring(w, x, y, radius, &found) : mss_world_pick(w, x, y, radius, &found);
    }
  }
}

/* Save, load into a new world: the same arrays and settings (same hash but
 * for the parts a file does not hold: backup, initial scene, drag). */
static void check_round_trip(const mss_world* w) {
  size_t need = 0, len = 0;
  char* text;
  mss_world* back = NULL;
  char err[512];
  int32_t n, m;
  if (mss_world_save_text(w, NULL, 0, &need) != MSS_ERR_FULL) abort();
  text = malloc(need + 1);
  MSS_FUZZ_REQUIRE(text && mss_world_save_text(w, text, need + 1, &len) == MSS_OK, "save_text");
  MSS_FUZZ_REQUIRE(mss_world_load_text(text, len, &back, err, sizeof err) == MSS_OK, "reload: %s", err);
  mss_fuzz_check_world(back);
  n = mss_world_particle_count(back);
  m = mss_world_spring_count(back);
  MSS_FUZZ_REQUIRE(n == mss_world_particle_count(w) - (mss_world_drag_target(w) >= 0), "reloaded count");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_positions_const(w), mss_world_positions_const(back), 2 * (size_t)n * 8), "x");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_velocities_const(w), mss_world_velocities_const(back), 2 * (size_t)n * 8),
                   "v");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_stiffnesses(w), mss_world_stiffnesses(back), (size_t)m * 8), "k");
  MSS_FUZZ_REQUIRE(!memcmp(mss_world_rest_lengths(w), mss_world_rest_lengths(back), (size_t)m * 8), "rest");
  free(text);
  mss_world_destroy(back);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bytes b;
  mss_world* w;
  int calls = 0;
  int32_t caps[3]; /* particles, springs, obstacles */
  /* MSS_FUZZ_TRACE=1 prints each call and the history after it, to read a crash input */
  const int trace = getenv("MSS_FUZZ_TRACE") != NULL;
  b.p = data;
  b.n = size;
  w = make_world(&b);
  mss_fuzz_check_world(w);
  caps[0] = mss_world_particle_capacity(w);
  caps[1] = mss_world_spring_capacity(w);
  caps[2] = mss_world_obstacle_capacity(w);
  while (b.n > 0 && calls++ < 256) {
    const uint64_t before = mss_world_hash(w);
    const uint8_t op = b.n > 0 ? *b.p : 0;
    const mss_result r = one_call(w, &b);
    if (trace) {
      mss_history_info h;
      mss_world_history_info(w, &h);
      fprintf(stderr, "call %d: op %d -> %s; %d particles, %d springs; history %d undo %d redo, %zu of %zu bytes\n",
              calls, op % 36, mss_result_string(r), (int)mss_world_particle_count(w), (int)mss_world_spring_count(w),
              (int)h.undo_levels, (int)h.redo_levels, h.bytes, h.max_bytes);
    }
    mss_fuzz_check_world(w);
    /* the capacities are fixed at creation (mss.h, mss_world_set_def) */
    MSS_FUZZ_REQUIRE(mss_world_particle_capacity(w) == caps[0] && mss_world_spring_capacity(w) == caps[1] &&
                         mss_world_obstacle_capacity(w) == caps[2],
                     "the capacities changed");
    if (r != MSS_OK) {
      MSS_FUZZ_REQUIRE(mss_world_hash(w) == before, "a refused call (%s) changed the world", mss_result_string(r));
    } else if (calls % 8 == 0 && mss_world_drag_target(w) < 0) {
      /* undo then redo is the identity on the whole world; and a few levels
       * deep (the levels below the top apply to the scene the one above
       * gives, bases shared between the two stacks): undo k, redo k comes
       * back, and undo k again passes the same scenes */
      const uint64_t now = mss_world_hash(w);
      if (mss_world_undo_edit(w) == MSS_OK) {
        uint64_t seen[4];
        int k = 1, j;
        seen[0] = mss_world_hash(w);
        mss_fuzz_check_world(w);
        MSS_FUZZ_REQUIRE(mss_world_redo_edit(w) == MSS_OK, "redo right after undo");
        MSS_FUZZ_REQUIRE(mss_world_hash(w) == now, "undo + redo is not exact");
        MSS_FUZZ_REQUIRE(mss_world_undo_edit(w) == MSS_OK, "undo again after undo + redo");
        MSS_FUZZ_REQUIRE(mss_world_hash(w) == seen[0], "undo after undo + redo is not the first undo");
        while (k < 4 && mss_world_undo_edit(w) == MSS_OK) seen[k++] = mss_world_hash(w);
        for (j = k - 1; j > 0; j--) {
          /* a redo may be refused (HISTORY_BOUND: the scene it leaves does not fit), with nothing changed */
          const mss_result r = mss_world_redo_edit(w);
          if (r != MSS_OK) {
            MSS_FUZZ_REQUIRE(mss_world_hash(w) == seen[j], "a refused redo changed the world");
            break;
          }
          MSS_FUZZ_REQUIRE(mss_world_hash(w) == seen[j - 1], "redo %d of %d is not the scene before its undo", k - j, k);
        }
        if (j == 0 && mss_world_redo_edit(w) == MSS_OK) {
          MSS_FUZZ_REQUIRE(mss_world_hash(w) == now, "undo %d + redo %d is not exact", k, k);
        }
        mss_fuzz_check_world(w);
      }
    }
    if (calls % 16 == 0) check_round_trip(w);
  }
  check_round_trip(w);
  mss_world_destroy(w);
  return 0;
}

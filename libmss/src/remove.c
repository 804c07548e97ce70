/* SPDX-License-Identifier: MIT */
/* Removing particles and springs: the arrays compacted in place, what stays
 * keeping its order (the index rule of mss.h, "Removing"). Each removal is
 * one edit; O(n + m), no allocation. */
#include "world_internal.h"

/* A map given with fewer than `need` rows. */
static bool mss__map_short(const int32_t* map, int32_t len, int32_t need) {
  return map != NULL && len < need;
}

/* Removes particle i (none when -1) with every spring that touches it, and
 * spring j (none when -1); the rest moves down, in order, and spring ends
 * follow their particles. The moves go to the maps (NULL: not wanted). */
static void mss__compact(mss_world* w, int32_t i, int32_t j, int32_t* particle_map, int32_t* spring_map) {
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  int32_t p, s, kept = 0;
  for (s = 0; s < m; s++) {
    /* row s is still where it was: only rows below `kept` <= s were written */
    const int32_t a = w->s.ends[2 * s], b = w->s.ends[2 * s + 1];
    const bool gone = s == j || (i >= 0 && (a == i || b == i));
    if (spring_map) spring_map[s] = gone ? -1 : kept;
    if (gone) continue;
    mss__scene_move_rows(&w->s, MSS__ROWS_SPRINGS, kept, s, 1);
    if (i >= 0) {
      w->s.ends[2 * kept] = a > i ? a - 1 : a;
      w->s.ends[2 * kept + 1] = b > i ? b - 1 : b;
    }
    kept++;
  }
  w->s.n_springs = kept;
  if (i >= 0) {
    mss__scene_move_rows(&w->s, MSS__ROWS_PARTICLES, i, i + 1, n - 1 - i);
    w->s.n_particles = n - 1;
  }
  if (particle_map) {
    for (p = 0; p < n; p++) particle_map[p] = p == i ? -1 : (i >= 0 && p > i ? p - 1 : p);
  }
  mss__world_scene_changed(w);
}

/* The checks both removals share, then the removal of particle `index`
 * (particle) or spring `index` as one edit. */
static mss_result mss__remove(mss_world* w, bool particle, int32_t index, int32_t* particle_map,
                              int32_t particle_map_len, int32_t* spring_map, int32_t spring_map_len) {
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->drag_target >= 0) return mss__refuse(w, MSS_ERR_DRAG_ACTIVE, NULL);
  if (particle ? !mss__index_ok(w, index) : !mss__spring_index_ok(w, index)) {
    return mss__refuse_index(w, particle ? "particle" : "spring", index, particle ? w->s.n_particles : w->s.n_springs);
  }
  if (mss__map_short(particle_map, particle_map_len, w->s.n_particles)) {
    return mss__refuse(w, MSS_ERR_BAD_VALUE, "particle_map_len %ld is shorter than the %ld particles", (long)particle_map_len,
                       (long)w->s.n_particles);
  }
  if (mss__map_short(spring_map, spring_map_len, w->s.n_springs)) {
    return mss__refuse(w, MSS_ERR_BAD_VALUE, "spring_map_len %ld is shorter than the %ld springs", (long)spring_map_len,
                       (long)w->s.n_springs);
  }
  mss__history_begin(w);
  mss__compact(w, particle ? index : -1, particle ? -1 : index, particle_map, spring_map);
  mss__history_end(w);
  return MSS_OK;
}

mss_result mss_world_remove_particle(mss_world* w, int32_t i, int32_t* particle_map, int32_t particle_map_len,
                                     int32_t* spring_map, int32_t spring_map_len) {
  return mss__remove(w, true, i, particle_map, particle_map_len, spring_map, spring_map_len);
}

mss_result mss_world_remove_spring(mss_world* w, int32_t j, int32_t* spring_map, int32_t spring_map_len) {
  return mss__remove(w, false, j, NULL, 0, spring_map, spring_map_len);
}

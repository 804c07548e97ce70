/* The incidence lists of the force pass (forces.c): for each particle, its
 * half-edges (2 j for end a of spring j, 2 j + 1 for end b) in spring order.
 * Rebuilt, O(n + m), at the first force pass after the springs changed. */
#include <string.h>
#include "world_internal.h"

void mss__topology_changed(mss_world* w) { w->topology_valid = false; }

/* Counting sort of the half-edges by particle; spring order inside each list. */
void mss__topology_update(mss_world* w) {
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  int32_t* off = w->inc_off;
  int32_t* inc = w->inc;
  int32_t i, j;
  if (w->topology_valid && w->topology_n == n && w->topology_m == m) return;
  memset(off, 0, ((size_t)n + 1) * sizeof(int32_t));
  for (j = 0; j < m; j++) {
    off[w->s.ends[2 * j] + 1]++;
    off[w->s.ends[2 * j + 1] + 1]++;
  }
  for (i = 0; i < n; i++) off[i + 1] += off[i];
  /* off[i] is particle i's cursor while filling, and ends at the start of
   * particle i + 1: shifting by one gives the starts back */
  for (j = 0; j < m; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    inc[off[a]++] = 2 * j;
    inc[off[b]++] = 2 * j + 1;
  }
  for (i = n; i > 0; i--) off[i] = off[i - 1];
  off[0] = 0;
  w->topology_valid = true;
  w->topology_n = n;
  w->topology_m = m;
}


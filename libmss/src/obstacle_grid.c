/* SPDX-License-Identifier: MIT */
/* The obstacles' broad phase: a uniform grid over the obstacles' bounding
 * boxes, rebuilt at every sub-step's contacts (obstacles are few and
 * static: O(k + the cells they cover)), and the query of a box that marks
 * the obstacles whose cells it meets. The obstacle pass (contacts.c) visits
 * the marked ones in rising order, the order it visited all of them in
 * before, and an unmarked one is one it would have passed over: the same
 * bits as testing every particle against every obstacle, at O(n + k) in
 * place of O(n k). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

/* At most this many cells a side, and this many cell entries per obstacle
 * of the capacity on average (a grid that would need more is coarsened). */
#define MSS__OGRID_SIDE 64
#define MSS__OGRID_ENTRIES 16

mss_result mss__obstacle_grid_alloc(mss__obstacle_grid* g, int32_t capacity) {
  const size_t cap = capacity > 0 ? (size_t)capacity : 1;
  memset(g, 0, sizeof *g);
  g->item_cap = (int32_t)(MSS__OGRID_ENTRIES * cap + MSS__OGRID_SIDE * MSS__OGRID_SIDE);
  g->start = mss__malloc(((size_t)MSS__OGRID_SIDE * MSS__OGRID_SIDE + 1) * sizeof(int32_t));
  g->items = mss__malloc((size_t)g->item_cap * sizeof(int32_t));
  g->box = mss__malloc(4 * cap * sizeof(double));
  g->sc = mss__malloc(2 * cap * sizeof(double));
  g->marks = mss__calloc((cap + 63) / 64, sizeof(uint64_t));
  if (!g->start || !g->items || !g->box || !g->sc || !g->marks) {
    mss__obstacle_grid_free(g);
    return MSS_ERR_NO_MEMORY;
  }
  return MSS_OK;
}

void mss__obstacle_grid_free(mss__obstacle_grid* g) {
  mss__free(g->start);
  mss__free(g->items);
  mss__free(g->box);
  mss__free(g->sc);
  mss__free(g->marks);
  memset(g, 0, sizeof *g);
}

/* Obstacle k's bounding box, grown by a hair for the rounding of the
 * distance that the pass compares; a box's from its sine and cosine sc (the
 * ones its distance turns by): its half extents |cos| hw + |sin| hh and
 * |sin| hw + |cos| hh. */
static void mss__obstacle_box(const mss_world* w, int32_t k, const double* sc, double* b) {
  const double* o = w->s.ogeom + (size_t)k * MSS_OBSTACLE_GEOMETRY;
  double x0, y0, x1, y1, r, hair;
  switch ((mss_obstacle_kind)w->s.okind[k]) {
    case MSS_OBSTACLE_SEGMENT:
      x0 = mss__dmin(o[0], o[2]), x1 = mss__dmax(o[0], o[2]);
      y0 = mss__dmin(o[1], o[3]), y1 = mss__dmax(o[1], o[3]);
      r = o[4];
      break;
    case MSS_OBSTACLE_CIRCLE:
      x0 = x1 = o[0], y0 = y1 = o[1];
      r = o[2];
      break;
    default: {
      const double as = fabs(sc[0]), ac = fabs(sc[1]);
      const double ex = ac * o[2] + as * o[3], ey = as * o[2] + ac * o[3];
      x0 = o[0] - ex, x1 = o[0] + ex, y0 = o[1] - ey, y1 = o[1] + ey;
      r = 0.0;
      break;
    }
  }
  hair = 1e-9 * (1.0 + r + mss__dmax(mss__dmax(fabs(x0), fabs(x1)), mss__dmax(fabs(y0), fabs(y1))));
  b[0] = x0 - r - hair;
  b[1] = y0 - r - hair;
  b[2] = x1 + r + hair;
  b[3] = y1 + r + hair;
}

/* The cell range [c0, c1] of a coordinate range on one axis, clamped to the
 * grid. A NaN (the path of a particle whose step went non-finite, a step
 * then refused) goes to cell 0, whose boxes it then meets none of: its
 * conversion to int32_t was undefined (found by tests/fuzz/fuzz_api). */
static void mss__ogrid_span(double lo, double hi, double origin, double inv, int32_t cells, int32_t* c0,
                            int32_t* c1) {
  const double a = floor((lo - origin) * inv), b = floor((hi - origin) * inv);
  *c0 = !(a >= 0.0) ? 0 : (a >= cells ? cells - 1 : (int32_t)a);
  *c1 = !(b >= 0.0) ? 0 : (b >= cells ? cells - 1 : (int32_t)b);
}

/* The cells [a0, a1] x [b0, b1] obstacle k's box covers. */
static void mss__ogrid_cells(const mss__obstacle_grid* g, int32_t k, int32_t* a0, int32_t* a1, int32_t* b0,
                             int32_t* b1) {
  const double* b = g->box + 4 * (size_t)k;
  mss__ogrid_span(b[0], b[2], g->ox, g->inv, g->gx, a0, a1);
  mss__ogrid_span(b[1], b[3], g->oy, g->inv, g->gy, b0, b1);
}

/* Entries the grid as set needs. */
static int64_t mss__ogrid_count(const mss__obstacle_grid* g, int32_t m) {
  int64_t total = 0;
  int32_t k;
  for (k = 0; k < m; k++) {
    int32_t a0, a1, b0, b1;
    mss__ogrid_cells(g, k, &a0, &a1, &b0, &b1);
    total += (int64_t)(a1 - a0 + 1) * (b1 - b0 + 1);
  }
  return total;
}

void mss__obstacle_grid_build(const mss_world* w, mss__obstacle_grid* g) {
  const int32_t m = w->s.n_obstacles;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, span, cell;
  int32_t k, side, c;
  for (k = 0; k < m; k++) {
    double* b = g->box + 4 * (size_t)k;
    double* sc = g->sc + 2 * (size_t)k;
    /* a box's turn, once a sub-step, not at every distance the pass asks */
    if (w->s.okind[k] == MSS_OBSTACLE_BOX) mss__sincos(w->s.ogeom[(size_t)k * MSS_OBSTACLE_GEOMETRY + 4], sc, sc + 1);
    mss__obstacle_box(w, k, sc, b);
    x0 = mss__dmin(x0, b[0]), y0 = mss__dmin(y0, b[1]);
    x1 = mss__dmax(x1, b[2]), y1 = mss__dmax(y1, b[3]);
  }
  g->bounds[0] = x0, g->bounds[1] = y0, g->bounds[2] = x1, g->bounds[3] = y1;
  g->ox = x0;
  g->oy = y0;
  span = mss__dmax(x1 - x0, y1 - y0);
  /* about two cells a side per square root of the obstacles, fewer when
   * their boxes would need more entries than there is room for */
  side = (int32_t)ceil(2.0 * sqrt((double)m));
  side = side < 1 ? 1 : (side > MSS__OGRID_SIDE ? MSS__OGRID_SIDE : side);
  for (;;) {
    cell = span > 0.0 ? span / side : 1.0;
    g->inv = 1.0 / cell;
    g->gx = (int32_t)mss__dmin(mss__dmax(ceil((x1 - x0) * g->inv), 1.0), MSS__OGRID_SIDE);
    g->gy = (int32_t)mss__dmin(mss__dmax(ceil((y1 - y0) * g->inv), 1.0), MSS__OGRID_SIDE);
    if (side == 1 || mss__ogrid_count(g, m) <= g->item_cap) break;
    side /= 2;
  }
  /* a counting sort of the entries by cell, each cell's obstacles rising */
  memset(g->start, 0, ((size_t)g->gx * g->gy + 1) * sizeof(int32_t));
  for (k = 0; k < m; k++) {
    int32_t a0, a1, b0, b1, a, bb;
    mss__ogrid_cells(g, k, &a0, &a1, &b0, &b1);
    for (bb = b0; bb <= b1; bb++) {
      for (a = a0; a <= a1; a++) g->start[bb * g->gx + a + 1]++;
    }
  }
  for (c = 0; c < g->gx * g->gy; c++) g->start[c + 1] += g->start[c];
  for (k = 0; k < m; k++) {
    int32_t a0, a1, b0, b1, a, bb;
    mss__ogrid_cells(g, k, &a0, &a1, &b0, &b1);
    for (bb = b0; bb <= b1; bb++) {
      for (a = a0; a <= a1; a++) g->items[g->start[bb * g->gx + a]++] = k;
    }
  }
  /* the fill moved each start to the next cell's: back */
  for (c = g->gx * g->gy; c > 0; c--) g->start[c] = g->start[c - 1];
  g->start[0] = 0;
}

bool mss__obstacle_grid_query(mss__obstacle_grid* g, const double* q, int32_t* w0, int32_t* w1) {
  int32_t a0, a1, b0, b1, a, b, lo = INT32_MAX, hi = -1;
  if (q[2] < g->bounds[0] || q[0] > g->bounds[2] || q[3] < g->bounds[1] || q[1] > g->bounds[3]) return false;
  mss__ogrid_span(q[0], q[2], g->ox, g->inv, g->gx, &a0, &a1);
  mss__ogrid_span(q[1], q[3], g->oy, g->inv, g->gy, &b0, &b1);
  for (b = b0; b <= b1; b++) {
    for (a = a0; a <= a1; a++) {
      const int32_t c = b * g->gx + a;
      int32_t e;
      for (e = g->start[c]; e < g->start[c + 1]; e++) {
        const int32_t k = g->items[e];
        const double* bx = g->box + 4 * (size_t)k;
        if (q[2] < bx[0] || q[0] > bx[2] || q[3] < bx[1] || q[1] > bx[3]) continue;
        g->marks[k >> 6] |= (uint64_t)1 << (k & 63);
        lo = k >> 6 < lo ? k >> 6 : lo;
        hi = k >> 6 > hi ? k >> 6 : hi;
      }
    }
  }
  *w0 = lo;
  *w1 = hi + 1;
  return hi >= 0;
}

int32_t mss__obstacle_grid_next(mss__obstacle_grid* g, int32_t after, int32_t w1) {
  int32_t k = after + 1, word = k >> 6;
  for (; word < w1; word++) {
    uint64_t bits = g->marks[word];
    if (word == k >> 6) bits &= ~(uint64_t)0 << (k & 63);
    if (bits) {
      int32_t b = 0;
      while (!(bits & 1)) bits >>= 1, b++;
      return word * 64 + b;
    }
  }
  return -1;
}

void mss__obstacle_grid_clear(mss__obstacle_grid* g, int32_t w0, int32_t w1) {
  if (w1 > w0) memset(g->marks + w0, 0, (size_t)(w1 - w0) * sizeof(uint64_t));
}

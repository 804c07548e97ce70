/* SPDX-License-Identifier: MIT */
/* Contacts: particle against particle (collisions on) and against the
 * static obstacles, after every sub-step (docs/physics.md, 3.2).
 *
 * The rule is the walls' one, generalised to a pair: two particles closer
 * than the sum of their radii and the contact gap are pushed apart along
 * the line of their centres to R + eps, each by its share of the inverse
 * masses (a nailed particle has none), and if they move together the
 * normal impulse J = -(1 + e) v_n / (w_i + w_j) reverses the approach speed
 * v_n scaled by the restitution e, less Coulomb friction: the tangent speed
 * loses up to mu J (w_i + w_j), never past 0, and the position the
 * integrator's share of that change (mss__position_share). An approach no
 * faster than MSS__CONTACT_REST_KICKS times the sub-step's own kick toward
 * the contact (at least |g| h) is a resting contact: e = 0, so a pile
 * settles instead of bouncing by e g h each sub-step. The pairs are solved
 * one after another in height order, lowest first (Gauss-Seidel),
 * contact_passes times, restitution in the first pass only (later passes
 * take out what approach is left), the last a shock pass (each pair's lower
 * particle held); every pass ends with the walls holding what the pairs
 * pushed into them. One sequence of IEEE operations on every thread count
 * and every CPU.
 *
 * The broad phase is a uniform grid of cells twice the largest radius
 * (dense over the particles' bounding box when that has no more cells than
 * the grid has slots, else hashed into them), rebuilt by a counting sort at
 * each sub-step's first pass: O(n) memory and time, each cell's particles
 * in the solve order. A particle's neighbours are in its own and the eight
 * cells around it; the first pass lists the pairs near enough to touch, and
 * the later passes solve only those.
 *
 * Obstacles take the walls' clamp rule along the surface normal of the
 * signed distance (obstacles.c), with the same resting and friction rule,
 * and a sweep: a particle whose straight path in the sub-step, from its
 * start, reaches an obstacle's surface (found by conservative advancement
 * on the distance) while its end is clear is put back at the first touch and
 * reflected there; so no speed the sub-step allows passes through an
 * obstacle. Then the walls' clamp again: the box has the last word. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

/* The approach speeds below MSS__CONTACT_REST_KICKS times the sub-step's
 * own kick toward the contact rest (see above): the kick is |g| h, or the
 * velocity change its forces (springs, a drag) made toward the contact when
 * larger; a particle on a support that itself rests is kicked toward it
 * once per sub-step, and the support's own rest can add another kick. */
#define MSS__CONTACT_REST_KICKS 2.0
/* Conservative advancement of the sweep: at most this many steps, and a
 * touch is within this share of the particle's contact gap. */
#define MSS__SWEEP_STEPS 64
/* The first pass lists the pairs closer than this many times their reach
 * (the sum of their radii and two contact gaps); the later passes solve
 * only those (a pair the passes' pushes bring together from farther waits
 * for the next sub-step). MSS__LIST_ROWS pairs a particle fit the list (a
 * disc among equal ones touches at most 6, so 3 a particle); a sub-step
 * that finds more solves its later passes from the grid. */
#define MSS__LIST_MARGIN 1.1
#define MSS__LIST_ROWS 4
/* A lower particle moving into the upper one by no more than this share
 * of the upper one's normal speed is at rest for the shock pass (the hair
 * rounding leaves); faster, it is not held (holding it would push the upper
 * one on, which gives energy). */
#define MSS__SHOCK_ROUNDING 1e-12
/* A pass uses the grid's slots for the rows in use (the particles and the
 * drag anchor's row), for no fewer than this many: a world of up to this
 * capacity uses all its slots, as before; a larger one touches (memory
 * resident, the pass's clearing) what it uses, not its capacity. */
#define MSS__GRID_ROWS_MIN 32768
#define MSS__SWEEP_TOLERANCE 1e-9

bool mss__contacts_active(const mss_world* w) {
  return w->s.n_obstacles > 0 || (w->s.def.collisions && w->s.n_particles >= 2);
}

mss_result mss__contacts_prepare(mss_world* w) {
  int32_t slots = 64;
  int32_t *start, *order, *slot, *rank, *list;
  const size_t rows = (size_t)w->s.particle_rows;
  if (!w->contact_v) {
    w->contact_v = mss__malloc(2 * rows * sizeof(double));
    if (!w->contact_v) return mss__refuse(w, MSS_ERR_NO_MEMORY, "the contacts' velocities of %ld particles", (long)rows);
  }
  if (!w->ogrid.start && w->s.n_obstacles > 0 &&
      mss__obstacle_grid_alloc(&w->ogrid, w->s.def.obstacle_capacity) != MSS_OK) {
    return mss__refuse(w, MSS_ERR_NO_MEMORY, "the obstacle grid of %ld obstacles", (long)w->s.def.obstacle_capacity);
  }
  if (w->grid_slots > 0 || !(w->s.def.collisions)) return MSS_OK;
  while (slots < 2 * w->s.particle_rows && slots < (1 << 30)) slots *= 2;
  start = mss__malloc(((size_t)slots + 1) * sizeof(int32_t));
  order = mss__malloc(rows * sizeof(int32_t));
  slot = mss__malloc(rows * sizeof(int32_t));
  rank = mss__malloc(rows * sizeof(int32_t));
  list = mss__malloc(2 * MSS__LIST_ROWS * rows * sizeof(int32_t));
  if (!start || !order || !slot || !rank || !list) {
    mss__free(start);
    mss__free(order);
    mss__free(slot);
    mss__free(rank);
    mss__free(list);
    return mss__refuse(w, MSS_ERR_NO_MEMORY, "the contact grid of %ld particles", (long)w->s.particle_rows);
  }
  w->grid_start = start;
  w->grid_order = order;
  w->grid_slot = slot;
  w->grid_rank = rank;
  w->pair_list = list;
  w->pair_cap = (int32_t)(MSS__LIST_ROWS * rows < (size_t)INT32_MAX ? MSS__LIST_ROWS * rows : (size_t)INT32_MAX);
  w->grid_slots = slots;
  return MSS_OK;
}

void mss__contacts_free(mss_world* w) {
  mss__obstacle_grid_free(&w->ogrid);
  mss__free(w->grid_start);
  mss__free(w->grid_order);
  mss__free(w->grid_slot);
  mss__free(w->grid_rank);
  mss__free(w->pair_list);
  mss__free(w->contact_v);
  mss__free(w->log_pairs);
  mss__free(w->log_impulse);
  w->grid_start = w->grid_order = w->grid_slot = w->grid_rank = w->pair_list = NULL;
  w->pair_cap = w->pair_n = 0;
  w->grid_slots = 0;
  w->contact_v = NULL;
  w->log_pairs = NULL;
  w->log_impulse = NULL;
  w->log_cap = 0;
}

/* The grid's cell geometry for this pass: dense (nx > 0), cell (cx, cy)
 * in slot cy nx + cx, when the particles' bounding box has no more cells
 * than there are slots (the slots of a row of cells then lie side by side
 * in memory); else hashed into the slots. */
typedef struct mss__grid {
  double ox, oy, inv; /* origin (the lowest coordinates) and 1 / cell size */
  int32_t mask;
  int64_t nx, ny;     /* the dense grid's size in cells, or 0 */
} mss__grid;

/* The grid's slot of cell (cx, cy), or -1 for a cell outside a dense grid. */
static int32_t mss__cell_slot(const mss__grid* g, int64_t cx, int64_t cy) {
  uint64_t h;
  if (g->nx > 0) return cx < 0 || cy < 0 || cx >= g->nx || cy >= g->ny ? -1 : (int32_t)(cy * g->nx + cx);
  h = (uint64_t)cx * 0x9E3779B97F4A7C15ull ^ (uint64_t)cy * 0xC2B2AE3D27D4EB4Full;
  return (int32_t)((h ^ (h >> 29)) & (uint64_t)g->mask);
}

static int64_t mss__cell_of(double q, double o, double inv) {
  const double c = floor((q - o) * inv);
  /* a particle flung far away still gets a cell (its own, in effect) */
  return c < -4e18 ? (int64_t)-4e18 : c > 4e18 ? (int64_t)4e18 : (int64_t)c;
}

/* Counting sort of the particles by slot (the solve order, mss__solve_order,
 * made first). false: no pair can touch. */
static bool mss__grid_build(mss_world* w, const double* x, mss__grid* g) {
  const int32_t n = w->s.n_particles;
  const int32_t rows = n + 1 > MSS__GRID_ROWS_MIN ? n + 1 : MSS__GRID_ROWS_MIN;
  int32_t i, k, run, slots = 64;
  double rmax = 0.0, ox = INFINITY, oy = INFINITY, hx = -INFINITY, hy = -INFINITY, cells_x, cells_y;
  for (i = 0; i < n; i++) {
    rmax = mss__dmax(rmax, w->s.radius[i]);
    ox = mss__dmin(ox, x[2 * i]);
    oy = mss__dmin(oy, x[2 * i + 1]);
    hx = mss__dmax(hx, x[2 * i]);
    hy = mss__dmax(hy, x[2 * i + 1]);
  }
  if (!(rmax > 0.0)) return false;
  /* mss__contacts_prepare's rule for the rows in use */
  while (slots < 2 * rows && slots < w->grid_slots) slots *= 2;
  g->ox = ox;
  g->oy = oy;
  g->inv = 1.0 / (2.0 * rmax);
  g->mask = slots - 1;
  cells_x = floor((hx - ox) * g->inv) + 1.0;
  cells_y = floor((hy - oy) * g->inv) + 1.0;
  g->nx = g->ny = 0;
  if (cells_x * cells_y <= (double)slots) {
    g->nx = (int64_t)cells_x;
    g->ny = (int64_t)cells_y;
  }
  memset(w->grid_start, 0, ((size_t)slots + 1) * sizeof(int32_t));
  for (i = 0; i < n; i++) {
    const int32_t s = mss__cell_slot(g, mss__cell_of(x[2 * i], ox, g->inv), mss__cell_of(x[2 * i + 1], oy, g->inv));
    w->grid_slot[i] = s;
    w->grid_start[s + 1]++;
  }
  run = 0;
  for (k = 0; k <= slots; k++) {
    run += w->grid_start[k];
    w->grid_start[k] = run;
  }
  /* grid_start[s] now ends slot s - 1: place each particle's place in the
   * solve order at its slot's next place, in that order, moving the starts
   * back as they fill; each slot then lists its particles' places rising */
  for (k = slots; k > 0; k--) w->grid_start[k] = w->grid_start[k - 1];
  w->grid_start[0] = 0;
  for (k = 0; k < n; k++) w->grid_order[w->grid_start[w->grid_slot[w->grid_rank[k]] + 1]++] = k;
  return true;
}

/* The order the pairs are solved in (rank: the particles in order): by height against gravity, the lowest first, so one
 * pass carries a support's push up a whole stack; in buckets of a share
 * 1 / n of the heights' range, each in index order (no gravity: by index).
 * A counting sort, with grid_start as its counts and grid_slot as each
 * particle's bucket (the grid, built after, takes both over). */
static void mss__solve_order(mss_world* w, const double* x) {
  const int32_t n = w->s.n_particles;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1], g = sqrt(gx * gx + gy * gy);
  int32_t* rank = w->grid_rank;
  int32_t* bucket = w->grid_slot; /* free until the grid is built */
  int32_t* count = w->grid_start;
  double lo = INFINITY, hi = -INFINITY, scale;
  int32_t i, k, run;
  for (i = 0; i < n && g > 0.0; i++) {
    const double up = -(gx * x[2 * i] + gy * x[2 * i + 1]) / g;
    lo = mss__dmin(lo, up);
    hi = mss__dmax(hi, up);
  }
  if (!(hi > lo) || !(hi - lo < INFINITY)) {
    for (i = 0; i < n; i++) rank[i] = i;
    return;
  }
  scale = (double)n / (hi - lo);
  memset(count, 0, ((size_t)n + 1) * sizeof(int32_t));
  for (i = 0; i < n; i++) {
    const double up = -(gx * x[2 * i] + gy * x[2 * i + 1]) / g;
    const double b = floor((up - lo) * scale);
    bucket[i] = b >= (double)n ? n - 1 : b < 0.0 ? 0 : (int32_t)b;
    count[bucket[i] + 1]++;
  }
  run = 0;
  for (k = 0; k <= n; k++) {
    run += count[k];
    count[k] = run;
  }
  for (i = 0; i < n; i++) rank[count[bucket[i]]++] = i;
}

/* Coulomb friction on the relative tangent speed of a contact with normal
 * (nx, ny): the relative velocity (rx, ry) after the normal impulse loses
 * up to mu * dvn of its tangent part; returns the tangent change to apply
 * to the relative velocity as (tx, ty). */
static void mss__friction_change(double rx, double ry, double nx, double ny, double mu, double dvn, double* tx,
                                 double* ty) {
  const double rn = rx * nx + ry * ny;
  const double ux = rx - rn * nx, uy = ry - rn * ny;
  const double ut = sqrt(ux * ux + uy * uy), take = mu * dvn;
  *tx = *ty = 0.0;
  if (!(take > 0.0) || !(ut > 0.0)) return;
  if (ut <= take) {
    *tx = -ux;
    *ty = -uy;
  } else {
    *tx = -ux / ut * take;
    *ty = -uy / ut * take;
  }
}

/* The share of a sub-step's velocity change its integrator's position
 * update saw: a friction impulse dv at the contact moves the position by
 * that share times dv h too, as if the friction had acted within the
 * sub-step (without it a slide runs ahead by mu g_n h^2 per sub-step).
 * Semi-implicit and implicit Euler move x with the new velocity, Verlet and
 * RK4 with half the change (x gains h^2 a / 2), explicit Euler with the old. */
static double mss__position_share(const mss_world* w) {
  switch (w->s.def.integrator) {
    case MSS_SEMI_IMPLICIT:
    case MSS_IMPLICIT: return 1.0;
    case MSS_VERLET:
    case MSS_RK4: return 0.5;
    default: return 0.0;
  }
}

static void mss__log(mss_world* w, int32_t i, int32_t j, double impulse) {
  if (w->log_n < w->log_cap) {
    w->log_pairs[2 * w->log_n] = i;
    w->log_pairs[2 * w->log_n + 1] = j;
    w->log_impulse[w->log_n] = impulse;
    w->log_n++;
  }
  w->log_total++;
}

/* The pair may collide: not of one nonzero group, not joined by a spring. */
static bool mss__may_collide(const mss_world* w, int32_t i, int32_t j) {
  return (w->s.group[i] == 0 || w->s.group[i] != w->s.group[j]) && !mss__pairs_has(&w->pairs, i, j);
}

/* One pair that may collide (mss__may_collide), i before j in the solve order.
 * Returns its overlap before the push (0 when it touches without one), or
 * -1 when it is no contact. */
static double mss__pair(mss_world* w, double* x, double* v, int32_t i, int32_t j, double e, double rest, double h,
                        bool first, bool shock) {
  const double eps = w->s.def.contact_epsilon;
  const double R = w->s.radius[i] + w->s.radius[j], reach = R + 2.0 * eps;
  const double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
  const double d2 = dx * dx + dy * dy;
  const double wj = w->inv_mass[j];
  double wi = w->inv_mass[i], ws = wi + wj;
  double d, nx, ny, overlap, vn;
  if (!(d2 < reach * reach) || ws == 0.0) return -1.0;
  d = sqrt(d2);
  if (d > 0.0) {
    nx = dx / d;
    ny = dy / d;
  } else {
    nx = 1.0; /* one on top of the other: apart along x, the lower index to the left */
    ny = 0.0;
  }
  if (shock && wj > 0.0 &&
      v[2 * i] * nx + v[2 * i + 1] * ny <= MSS__SHOCK_ROUNDING * fabs(v[2 * j] * nx + v[2 * j + 1] * ny)) {
    /* the shock pass holds the lower one (i), unless it moves into the
     * upper (by more than rounding: a support at rest keeps a hair of
     * speed): the upper alone gives way, so a stack's weight reaches its
     * support in one pass, and an approach is only ever taken out */
    wi = 0.0;
    ws = wj;
  }
  overlap = R - d;
  if (d < R + eps) {
    /* apart to R + eps, as a wall keeps r + eps */
    const double push = R + eps - d;
    x[2 * i] -= nx * (push * (wi / ws));
    x[2 * i + 1] -= ny * (push * (wi / ws));
    x[2 * j] += nx * (push * (wj / ws));
    x[2 * j + 1] += ny * (push * (wj / ws));
  }
  vn = (v[2 * j] - v[2 * i]) * nx + (v[2 * j + 1] - v[2 * i + 1]) * ny;
  if (vn < 0.0) {
    /* what the sub-step's own forces gave the pair toward each other: an
     * approach no faster (than the larger of that and gravity's) rests */
    const double* vs = w->wall_vs;
    const double* vc = w->contact_v;
    const double kick = -((vc[2 * j] - vs[2 * j] - (vc[2 * i] - vs[2 * i])) * nx +
                          (vc[2 * j + 1] - vs[2 * j + 1] - (vc[2 * i + 1] - vs[2 * i + 1])) * ny);
    const double ee = first && -vn > mss__dmax(rest, (1.0 + 1e-9) * MSS__CONTACT_REST_KICKS * kick) ? e : 0.0;
    const double dvn = -(1.0 + ee) * vn; /* the change of the relative normal speed */
    double rx, ry, tx, ty;
    const double J = dvn / ws;
    v[2 * i] -= nx * (J * wi);
    v[2 * i + 1] -= ny * (J * wi);
    v[2 * j] += nx * (J * wj);
    v[2 * j + 1] += ny * (J * wj);
    rx = v[2 * j] - v[2 * i];
    ry = v[2 * j + 1] - v[2 * i + 1];
    mss__friction_change(rx, ry, nx, ny, w->s.def.friction, dvn, &tx, &ty);
    if (tx != 0.0 || ty != 0.0) {
      const double sh = mss__position_share(w) * h;
      v[2 * i] -= tx * (wi / ws);
      v[2 * i + 1] -= ty * (wi / ws);
      v[2 * j] += tx * (wj / ws);
      v[2 * j + 1] += ty * (wj / ws);
      x[2 * i] -= sh * (tx * (wi / ws));
      x[2 * i + 1] -= sh * (ty * (wi / ws));
      x[2 * j] += sh * (tx * (wj / ws));
      x[2 * j + 1] += sh * (ty * (wj / ws));
    }
    if (first) mss__log(w, i, j, J);
  } else if (first) {
    mss__log(w, i, j, 0.0);
  }
  return mss__dmax(overlap, 0.0);
}

/* One pass over every pair the grid finds; returns the pairs that touched,
 * and the largest overlap met into *worst. */
/* One pair of a pass: solved, and counted when it touched. */
static void mss__solve_pair(mss_world* w, double* x, double* v, int32_t i, int32_t j, double e, double rest, double h,
                            bool first, bool shock, int64_t* touched, double* worst) {
  const double o = mss__pair(w, x, v, i, j, e, rest, h, first, shock);
  if (o >= 0.0) {
    (*touched)++;
    *worst = mss__dmax(*worst, o);
  }
}

/* The pair (i, j), near enough (within MSS__LIST_MARGIN of touching) and
 * free to collide, goes on the list the later passes solve. */
static void mss__list_pair(mss_world* w, int32_t i, int32_t j) {
  if (w->pair_n >= w->pair_cap) {
    w->pair_overflow = true;
    return;
  }
  w->pair_list[2 * w->pair_n] = i;
  w->pair_list[2 * w->pair_n + 1] = j;
  w->pair_n++;
}

/* One pass: the grid's (the first, which also lists the pairs near enough
 * to touch in this sub-step) or the list's (the later ones; the grid's
 * again when the list ran out of room). Returns the pairs that touched, and
 * the largest overlap met into *worst. */
static int64_t mss__pairs_pass(mss_world* w, double* x, double* v, double e, double rest, double h, bool first,
                               bool shock, double* worst) {
  const int32_t n = w->s.n_particles;
  mss__grid g;
  int64_t touched = 0;
  int32_t r;
  *worst = 0.0;
  if (!first && !w->pair_overflow) {
    int32_t k;
    for (k = 0; k < w->pair_n; k++) {
      mss__solve_pair(w, x, v, w->pair_list[2 * k], w->pair_list[2 * k + 1], e, rest, h, first, shock, &touched,
                      worst);
    }
    return touched;
  }
  if (first) {
    w->pair_n = 0;
    w->pair_overflow = false;
  }
  if (!mss__grid_build(w, x, &g)) return 0;
  for (r = 0; r < n; r++) {
    const int32_t i = w->grid_rank[r];
    const int64_t cx = mss__cell_of(x[2 * i], g.ox, g.inv), cy = mss__cell_of(x[2 * i + 1], g.oy, g.inv);
    const double xi = x[2 * i], yi = x[2 * i + 1], ri = w->s.radius[i] + 2.0 * w->s.def.contact_epsilon;
    int32_t seen[9], nseen = 0, a, b, q;
    for (a = -1; a <= 1; a++) {
      for (b = -1; b <= 1; b++) {
        const int32_t s = mss__cell_slot(&g, cx + a, cy + b);
        int32_t k, dup = s < 0;
        for (q = 0; q < nseen; q++) dup |= seen[q] == s;
        if (dup) continue; /* two cells hashed to one slot: once */
        seen[nseen++] = s;
        /* the slot's particles after i in the solve order: its last ones */
        for (k = w->grid_start[s + 1] - 1; k >= w->grid_start[s] && w->grid_order[k] > r; k--) {
          const int32_t j = w->grid_rank[w->grid_order[k]];
          double dx, dy, near;
          /* most candidates are too far to list or to touch: out at once */
          dx = x[2 * j] - xi;
          dy = x[2 * j + 1] - yi;
          near = (ri + w->s.radius[j]) * MSS__LIST_MARGIN;
          if (!(dx * dx + dy * dy < near * near) || !mss__may_collide(w, i, j)) continue;
          if (first) mss__list_pair(w, i, j);
          mss__solve_pair(w, x, v, i, j, e, rest, h, first, shock, &touched, worst);
        }
      }
    }
  }
  return touched;
}

/* Obstacle k's distance in a pass, with the box's sine and cosine the
 * obstacle grid computed for the sub-step. */
static inline double mss__grid_distance(const mss_world* w, int32_t k, double px, double py, double* nx, double* ny) {
  return mss__obstacle_distance_sc(w, k, w->ogrid.sc + 2 * (size_t)k, px, py, nx, ny);
}

/* The first touch of the straight path from (sx, sy) to (ex, ey) with
 * obstacle k's surface grown by gap, as a share t of the path, or -1. */
static double mss__sweep(const mss_world* w, int32_t k, double sx, double sy, double ex, double ey, double gap) {
  const double dx = ex - sx, dy = ey - sy, len = sqrt(dx * dx + dy * dy);
  double t = 0.0, nx, ny;
  int it;
  if (!(len > 0.0)) return -1.0;
  for (it = 0; it < MSS__SWEEP_STEPS; it++) {
    const double d = mss__grid_distance(w, k, sx + t * dx, sy + t * dy, &nx, &ny) - gap;
    if (d <= MSS__SWEEP_TOLERANCE * gap) return t;
    t += d / len;
    if (t >= 1.0) return -1.0;
  }
  return -1.0;
}

/* The obstacles particle i may touch, marked in the obstacle grid: those
 * whose boxes meet the box q of its path (from xs, when the pass sweeps,
 * to x) grown by its reach and as much again; `hold` is where x may go,
 * pushed by the obstacles it meets, before q no longer covers it. */
static bool mss__obstacle_query(mss_world* w, int32_t i, const double* x, const double* xs, double reach, double* q,
                                double* hold, int32_t* w0, int32_t* w1) {
  const double px = x[2 * i], py = x[2 * i + 1];
  const double sx = xs ? xs[2 * i] : px, sy = xs ? xs[2 * i + 1] : py;
  hold[0] = mss__dmin(px, sx) - reach;
  hold[1] = mss__dmin(py, sy) - reach;
  hold[2] = mss__dmax(px, sx) + reach;
  hold[3] = mss__dmax(py, sy) + reach;
  q[0] = hold[0] - reach;
  q[1] = hold[1] - reach;
  q[2] = hold[2] + reach;
  q[3] = hold[3] + reach;
  *w0 = *w1 = 0;
  return mss__obstacle_grid_query(&w->ogrid, q, w0, w1);
}

/* The marked obstacle after k; when the pass has pushed x out of `hold`,
 * the query is made again from there (the marks of both kept until the
 * particle is done), so every obstacle the particle can meet is visited, in
 * rising order. */
static int32_t mss__obstacle_next(mss_world* w, int32_t i, const double* x, const double* xs, double reach, int32_t k,
                                  double* q, double* hold, int32_t* w0, int32_t* w1) {
  const double px = x[2 * i], py = x[2 * i + 1];
  if (px < hold[0] || px > hold[2] || py < hold[1] || py > hold[3]) {
    int32_t a, b;
    if (mss__obstacle_query(w, i, x, xs, reach, q, hold, &a, &b)) {
      *w0 = a < *w0 ? a : *w0;
      *w1 = b > *w1 ? b : *w1;
    }
  }
  return mss__obstacle_grid_next(&w->ogrid, k, *w1);
}

/* Every free particle against the obstacles near it. Returns the contacts. */
static int64_t mss__obstacles_pass(mss_world* w, double* x, double* v, const double* xs, double h, bool first,
                                   int64_t* swept) {
  const int32_t n = w->s.n_particles;
  const double e = w->s.def.restitution, eps = w->s.def.contact_epsilon, mu = w->s.def.friction;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1], room = 1.0 + 1e-9;
  const double share = mss__position_share(w) * h;
  int64_t hits = 0;
  int32_t i, k;
  for (i = 0; i < n; i++) {
    const double gap = w->s.radius[i] + eps, reach = gap + eps;
    double q[4], hold[4];
    int32_t w0, w1;
    if (w->s.nailed[i]) continue;
    if (!mss__obstacle_query(w, i, x, first ? xs : NULL, reach, q, hold, &w0, &w1)) continue;
    for (k = mss__obstacle_grid_next(&w->ogrid, -1, w1); k >= 0; k = mss__obstacle_next(w, i, x, first ? xs : NULL, reach, k, q, hold, &w0, &w1)) {
      double nx, ny, d = mss__grid_distance(w, k, x[2 * i], x[2 * i + 1], &nx, &ny), vn;
      bool by_sweep = false;
      if (!(d < reach) && first && xs) {
        /* the end is clear: did the path cross the obstacle? */
        double snx, sny;
        const double ds = mss__grid_distance(w, k, xs[2 * i], xs[2 * i + 1], &snx, &sny);
        const double ddx = x[2 * i] - xs[2 * i], ddy = x[2 * i + 1] - xs[2 * i + 1];
        if (ds >= gap && ds - gap <= sqrt(ddx * ddx + ddy * ddy) && ddx * snx + ddy * sny < 0.0) {
          const double t = mss__sweep(w, k, xs[2 * i], xs[2 * i + 1], x[2 * i], x[2 * i + 1], gap);
          if (t >= 0.0) {
            x[2 * i] = xs[2 * i] + t * ddx;
            x[2 * i + 1] = xs[2 * i + 1] + t * ddy;
            d = mss__grid_distance(w, k, x[2 * i], x[2 * i + 1], &nx, &ny);
            by_sweep = true;
          }
        }
      }
      if (!(d < reach) && !by_sweep) continue;
      if (d < gap) {
        x[2 * i] += nx * (gap - d);
        x[2 * i + 1] += ny * (gap - d);
      }
      hits++;
      *swept += by_sweep;
      vn = v[2 * i] * nx + v[2 * i + 1] * ny;
      if (vn < 0.0) {
        /* the speed toward the surface that gravity, or all the sub-step's
         * forces (the velocity change since its start), gave in h: an
         * approach no faster rests */
        const double gn = -(gx * nx + gy * ny);
        const double kick = -((w->contact_v[2 * i] - w->wall_vs[2 * i]) * nx +
                              (w->contact_v[2 * i + 1] - w->wall_vs[2 * i + 1]) * ny);
        const double rest = room * MSS__CONTACT_REST_KICKS * mss__dmax(mss__dmax(gn * h, kick), 0.0);
        const double ee = first && -vn > rest ? e : 0.0;
        const double dvn = -(1.0 + ee) * vn;
        double tx, ty;
        v[2 * i] += nx * dvn;
        v[2 * i + 1] += ny * dvn;
        mss__friction_change(v[2 * i], v[2 * i + 1], nx, ny, mu, dvn, &tx, &ty);
        v[2 * i] += tx;
        v[2 * i + 1] += ty;
        x[2 * i] += share * tx;
        x[2 * i + 1] += share * ty;
        if (first) mss__log(w, i, -1 - k, dvn * w->s.mass[i]);
      } else if (first) {
        mss__log(w, i, -1 - k, 0.0);
      }
    }
    mss__obstacle_grid_clear(&w->ogrid, w0, w1);
  }
  return hits;
}

bool mss__contacts_enforce(mss_world* w, double* x, double* v, const double* xs, double h) {
  const double g = sqrt(w->s.def.gravity[0] * w->s.def.gravity[0] + w->s.def.gravity[1] * w->s.def.gravity[1]);
  const double rest = (1.0 + 1e-9) * MSS__CONTACT_REST_KICKS * g * h;
  const bool pairs = w->s.def.collisions && w->s.n_particles >= 2 && w->grid_slots > 0;
  int32_t pass;
  int64_t hits = 0;
  double worst = 0.0; /* the largest overlap the last pass met */
  memset(&w->contacts, 0, sizeof w->contacts);
  /* the velocities the sub-step's forces and the walls left: with the
   * sub-step's start, its kick toward each contact */
  memcpy(w->contact_v, v, 2 * (size_t)w->s.n_particles * sizeof(double));
  w->log_n = 0;
  w->log_total = 0;
  const int32_t passes = w->s.def.contact_passes;
  if (pairs) mss__solve_order(w, x);
  for (pass = 0; pass < passes; pass++) {
    const bool first = pass == 0, shock = passes > 1 && pass == passes - 1 && g > 0.0;
    int64_t touched = 0, swept = 0, o = 0;
    /* the supports first in the shock pass: the walls and obstacles hold the
     * bottom of each stack before the pairs carry it up */
    if (shock) mss__walls_hold(w, x, v, h);
    if (first && w->s.n_obstacles > 0) mss__obstacle_grid_build(w, &w->ogrid);
    if (shock && w->s.n_obstacles > 0) o = mss__obstacles_pass(w, x, v, xs, h, first, &swept);
    if (pairs) {
      touched = mss__pairs_pass(w, x, v, w->s.def.restitution, rest, h, first, shock, &worst);
      if (first) w->contacts.particle_pairs = touched;
    }
    if (!shock && w->s.n_obstacles > 0) o = mss__obstacles_pass(w, x, v, xs, h, first, &swept);
    if (first) {
      w->contacts.obstacle_hits = o;
      w->contacts.swept = swept;
    }
    touched += o;
    hits += touched;
    if (!pairs || touched == 0) worst = 0.0;
    if (touched > 0) mss__walls_hold(w, x, v, h);
    if (touched == 0) break; /* nothing touches: later passes would change nothing */
  }
  w->contacts.max_overlap = worst;
  return hits > 0;
}

void mss__boundaries_enforce(mss_world* w, double* x, double* v, double h, double vscale) {
  mss__walls_enforce(w, x, v, h, vscale);
  if (mss__contacts_active(w)) mss__contacts_enforce(w, x, v, w->wall_xs, h);
}

double mss__contacts_max_dt(const mss_world* w) {
  double rmin = INFINITY, v2 = 0.0;
  int32_t i;
  if (!mss__contacts_active(w)) return INFINITY;
  for (i = 0; i < w->s.n_particles; i++) {
    const double vx = w->s.v[2 * i], vy = w->s.v[2 * i + 1];
    if (w->s.nailed[i] || !(w->s.radius[i] > 0.0)) continue;
    rmin = mss__dmin(rmin, w->s.radius[i]);
    v2 = mss__dmax(v2, vx * vx + vy * vy);
  }
  if (!(v2 > 0.0) || rmin == INFINITY) return INFINITY;
  return rmin / sqrt(v2);
}

mss_result mss_world_contact_info(const mss_world* w, mss_contact_info* out) {
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = w->contacts;
  return MSS_OK;
}

mss_result mss_world_set_contact_log(mss_world* w, int32_t capacity) {
  int32_t* pairs = NULL;
  double* impulse = NULL;
  if (!w) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (capacity < 0 || capacity > MSS_MAX_CAPACITY) {
    return mss__refuse(w, MSS_ERR_BAD_VALUE, "contact log capacity %ld: from 0 to %ld", (long)capacity,
                       (long)MSS_MAX_CAPACITY);
  }
  if (capacity > 0) {
    pairs = mss__malloc(2 * (size_t)capacity * sizeof(int32_t));
    impulse = mss__malloc((size_t)capacity * sizeof(double));
    if (!pairs || !impulse) {
      mss__free(pairs);
      mss__free(impulse);
      return mss__refuse(w, MSS_ERR_NO_MEMORY, "a contact log of %ld", (long)capacity);
    }
  }
  mss__free(w->log_pairs);
  mss__free(w->log_impulse);
  w->log_pairs = pairs;
  w->log_impulse = impulse;
  w->log_cap = capacity;
  w->log_n = 0;
  w->log_total = 0;
  return MSS_OK;
}

mss_result mss_world_contact_log(const mss_world* w, int32_t* out_n, int64_t* out_total, const int32_t** out_pairs,
                                 const double** out_impulses) {
  if (!w || !out_n || !out_pairs || !out_impulses) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out_n = w->log_n;
  if (out_total) *out_total = w->log_total;
  *out_pairs = w->log_pairs;
  *out_impulses = w->log_impulse;
  return MSS_OK;
}

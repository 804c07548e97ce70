/* Stable-step estimates. For every free particle i the Gershgorin bound on
 * the stiffness and damping rows gives
 *   omega_i^2 = (1 / m_i) sum_{springs at i} k (1 + free_j),
 *   gamma_i = (c_p + c_s sum_{springs at i} (1 + free_j)) / m_i
 * (gamma = 2 zeta omega for the model spring), and the integrator's stability
 * limit for that (omega, gamma) pair bounds the sub-step; the scene's limit is
 * the smallest over particles (docs/physics.md, "The stable-step estimate"):
 *   semi-implicit Euler: a < 2 (sqrt(1 + zeta^2) - zeta)  <=>  h < 4 / (sqrt(4 w^2 + g^2) + g)
 *   explicit Euler:      h <= g / w^2 (zeta <= 1),  h <= 4 / (g + sqrt(g^2 - 4 w^2)) (zeta >= 1)
 *   RK4:                 |lambda| h <= 2 sqrt 2 on the imaginary axis (2.78 on the real one)
 *   implicit Euler:      unconditionally stable. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "world_internal.h"

/* The limit of one (omega^2, gamma) pair for an integrator. */
static double mss__pair_limit(mss_integrator integrator, double w2, double g) {
  const double w = sqrt(w2);
  switch (integrator) {
    case MSS_SEMI_IMPLICIT:
    case MSS_VERLET:
      if (w2 == 0.0 && g == 0.0) return INFINITY;
      return 4.0 / (sqrt(4.0 * w2 + g * g) + g);
    case MSS_EULER:
      if (w2 == 0.0) return g > 0.0 ? 2.0 / g : INFINITY;
      if (g <= 2.0 * w) return g / w2;
      return 4.0 / (g + sqrt(g * g - 4.0 * w2));
    case MSS_RK4: {
      /* the largest eigenvalue modulus of the 2x2 model system */
      const double disc = g * g - 4.0 * w2;
      const double lam = disc <= 0.0 ? w : 0.5 * (g + sqrt(disc));
      if (lam == 0.0) return INFINITY;
      return (disc <= 0.0 ? 2.0 * sqrt(2.0) : 2.78) / lam;
    }
    case MSS_IMPLICIT:
    default:
      return INFINITY;
  }
}

/* Gershgorin rows of the stiffness and damping matrices (divided by the
 * mass later): a spring (a, b) puts its block norm on a's diagonal, and once
 * more off the diagonal when b is free (a nailed b is no unknown), so
 * sk[a] = sum norm (1 + free_b) and sc[a] = sum (1 + free_b), the damping
 * row per unit c_s. A spring's stiffness block k [u u^T + t (I - u u^T)],
 * t = 1 - l / L, has norm k max(1, |t|): a spring compressed below half its
 * rest length is stiffer sideways than along itself, which is what makes a
 * folding chain blow up below the plain k bound. L is floored at l / 100. */
static void mss__row_sums(const mss_world* w, double* sk, double* sc) {
  const mss_scene* s = &w->s;
  int32_t j;
  memset(sk, 0, (size_t)w->s.n_particles * sizeof(double));
  memset(sc, 0, (size_t)w->s.n_particles * sizeof(double));
  for (j = 0; j < w->s.n_springs; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    const double len = mss__distance(s, a, b), rest = w->s.rest[j];
    const double t = rest > 0.0 ? 1.0 - rest / (len > 0.01 * rest ? len : 0.01 * rest) : 1.0;
    const double norm = w->s.k[j] * (fabs(t) > 1.0 ? fabs(t) : 1.0);
    const double wa = w->s.nailed[b] ? 1.0 : 2.0, wb = w->s.nailed[a] ? 1.0 : 2.0;
    sk[a] += norm * wa;
    sk[b] += norm * wb;
    sc[a] += wa;
    sc[b] += wb;
  }
}

/* The rows need 2 n doubles of working memory: a caller that may write the
 * world passes its force scratch, a reader gets its own (so readers on
 * several threads never share it). */
static double* mss__rows_memory(const mss_world* w) {
  return malloc(2 * (size_t)(w->s.n_particles > 0 ? w->s.n_particles : 1) * sizeof(double));
}

static double mss__omega_max(const mss_world* w, double* rows) {
  const double* sk = rows;
  double best = 0.0;
  int32_t i;
  mss__row_sums(w, rows, rows + w->s.n_particles);
  for (i = 0; i < w->s.n_particles; i++) {
    if (w->s.nailed[i]) continue;
    if (!(w->s.mass[i] > 0.0) || !mss__finite(w->s.mass[i])) return INFINITY;
    if (sk[i] / w->s.mass[i] > best) best = sk[i] / w->s.mass[i];
  }
  return sqrt(best);
}

double mss__max_stable_dt(const mss_world* w, double* rows) {
  const double* sk = rows;
  const double* sc = rows + w->s.n_particles;
  double best = INFINITY;
  int32_t i;
  if (w->s.def.integrator == MSS_IMPLICIT) return INFINITY;
  mss__row_sums(w, rows, rows + w->s.n_particles);
  for (i = 0; i < w->s.n_particles; i++) {
    double w2, g, lim;
    if (w->s.nailed[i]) continue;
    if (!(w->s.mass[i] > 0.0) || !mss__finite(w->s.mass[i])) return 0.0; /* a bad mass written through the array */
    w2 = sk[i] / w->s.mass[i];
    g = (w->s.def.point_damping + w->s.def.spring_damping * sc[i]) / w->s.mass[i];
    lim = mss__pair_limit(w->s.def.integrator, w2, g);
    if (lim < best) best = lim;
  }
  return best;
}

double mss_world_omega_max(const mss_world* w) {
  double* rows;
  double r;
  if (!w) return 0.0;
  rows = mss__rows_memory(w);
  if (!rows) return INFINITY; /* no bound known */
  r = mss__omega_max(w, rows);
  free(rows);
  return r;
}

double mss_world_max_stable_dt(const mss_world* w) {
  double* rows;
  double r;
  if (!w) return 0.0;
  if (w->s.def.integrator == MSS_IMPLICIT) return INFINITY;
  rows = mss__rows_memory(w);
  if (!rows) return 0.0; /* no step is known to be stable */
  r = mss__max_stable_dt(w, rows);
  free(rows);
  return r;
}

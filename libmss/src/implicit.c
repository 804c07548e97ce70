/* SPDX-License-Identifier: MIT */
/* Implicit (backward) Euler, after Baraff and Witkin (1998): one Newton step
 *   (M - h C - h^2 K) dv = h (f0 + h K v0),   v1 = v0 + dv,   x1 = x0 + h v1,
 * with K = df/dx and C = df/dv from the springs (and -c_p I from point
 * damping), solved matrix-free by Jacobi-preconditioned conjugate gradients
 * over the free particles only (a nailed particle's dv is 0).
 *
 * Per spring, with u the unit vector from a to b, L its length and l its rest
 * length, df_a/dx_b = k [u u^T + (1 - l / L) (I - u u^T)]. The transverse term
 * is negative for a compressed spring, which would make the system
 * indefinite; it is clamped at 0 (as in Choi and Ko 2002) so the matrix stays
 * symmetric positive definite and CG converges. So each spring contributes the
 * 2x2 block B = beta I + (alpha - beta) u u^T, with alpha = h c_s + h^2 k and
 * beta = h^2 k max(0, 1 - l / L). */
#include <math.h>
#include <string.h>
#include "world_internal.h"

#define MSS_CG_MIN_CAP 400     /* iterations a solve may take at least; twice the unknowns if more */
#define MSS_CG_TOLERANCE 1e-12 /* relative to the right-hand side, squared norm */

typedef struct mss__cg {
  double *r, *z, *p, *q, *dv, *b, *diag;
  double *ux, *uy, *alpha, *beta; /* per spring, in the force scratch's place */
} mss__cg;

/* y = A p for the free particles (nailed rows stay 0). */
static void mss__cg_matvec(const mss_world* w, const mss__cg* c, double h, const double* p, double* y) {
  const int32_t n = w->s.n_particles;
  const double cp = h * w->s.def.point_damping;
  int32_t i, j;
  for (i = 0; i < n; i++) {
    const double d = w->s.nailed[i] ? 0.0 : w->s.mass[i] + cp;
    y[2 * i] = d * p[2 * i];
    y[2 * i + 1] = d * p[2 * i + 1];
  }
  for (j = 0; j < w->s.n_springs; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    const double dx = p[2 * a] - p[2 * b], dy = p[2 * a + 1] - p[2 * b + 1];
    const double ud = (c->alpha[j] - c->beta[j]) * (c->ux[j] * dx + c->uy[j] * dy);
    const double yx = c->beta[j] * dx + ud * c->ux[j];
    const double yy = c->beta[j] * dy + ud * c->uy[j];
    y[2 * a] += yx;
    y[2 * a + 1] += yy;
    y[2 * b] -= yx;
    y[2 * b + 1] -= yy;
  }
  for (i = 0; i < n; i++) {
    if (w->s.nailed[i]) y[2 * i] = y[2 * i + 1] = 0.0;
  }
}

static double mss__dot(const double* a, const double* b, size_t count) {
  double s = 0.0;
  size_t i;
  for (i = 0; i < count; i++) s += a[i] * b[i];
  return s;
}

void mss__implicit_substep(mss_world* w, double h) {
  const int32_t n = w->s.n_particles, m = w->s.n_springs;
  const size_t count = 2 * (size_t)n;
  const size_t stride = 2 * (size_t)w->s.particle_rows;
  const double cs = w->s.def.spring_damping;
  double* x = w->s.x;
  double* v = w->s.v;
  mss__cg c;
  double rz, bb;
  int32_t i, j, it;

  c.r = w->scratch;
  c.z = c.r + stride;
  c.p = c.z + stride;
  c.q = c.p + stride;
  c.dv = c.q + stride;
  c.b = c.dv + stride;
  c.diag = c.b + stride;
  /* per-spring data: four arrays of scap doubles after the seven vectors */
  c.ux = c.diag + stride;
  c.uy = c.ux + w->s.spring_rows;
  c.alpha = c.uy + w->s.spring_rows;
  c.beta = c.alpha + w->s.spring_rows;

  /* f0 = f(x0, v0) */
  mss__forces(w, x, v, w->f);

  /* spring blocks, b = h (f0 + h K v0), and the Jacobi diagonal */
  for (i = 0; i < n; i++) {
    const double d = w->s.mass[i] + h * w->s.def.point_damping;
    c.diag[2 * i] = d;
    c.diag[2 * i + 1] = d;
    c.b[2 * i] = h * w->f[2 * i];
    c.b[2 * i + 1] = h * w->f[2 * i + 1];
  }
  for (j = 0; j < m; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    const double dx = x[2 * b] - x[2 * a], dy = x[2 * b + 1] - x[2 * a + 1];
    const double len = sqrt(dx * dx + dy * dy);
    const double inv = len > 0.0 ? 1.0 / len : 0.0;
    const double k = w->s.k[j];
    const double trans = len > 0.0 && len > w->s.rest[j] ? 1.0 - w->s.rest[j] * inv : 0.0;
    double ux = dx * inv, uy = dy * inv, kvx, kvy, dvx, dvy, ud;
    if (len == 0.0) {
      /* coincident ends: no direction, the block is isotropic (beta = alpha) */
      ux = 1.0;
      uy = 0.0;
    }
    c.ux[j] = ux;
    c.uy[j] = uy;
    c.alpha[j] = h * cs + h * h * k;
    c.beta[j] = len == 0.0 ? c.alpha[j] : h * h * k * trans;
    /* h K v0 on a: h k [u u^T + trans (I - u u^T)] (v_b - v_a) = B (v_b - v_a) / h
     * without the damping part of alpha */
    dvx = v[2 * b] - v[2 * a];
    dvy = v[2 * b + 1] - v[2 * a + 1];
    ud = (h * h * k - c.beta[j]) * (ux * dvx + uy * dvy);
    kvx = (len == 0.0 ? h * h * k * dvx : c.beta[j] * dvx + ud * ux);
    kvy = (len == 0.0 ? h * h * k * dvy : c.beta[j] * dvy + ud * uy);
    c.b[2 * a] += kvx;
    c.b[2 * a + 1] += kvy;
    c.b[2 * b] -= kvx;
    c.b[2 * b + 1] -= kvy;
    /* diagonal of B = beta + (alpha - beta) u_i^2, added to both ends */
    c.diag[2 * a] += c.beta[j] + (c.alpha[j] - c.beta[j]) * ux * ux;
    c.diag[2 * a + 1] += c.beta[j] + (c.alpha[j] - c.beta[j]) * uy * uy;
    c.diag[2 * b] += c.beta[j] + (c.alpha[j] - c.beta[j]) * ux * ux;
    c.diag[2 * b + 1] += c.beta[j] + (c.alpha[j] - c.beta[j]) * uy * uy;
  }
  for (i = 0; i < n; i++) {
    if (w->s.nailed[i]) c.b[2 * i] = c.b[2 * i + 1] = 0.0;
  }

  /* preconditioned CG from dv = 0 */
  memset(c.dv, 0, count * sizeof(double));
  memcpy(c.r, c.b, count * sizeof(double));
  for (i = 0; i < (int32_t)count; i++) c.z[i] = c.r[i] / c.diag[i];
  memcpy(c.p, c.z, count * sizeof(double));
  rz = mss__dot(c.r, c.z, count);
  bb = mss__dot(c.b, c.b, count);
  {
    /* in exact arithmetic CG ends within as many iterations as unknowns */
    const int32_t cap = 2 * (int32_t)count > MSS_CG_MIN_CAP ? 2 * (int32_t)count : MSS_CG_MIN_CAP;
    double rr = mss__dot(c.r, c.r, count);
    bool converged = !(bb > 0.0) || rr <= MSS_CG_TOLERANCE * bb;
    for (it = 0; it < cap && !converged; it++) {
      double pq, alpha, rz_new, beta;
      size_t q;
      mss__cg_matvec(w, &c, h, c.p, c.q);
      pq = mss__dot(c.p, c.q, count);
      if (!(pq > 0.0)) break; /* not positive definite any more: reported below */
      alpha = rz / pq;
      for (q = 0; q < count; q++) {
        c.dv[q] += alpha * c.p[q];
        c.r[q] -= alpha * c.q[q];
        c.z[q] = c.r[q] / c.diag[q];
      }
      rz_new = mss__dot(c.r, c.z, count);
      beta = rz_new / rz;
      rz = rz_new;
      for (q = 0; q < count; q++) c.p[q] = c.z[q] + beta * c.p[q];
      rr = mss__dot(c.r, c.r, count);
      converged = rr <= MSS_CG_TOLERANCE * bb;
    }
    /* the worst solve of the step (mss_world_step resets this) */
    if (it > w->solver.iterations) w->solver.iterations = it;
    w->solver.max_iterations = cap;
    {
      const double rel = bb > 0.0 ? sqrt(rr / bb) : 0.0;
      if (rel > w->solver.residual) w->solver.residual = rel;
    }
    if (!converged) w->solver.converged = false;
  }

  for (i = 0; i < (int32_t)count; i++) {
    v[i] += c.dv[i];
    x[i] += h * v[i];
  }
  mss__walls_enforce(w, x, v, h, 1.0);
}

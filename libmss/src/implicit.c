/* SPDX-License-Identifier: MIT */
/* Implicit (backward) Euler as the minimisation of its incremental
 * potential (docs/physics.md 2.4). With x_s, v_s the sub-step's start and
 * x^ = x_s + h v_s, the sub-step's end x minimises (scaled by h^2)
 *   Phi(x) = 1/2 |x - x^|_M^2 + h^2 (U_springs(x) - sum m g . x)
 *          + h c_p / 2 |x - x_s|^2 + h c_s / 2 sum_springs ((dx_b - dx_a) . u_s)^2,
 * dx = x - x_s, u_s a spring's direction at the start, and v = (x - x_s) / h.
 * Its stationary point is backward Euler's equations, M (v - v_s) = h F(x, v)
 * (the spring damping along the start's direction). Newton's method finds
 * it: each iteration solves H d = -grad Phi by conjugate gradients (matrix
 * free, block-Jacobi preconditioned, over the free particles), with H
 * definite by construction (a compressed spring's transverse stiffness
 * k (1 - l / L) < 0 is taken as 0, as in Choi and Ko 2002), so d descends,
 * and a backtracking line search takes the largest of 1, 1/2, 1/4, ...
 * that lowers Phi (Armijo). Phi never rises from the start, which is why a
 * step cannot gain energy: Phi(x_s) is the mechanical energy before the
 * step (times h^2, less a constant) and Phi(x) is at least the potential
 * energy after it.
 *
 * Per spring, with u the unit vector from a to b, L its length and l its rest
 * length, the Hessian block is B = h^2 k [u u^T + max(0, 1 - l / L) (I - u u^T)]
 * + h c_s u_s u_s^T, added on both ends' diagonal and subtracted off it. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

#define MSS__CG_MIN_CAP 400          /* iterations a solve may take at least; twice the unknowns if more */
#define MSS__NEWTON_CAP 500          /* Newton iterations a sub-step may take (114 at K = 1e8 on a shaken cloth) */
#define MSS__NEWTON_TOLERANCE 1e-9   /* |grad Phi| relative to its value at the start */
#define MSS__LINE_SEARCH_HALVINGS 40 /* a step of 2^-40 that still does not lower Phi: the minimum to rounding */

typedef struct mss__ie {
  double h;
  bool clamp; /* the Hessian with every compressed spring's transverse term taken as 0 (definite) */
  double *xs, *xt, *g, *r, *z, *p, *q, *d, *diag, *offd; /* 2 n each; diag and offd: the blocks' inverse */
  double *ux, *uy, *u0x, *u0y, *alpha, *beta;            /* per spring */
} mss__ie;

static double mss__dot(const double* a, const double* b, size_t count) {
  double s = 0.0;
  size_t i;
  for (i = 0; i < count; i++) s += a[i] * b[i];
  return s;
}

/* A spring's direction and length at x (u = 0 for coincident ends). */
static double mss__ie_direction(const mss_world* w, const double* x, int32_t j, double* ux, double* uy) {
  const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
  const double dx = x[2 * b] - x[2 * a], dy = x[2 * b + 1] - x[2 * a + 1];
  const double len = sqrt(dx * dx + dy * dy);
  const double inv = len > 0.0 ? 1.0 / len : 0.0;
  *ux = dx * inv;
  *uy = dy * inv;
  return len;
}

/* Phi at x (the free particles move; a nailed one is at its start). */
static double mss__ie_phi(const mss_world* w, const mss__ie* c, const double* x, double* size) {
  const double h = c->h, cp = w->s.def.point_damping, cs = w->s.def.spring_damping;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  const double* v = w->s.v;
  double inertia = 0.0, potential = 0.0, damping = 0.0, gravity_size = 0.0;
  int32_t i, j;
  for (i = 0; i < w->s.n_particles; i++) {
    const double m = w->s.mass[i];
    const double ex = x[2 * i] - (c->xs[2 * i] + h * v[2 * i]), ey = x[2 * i + 1] - (c->xs[2 * i + 1] + h * v[2 * i + 1]);
    const double sx = x[2 * i] - c->xs[2 * i], sy = x[2 * i + 1] - c->xs[2 * i + 1];
    if (w->s.nailed[i]) continue;
    inertia += m * (ex * ex + ey * ey);
    potential -= m * (gx * x[2 * i] + gy * x[2 * i + 1]);
    gravity_size += m * (fabs(gx * x[2 * i]) + fabs(gy * x[2 * i + 1]));
    damping += cp * (sx * sx + sy * sy);
  }
  for (j = 0; j < w->s.n_springs; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    double ux, uy;
    const double stretch = mss__ie_direction(w, x, j, &ux, &uy) - w->s.rest[j];
    const double s = (x[2 * b] - c->xs[2 * b] - x[2 * a] + c->xs[2 * a]) * c->u0x[j] +
                     (x[2 * b + 1] - c->xs[2 * b + 1] - x[2 * a + 1] + c->xs[2 * a + 1]) * c->u0y[j];
    potential += 0.5 * w->s.k[j] * stretch * stretch;
    damping += cs * s * s;
  }
  /* every term is >= 0 but gravity's: the sum of their sizes bounds Phi's rounding */
  if (size) *size = 0.5 * inertia + h * h * (fabs(potential) + 2.0 * gravity_size) + 0.5 * h * damping;
  return 0.5 * inertia + h * h * potential + 0.5 * h * damping;
}

/* grad Phi at x into c->g, the Hessian's spring data at x, and the
 * preconditioner (each free particle's 2x2 diagonal block, inverted);
 * returns |grad Phi|^2 over the free particles. */
static double mss__ie_linearise(const mss_world* w, mss__ie* c, const double* x) {
  const int32_t n = w->s.n_particles;
  const double h = c->h, cp = w->s.def.point_damping, cs = w->s.def.spring_damping;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  const double* v = w->s.v;
  double* dg = c->diag; /* the blocks (a, c) before inversion, then their inverse */
  double* off = c->offd;
  int32_t i, j;
  for (i = 0; i < n; i++) {
    const double m = w->s.mass[i], d = m + h * cp;
    c->g[2 * i] = m * (x[2 * i] - c->xs[2 * i] - h * v[2 * i]) - h * h * m * gx + h * cp * (x[2 * i] - c->xs[2 * i]);
    c->g[2 * i + 1] = m * (x[2 * i + 1] - c->xs[2 * i + 1] - h * v[2 * i + 1]) - h * h * m * gy +
                      h * cp * (x[2 * i + 1] - c->xs[2 * i + 1]);
    dg[2 * i] = dg[2 * i + 1] = d;
    off[i] = 0.0;
  }
  for (j = 0; j < w->s.n_springs; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    double ux, uy;
    const double len = mss__ie_direction(w, x, j, &ux, &uy), k = w->s.k[j];
    const double trans = len > 0.0 ? 1.0 - w->s.rest[j] / len : 0.0; /* < 0 compressed */
    const double trans_plus = trans > 0.0 ? trans : 0.0;
    const double s = (x[2 * b] - c->xs[2 * b] - x[2 * a] + c->xs[2 * a]) * c->u0x[j] +
                     (x[2 * b + 1] - c->xs[2 * b + 1] - x[2 * a + 1] + c->xs[2 * a + 1]) * c->u0y[j];
    const double fs = h * h * k * (len - w->s.rest[j]), fd = h * cs * s;
    const double gxj = fs * ux + fd * c->u0x[j], gyj = fs * uy + fd * c->u0y[j];
    double bxx, bxy, byy;
    c->g[2 * a] -= gxj;
    c->g[2 * a + 1] -= gyj;
    c->g[2 * b] += gxj;
    c->g[2 * b + 1] += gyj;
    c->ux[j] = ux;
    c->uy[j] = uy;
    c->alpha[j] = h * h * k;
    c->beta[j] = len > 0.0 ? h * h * k * trans : h * h * k; /* coincident ends: isotropic */
    {
      /* the preconditioner from the definite blocks */
      const double bp = len > 0.0 ? h * h * k * trans_plus : h * h * k;
      bxx = bp + (c->alpha[j] - bp) * ux * ux + h * cs * c->u0x[j] * c->u0x[j];
      bxy = (c->alpha[j] - bp) * ux * uy + h * cs * c->u0x[j] * c->u0y[j];
      byy = bp + (c->alpha[j] - bp) * uy * uy + h * cs * c->u0y[j] * c->u0y[j];
    }
    dg[2 * a] += bxx, off[a] += bxy, dg[2 * a + 1] += byy;
    dg[2 * b] += bxx, off[b] += bxy, dg[2 * b + 1] += byy;
  }
  for (i = 0; i < n; i++) {
    const double p = dg[2 * i], q = off[i], r = dg[2 * i + 1], det = p * r - q * q;
    if (w->s.nailed[i]) {
      c->g[2 * i] = c->g[2 * i + 1] = 0.0;
      dg[2 * i] = dg[2 * i + 1] = off[i] = 0.0;
      continue;
    }
    /* a definite block (mass > 0 on its diagonal): its inverse */
    dg[2 * i] = r / det;
    dg[2 * i + 1] = p / det;
    off[i] = -q / det;
  }
  return mss__dot(c->g, c->g, 2 * (size_t)n);
}

/* y = H p over the free particles (nailed rows 0). */
static void mss__ie_matvec(const mss_world* w, const mss__ie* c, const double* p, double* y) {
  const double h = c->h, cp = w->s.def.point_damping, cs = w->s.def.spring_damping;
  int32_t i, j;
  for (i = 0; i < w->s.n_particles; i++) {
    const double d = w->s.nailed[i] ? 0.0 : w->s.mass[i] + h * cp;
    y[2 * i] = d * p[2 * i];
    y[2 * i + 1] = d * p[2 * i + 1];
  }
  for (j = 0; j < w->s.n_springs; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    const double dx = p[2 * a] - p[2 * b], dy = p[2 * a + 1] - p[2 * b + 1];
    const double beta = c->clamp && c->beta[j] < 0.0 ? 0.0 : c->beta[j];
    const double ud = (c->alpha[j] - beta) * (c->ux[j] * dx + c->uy[j] * dy);
    const double dd = h * cs * (c->u0x[j] * dx + c->u0y[j] * dy);
    const double yx = beta * dx + ud * c->ux[j] + dd * c->u0x[j];
    const double yy = beta * dy + ud * c->uy[j] + dd * c->u0y[j];
    y[2 * a] += yx;
    y[2 * a + 1] += yy;
    y[2 * b] -= yx;
    y[2 * b + 1] -= yy;
  }
  for (i = 0; i < w->s.n_particles; i++) {
    if (w->s.nailed[i]) y[2 * i] = y[2 * i + 1] = 0.0;
  }
}

/* z = P^-1 r, the blocks' inverses. */
static void mss__ie_precondition(const mss_world* w, const mss__ie* c, const double* r, double* z) {
  int32_t i;
  for (i = 0; i < w->s.n_particles; i++) {
    z[2 * i] = c->diag[2 * i] * r[2 * i] + c->offd[i] * r[2 * i + 1];
    z[2 * i + 1] = c->offd[i] * r[2 * i] + c->diag[2 * i + 1] * r[2 * i + 1];
  }
}

/* d with H d = -g to |r| <= eta |g| by preconditioned CG from d = 0, within
 * cap iterations; returns the iterations, *ok false when the cap was hit.
 * *curved false when H is not definite along a direction CG took (then d
 * is what CG had, a descent direction still, and the caller solves again
 * with the definite Hessian). */
static int32_t mss__ie_solve(const mss_world* w, mss__ie* c, double gg, double eta, int32_t cap, bool* ok,
                             bool* curved) {
  const size_t count = 2 * (size_t)w->s.n_particles;
  double rz, rr = gg;
  size_t q;
  int32_t it;
  for (q = 0; q < count; q++) {
    c->d[q] = 0.0;
    c->r[q] = -c->g[q];
  }
  mss__ie_precondition(w, c, c->r, c->z);
  memcpy(c->p, c->z, count * sizeof(double));
  rz = mss__dot(c->r, c->z, count);
  *ok = true;
  *curved = true;
  for (it = 0; it < cap && rr > eta * eta * gg; it++) {
    double pq, step, rz_new, beta;
    mss__ie_matvec(w, c, c->p, c->q);
    pq = mss__dot(c->p, c->q, count);
    if (!(pq > 0.0)) {
      *curved = false;
      break;
    }
    step = rz / pq;
    for (q = 0; q < count; q++) {
      c->d[q] += step * c->p[q];
      c->r[q] -= step * c->q[q];
    }
    mss__ie_precondition(w, c, c->r, c->z);
    rz_new = mss__dot(c->r, c->z, count);
    beta = rz_new / rz;
    rz = rz_new;
    for (q = 0; q < count; q++) c->p[q] = c->z[q] + beta * c->p[q];
    rr = mss__dot(c->r, c->r, count);
  }
  if (rr > eta * eta * gg && it == cap) *ok = false;
  return it;
}

/* Backtracking from x along d: x becomes the first x + 2^-k d that lowers
 * Phi below *phi, by at least 1e-4 of the slope g . d times the step
 * (Armijo's test); false, x unchanged, when none does within
 * MSS__LINE_SEARCH_HALVINGS. */
static bool mss__ie_line_search(const mss_world* w, mss__ie* c, double* x, double* phi) {
  const size_t count = 2 * (size_t)w->s.n_particles;
  const double slope = mss__dot(c->g, c->d, count);
  double t = 1.0;
  int k;
  size_t q;
  if (!(slope < 0.0)) return false;
  for (k = 0; k < MSS__LINE_SEARCH_HALVINGS; k++, t *= 0.5) {
    double trial;
    for (q = 0; q < count; q++) c->xt[q] = x[q] + t * c->d[q];
    trial = mss__ie_phi(w, c, c->xt, NULL);
    if (trial < *phi && trial <= *phi + 1e-4 * t * slope) {
      memcpy(x, c->xt, count * sizeof(double));
      *phi = trial;
      return true;
    }
  }
  return false;
}

static void mss__ie_bind(mss_world* w, mss__ie* c, double h) {
  const size_t stride = 2 * (size_t)w->s.particle_rows, srows = (size_t)w->s.spring_rows;
  double* s = w->scratch;
  int32_t j;
  c->h = h;
  c->xs = s, c->xt = s + stride, c->g = s + 2 * stride, c->r = s + 3 * stride, c->z = s + 4 * stride;
  c->p = s + 5 * stride, c->q = s + 6 * stride, c->d = s + 7 * stride, c->diag = s + 8 * stride;
  c->offd = s + 9 * stride;
  s += MSS__SCRATCH_VECTORS * stride;
  c->ux = s, c->uy = s + srows, c->u0x = s + 2 * srows, c->u0y = s + 3 * srows, c->alpha = s + 4 * srows;
  c->beta = s + 5 * srows;
  memcpy(c->xs, w->s.x, 2 * (size_t)w->s.n_particles * sizeof(double));
  for (j = 0; j < w->s.n_springs; j++) mss__ie_direction(w, c->xs, j, &c->u0x[j], &c->u0y[j]);
}

/* Newton's iterations on Phi from the better of x_s and x^ (the warm start),
 * x in place; reports them in w->solver. They end converged when
 * |grad Phi| falls below MSS__NEWTON_TOLERANCE of its start, or when the
 * decrease a Newton step predicts, -g . d / 2, is below Phi's rounding
 * (MSS__PHI_ROUNDING of the size of its terms): nothing is left to gain. */
#define MSS__PHI_ROUNDING 1e-14
static void mss__ie_newton(mss_world* w, mss__ie* c, double* x) {
  const size_t count = 2 * (size_t)w->s.n_particles;
  int32_t free = 0, i, newton = 0, cg = 0, cap;
  double phi, phi_hat, size, gg, gg0, decrease;
  bool converged = false;
  for (i = 0; i < w->s.n_particles; i++) free += !w->s.nailed[i];
  cap = 4 * free > MSS__CG_MIN_CAP ? 4 * free : MSS__CG_MIN_CAP; /* twice the unknowns */
  phi = mss__ie_phi(w, c, c->xs, &size);
  gg0 = mss__ie_linearise(w, c, c->xs);
  for (i = 0; i < (int32_t)count; i++) c->xt[i] = w->s.nailed[i >> 1] ? c->xs[i] : c->xs[i] + c->h * w->s.v[i];
  phi_hat = mss__ie_phi(w, c, c->xt, NULL);
  memcpy(x, phi_hat < phi ? c->xt : c->xs, count * sizeof(double));
  gg = gg0;
  if (phi_hat < phi) {
    phi = phi_hat;
    gg = mss__ie_linearise(w, c, x);
  }
  while (newton < MSS__NEWTON_CAP) {
    bool ok;
    if (!(gg > MSS__NEWTON_TOLERANCE * MSS__NEWTON_TOLERANCE * gg0)) {
      converged = true;
      break;
    }
    /* inexact Newton: the solve's accuracy follows the gradient's fall; on
     * the full Hessian (quadratic convergence where it is definite, as the
     * inertia term makes it for most compressed springs), else again on
     * the definite one */
    const double eta = mss__dmin(0.1, sqrt(sqrt(gg / gg0)));
    bool curved;
    c->clamp = false;
    cg += mss__ie_solve(w, c, gg, eta, cap, &ok, &curved);
    if (!curved) {
      c->clamp = true;
      cg += mss__ie_solve(w, c, gg, eta, cap, &ok, &curved);
    }
    newton++;
    decrease = -0.5 * mss__dot(c->g, c->d, count);
    if (ok && decrease <= MSS__PHI_ROUNDING * size) {
      converged = true;
      break;
    }
    /* a solve cut at its cap still descends (CG's iterates do): it is searched along too */
    if (!mss__ie_line_search(w, c, x, &phi)) {
      /* no step lowers Phi: at its floor when what is left is within 1e4 times rounding */
      converged = ok && decrease <= 1e4 * MSS__PHI_ROUNDING * size;
      break;
    }
    gg = mss__ie_linearise(w, c, x);
  }
  if (cg > w->solver.iterations) w->solver.iterations = cg;
  if (newton > w->solver.newton_iterations) w->solver.newton_iterations = newton;
  w->solver.max_iterations = cap;
  w->solver.max_newton_iterations = MSS__NEWTON_CAP;
  {
    const double rel = gg0 > 0.0 ? sqrt(gg / gg0) : 0.0;
    if (rel > w->solver.residual) w->solver.residual = rel;
  }
  if (!converged) w->solver.converged = false;
}

void mss__implicit_substep(mss_world* w, double h) {
  const size_t count = 2 * (size_t)w->s.n_particles;
  double* x = w->s.x;
  double* v = w->s.v;
  mss_energy before, after;
  mss__ie c;
  size_t i;
  mss_world_energy(w, &before);
  mss__ie_bind(w, &c, h);
  mss__ie_newton(w, &c, x);
  for (i = 0; i < count; i++) {
    if (!w->s.nailed[i >> 1]) v[i] = (x[i] - c.xs[i]) / h;
  }
  mss__boundaries_enforce(w, x, v, h, 1.0);
  mss_world_energy(w, &after);
  w->solver.energy_change += after.total - before.total;
}

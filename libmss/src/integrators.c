/* SPDX-License-Identifier: MIT */
/* The explicit integrators' sub-steps: explicit Euler, velocity Verlet and
 * RK4 (semi-implicit Euler is semi_implicit.c, implicit Euler implicit.c). */
#include <string.h>
#include "step.h"

/* The integration loops run per particle, x and y together, so the compiler
 * keeps each particle's pair in one vector register. */
void mss__substep_euler(mss_world* w, double h) {
  const int32_t n = w->s.n_particles;
  double* restrict x = w->s.x;
  double* restrict v = w->s.v;
  double* restrict f = w->f;
  const double* restrict im = w->inv_mass;
  int32_t i;
  mss__forces(w, x, v, f);
  for (i = 0; i < n; i++) {
    const double hm = h * im[i];
    x[2 * i] += h * v[2 * i];
    x[2 * i + 1] += h * v[2 * i + 1];
    v[2 * i] += hm * f[2 * i];
    v[2 * i + 1] += hm * f[2 * i + 1];
  }
  mss__boundaries_enforce(w, x, v, h, 1.0);
  /* x moved with the old v: a particle resting on a wall line got g h into
   * it without moving past it, which the wall's normal force takes back */
  mss__walls_settle(w, x, v, h);
}

/* Velocity Verlet, kick-drift-kick, with the damping forces made second
 * order (docs/physics.md, 2.3):
 *   v' = v_n + (h/2) a(x_n, v_n);  x_{n+1} = x_n + h v' (then the walls);
 *   v~ = v' + (h/2) a(x_n, v_n);   v_{n+1} = v' + (h/2) a(x_{n+1}, v~).
 * v~ (= v_n + h a_n before a contact) is v_{n+1} to O(h^2), so the damping
 * in the last kick is right to O(h^2) and the local error is O(h^3). Each
 * sub-step depends on (x_n, v_n) alone, so how sub-steps are grouped into
 * calls never changes a bit. What f carries from one sub-step to the next is
 * a function of the positions alone, the same bits a new call computes:
 *  - undamped (MSS__VERLET_PLAIN) the force reads no velocity: f = a(x) M,
 *    one force evaluation per sub-step, the Stormer-Verlet method;
 *  - with point damping only (MSS__VERLET_POINT) the force is f(x, 0) - c_p v
 *    with f(x, 0) = gravity + springs: f carries f(x, 0) (the force at a
 *    zero velocity, `zero`), the damping is added per particle, one force
 *    evaluation per sub-step;
 *  - with spring damping (MSS__VERLET_SPRING) the springs' damping needs the
 *    springs' directions: a(x_n, v_n) is evaluated at the start of every
 *    sub-step, two evaluations.
 * vt is scratch for a_n and then v~. */

int mss__verlet_kind(const mss_world* w) {
  if (w->s.def.spring_damping > 0.0) return MSS__VERLET_SPRING;
  return w->s.def.point_damping > 0.0 ? MSS__VERLET_POINT : MSS__VERLET_PLAIN;
}

void mss__substep_verlet(mss_world* w, double h, int kind, const double* zero) {
  const size_t count = 2 * (size_t)w->s.n_particles;
  const double hh = 0.5 * h, cp = w->s.def.point_damping;
  double* x = w->s.x;
  double* v = w->s.v;
  double* f = w->f;
  double* vt = w->scratch;
  const double* im = w->inv_mass;
  size_t i;
  switch (kind) {
    case MSS__VERLET_PLAIN:
      for (i = 0; i < count; i++) {
        v[i] += hh * f[i] * im[i >> 1];
        x[i] += h * v[i];
      }
      mss__boundaries_enforce(w, x, v, h, 0.5);
      mss__forces(w, x, v, f);
      for (i = 0; i < count; i++) v[i] += hh * f[i] * im[i >> 1];
      mss__walls_settle(w, x, v, hh);
      break;
    case MSS__VERLET_POINT:
      for (i = 0; i < count; i++) {
        const double fi = f[i] - cp * v[i];
        vt[i] = fi;
        v[i] += hh * fi * im[i >> 1];
        x[i] += h * v[i];
      }
      mss__boundaries_enforce(w, x, v, h, 0.5);
      for (i = 0; i < count; i++) vt[i] = v[i] + hh * vt[i] * im[i >> 1];
      mss__forces(w, x, zero, f);
      for (i = 0; i < count; i++) v[i] += hh * (f[i] - cp * vt[i]) * im[i >> 1];
      mss__walls_settle(w, x, v, hh);
      break;
    default:
      mss__forces(w, x, v, f);
      for (i = 0; i < count; i++) {
        v[i] += hh * f[i] * im[i >> 1];
        x[i] += h * v[i];
      }
      mss__boundaries_enforce(w, x, v, h, 0.5);
      for (i = 0; i < count; i++) vt[i] = v[i] + hh * f[i] * im[i >> 1];
      mss__forces(w, x, vt, f);
      for (i = 0; i < count; i++) v[i] += hh * f[i] * im[i >> 1];
      mss__walls_settle(w, x, v, hh);
      break;
  }
}

/* Classical RK4 on (x, v). Scratch: xt, vt (the stage state), sx, sv (the
 * weighted sums of the stage derivatives). */
void mss__substep_rk4(mss_world* w, double h) {
  const size_t count = 2 * (size_t)w->s.n_particles;
  const size_t stride = 2 * (size_t)w->s.particle_rows;
  double* x = w->s.x;
  double* v = w->s.v;
  double* f = w->f;
  double* xt = w->scratch;
  double* vt = xt + stride;
  double* sx = vt + stride;
  double* sv = sx + stride;
  const double* im = w->inv_mass;
  size_t i;
  mss__forces(w, x, v, f);
  for (i = 0; i < count; i++) {
    const double a = f[i] * im[i >> 1];
    sx[i] = v[i];
    sv[i] = a;
    xt[i] = x[i] + 0.5 * h * v[i];
    vt[i] = v[i] + 0.5 * h * a;
  }
  mss__forces(w, xt, vt, f);
  for (i = 0; i < count; i++) {
    const double a = f[i] * im[i >> 1];
    sx[i] += 2.0 * vt[i];
    sv[i] += 2.0 * a;
    xt[i] = x[i] + 0.5 * h * vt[i];
    vt[i] = v[i] + 0.5 * h * a;
  }
  mss__forces(w, xt, vt, f);
  for (i = 0; i < count; i++) {
    const double a = f[i] * im[i >> 1];
    sx[i] += 2.0 * vt[i];
    sv[i] += 2.0 * a;
    xt[i] = x[i] + h * vt[i];
    vt[i] = v[i] + h * a;
  }
  mss__forces(w, xt, vt, f);
  for (i = 0; i < count; i++) {
    const double a = f[i] * im[i >> 1];
    x[i] += h / 6.0 * (sx[i] + vt[i]);
    v[i] += h / 6.0 * (sv[i] + a);
  }
  mss__boundaries_enforce(w, x, v, h, 1.0);
}


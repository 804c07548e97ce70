/* Forces: gravity, point damping, Hooke springs and damped springs. The hot
 * loop of the library. Each term is chosen once per call, never per spring:
 * a scene without damping runs a loop without damping in it. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

/* f_i = m_i g - c_p v_i for every particle. */
static void mss__external(const mss_world* w, const double* v, double* f) {
  const int32_t n = w->n;
  const double gx = w->def.gravity[0], gy = w->def.gravity[1];
  const double cp = w->def.point_damping;
  const double* mass = w->mass;
  int32_t i;
  if (cp > 0.0) {
    for (i = 0; i < n; i++) {
      f[2 * i] = mass[i] * gx - cp * v[2 * i];
      f[2 * i + 1] = mass[i] * gy - cp * v[2 * i + 1];
    }
  } else if (gx != 0.0 || gy != 0.0) {
    for (i = 0; i < n; i++) {
      f[2 * i] = mass[i] * gx;
      f[2 * i + 1] = mass[i] * gy;
    }
  } else {
    memset(f, 0, 2 * (size_t)n * sizeof(double));
  }
}

/* Hooke springs: force on a is k (L - l) u, u the unit vector from a to b;
 * the negative on b. At L = 0 the direction is undefined and the force is 0
 * (for l = 0 it is exactly k (b - a), which is 0 there too). */
static void mss__springs(const mss_world* w, const double* x, double* f) {
  const int32_t m = w->m;
  const int32_t* e = w->ends;
  const double* rest = w->rest;
  const double* k = w->k;
  int32_t j;
  for (j = 0; j < m; j++) {
    const int32_t a = e[2 * j], b = e[2 * j + 1];
    const double dx = x[2 * b] - x[2 * a];
    const double dy = x[2 * b + 1] - x[2 * a + 1];
    const double len = sqrt(dx * dx + dy * dy);
    const double inv = len > 0.0 ? 1.0 / len : 0.0;
    const double s = k[j] * (len - rest[j]) * inv;
    const double fx = s * dx, fy = s * dy;
    f[2 * a] += fx;
    f[2 * a + 1] += fy;
    f[2 * b] -= fx;
    f[2 * b + 1] -= fy;
  }
}

/* The same with damping along the spring: c_s ((v_b - v_a) . u) u on a. */
static void mss__damped_springs(const mss_world* w, const double* x, const double* v, double* f) {
  const int32_t m = w->m;
  const int32_t* e = w->ends;
  const double* rest = w->rest;
  const double* k = w->k;
  const double cs = w->def.spring_damping;
  int32_t j;
  for (j = 0; j < m; j++) {
    const int32_t a = e[2 * j], b = e[2 * j + 1];
    const double dx = x[2 * b] - x[2 * a];
    const double dy = x[2 * b + 1] - x[2 * a + 1];
    const double dvx = v[2 * b] - v[2 * a];
    const double dvy = v[2 * b + 1] - v[2 * a + 1];
    const double len = sqrt(dx * dx + dy * dy);
    const double inv = len > 0.0 ? 1.0 / len : 0.0;
    const double s = k[j] * (len - rest[j]) * inv + cs * (dvx * dx + dvy * dy) * inv * inv;
    const double fx = s * dx, fy = s * dy;
    f[2 * a] += fx;
    f[2 * a + 1] += fy;
    f[2 * b] -= fx;
    f[2 * b + 1] -= fy;
  }
}

void mss__forces(const mss_world* w, const double* x, const double* v, double* f) {
  mss__external(w, v, f);
  if (w->m == 0) return;
  if (w->def.spring_damping > 0.0) {
    mss__damped_springs(w, x, v, f);
  } else {
    mss__springs(w, x, f);
  }
}

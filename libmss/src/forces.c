/* Forces: gravity, point damping, Hooke springs and damped springs. The hot
 * loop of the library, in two passes that share nothing but read-only data,
 * so each can be cut into pieces for several threads:
 *
 *  1. the spring pass, over springs: each spring's force on its end a,
 *     he[2 j], he[2 j + 1] (end b's is its exact negation);
 *  2. the particle pass, over particles: f_i = m_i g - c_p v_i, then the
 *     forces of the springs at particle i, negated at ends b, added in the
 *     order of their spring indices (the incidence lists of topology.c).
 *
 * This is bit for bit the sum the one-pass scatter (f[a] += s d, f[b] -= s d
 * in spring order) forms, since x - y is x + (-y) in IEEE arithmetic; and it
 * is the same however the passes are cut, so every thread count gives the
 * same bits. Each term is chosen once per call, never per spring: a scene
 * without damping runs a loop without damping in it. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

/* ---- the spring pass ------------------------------------------------------- */

/* Hooke springs: force on a is k (L - l) u, u the unit vector from a to b;
 * the negative on b. At L = 0 the direction is undefined and the force is 0
 * (for l = 0 it is exactly k (b - a), which is 0 there too). With damping,
 * c_s ((v_b - v_a) . u) u is added on a.
 *
 * On x86-64 the loop takes two springs at a time in SSE2 registers (part of
 * every x86-64 CPU): the square root and the division, which bound the loop,
 * then cost half as much. Each lane performs the scalar loop's operations in
 * the same order, so both paths give bit-identical results. */
#if defined(__SSE2__) && !defined(MSS_NO_SIMD)
#include <emmintrin.h>
#define MSS_SIMD_PAIRS 1
#else
#define MSS_SIMD_PAIRS 0
#endif

/* The loops are written once, as macros, and instantiated with and without
 * damping, so neither variant tests the option per spring (DAMPED is 0 or
 * 1), and for two outputs (OUT): SCATTER adds the force into f at both ends
 * at once (f[a] += F, f[b] -= F, in spring order: the one-thread pass), HALF
 * stores it in he[2 j] for the particle pass to gather (the split passes). */
#define MSS__OUT_SCATTER(j, a, b, fx, fy) \
  do {                                    \
    out[2 * (a)] += (fx);                 \
    out[2 * (a) + 1] += (fy);             \
    out[2 * (b)] -= (fx);                 \
    out[2 * (b) + 1] -= (fy);             \
  } while (0)
#define MSS__OUT_HALF(j, a, b, fx, fy) \
  do {                                 \
    out[2 * (j)] = (fx);               \
    out[2 * (j) + 1] = (fy);           \
  } while (0)

/* the scalar loop over springs [j0, j1) */
#define MSS__SPRINGS_SCALAR(NAME, DAMPED, OUT)                                                          \
  static void NAME(const mss_world* w, const double* restrict x, const double* restrict v,            \
                   double* restrict out, int32_t j0, int32_t j1) {                                     \
    const int32_t* restrict e = w->s.ends;                                                             \
    const double* restrict rest = w->s.rest;                                                           \
    const double* restrict k = w->s.k;                                                                 \
    const double cs = w->s.def.spring_damping;                                                         \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    for (j = j0; j < j1; j++) {                                                                        \
      const int32_t a = e[2 * j], b = e[2 * j + 1];                                                    \
      const double dx = x[2 * b] - x[2 * a];                                                           \
      const double dy = x[2 * b + 1] - x[2 * a + 1];                                                   \
      const double len = sqrt(dx * dx + dy * dy);                                                      \
      const double inv = len > 0.0 ? 1.0 / len : 0.0;                                                  \
      double s = k[j] * (len - rest[j]) * inv;                                                         \
      if (DAMPED) {                                                                                    \
        const double dvx = v[2 * b] - v[2 * a];                                                        \
        const double dvy = v[2 * b + 1] - v[2 * a + 1];                                                \
        s += cs * (dvx * dx + dvy * dy) * inv * inv;                                                   \
      }                                                                                                \
      OUT(j, a, b, s * dx, s * dy);                                                                    \
    }                                                                                                  \
  }
MSS__SPRINGS_SCALAR(mss__springs_scalar_plain, 0, MSS__OUT_SCATTER)
MSS__SPRINGS_SCALAR(mss__springs_scalar_damped, 1, MSS__OUT_SCATTER)
MSS__SPRINGS_SCALAR(mss__springs_scalar_plain_half, 0, MSS__OUT_HALF)
MSS__SPRINGS_SCALAR(mss__springs_scalar_damped_half, 1, MSS__OUT_HALF)

#if MSS_SIMD_PAIRS
#define MSS__OUT2_SCATTER(j, a0, b0, a1, b1, f0, f1)                          \
  do {                                                                        \
    _mm_storeu_pd(out + 2 * (a0), _mm_add_pd(_mm_loadu_pd(out + 2 * (a0)), f0)); \
    _mm_storeu_pd(out + 2 * (b0), _mm_sub_pd(_mm_loadu_pd(out + 2 * (b0)), f0)); \
    _mm_storeu_pd(out + 2 * (a1), _mm_add_pd(_mm_loadu_pd(out + 2 * (a1)), f1)); \
    _mm_storeu_pd(out + 2 * (b1), _mm_sub_pd(_mm_loadu_pd(out + 2 * (b1)), f1)); \
  } while (0)
#define MSS__OUT2_HALF(j, a0, b0, a1, b1, f0, f1) \
  do {                                            \
    _mm_storeu_pd(out + 2 * (j), f0);             \
    _mm_storeu_pd(out + 2 * (j) + 2, f1);         \
  } while (0)

/* Two springs per iteration over [j0, j1); returns the first spring it left
 * for the scalar loop. */
#define MSS__SPRINGS_PAIRS(NAME, DAMPED, OUT)                                                           \
  static int32_t NAME(const mss_world* w, const double* restrict x, const double* restrict v,         \
                      double* restrict out, int32_t j0, int32_t j1) {                                  \
    const int32_t* restrict e = w->s.ends;                                                             \
    const double* restrict rest = w->s.rest;                                                           \
    const double* restrict k = w->s.k;                                                                 \
    const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();                                     \
    const __m128d cs = _mm_set1_pd(w->s.def.spring_damping);                                           \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    for (j = j0; j + 1 < j1; j += 2) {                                                                 \
      const int32_t a0 = e[2 * j], b0 = e[2 * j + 1], a1 = e[2 * j + 2], b1 = e[2 * j + 3];            \
      /* (dx, dy) of each spring, then transposed to (dx0, dx1), (dy0, dy1) */                         \
      const __m128d d0 = _mm_sub_pd(_mm_loadu_pd(x + 2 * b0), _mm_loadu_pd(x + 2 * a0));              \
      const __m128d d1 = _mm_sub_pd(_mm_loadu_pd(x + 2 * b1), _mm_loadu_pd(x + 2 * a1));              \
      const __m128d dx = _mm_unpacklo_pd(d0, d1), dy = _mm_unpackhi_pd(d0, d1);                        \
      const __m128d len = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)));             \
      const __m128d inv = _mm_and_pd(_mm_cmpgt_pd(len, zero), _mm_div_pd(one, len));                   \
      __m128d s = _mm_mul_pd(_mm_mul_pd(_mm_loadu_pd(k + j), _mm_sub_pd(len, _mm_loadu_pd(rest + j))), \
                             inv);                                                                     \
      __m128d f0, f1;                                                                                  \
      if (DAMPED) {                                                                                    \
        const __m128d dv0 = _mm_sub_pd(_mm_loadu_pd(v + 2 * b0), _mm_loadu_pd(v + 2 * a0));           \
        const __m128d dv1 = _mm_sub_pd(_mm_loadu_pd(v + 2 * b1), _mm_loadu_pd(v + 2 * a1));           \
        const __m128d dot = _mm_add_pd(_mm_mul_pd(_mm_unpacklo_pd(dv0, dv1), dx),                      \
                                       _mm_mul_pd(_mm_unpackhi_pd(dv0, dv1), dy));                     \
        s = _mm_add_pd(s, _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(cs, dot), inv), inv));                      \
      }                                                                                                \
      f0 = _mm_mul_pd(_mm_unpacklo_pd(s, s), d0);                                                      \
      f1 = _mm_mul_pd(_mm_unpackhi_pd(s, s), d1);                                                      \
      OUT(j, a0, b0, a1, b1, f0, f1);                                                                  \
    }                                                                                                  \
    return j;                                                                                          \
  }
MSS__SPRINGS_PAIRS(mss__springs_pairs_plain, 0, MSS__OUT2_SCATTER)
MSS__SPRINGS_PAIRS(mss__springs_pairs_damped, 1, MSS__OUT2_SCATTER)
MSS__SPRINGS_PAIRS(mss__springs_pairs_plain_half, 0, MSS__OUT2_HALF)
MSS__SPRINGS_PAIRS(mss__springs_pairs_damped_half, 1, MSS__OUT2_HALF)
#else
#define mss__springs_pairs_plain(w, x, v, out, j0, j1) (j0)
#define mss__springs_pairs_damped(w, x, v, out, j0, j1) (j0)
#define mss__springs_pairs_plain_half(w, x, v, out, j0, j1) (j0)
#define mss__springs_pairs_damped_half(w, x, v, out, j0, j1) (j0)
#endif

void mss__spring_pass(const mss_world* w, const double* x, const double* v, double* he, int32_t j0, int32_t j1) {
  if (w->s.def.spring_damping > 0.0) {
    j0 = mss__springs_pairs_damped_half(w, x, v, he, j0, j1);
    mss__springs_scalar_damped_half(w, x, v, he, j0, j1);
  } else {
    j0 = mss__springs_pairs_plain_half(w, x, v, he, j0, j1);
    mss__springs_scalar_plain_half(w, x, v, he, j0, j1);
  }
}

/* Every spring's force added into f, at both ends, in spring order. */
static void mss__spring_scatter(const mss_world* w, const double* x, const double* v, double* f) {
  const int32_t m = w->s.n_springs;
  int32_t j0;
  if (w->s.def.spring_damping > 0.0) {
    j0 = mss__springs_pairs_damped(w, x, v, f, 0, m);
    mss__springs_scalar_damped(w, x, v, f, j0, m);
  } else {
    j0 = mss__springs_pairs_plain(w, x, v, f, 0, m);
    mss__springs_scalar_plain(w, x, v, f, j0, m);
  }
}

/* ---- the particle pass ----------------------------------------------------- */

void mss__external_forces(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1) {
  const mss__external ext = mss__external_of(w);
  const double* mass = w->s.mass;
  int32_t i;
  if (ext.damped) {
    for (i = i0; i < i1; i++) {
      f[2 * i] = mass[i] * ext.gx - ext.cp * v[2 * i];
      f[2 * i + 1] = mass[i] * ext.gy - ext.cp * v[2 * i + 1];
    }
  } else {
    for (i = i0; i < i1; i++) {
      f[2 * i] = mass[i] * ext.gx;
      f[2 * i + 1] = mass[i] * ext.gy;
    }
  }
}

void mss__gather_forces(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1) {
  const mss__external ext = mss__external_of(w);
  int32_t i;
  for (i = i0; i < i1; i++) mss__particle_force(w, &ext, w->he, v, i, &f[2 * i], &f[2 * i + 1]);
}

void mss__forces_one_thread(const mss_world* w, const double* x, const double* v, double* f) {
  mss__external_forces(w, v, f, 0, w->s.n_particles);
  if (w->s.n_springs > 0) mss__spring_scatter(w, x, v, f);
}

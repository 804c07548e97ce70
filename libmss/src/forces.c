/* Forces: gravity, point damping, Hooke springs and damped springs. The hot
 * loop of the library. Each term is chosen once per call, never per spring:
 * a scene without damping runs a loop without damping in it. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

/* f_i = m_i g - c_p v_i for every particle. */
static void mss__external(const mss_world* w, const double* v, double* f) {
  const int32_t n = w->s.n_particles;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  const double cp = w->s.def.point_damping;
  const double* mass = w->s.mass;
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
 * (for l = 0 it is exactly k (b - a), which is 0 there too). With damping,
 * c_s ((v_b - v_a) . u) u is added on a.
 *
 * On x86-64 the loops take two springs at a time in SSE2 registers (part of
 * every x86-64 CPU): the square root and the division, which bound the loop,
 * then cost half as much. Each lane performs the scalar loop's operations in
 * the same order, so both paths give bit-identical results; the scatter into
 * f stays sequential, so springs sharing a particle are summed in order. */
#if defined(__SSE2__) && !defined(MSS_NO_SIMD)
#include <emmintrin.h>
#define MSS_SIMD_PAIRS 1
#else
#define MSS_SIMD_PAIRS 0
#endif

/* The loops are written once, as macros, and instantiated with and without
 * damping, so neither variant tests the option per spring. DAMPED is 0 or 1. */

/* the scalar loop over springs [j0, m) */
#define MSS__SPRINGS_SCALAR(NAME, DAMPED)                                                               \
  static void NAME(const mss_world* w, const double* restrict x, const double* restrict v,            \
                   double* restrict f, int32_t j0) {                                                   \
    const int32_t m = w->s.n_springs;                                                                            \
    const int32_t* restrict e = w->s.ends;                                                               \
    const double* restrict rest = w->s.rest;                                                             \
    const double* restrict k = w->s.k;                                                                   \
    const double cs = w->s.def.spring_damping;                                                           \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    for (j = j0; j < m; j++) {                                                                         \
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
      f[2 * a] += s * dx;                                                                              \
      f[2 * a + 1] += s * dy;                                                                          \
      f[2 * b] -= s * dx;                                                                              \
      f[2 * b + 1] -= s * dy;                                                                          \
    }                                                                                                  \
  }
MSS__SPRINGS_SCALAR(mss__springs_scalar_plain, 0)
MSS__SPRINGS_SCALAR(mss__springs_scalar_damped, 1)

#if MSS_SIMD_PAIRS
/* Two springs per iteration; returns the first spring it left for the scalar
 * loop. */
#define MSS__SPRINGS_PAIRS(NAME, DAMPED)                                                                \
  static int32_t NAME(const mss_world* w, const double* restrict x, const double* restrict v,         \
                      double* restrict f) {                                                            \
    const int32_t m = w->s.n_springs;                                                                            \
    const int32_t* restrict e = w->s.ends;                                                               \
    const double* restrict rest = w->s.rest;                                                             \
    const double* restrict k = w->s.k;                                                                   \
    const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();                                     \
    const __m128d cs = _mm_set1_pd(w->s.def.spring_damping);                                             \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    for (j = 0; j + 1 < m; j += 2) {                                                                   \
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
      _mm_storeu_pd(f + 2 * a0, _mm_add_pd(_mm_loadu_pd(f + 2 * a0), f0));                             \
      _mm_storeu_pd(f + 2 * b0, _mm_sub_pd(_mm_loadu_pd(f + 2 * b0), f0));                             \
      _mm_storeu_pd(f + 2 * a1, _mm_add_pd(_mm_loadu_pd(f + 2 * a1), f1));                             \
      _mm_storeu_pd(f + 2 * b1, _mm_sub_pd(_mm_loadu_pd(f + 2 * b1), f1));                             \
    }                                                                                                  \
    return j;                                                                                          \
  }
MSS__SPRINGS_PAIRS(mss__springs_pairs_plain, 0)
MSS__SPRINGS_PAIRS(mss__springs_pairs_damped, 1)
#endif

static void mss__springs(const mss_world* w, const double* x, const double* v, double* f, int damped) {
  int32_t j0 = 0;
  if (damped) {
#if MSS_SIMD_PAIRS
    j0 = mss__springs_pairs_damped(w, x, v, f);
#endif
    mss__springs_scalar_damped(w, x, v, f, j0);
  } else {
#if MSS_SIMD_PAIRS
    j0 = mss__springs_pairs_plain(w, x, v, f);
#endif
    mss__springs_scalar_plain(w, x, v, f, j0);
  }
}

void mss__forces(const mss_world* w, const double* x, const double* v, double* f) {
  mss__external(w, v, f);
  if (w->s.n_springs == 0) return;
  mss__springs(w, x, v, f, w->s.def.spring_damping > 0.0);
}

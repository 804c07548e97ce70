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

/* Four springs per iteration in AVX2 registers, on CPUs that have them
 * (chosen at run time; the library itself is built for plain x86-64). The
 * four lanes hold springs (0, 2, 1, 3) of the group, the order the 128-bit
 * halves of AVX2's unpack give, and every lane performs the scalar loop's
 * operations in the same order: no fused multiply-add, the same roundings,
 * so the result is bit-identical to the SSE2 and scalar loops. */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>

#define MSS__OUT4_SCATTER(j, e, f01, f23)                                                            \
  do {                                                                                               \
    const __m128d q0 = _mm256_castpd256_pd128(f01), q1 = _mm256_extractf128_pd(f01, 1);               \
    const __m128d q2 = _mm256_castpd256_pd128(f23), q3 = _mm256_extractf128_pd(f23, 1);               \
    _mm_storeu_pd(out + 2 * e[0], _mm_add_pd(_mm_loadu_pd(out + 2 * e[0]), q0));                      \
    _mm_storeu_pd(out + 2 * e[1], _mm_sub_pd(_mm_loadu_pd(out + 2 * e[1]), q0));                      \
    _mm_storeu_pd(out + 2 * e[2], _mm_add_pd(_mm_loadu_pd(out + 2 * e[2]), q1));                      \
    _mm_storeu_pd(out + 2 * e[3], _mm_sub_pd(_mm_loadu_pd(out + 2 * e[3]), q1));                      \
    _mm_storeu_pd(out + 2 * e[4], _mm_add_pd(_mm_loadu_pd(out + 2 * e[4]), q2));                      \
    _mm_storeu_pd(out + 2 * e[5], _mm_sub_pd(_mm_loadu_pd(out + 2 * e[5]), q2));                      \
    _mm_storeu_pd(out + 2 * e[6], _mm_add_pd(_mm_loadu_pd(out + 2 * e[6]), q3));                      \
    _mm_storeu_pd(out + 2 * e[7], _mm_sub_pd(_mm_loadu_pd(out + 2 * e[7]), q3));                      \
  } while (0)
#define MSS__OUT4_HALF(j, e, f01, f23)   \
  do {                                   \
    _mm256_storeu_pd(out + 2 * (j), f01);     \
    _mm256_storeu_pd(out + 2 * (j) + 4, f23); \
  } while (0)

/* (q[2 i + 1] - q[2 i]) for the four springs at e, as (0, 1) and (2, 3) pairs */
#define MSS__DIFF4(q, e, d01, d23)                                                                    \
  do {                                                                                               \
    d01 = _mm256_sub_pd(_mm256_set_m128d(_mm_loadu_pd(q + 2 * e[3]), _mm_loadu_pd(q + 2 * e[1])),     \
                        _mm256_set_m128d(_mm_loadu_pd(q + 2 * e[2]), _mm_loadu_pd(q + 2 * e[0])));    \
    d23 = _mm256_sub_pd(_mm256_set_m128d(_mm_loadu_pd(q + 2 * e[7]), _mm_loadu_pd(q + 2 * e[5])),     \
                        _mm256_set_m128d(_mm_loadu_pd(q + 2 * e[6]), _mm_loadu_pd(q + 2 * e[4])));    \
  } while (0)

#define MSS__SPRINGS_QUADS(NAME, DAMPED, OUT)                                                           \
  __attribute__((target("avx2"))) static int32_t NAME(const mss_world* w, const double* restrict x,   \
                                                      const double* restrict v, double* restrict out,  \
                                                      int32_t j0, int32_t j1) {                        \
    const int32_t* restrict ends = w->s.ends;                                                          \
    const double* restrict rest = w->s.rest;                                                           \
    const double* restrict k = w->s.k;                                                                 \
    const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();                               \
    const __m256d cs = _mm256_set1_pd(w->s.def.spring_damping);                                        \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    for (j = j0; j + 3 < j1; j += 4) {                                                                 \
      const int32_t* e = ends + 2 * j;                                                                 \
      __m256d d01, d23;                                                                                \
      MSS__DIFF4(x, e, d01, d23);                                                                      \
      {                                                                                                \
        /* lanes (0, 2, 1, 3): dx and dy of each spring */                                             \
        const __m256d dx = _mm256_unpacklo_pd(d01, d23), dy = _mm256_unpackhi_pd(d01, d23);            \
        const __m256d len = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy))); \
        const __m256d inv = _mm256_and_pd(_mm256_cmp_pd(len, zero, _CMP_GT_OQ), _mm256_div_pd(one, len)); \
        const __m256d kk = _mm256_permute4x64_pd(_mm256_loadu_pd(k + j), 0xD8);                        \
        const __m256d rr = _mm256_permute4x64_pd(_mm256_loadu_pd(rest + j), 0xD8);                     \
        __m256d s = _mm256_mul_pd(_mm256_mul_pd(kk, _mm256_sub_pd(len, rr)), inv);                     \
        if (DAMPED) {                                                                                  \
          __m256d v01, v23;                                                                            \
          MSS__DIFF4(v, e, v01, v23);                                                                  \
          s = _mm256_add_pd(                                                                           \
              s, _mm256_mul_pd(                                                                        \
                     _mm256_mul_pd(_mm256_mul_pd(cs, _mm256_add_pd(                                     \
                                                         _mm256_mul_pd(_mm256_unpacklo_pd(v01, v23), dx), \
                                                         _mm256_mul_pd(_mm256_unpackhi_pd(v01, v23), dy))), \
                                   inv),                                                               \
                     inv));                                                                            \
        }                                                                                              \
        {                                                                                              \
          const __m256d f01 = _mm256_mul_pd(_mm256_unpacklo_pd(s, s), d01);                            \
          const __m256d f23 = _mm256_mul_pd(_mm256_unpackhi_pd(s, s), d23);                            \
          OUT(j, e, f01, f23);                                                                         \
        }                                                                                              \
      }                                                                                                \
    }                                                                                                  \
    return j;                                                                                          \
  }
MSS__SPRINGS_QUADS(mss__springs_quads_plain, 0, MSS__OUT4_SCATTER)
MSS__SPRINGS_QUADS(mss__springs_quads_damped, 1, MSS__OUT4_SCATTER)
MSS__SPRINGS_QUADS(mss__springs_quads_plain_half, 0, MSS__OUT4_HALF)
MSS__SPRINGS_QUADS(mss__springs_quads_damped_half, 1, MSS__OUT4_HALF)

/* 2 when this CPU runs AVX2 and the library may use it, else 1; tests set
 * the level to compare the paths (mss__set_simd_level). */
static int mss__simd_override = 0;
void mss__set_simd_level(int level) { mss__simd_override = level; }
static int mss__simd_level(void) {
  if (mss__simd_override) return mss__simd_override;
  return __builtin_cpu_supports("avx2") ? 2 : 1;
}
#define MSS__QUADS(name, w, x, v, out, j0, j1) (mss__simd_level() >= 2 ? name(w, x, v, out, j0, j1) : (j0))
#else
void mss__set_simd_level(int level) { (void)level; }
#define MSS__QUADS(name, w, x, v, out, j0, j1) (j0)
#endif
#else
void mss__set_simd_level(int level) { (void)level; }
#define MSS__QUADS(name, w, x, v, out, j0, j1) (j0)
#define mss__springs_pairs_plain(w, x, v, out, j0, j1) (j0)
#define mss__springs_pairs_damped(w, x, v, out, j0, j1) (j0)
#define mss__springs_pairs_plain_half(w, x, v, out, j0, j1) (j0)
#define mss__springs_pairs_damped_half(w, x, v, out, j0, j1) (j0)
#endif

void mss__spring_pass(const mss_world* w, const double* x, const double* v, double* he, int32_t j0, int32_t j1) {
  if (w->s.def.spring_damping > 0.0) {
    j0 = MSS__QUADS(mss__springs_quads_damped_half, w, x, v, he, j0, j1);
    j0 = mss__springs_pairs_damped_half(w, x, v, he, j0, j1);
    mss__springs_scalar_damped_half(w, x, v, he, j0, j1);
  } else {
    j0 = MSS__QUADS(mss__springs_quads_plain_half, w, x, v, he, j0, j1);
    j0 = mss__springs_pairs_plain_half(w, x, v, he, j0, j1);
    mss__springs_scalar_plain_half(w, x, v, he, j0, j1);
  }
}

/* Every spring's force added into f, at both ends, in spring order. */
static void mss__spring_scatter(const mss_world* w, const double* x, const double* v, double* f) {
  const int32_t m = w->s.n_springs;
  int32_t j0;
  if (w->s.def.spring_damping > 0.0) {
    j0 = MSS__QUADS(mss__springs_quads_damped, w, x, v, f, 0, m);
    j0 = mss__springs_pairs_damped(w, x, v, f, j0, m);
    mss__springs_scalar_damped(w, x, v, f, j0, m);
  } else {
    j0 = MSS__QUADS(mss__springs_quads_plain, w, x, v, f, 0, m);
    j0 = mss__springs_pairs_plain(w, x, v, f, j0, m);
    mss__springs_scalar_plain(w, x, v, f, j0, m);
  }
}

/* ---- the particle pass ----------------------------------------------------- */

MSS__CLONES void mss__external_forces(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1) {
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

MSS__CLONES void mss__gather_forces(const mss_world* w, const double* v, double* f, int32_t i0, int32_t i1) {
  const mss__external ext = mss__external_of(w);
  int32_t i;
  for (i = i0; i < i1; i++) mss__particle_force(w, &ext, w->he, v, i, &f[2 * i], &f[2 * i + 1]);
}

void mss__forces_one_thread(const mss_world* w, const double* x, const double* v, double* f) {
  mss__external_forces(w, v, f, 0, w->s.n_particles);
  if (w->s.n_springs > 0) mss__spring_scatter(w, x, v, f);
}

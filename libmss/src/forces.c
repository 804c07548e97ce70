/* Forces: gravity, point damping, Hooke springs and damped springs. The hot
 * loop of the library. The force on particle i is its external force
 * m_i g - c_p v_i, then the force of each of its springs added in spring
 * order: the spring loop scatters each spring's force into both ends
 * (f[a] += s d, f[b] -= s d), or, for a part of several threads, into the
 * rows the plan gives (plan.c), where the same sums in the same order come
 * out. Each term is chosen once per call, never per spring: a scene without
 * damping runs a loop without damping in it. */
#include <math.h>
#include <string.h>
#include "world_internal.h"

/* ---- the spring loop ------------------------------------------------------- */

/* Hooke springs: force on a is k (L - l) u, u the unit vector from a to b;
 * the negative on b. At L = 0 the direction is undefined and the force is 0
 * (for l = 0 it is exactly k (b - a), which is 0 there too). With damping,
 * c_s ((v_b - v_a) . u) u is added on a.
 *
 * On x86-64 the loop takes two springs at a time in SSE2 registers (part of
 * every x86-64 CPU), or four in AVX2 registers where the CPU has them, and
 * the plan's runs eight at a time in AVX-512 registers or four in AVX2 ones
 * (chosen at run time; the library itself is built for plain x86-64). Each
 * lane performs the scalar loop's operations in the same order, with no
 * fused multiply-add (ISO C mode contracts nothing), so every path gives
 * bit-identical results.
 *
 * The loops are written once, as macros, and instantiated with and without
 * damping (DAMPED is 0 or 1), so neither variant tests the option per
 * spring, and for two kinds of output rows (TO): the ends themselves (TO is
 * e, the one-thread step) or the plan's targets (TO is t, a part of several
 * threads). Within a group of springs, TO[2 i] and TO[2 i + 1] are the rows
 * of spring i's ends a and b. */
#define MSS__SPRINGS_SCALAR(NAME, DAMPED, TO)                                                           \
  static void NAME(const mss_world* w, const double* restrict x, const double* restrict v,            \
                   double* restrict out, const int32_t* restrict targets, int32_t j0, int32_t j1) {    \
    const int32_t* restrict ends = w->plan.ends;                                                       \
    const double* restrict rest = w->plan.rest;                                                        \
    const double* restrict k = w->plan.k;                                                              \
    const double cs = w->s.def.spring_damping;                                                         \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    (void)targets;                                                                                     \
    for (j = j0; j < j1; j++) {                                                                        \
      const int32_t* e = ends + 2 * j;                                                                 \
      const int32_t* t = targets + 2 * j;                                                              \
      const int32_t a = e[0], b = e[1];                                                                \
      const double dx = x[2 * b] - x[2 * a];                                                           \
      const double dy = x[2 * b + 1] - x[2 * a + 1];                                                   \
      const double len = sqrt(dx * dx + dy * dy);                                                      \
      const double inv = len > 0.0 ? 1.0 / len : 0.0;                                                  \
      double s = k[j] * (len - rest[j]) * inv;                                                         \
      (void)t;                                                                                         \
      if (DAMPED) {                                                                                    \
        const double dvx = v[2 * b] - v[2 * a];                                                        \
        const double dvy = v[2 * b + 1] - v[2 * a + 1];                                                \
        s += cs * (dvx * dx + dvy * dy) * inv * inv;                                                   \
      }                                                                                                \
      out[2 * TO[0]] += s * dx;                                                                        \
      out[2 * TO[0] + 1] += s * dy;                                                                    \
      out[2 * TO[1]] -= s * dx;                                                                        \
      out[2 * TO[1] + 1] -= s * dy;                                                                    \
    }                                                                                                  \
  }
MSS__SPRINGS_SCALAR(mss__springs_scalar_plain, 0, e)
MSS__SPRINGS_SCALAR(mss__springs_scalar_damped, 1, e)
MSS__SPRINGS_SCALAR(mss__springs_scalar_plain_to, 0, t)
MSS__SPRINGS_SCALAR(mss__springs_scalar_damped_to, 1, t)

#if defined(__SSE2__) && !defined(MSS_NO_SIMD)
#include <emmintrin.h>

/* 128-bit rows: force q added at row TO[ia] and subtracted at row TO[ib] */
#define MSS__ADD_SUB(TO, ia, ib, q)                                                          \
  do {                                                                                       \
    _mm_storeu_pd(out + 2 * TO[ia], _mm_add_pd(_mm_loadu_pd(out + 2 * TO[ia]), q));         \
    _mm_storeu_pd(out + 2 * TO[ib], _mm_sub_pd(_mm_loadu_pd(out + 2 * TO[ib]), q));         \
  } while (0)

/* Two springs per iteration over [j0, j1); returns the first spring it left
 * for the scalar loop. */
#define MSS__SPRINGS_PAIRS(NAME, DAMPED, TO)                                                            \
  static int32_t NAME(const mss_world* w, const double* restrict x, const double* restrict v,         \
                      double* restrict out, const int32_t* restrict targets, int32_t j0, int32_t j1) { \
    const int32_t* restrict ends = w->plan.ends;                                                       \
    const double* restrict rest = w->plan.rest;                                                        \
    const double* restrict k = w->plan.k;                                                              \
    const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();                                     \
    const __m128d cs = _mm_set1_pd(w->s.def.spring_damping);                                           \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    (void)targets;                                                                                     \
    for (j = j0; j + 1 < j1; j += 2) {                                                                 \
      const int32_t* e = ends + 2 * j;                                                                 \
      const int32_t* t = targets + 2 * j;                                                              \
      /* (dx, dy) of each spring, then transposed to (dx0, dx1), (dy0, dy1) */                         \
      const __m128d d0 = _mm_sub_pd(_mm_loadu_pd(x + 2 * e[1]), _mm_loadu_pd(x + 2 * e[0]));          \
      const __m128d d1 = _mm_sub_pd(_mm_loadu_pd(x + 2 * e[3]), _mm_loadu_pd(x + 2 * e[2]));          \
      const __m128d dx = _mm_unpacklo_pd(d0, d1), dy = _mm_unpackhi_pd(d0, d1);                        \
      const __m128d len = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)));             \
      const __m128d inv = _mm_and_pd(_mm_cmpgt_pd(len, zero), _mm_div_pd(one, len));                   \
      __m128d s = _mm_mul_pd(_mm_mul_pd(_mm_loadu_pd(k + j), _mm_sub_pd(len, _mm_loadu_pd(rest + j))), \
                             inv);                                                                     \
      (void)t;                                                                                         \
      if (DAMPED) {                                                                                    \
        const __m128d dv0 = _mm_sub_pd(_mm_loadu_pd(v + 2 * e[1]), _mm_loadu_pd(v + 2 * e[0]));       \
        const __m128d dv1 = _mm_sub_pd(_mm_loadu_pd(v + 2 * e[3]), _mm_loadu_pd(v + 2 * e[2]));       \
        const __m128d dot = _mm_add_pd(_mm_mul_pd(_mm_unpacklo_pd(dv0, dv1), dx),                      \
                                       _mm_mul_pd(_mm_unpackhi_pd(dv0, dv1), dy));                     \
        s = _mm_add_pd(s, _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(cs, dot), inv), inv));                      \
      }                                                                                                \
      MSS__ADD_SUB(TO, 0, 1, _mm_mul_pd(_mm_unpacklo_pd(s, s), d0));                                   \
      MSS__ADD_SUB(TO, 2, 3, _mm_mul_pd(_mm_unpackhi_pd(s, s), d1));                                   \
    }                                                                                                  \
    return j;                                                                                          \
  }
MSS__SPRINGS_PAIRS(mss__springs_pairs_plain, 0, e)
MSS__SPRINGS_PAIRS(mss__springs_pairs_damped, 1, e)
MSS__SPRINGS_PAIRS(mss__springs_pairs_plain_to, 0, t)
MSS__SPRINGS_PAIRS(mss__springs_pairs_damped_to, 1, t)

/* Four springs per iteration in AVX2 registers. The four lanes hold springs
 * (0, 2, 1, 3) of the group, the order the 128-bit halves of AVX2's unpack
 * give. */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define MSS__HAVE_QUADS 1

/* (q[2 i + 1] - q[2 i]) for the four springs at e, as (0, 1) and (2, 3) pairs */
#define MSS__DIFF4(q, e, d01, d23)                                                                    \
  do {                                                                                               \
    d01 = _mm256_sub_pd(_mm256_set_m128d(_mm_loadu_pd(q + 2 * e[3]), _mm_loadu_pd(q + 2 * e[1])),     \
                        _mm256_set_m128d(_mm_loadu_pd(q + 2 * e[2]), _mm_loadu_pd(q + 2 * e[0])));    \
    d23 = _mm256_sub_pd(_mm256_set_m128d(_mm_loadu_pd(q + 2 * e[7]), _mm_loadu_pd(q + 2 * e[5])),     \
                        _mm256_set_m128d(_mm_loadu_pd(q + 2 * e[6]), _mm_loadu_pd(q + 2 * e[4])));    \
  } while (0)

#define MSS__SPRINGS_QUADS(NAME, DAMPED, TO)                                                            \
  __attribute__((target("avx2"))) static int32_t NAME(const mss_world* w, const double* restrict x,   \
                                                      const double* restrict v, double* restrict out,  \
                                                      const int32_t* restrict targets, int32_t j0,     \
                                                      int32_t j1) {                                    \
    const int32_t* restrict ends = w->plan.ends;                                                       \
    const double* restrict rest = w->plan.rest;                                                        \
    const double* restrict k = w->plan.k;                                                              \
    const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();                               \
    const __m256d cs = _mm256_set1_pd(w->s.def.spring_damping);                                        \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    (void)targets;                                                                                     \
    for (j = j0; j + 3 < j1; j += 4) {                                                                 \
      const int32_t* e = ends + 2 * j;                                                                 \
      const int32_t* t = targets + 2 * j;                                                              \
      __m256d d01, d23;                                                                                \
      (void)t;                                                                                         \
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
          MSS__ADD_SUB(TO, 0, 1, _mm256_castpd256_pd128(f01));                                         \
          MSS__ADD_SUB(TO, 2, 3, _mm256_extractf128_pd(f01, 1));                                       \
          MSS__ADD_SUB(TO, 4, 5, _mm256_castpd256_pd128(f23));                                         \
          MSS__ADD_SUB(TO, 6, 7, _mm256_extractf128_pd(f23, 1));                                       \
        }                                                                                              \
      }                                                                                                \
    }                                                                                                  \
    return j;                                                                                          \
  }
MSS__SPRINGS_QUADS(mss__springs_quads_plain, 0, e)
MSS__SPRINGS_QUADS(mss__springs_quads_damped, 1, e)
MSS__SPRINGS_QUADS(mss__springs_quads_plain_to, 0, t)
MSS__SPRINGS_QUADS(mss__springs_quads_damped_to, 1, t)

/* A run, eight springs per iteration in AVX-512 registers (with UNIFORM,
 * one stiffness and one rest length for all, held in registers): plan springs
 * [j0, j1) with ends a0 + t and a0 + d + t (t = j - j0), so their rows are
 * contiguous and are read and written as such, four rows per register.
 * Unpacking the two registers of a group gives the lanes springs (0, 4, 1,
 * 5, 2, 6, 3, 7). Where the b rows of a group overlap its a rows (d < 8)
 * the b rows are written first: a particle that is end b of spring t - d
 * and end a of spring t gets the two forces in spring order, as the scalar
 * loop adds them. For d = 1 (a chain: each spring's end b is the next
 * one's end a) the group's b forces are its a forces shifted by one row,
 * the row shifted out carried to the next group, so each row of the group
 * is read and written once: (f - F[t - 1]) + F[t], the same two additions
 * in the same order, and no load waits on the store before it. Returns the
 * first spring it left (its rows complete: the carry is added). */
#define MSS__TARGET512 __attribute__((target("avx512f")))
#define MSS__ROWS_RMW(q, op, f)                                        \
  do {                                                                 \
    _mm512_storeu_pd(q, op(_mm512_loadu_pd(q), (f)[0]));               \
    _mm512_storeu_pd((q) + 8, op(_mm512_loadu_pd((q) + 8), (f)[1]));   \
  } while (0)
#define MSS__SPRINGS_RUN(NAME, DAMPED, UNIFORM)                                                                \
  MSS__TARGET512 static int32_t NAME(const mss_world* w, const double* restrict x,                      \
                                     const double* restrict v, double* restrict out, int32_t j0,        \
                                     int32_t j1) {                                                     \
    const double* restrict rest = w->plan.rest;                                                        \
    const double* restrict k = w->plan.k;                                                              \
    const int32_t a0 = w->plan.ends[2 * j0], d = w->plan.ends[2 * j0 + 1] - a0;                        \
    const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();                               \
    const __m512d cs = _mm512_set1_pd(w->s.def.spring_damping);                                        \
    const __m512i lanes = _mm512_set_epi64(7, 3, 6, 2, 5, 1, 4, 0);                                    \
    __m512d carry = _mm512_setzero_pd(); /* d = 1: the last row's b force, +0 before the first group */ \
    int32_t j;                                                                                         \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    for (j = j0; j + 7 < j1; j += 8) {                                                                 \
      const size_t ra = 2 * ((size_t)a0 + (size_t)(j - j0)), rb = ra + 2 * (size_t)d;                  \
      const __m512d d0 = _mm512_sub_pd(_mm512_loadu_pd(x + rb), _mm512_loadu_pd(x + ra));              \
      const __m512d d1 = _mm512_sub_pd(_mm512_loadu_pd(x + rb + 8), _mm512_loadu_pd(x + ra + 8));      \
      const __m512d dx = _mm512_unpacklo_pd(d0, d1), dy = _mm512_unpackhi_pd(d0, d1);                  \
      const __m512d len = _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy))); \
      const __m512d inv = _mm512_maskz_div_pd(_mm512_cmp_pd_mask(len, zero, _CMP_GT_OQ), one, len);    \
      const __m512d kk = UNIFORM ? _mm512_set1_pd(k[j0]) : _mm512_permutexvar_pd(lanes, _mm512_loadu_pd(k + j)); \
      const __m512d rr = UNIFORM ? _mm512_set1_pd(rest[j0]) : _mm512_permutexvar_pd(lanes, _mm512_loadu_pd(rest + j)); \
      __m512d s = _mm512_mul_pd(_mm512_mul_pd(kk, _mm512_sub_pd(len, rr)), inv);                       \
      __m512d f[2];                                                                                    \
      if (DAMPED) {                                                                                    \
        const __m512d v0 = _mm512_sub_pd(_mm512_loadu_pd(v + rb), _mm512_loadu_pd(v + ra));            \
        const __m512d v1 = _mm512_sub_pd(_mm512_loadu_pd(v + rb + 8), _mm512_loadu_pd(v + ra + 8));    \
        const __m512d dot = _mm512_add_pd(_mm512_mul_pd(_mm512_unpacklo_pd(v0, v1), dx),               \
                                          _mm512_mul_pd(_mm512_unpackhi_pd(v0, v1), dy));              \
        s = _mm512_add_pd(s, _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(cs, dot), inv), inv));          \
      }                                                                                                \
      f[0] = _mm512_mul_pd(_mm512_unpacklo_pd(s, s), d0);                                              \
      f[1] = _mm512_mul_pd(_mm512_unpackhi_pd(s, s), d1);                                              \
      if (d == 1) {                                                                                    \
        const __m512i c_ = _mm512_castpd_si512(carry);                                                 \
        const __m512i f0_ = _mm512_castpd_si512(f[0]), f1_ = _mm512_castpd_si512(f[1]);                 \
        const __m512d b[2] = {_mm512_castsi512_pd(_mm512_alignr_epi64(f0_, c_, 6)),                     \
                              _mm512_castsi512_pd(_mm512_alignr_epi64(f1_, f0_, 6))};                   \
        _mm512_storeu_pd(out + ra, _mm512_add_pd(_mm512_sub_pd(_mm512_loadu_pd(out + ra), b[0]), f[0])); \
        _mm512_storeu_pd(out + ra + 8, _mm512_add_pd(_mm512_sub_pd(_mm512_loadu_pd(out + ra + 8), b[1]), f[1])); \
        carry = f[1];                                                                                  \
      } else if (d < 8) {                                                                              \
        MSS__ROWS_RMW(out + rb, _mm512_sub_pd, f);                                                     \
        MSS__ROWS_RMW(out + ra, _mm512_add_pd, f);                                                     \
      } else {                                                                                         \
        MSS__ROWS_RMW(out + ra, _mm512_add_pd, f);                                                     \
        MSS__ROWS_RMW(out + rb, _mm512_sub_pd, f);                                                     \
      }                                                                                                \
    }                                                                                                  \
    if (d == 1 && j > j0) {                                                                            \
      /* the last group's last spring on its end b, the row after the group */                        \
      double* q = out + 2 * ((size_t)a0 + (size_t)(j - j0));                                           \
      _mm_storeu_pd(q, _mm_sub_pd(_mm_loadu_pd(q), _mm256_extractf128_pd(_mm512_extractf64x4_pd(carry, 1), 1))); \
    }                                                                                                  \
    return j;                                                                                          \
  }
MSS__SPRINGS_RUN(mss__springs_run_plain, 0, 0)
MSS__SPRINGS_RUN(mss__springs_run_damped, 1, 0)
MSS__SPRINGS_RUN(mss__springs_run_plain_uniform, 0, 1)
MSS__SPRINGS_RUN(mss__springs_run_damped_uniform, 1, 1)

/* A run, four springs per iteration in AVX2 registers (mss__springs_run's
 * plan, two rows per register): unpacking gives the lanes springs (0, 2, 1,
 * 3), as in the quads' loop. Where the b rows of a group overlap its a rows
 * (d < 4) the b rows are written first, and for d = 1 the b forces are the
 * a forces shifted by one row with a carry, as in the AVX-512 loop above:
 * the same additions in the same order as the scalar loop. */
#define MSS__ROWS_RMW4(q, op, f)                                       \
  do {                                                                 \
    _mm256_storeu_pd(q, op(_mm256_loadu_pd(q), (f)[0]));               \
    _mm256_storeu_pd((q) + 4, op(_mm256_loadu_pd((q) + 4), (f)[1]));   \
  } while (0)
/* A group's geometry: the rows' differences d0, d1 (springs (0, 1) and
 * (2, 3)), their x and y parts dx, dy, the lengths and their inverses,
 * lanes (0, 2, 1, 3). */
#define MSS__RUN4_GEOMETRY(ra, rb, d0, d1, dx, dy, len, inv)                                             \
  do {                                                                                                  \
    d0 = _mm256_sub_pd(_mm256_loadu_pd(x + (rb)), _mm256_loadu_pd(x + (ra)));                          \
    d1 = _mm256_sub_pd(_mm256_loadu_pd(x + (rb) + 4), _mm256_loadu_pd(x + (ra) + 4));                  \
    dx = _mm256_unpacklo_pd(d0, d1);                                                                    \
    dy = _mm256_unpackhi_pd(d0, d1);                                                                    \
    len = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)));                  \
    inv = _mm256_and_pd(_mm256_cmp_pd(len, zero, _CMP_GT_OQ), _mm256_div_pd(one, len));                 \
  } while (0)
/* The loop is pipelined by hand: each iteration starts the next group's
 * square root and division before it finishes its own group, so the
 * divider's latency is hidden behind a group's other work (the same
 * operations on the same values: the same bits). */
#define MSS__SPRINGS_RUN4(NAME, DAMPED, UNIFORM)                                                               \
  __attribute__((target("avx2"))) static int32_t NAME(const mss_world* w, const double* restrict x,   \
                                                      const double* restrict v, double* restrict out,  \
                                                      int32_t j0, int32_t j1) {                        \
    const double* restrict rest = w->plan.rest;                                                        \
    const double* restrict k = w->plan.k;                                                              \
    const int32_t a0 = w->plan.ends[2 * j0], d = w->plan.ends[2 * j0 + 1] - a0;                        \
    const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();                               \
    const __m256d cs = _mm256_set1_pd(w->s.def.spring_damping);                                        \
    __m256d carry = _mm256_setzero_pd(); /* d = 1: the last row's b force, +0 before the first group */ \
    __m256d d0 = zero, d1 = zero, ex = zero, ey = zero, len = zero, inv = zero;                        \
    int32_t j = j0;                                                                                    \
    (void)v;                                                                                           \
    (void)cs;                                                                                          \
    if (j + 3 < j1) MSS__RUN4_GEOMETRY(2 * (size_t)a0, 2 * ((size_t)a0 + (size_t)d), d0, d1, ex, ey, len, inv); \
    for (; j + 3 < j1; j += 4) {                                                                       \
      const size_t ra = 2 * ((size_t)a0 + (size_t)(j - j0)), rb = ra + 2 * (size_t)d;                  \
      const __m256d c0 = d0, c1 = d1, dx = ex, dy = ey, clen = len, cinv = inv;                        \
      const __m256d kk = UNIFORM ? _mm256_set1_pd(k[j0]) : _mm256_permute4x64_pd(_mm256_loadu_pd(k + j), 0xD8); \
      const __m256d rr = UNIFORM ? _mm256_set1_pd(rest[j0]) : _mm256_permute4x64_pd(_mm256_loadu_pd(rest + j), 0xD8); \
      __m256d s, f[2];                                                                                 \
      if (j + 7 < j1) MSS__RUN4_GEOMETRY(ra + 8, rb + 8, d0, d1, ex, ey, len, inv);                    \
      s = _mm256_mul_pd(_mm256_mul_pd(kk, _mm256_sub_pd(clen, rr)), cinv);                             \
      if (DAMPED) {                                                                                    \
        const __m256d v0 = _mm256_sub_pd(_mm256_loadu_pd(v + rb), _mm256_loadu_pd(v + ra));            \
        const __m256d v1 = _mm256_sub_pd(_mm256_loadu_pd(v + rb + 4), _mm256_loadu_pd(v + ra + 4));    \
        const __m256d dot = _mm256_add_pd(_mm256_mul_pd(_mm256_unpacklo_pd(v0, v1), dx),               \
                                          _mm256_mul_pd(_mm256_unpackhi_pd(v0, v1), dy));              \
        s = _mm256_add_pd(s, _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(cs, dot), cinv), cinv));        \
      }                                                                                                \
      f[0] = _mm256_mul_pd(_mm256_unpacklo_pd(s, s), c0);                                              \
      f[1] = _mm256_mul_pd(_mm256_unpackhi_pd(s, s), c1);                                              \
      if (d == 1) {                                                                                    \
        const __m256d b0 = _mm256_permute2f128_pd(carry, f[0], 0x21);                                  \
        const __m256d b1 = _mm256_permute2f128_pd(f[0], f[1], 0x21);                                   \
        _mm256_storeu_pd(out + ra, _mm256_add_pd(_mm256_sub_pd(_mm256_loadu_pd(out + ra), b0), f[0])); \
        _mm256_storeu_pd(out + ra + 4, _mm256_add_pd(_mm256_sub_pd(_mm256_loadu_pd(out + ra + 4), b1), f[1])); \
        carry = f[1];                                                                                  \
      } else if (d < 4) {                                                                              \
        MSS__ROWS_RMW4(out + rb, _mm256_sub_pd, f);                                                    \
        MSS__ROWS_RMW4(out + ra, _mm256_add_pd, f);                                                    \
      } else {                                                                                         \
        MSS__ROWS_RMW4(out + ra, _mm256_add_pd, f);                                                    \
        MSS__ROWS_RMW4(out + rb, _mm256_sub_pd, f);                                                    \
      }                                                                                                \
    }                                                                                                  \
    if (d == 1 && j > j0) {                                                                            \
      /* the last group's last spring on its end b, the row after the group */                        \
      double* q = out + 2 * ((size_t)a0 + (size_t)(j - j0));                                           \
      _mm_storeu_pd(q, _mm_sub_pd(_mm_loadu_pd(q), _mm256_extractf128_pd(carry, 1)));                 \
    }                                                                                                  \
    return j;                                                                                          \
  }
MSS__SPRINGS_RUN4(mss__springs_run4_plain, 0, 0)
MSS__SPRINGS_RUN4(mss__springs_run4_damped, 1, 0)
MSS__SPRINGS_RUN4(mss__springs_run4_plain_uniform, 0, 1)
MSS__SPRINGS_RUN4(mss__springs_run4_damped_uniform, 1, 1)
#endif
#endif

/* 3 when this CPU runs AVX-512 (the runs' loop), 2 AVX2, 1 SSE2, 0 the
 * scalar loop alone; tests cap it to compare the paths (mss__set_simd_level). */
static int mss__simd_cap = 0;
void mss__set_simd_level(int level) { mss__simd_cap = level; }
static int mss__simd_level(void) {
#if defined(MSS__HAVE_QUADS)
  const int cpu = __builtin_cpu_supports("avx512f") ? 3 : __builtin_cpu_supports("avx2") ? 2 : 1;
#elif defined(__SSE2__) && !defined(MSS_NO_SIMD)
  const int cpu = 1;
#else
  const int cpu = 0;
#endif
  return mss__simd_cap && mss__simd_cap < cpu ? mss__simd_cap : cpu;
}

bool mss__simd_wide(void) { return mss__simd_level() >= 3; }
bool mss__simd_avx2(void) { return mss__simd_level() >= 2; }

/* Springs [j0, j1) of one variant (plain, damped, plain_to, damped_to) on
 * the widest loop the level allows, each leaving its remainder to the next
 * narrower one. */
#if defined(MSS__HAVE_QUADS)
#define MSS__SPRINGS(NAME)                                                          \
  do {                                                                                  \
    const int level_ = mss__simd_level();                                               \
    int32_t j_ = j0;                                                                    \
    if (level_ >= 2) j_ = mss__springs_quads_##NAME(w, x, v, f, targets, j_, j1);       \
    if (level_ >= 1) j_ = mss__springs_pairs_##NAME(w, x, v, f, targets, j_, j1);       \
    mss__springs_scalar_##NAME(w, x, v, f, targets, j_, j1);                            \
  } while (0)
#elif defined(__SSE2__) && !defined(MSS_NO_SIMD)
#define MSS__SPRINGS(NAME)                                                                              \
  mss__springs_scalar_##NAME(w, x, v, f, targets,                                                       \
                             mss__simd_level() ? mss__springs_pairs_##NAME(w, x, v, f, targets, j0, j1) : j0, j1)
#else
#define MSS__SPRINGS(NAME) ((void)mss__simd_level(), mss__springs_scalar_##NAME(w, x, v, f, targets, j0, j1))
#endif

void mss__spring_scatter(const mss_world* w, const double* x, const double* v, double* f, const int32_t* to,
                         int32_t j0, int32_t j1) {
  const bool damped = w->s.def.spring_damping > 0.0;
  /* the loops writing to the ends never read targets; they get the ends, so
   * no offset is ever taken from a null pointer */
  const int32_t* targets = to ? to : w->plan.ends;
  if (j1 <= j0) return;
  if (!to) {
    if (damped) {
      MSS__SPRINGS(damped);
    } else {
      MSS__SPRINGS(plain);
    }
  } else if (damped) {
    MSS__SPRINGS(damped_to);
  } else {
    MSS__SPRINGS(plain_to);
  }
}

#if defined(MSS__HAVE_QUADS)
typedef int32_t mss__run_loop(const mss_world*, const double*, const double*, double*, int32_t, int32_t);
#endif

void mss__spring_segments(const mss_world* w, const double* x, const double* v, double* f, const int32_t* targets,
                          int32_t s0, int32_t s1) {
  const mss__plan* pl = &w->plan;
  int32_t s;
#if defined(MSS__HAVE_QUADS)
  /* the run loops, AVX-512 and AVX2, by [uniform][damped] */
  static mss__run_loop* const run8[2][2] = {{mss__springs_run_plain, mss__springs_run_damped},
                                            {mss__springs_run_plain_uniform, mss__springs_run_damped_uniform}};
  static mss__run_loop* const run4[2][2] = {{mss__springs_run4_plain, mss__springs_run4_damped},
                                            {mss__springs_run4_plain_uniform, mss__springs_run4_damped_uniform}};
  const bool damped = w->s.def.spring_damping > 0.0;
  const int level = mss__simd_level();
  for (s = s0; s < s1; s++) {
    int32_t j0 = pl->seg_j[s];
    const int32_t j1 = pl->seg_j[s + 1];
    if (pl->seg_run[s] && level >= 2) {
      j0 = (level >= 3 ? run8 : run4)[pl->seg_run[s] == 2][damped](w, x, v, f, j0, j1);
      mss__spring_scatter(w, x, v, f, NULL, j0, j1); /* the run's last springs */
    } else {
      mss__spring_scatter(w, x, v, f, pl->seg_run[s] ? NULL : targets, j0, j1);
    }
  }
#else
  for (s = s0; s < s1; s++) mss__spring_scatter(w, x, v, f, pl->seg_run[s] ? NULL : targets, pl->seg_j[s], pl->seg_j[s + 1]);
#endif
}

/* ---- the external forces --------------------------------------------------- */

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

/* ---- the parts of several threads ------------------------------------------- */

void mss__slots_clear(const mss_world* w, double* f, int32_t part) {
  const mss__plan* pl = &w->plan;
  int32_t s;
  /* -0, so each slot holds its force exactly */
  for (s = pl->part_slot[part]; s < pl->part_slot[part + 1]; s++) {
    f[2 * ((size_t)w->s.n_particles + s)] = -0.0;
    f[2 * ((size_t)w->s.n_particles + s) + 1] = -0.0;
  }
}

void mss__forces_part(const mss_world* w, const double* x, const double* v, double* f, int32_t part) {
  const mss__plan* pl = &w->plan;
  mss__slots_clear(w, f, part);
  mss__spring_segments(w, x, v, f, pl->parts > 1 ? pl->targets : NULL, pl->block_seg[pl->part_block[part]],
                       pl->block_seg[pl->part_block[part + 1]]);
}

void mss__forces_boundary(const mss_world* w, double* f, int32_t k) {
  const mss__plan* pl = &w->plan;
  const int32_t p = pl->boundary[k];
  double fx = f[2 * p], fy = f[2 * p + 1];
  int32_t s;
  for (s = pl->slot_off[k]; s < pl->slot_off[k + 1]; s++) {
    fx += f[2 * pl->slots[s]];
    fy += f[2 * pl->slots[s] + 1];
  }
  f[2 * p] = fx;
  f[2 * p + 1] = fy;
}

void mss__forces_one_thread(const mss_world* w, const double* x, const double* v, double* f) {
  mss__external_forces(w, v, f, 0, w->s.n_particles);
  mss__spring_segments(w, x, v, f, NULL, 0, w->plan.block_seg[w->plan.part_block[w->plan.parts]]);
}

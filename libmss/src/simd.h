/* SPDX-License-Identifier: MIT */
/* The one vector type of the hot loops: a float64 vector of MSS_W lanes,
 * its masks, and the few data movements the loops need, for one target,
 * chosen by MSS__SIMD_TARGET when kernels.c is compiled (libmss/CMakeLists.txt
 * compiles it once per target; kernels_dispatch.c picks one at run time).
 * Intrinsics appear in this file alone.
 *
 * Every arithmetic operation is one correctly rounded IEEE operation per lane
 * (add, sub, mul, div, sqrt), never fused (the kernels are compiled with
 * -ffp-contract=off), so a lane computes the bits the scalar target computes
 * for the same expression. min keeps the second operand where either is NaN,
 * on every target (x86's rule).
 *
 * Rows and pairs: a particle's or a spring's (x, y) is a row of two doubles.
 * A group of MSS_W rows is held in two vectors, lo and hi, the 2 MSS_W
 * doubles in memory order (for MSS_W = 1, lo is the x and hi the y of the one
 * row). unzip turns a group of rows into a vector of x's and one of y's, one
 * lane per row, in an order P of the target's (the order its unpack
 * instructions give); load_p loads MSS_W consecutive values in that order,
 * and spread_p turns a vector in order P back into rows, each lane twice.
 * The emulated targets use the P of the real target of their width, so the
 * same kernel logic is tested lane for lane on any CPU. */
#ifndef MSS_SIMD_H
#define MSS_SIMD_H

#include <stdint.h>
#include <string.h>

#define MSS__SIMD_SCALAR 1
#define MSS__SIMD_SSE2 2
#define MSS__SIMD_AVX2 3
#define MSS__SIMD_AVX512 4
#define MSS__SIMD_NEON 5
#define MSS__SIMD_EMU4 6
#define MSS__SIMD_EMU8 7

#if !defined(MSS__SIMD_TARGET)
#error "simd.h: MSS__SIMD_TARGET names the target (libmss/CMakeLists.txt)"
#endif

#if defined(__GNUC__) || defined(__clang__)
#define MSS__VI static inline __attribute__((always_inline))
#else
#define MSS__VI static inline
#endif

#if MSS__SIMD_TARGET == MSS__SIMD_SCALAR || MSS__SIMD_TARGET == MSS__SIMD_EMU4 || MSS__SIMD_TARGET == MSS__SIMD_EMU8
/* plain C: a row is a struct of two doubles; no streaming stores */
typedef struct mss_r {
  double x, y;
} mss_r;
MSS__VI mss_r mss_r_load(const double* p) {
  mss_r r;
  r.x = p[0];
  r.y = p[1];
  return r;
}
MSS__VI void mss_r_store(double* p, mss_r r) {
  p[0] = r.x;
  p[1] = r.y;
}
MSS__VI mss_r mss_r_add(mss_r a, mss_r b) {
  a.x += b.x;
  a.y += b.y;
  return a;
}
MSS__VI mss_r mss_r_sub(mss_r a, mss_r b) {
  a.x -= b.x;
  a.y -= b.y;
  return a;
}
MSS__VI void mss_stream_fence(void) {}
#endif

/* ======================================================================= */
#if MSS__SIMD_TARGET == MSS__SIMD_SCALAR
/* One lane: plain doubles. */
#define MSS_W 1
typedef double mss_v;
typedef int mss_m;
MSS__VI mss_v mss_v_load(const double* p) { return *p; }
MSS__VI void mss_v_store(double* p, mss_v a) { *p = a; }
MSS__VI mss_v mss_v_set1(double a) { return a; }
MSS__VI mss_v mss_v_add(mss_v a, mss_v b) { return a + b; }
MSS__VI mss_v mss_v_sub(mss_v a, mss_v b) { return a - b; }
MSS__VI mss_v mss_v_mul(mss_v a, mss_v b) { return a * b; }
MSS__VI mss_v mss_v_div(mss_v a, mss_v b) { return a / b; }
MSS__VI mss_v mss_v_sqrt(mss_v a) { return __builtin_sqrt(a); }
MSS__VI mss_v mss_v_min(mss_v a, mss_v b) { return a < b ? a : b; }
MSS__VI mss_v mss_v_and(mss_m m, mss_v a) { return m ? a : 0.0; }
MSS__VI mss_v mss_v_blend(mss_m m, mss_v a, mss_v b) { return m ? b : a; }
MSS__VI mss_m mss_m_gt(mss_v a, mss_v b) { return a > b; }
MSS__VI mss_m mss_m_eq(mss_v a, mss_v b) { return a == b; }
MSS__VI mss_m mss_m_ngt(mss_v a, mss_v b) { return !(a > b); }
MSS__VI mss_m mss_m_nge(mss_v a, mss_v b) { return !(a >= b); }
MSS__VI mss_m mss_m_nle(mss_v a, mss_v b) { return !(a <= b); }
MSS__VI mss_m mss_m_nlt(mss_v a, mss_v b) { return !(a < b); }
MSS__VI mss_m mss_m_ne(mss_v a, mss_v b) { return !(a == b); }
MSS__VI mss_m mss_m_or(mss_m a, mss_m b) { return a | b; }
MSS__VI mss_m mss_m_and(mss_m a, mss_m b) { return a & b; }
MSS__VI mss_m mss_m_none(void) { return 0; }
MSS__VI int mss_m_any(mss_m m) { return m != 0; }
MSS__VI mss_m mss_m_bits(mss_v a) {
  uint64_t u;
  memcpy(&u, &a, sizeof u);
  return u != 0;
}
MSS__VI mss_v mss_v_u8(const uint8_t* p) { return (double)p[0]; }
MSS__VI void mss_v_pair(double a, double b, mss_v* lo, mss_v* hi) {
  *lo = a;
  *hi = b;
}
MSS__VI void mss_v_spread(mss_v a, mss_v* lo, mss_v* hi) { *lo = *hi = a; }
MSS__VI void mss_v_unzip(mss_v lo, mss_v hi, mss_v* xs, mss_v* ys) {
  *xs = lo;
  *ys = hi;
}
MSS__VI mss_v mss_v_load_p(const double* p) { return *p; }
MSS__VI void mss_v_spread_p(mss_v a, mss_v* lo, mss_v* hi) { *lo = *hi = a; }
MSS__VI void mss_v_pair_sum(mss_v lo, mss_v hi, mss_v* slo, mss_v* shi) { *slo = *shi = lo + hi; }
MSS__VI void mss_v_shift_rows(mss_v p0, mss_v p1, mss_v c0, mss_v c1, mss_v* b0, mss_v* b1) {
  (void)c0;
  (void)c1;
  *b0 = p0;
  *b1 = p1;
}
MSS__VI mss_r mss_v_last_row(mss_v lo, mss_v hi) {
  mss_r r;
  r.x = lo;
  r.y = hi;
  return r;
}
MSS__VI void mss_v_fold_min(mss_v lo, mss_v hi, double* mx, double* my) {
  *mx = lo;
  *my = hi;
}
MSS__VI void mss_v_gather_rows(const double* base, const int32_t* idx, int stride, mss_v* lo, mss_v* hi) {
  (void)stride;
  *lo = base[2 * (size_t)idx[0]];
  *hi = base[2 * (size_t)idx[0] + 1];
}
MSS__VI void mss_v_scatter_rows(double* out, const int32_t* to, mss_v lo, mss_v hi) {
  double* qa = out + 2 * (size_t)to[0];
  double* qb = out + 2 * (size_t)to[1];
  qa[0] += lo;
  qa[1] += hi;
  qb[0] -= lo;
  qb[1] -= hi;
}
MSS__VI void mss_v_stream(double* p, mss_v a) { *p = a; }

/* ======================================================================= */
#elif MSS__SIMD_TARGET == MSS__SIMD_EMU4 || MSS__SIMD_TARGET == MSS__SIMD_EMU8
/* Plain arrays of 4 or 8 lanes, on any CPU: the wide targets' logic (their
 * lane order P, masks, tails and carries) without their instructions. */
#if MSS__SIMD_TARGET == MSS__SIMD_EMU4
#define MSS_W 4
#else
#define MSS_W 8
#endif
#define MSS__H (MSS_W / 2)
typedef struct mss_v {
  double l[MSS_W];
} mss_v;
typedef unsigned mss_m; /* bit i: lane i */
#define MSS__EACH(i) for (i = 0; i < MSS_W; i++)
/* lane 2 q + h of an unzipped vector holds row q + h W/2 */
#define MSS__P(lane) ((lane) / 2 + ((lane) % 2) * MSS__H)
MSS__VI mss_v mss_v_load(const double* p) {
  mss_v r;
  memcpy(r.l, p, sizeof r.l);
  return r;
}
MSS__VI void mss_v_store(double* p, mss_v a) { memcpy(p, a.l, sizeof a.l); }
MSS__VI mss_v mss_v_set1(double a) {
  mss_v r;
  int i;
  MSS__EACH(i) r.l[i] = a;
  return r;
}
#define MSS__EMU_OP(name, expr)                \
  MSS__VI mss_v name(mss_v a, mss_v b) {       \
    mss_v r;                                   \
    int i;                                     \
    MSS__EACH(i) r.l[i] = expr;                \
    return r;                                  \
  }
MSS__EMU_OP(mss_v_add, a.l[i] + b.l[i])
MSS__EMU_OP(mss_v_sub, a.l[i] - b.l[i])
MSS__EMU_OP(mss_v_mul, a.l[i] * b.l[i])
MSS__EMU_OP(mss_v_div, a.l[i] / b.l[i])
MSS__EMU_OP(mss_v_min, a.l[i] < b.l[i] ? a.l[i] : b.l[i])
#undef MSS__EMU_OP
MSS__VI mss_v mss_v_sqrt(mss_v a) {
  int i;
  MSS__EACH(i) a.l[i] = __builtin_sqrt(a.l[i]);
  return a;
}
MSS__VI mss_v mss_v_and(mss_m m, mss_v a) {
  int i;
  MSS__EACH(i) a.l[i] = (m >> i) & 1u ? a.l[i] : 0.0;
  return a;
}
MSS__VI mss_v mss_v_blend(mss_m m, mss_v a, mss_v b) {
  int i;
  MSS__EACH(i) a.l[i] = (m >> i) & 1u ? b.l[i] : a.l[i];
  return a;
}
#define MSS__EMU_CMP(name, expr)               \
  MSS__VI mss_m name(mss_v a, mss_v b) {       \
    mss_m m = 0;                               \
    int i;                                     \
    MSS__EACH(i) m |= (unsigned)(expr) << i;   \
    return m;                                  \
  }
MSS__EMU_CMP(mss_m_gt, a.l[i] > b.l[i])
MSS__EMU_CMP(mss_m_eq, a.l[i] == b.l[i])
MSS__EMU_CMP(mss_m_ngt, !(a.l[i] > b.l[i]))
MSS__EMU_CMP(mss_m_nge, !(a.l[i] >= b.l[i]))
MSS__EMU_CMP(mss_m_nle, !(a.l[i] <= b.l[i]))
MSS__EMU_CMP(mss_m_nlt, !(a.l[i] < b.l[i]))
MSS__EMU_CMP(mss_m_ne, !(a.l[i] == b.l[i]))
#undef MSS__EMU_CMP
MSS__VI mss_m mss_m_or(mss_m a, mss_m b) { return a | b; }
MSS__VI mss_m mss_m_and(mss_m a, mss_m b) { return a & b; }
MSS__VI mss_m mss_m_none(void) { return 0; }
MSS__VI int mss_m_any(mss_m m) { return m != 0; }
MSS__VI mss_m mss_m_bits(mss_v a) {
  mss_m m = 0;
  int i;
  MSS__EACH(i) {
    uint64_t u;
    memcpy(&u, &a.l[i], sizeof u);
    m |= (unsigned)(u != 0) << i;
  }
  return m;
}
MSS__VI mss_v mss_v_u8(const uint8_t* p) {
  mss_v r;
  int i;
  MSS__EACH(i) r.l[i] = (double)p[i];
  return r;
}
MSS__VI void mss_v_pair(double a, double b, mss_v* lo, mss_v* hi) {
  int i;
  MSS__EACH(i) lo->l[i] = hi->l[i] = i % 2 ? b : a;
}
MSS__VI void mss_v_spread(mss_v a, mss_v* lo, mss_v* hi) {
  int i;
  MSS__EACH(i) {
    lo->l[i] = a.l[i / 2];
    hi->l[i] = a.l[MSS__H + i / 2];
  }
}
MSS__VI void mss_v_unzip(mss_v lo, mss_v hi, mss_v* xs, mss_v* ys) {
  int i;
  MSS__EACH(i) {
    const int row = MSS__P(i);
    const double* q = row < MSS__H ? lo.l + 2 * row : hi.l + 2 * (row - MSS__H);
    xs->l[i] = q[0];
    ys->l[i] = q[1];
  }
}
MSS__VI mss_v mss_v_load_p(const double* p) {
  mss_v r;
  int i;
  MSS__EACH(i) r.l[i] = p[MSS__P(i)];
  return r;
}
MSS__VI void mss_v_spread_p(mss_v a, mss_v* lo, mss_v* hi) {
  int i;
  /* row q's lane is 2 q (rows below W/2) or 2 (q - W/2) + 1 */
  MSS__EACH(i) {
    lo->l[i] = a.l[2 * (i / 2)];
    hi->l[i] = a.l[2 * (i / 2) + 1];
  }
}
MSS__VI void mss_v_pair_sum(mss_v lo, mss_v hi, mss_v* slo, mss_v* shi) {
  int i;
  MSS__EACH(i) {
    slo->l[i] = lo.l[i] + lo.l[i ^ 1];
    shi->l[i] = hi.l[i] + hi.l[i ^ 1];
  }
}
MSS__VI void mss_v_shift_rows(mss_v p0, mss_v p1, mss_v c0, mss_v c1, mss_v* b0, mss_v* b1) {
  double all[3 * MSS_W];
  (void)p0;
  memcpy(all, p1.l + MSS_W - 2, 2 * sizeof(double));
  memcpy(all + 2, c0.l, sizeof c0.l);
  memcpy(all + 2 + MSS_W, c1.l, sizeof c1.l);
  memcpy(b0->l, all, sizeof b0->l);
  memcpy(b1->l, all + MSS_W, sizeof b1->l);
}
MSS__VI mss_r mss_v_last_row(mss_v lo, mss_v hi) {
  mss_r r;
  (void)lo;
  r.x = hi.l[MSS_W - 2];
  r.y = hi.l[MSS_W - 1];
  return r;
}
MSS__VI void mss_v_fold_min(mss_v lo, mss_v hi, double* mx, double* my) {
  const mss_v m = mss_v_min(lo, hi);
  double x = m.l[0], y = m.l[1];
  int i;
  for (i = 2; i < MSS_W; i += 2) {
    x = m.l[i] < x ? m.l[i] : x;
    y = m.l[i + 1] < y ? m.l[i + 1] : y;
  }
  *mx = x;
  *my = y;
}
MSS__VI void mss_v_gather_rows(const double* base, const int32_t* idx, int stride, mss_v* lo, mss_v* hi) {
  int i;
  for (i = 0; i < MSS__H; i++) {
    memcpy(lo->l + 2 * i, base + 2 * (size_t)idx[i * stride], 2 * sizeof(double));
    memcpy(hi->l + 2 * i, base + 2 * (size_t)idx[(i + MSS__H) * stride], 2 * sizeof(double));
  }
}
MSS__VI void mss_v_scatter_rows(double* out, const int32_t* to, mss_v lo, mss_v hi) {
  int i;
  for (i = 0; i < MSS_W; i++) {
    const double* f = i < MSS__H ? lo.l + 2 * i : hi.l + 2 * (i - MSS__H);
    double* qa = out + 2 * (size_t)to[2 * i];
    double* qb = out + 2 * (size_t)to[2 * i + 1];
    qa[0] += f[0];
    qa[1] += f[1];
    qb[0] -= f[0];
    qb[1] -= f[1];
  }
}
MSS__VI void mss_v_stream(double* p, mss_v a) { mss_v_store(p, a); }
#undef MSS__EACH
#undef MSS__P

/* ======================================================================= */
#elif MSS__SIMD_TARGET == MSS__SIMD_SSE2 || MSS__SIMD_TARGET == MSS__SIMD_AVX2 || \
    MSS__SIMD_TARGET == MSS__SIMD_AVX512
#include <immintrin.h>
/* x86-64: the row type is SSE2's, part of every x86-64 CPU */
typedef __m128d mss_r;
MSS__VI mss_r mss_r_load(const double* p) { return _mm_loadu_pd(p); }
MSS__VI void mss_r_store(double* p, mss_r r) { _mm_storeu_pd(p, r); }
MSS__VI mss_r mss_r_add(mss_r a, mss_r b) { return _mm_add_pd(a, b); }
MSS__VI mss_r mss_r_sub(mss_r a, mss_r b) { return _mm_sub_pd(a, b); }
/* spring i's force f at its rows: + at to[0], - at to[1] */
MSS__VI void mss__row_add_sub(double* out, const int32_t* to, mss_r f) {
  double* qa = out + 2 * (size_t)to[0];
  double* qb = out + 2 * (size_t)to[1];
  mss_r_store(qa, mss_r_add(mss_r_load(qa), f));
  mss_r_store(qb, mss_r_sub(mss_r_load(qb), f));
}
MSS__VI void mss_stream_fence(void) { _mm_sfence(); }

#if MSS__SIMD_TARGET == MSS__SIMD_SSE2
#define MSS_W 2
typedef __m128d mss_v;
typedef __m128d mss_m;
#define MSS__X(op) _mm_##op
MSS__VI mss_v mss_v_u8(const uint8_t* p) { return _mm_set_pd((double)p[1], (double)p[0]); }
MSS__VI mss_m mss_m_bits(mss_v a) {
  /* no 64-bit compare in SSE2: both 32-bit halves zero */
  const __m128i z = _mm_cmpeq_epi32(_mm_castpd_si128(a), _mm_setzero_si128());
  const __m128i both = _mm_and_si128(z, _mm_shuffle_epi32(z, 0xB1));
  return _mm_castsi128_pd(_mm_xor_si128(both, _mm_set1_epi32(-1)));
}
MSS__VI int mss_m_any(mss_m m) { return _mm_movemask_pd(m) != 0; }
MSS__VI void mss_v_pair(double a, double b, mss_v* lo, mss_v* hi) { *lo = *hi = _mm_set_pd(b, a); }
MSS__VI void mss_v_spread(mss_v a, mss_v* lo, mss_v* hi) {
  *lo = _mm_unpacklo_pd(a, a);
  *hi = _mm_unpackhi_pd(a, a);
}
MSS__VI void mss_v_unzip(mss_v lo, mss_v hi, mss_v* xs, mss_v* ys) {
  *xs = _mm_unpacklo_pd(lo, hi);
  *ys = _mm_unpackhi_pd(lo, hi);
}
MSS__VI mss_v mss__swap_pairs(mss_v a) { return _mm_shuffle_pd(a, a, 1); }
MSS__VI void mss_v_fold_min(mss_v lo, mss_v hi, double* mx, double* my) {
  const mss_v m = _mm_min_pd(lo, hi);
  *mx = _mm_cvtsd_f64(m);
  *my = _mm_cvtsd_f64(_mm_unpackhi_pd(m, m));
}
MSS__VI void mss_v_stream(double* p, mss_v a) { _mm_stream_pd(p, a); }

#elif MSS__SIMD_TARGET == MSS__SIMD_AVX2
#define MSS_W 4
typedef __m256d mss_v;
typedef __m256d mss_m;
#define MSS__X(op) _mm256_##op
MSS__VI mss_v mss_v_u8(const uint8_t* p) {
  uint32_t b;
  memcpy(&b, p, sizeof b);
  return _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_cvtsi32_si128((int)b)));
}
MSS__VI mss_m mss_m_bits(mss_v a) {
  const __m256i z = _mm256_cmpeq_epi64(_mm256_castpd_si256(a), _mm256_setzero_si256());
  return _mm256_castsi256_pd(_mm256_xor_si256(z, _mm256_set1_epi64x(-1)));
}
MSS__VI int mss_m_any(mss_m m) { return _mm256_movemask_pd(m) != 0; }
MSS__VI void mss_v_pair(double a, double b, mss_v* lo, mss_v* hi) { *lo = *hi = _mm256_set_pd(b, a, b, a); }
MSS__VI void mss_v_spread(mss_v a, mss_v* lo, mss_v* hi) {
  *lo = _mm256_permute4x64_pd(a, 0x50);
  *hi = _mm256_permute4x64_pd(a, 0xFA);
}
/* P = (0, 2, 1, 3) */
MSS__VI void mss_v_unzip(mss_v lo, mss_v hi, mss_v* xs, mss_v* ys) {
  *xs = _mm256_unpacklo_pd(lo, hi);
  *ys = _mm256_unpackhi_pd(lo, hi);
}
MSS__VI mss_v mss_v_load_p(const double* p) { return _mm256_permute4x64_pd(_mm256_loadu_pd(p), 0xD8); }
MSS__VI void mss_v_spread_p(mss_v a, mss_v* lo, mss_v* hi) {
  *lo = _mm256_unpacklo_pd(a, a);
  *hi = _mm256_unpackhi_pd(a, a);
}
MSS__VI mss_v mss__swap_pairs(mss_v a) { return _mm256_permute_pd(a, 0x5); }
MSS__VI void mss_v_shift_rows(mss_v p0, mss_v p1, mss_v c0, mss_v c1, mss_v* b0, mss_v* b1) {
  (void)p0;
  *b0 = _mm256_permute2f128_pd(p1, c0, 0x21);
  *b1 = _mm256_permute2f128_pd(c0, c1, 0x21);
}
MSS__VI mss_r mss_v_last_row(mss_v lo, mss_v hi) {
  (void)lo;
  return _mm256_extractf128_pd(hi, 1);
}
MSS__VI void mss_v_fold_min(mss_v lo, mss_v hi, double* mx, double* my) {
  const mss_v m = _mm256_min_pd(lo, hi);
  const __m128d m2 = _mm_min_pd(_mm256_castpd256_pd128(m), _mm256_extractf128_pd(m, 1));
  *mx = _mm_cvtsd_f64(m2);
  *my = _mm_cvtsd_f64(_mm_unpackhi_pd(m2, m2));
}
MSS__VI void mss_v_gather_rows(const double* base, const int32_t* idx, int stride, mss_v* lo, mss_v* hi) {
  *lo = _mm256_set_m128d(_mm_loadu_pd(base + 2 * (size_t)idx[stride]), _mm_loadu_pd(base + 2 * (size_t)idx[0]));
  *hi = _mm256_set_m128d(_mm_loadu_pd(base + 2 * (size_t)idx[3 * stride]),
                         _mm_loadu_pd(base + 2 * (size_t)idx[2 * stride]));
}
MSS__VI void mss_v_scatter_rows(double* out, const int32_t* to, mss_v lo, mss_v hi) {
  mss__row_add_sub(out, to, _mm256_castpd256_pd128(lo));
  mss__row_add_sub(out, to + 2, _mm256_extractf128_pd(lo, 1));
  mss__row_add_sub(out, to + 4, _mm256_castpd256_pd128(hi));
  mss__row_add_sub(out, to + 6, _mm256_extractf128_pd(hi, 1));
}
MSS__VI void mss_v_stream(double* p, mss_v a) {
  /* the rows are 16-byte aligned, not 32 */
  _mm_stream_pd(p, _mm256_castpd256_pd128(a));
  _mm_stream_pd(p + 2, _mm256_extractf128_pd(a, 1));
}

#else /* AVX-512 */
#define MSS_W 8
typedef __m512d mss_v;
typedef __mmask8 mss_m;
MSS__VI mss_v mss_v_load(const double* p) { return _mm512_loadu_pd(p); }
MSS__VI void mss_v_store(double* p, mss_v a) { _mm512_storeu_pd(p, a); }
MSS__VI mss_v mss_v_set1(double a) { return _mm512_set1_pd(a); }
MSS__VI mss_v mss_v_add(mss_v a, mss_v b) { return _mm512_add_pd(a, b); }
MSS__VI mss_v mss_v_sub(mss_v a, mss_v b) { return _mm512_sub_pd(a, b); }
MSS__VI mss_v mss_v_mul(mss_v a, mss_v b) { return _mm512_mul_pd(a, b); }
MSS__VI mss_v mss_v_div(mss_v a, mss_v b) { return _mm512_div_pd(a, b); }
MSS__VI mss_v mss_v_sqrt(mss_v a) { return _mm512_sqrt_pd(a); }
MSS__VI mss_v mss_v_min(mss_v a, mss_v b) { return _mm512_min_pd(a, b); }
MSS__VI mss_v mss_v_and(mss_m m, mss_v a) { return _mm512_maskz_mov_pd(m, a); }
MSS__VI mss_v mss_v_blend(mss_m m, mss_v a, mss_v b) { return _mm512_mask_blend_pd(m, a, b); }
MSS__VI mss_m mss_m_gt(mss_v a, mss_v b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
MSS__VI mss_m mss_m_eq(mss_v a, mss_v b) { return _mm512_cmp_pd_mask(a, b, _CMP_EQ_OQ); }
MSS__VI mss_m mss_m_ngt(mss_v a, mss_v b) { return _mm512_cmp_pd_mask(a, b, _CMP_NGT_UQ); }
MSS__VI mss_m mss_m_nge(mss_v a, mss_v b) { return _mm512_cmp_pd_mask(a, b, _CMP_NGE_UQ); }
MSS__VI mss_m mss_m_nle(mss_v a, mss_v b) { return _mm512_cmp_pd_mask(a, b, _CMP_NLE_UQ); }
MSS__VI mss_m mss_m_nlt(mss_v a, mss_v b) { return _mm512_cmp_pd_mask(a, b, _CMP_NLT_UQ); }
MSS__VI mss_m mss_m_ne(mss_v a, mss_v b) { return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ); }
MSS__VI mss_m mss_m_or(mss_m a, mss_m b) { return (mss_m)(a | b); }
MSS__VI mss_m mss_m_and(mss_m a, mss_m b) { return (mss_m)(a & b); }
MSS__VI mss_m mss_m_none(void) { return 0; }
MSS__VI int mss_m_any(mss_m m) { return m != 0; }
MSS__VI mss_m mss_m_bits(mss_v a) {
  const __m512i u = _mm512_castpd_si512(a);
  return _mm512_test_epi64_mask(u, u);
}
MSS__VI mss_v mss_v_u8(const uint8_t* p) {
  return _mm512_cvtepi32_pd(_mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i*)(const void*)p)));
}
MSS__VI void mss_v_pair(double a, double b, mss_v* lo, mss_v* hi) {
  *lo = *hi = _mm512_set_pd(b, a, b, a, b, a, b, a);
}
MSS__VI void mss_v_spread(mss_v a, mss_v* lo, mss_v* hi) {
  *lo = _mm512_permutexvar_pd(_mm512_set_epi64(3, 3, 2, 2, 1, 1, 0, 0), a);
  *hi = _mm512_permutexvar_pd(_mm512_set_epi64(7, 7, 6, 6, 5, 5, 4, 4), a);
}
/* P = (0, 4, 1, 5, 2, 6, 3, 7) */
MSS__VI void mss_v_unzip(mss_v lo, mss_v hi, mss_v* xs, mss_v* ys) {
  *xs = _mm512_unpacklo_pd(lo, hi);
  *ys = _mm512_unpackhi_pd(lo, hi);
}
MSS__VI mss_v mss_v_load_p(const double* p) {
  return _mm512_permutexvar_pd(_mm512_set_epi64(7, 3, 6, 2, 5, 1, 4, 0), _mm512_loadu_pd(p));
}
MSS__VI void mss_v_spread_p(mss_v a, mss_v* lo, mss_v* hi) {
  *lo = _mm512_unpacklo_pd(a, a);
  *hi = _mm512_unpackhi_pd(a, a);
}
MSS__VI void mss_v_pair_sum(mss_v lo, mss_v hi, mss_v* slo, mss_v* shi) {
  *slo = _mm512_add_pd(lo, _mm512_permute_pd(lo, 0x55));
  *shi = _mm512_add_pd(hi, _mm512_permute_pd(hi, 0x55));
}
MSS__VI void mss_v_shift_rows(mss_v p0, mss_v p1, mss_v c0, mss_v c1, mss_v* b0, mss_v* b1) {
  const __m512i q1 = _mm512_castpd_si512(p1), d0 = _mm512_castpd_si512(c0), d1 = _mm512_castpd_si512(c1);
  (void)p0;
  *b0 = _mm512_castsi512_pd(_mm512_alignr_epi64(d0, q1, 6));
  *b1 = _mm512_castsi512_pd(_mm512_alignr_epi64(d1, d0, 6));
}
MSS__VI mss_r mss_v_last_row(mss_v lo, mss_v hi) {
  (void)lo;
  return _mm256_extractf128_pd(_mm512_extractf64x4_pd(hi, 1), 1);
}
MSS__VI void mss_v_fold_min(mss_v lo, mss_v hi, double* mx, double* my) {
  const mss_v m = _mm512_min_pd(lo, hi);
  const __m256d m4 = _mm256_min_pd(_mm512_castpd512_pd256(m), _mm512_extractf64x4_pd(m, 1));
  const __m128d m2 = _mm_min_pd(_mm256_castpd256_pd128(m4), _mm256_extractf128_pd(m4, 1));
  *mx = _mm_cvtsd_f64(m2);
  *my = _mm_cvtsd_f64(_mm_unpackhi_pd(m2, m2));
}
MSS__VI __m256d mss__rows2(const double* base, int32_t a, int32_t b) {
  return _mm256_set_m128d(_mm_loadu_pd(base + 2 * (size_t)b), _mm_loadu_pd(base + 2 * (size_t)a));
}
MSS__VI void mss_v_gather_rows(const double* base, const int32_t* idx, int stride, mss_v* lo, mss_v* hi) {
  *lo = _mm512_insertf64x4(_mm512_castpd256_pd512(mss__rows2(base, idx[0], idx[stride])),
                           mss__rows2(base, idx[2 * stride], idx[3 * stride]), 1);
  *hi = _mm512_insertf64x4(_mm512_castpd256_pd512(mss__rows2(base, idx[4 * stride], idx[5 * stride])),
                           mss__rows2(base, idx[6 * stride], idx[7 * stride]), 1);
}
MSS__VI void mss__scatter4(double* out, const int32_t* to, mss_v a) {
  const __m256d l = _mm512_castpd512_pd256(a), h = _mm512_extractf64x4_pd(a, 1);
  mss__row_add_sub(out, to, _mm256_castpd256_pd128(l));
  mss__row_add_sub(out, to + 2, _mm256_extractf128_pd(l, 1));
  mss__row_add_sub(out, to + 4, _mm256_castpd256_pd128(h));
  mss__row_add_sub(out, to + 6, _mm256_extractf128_pd(h, 1));
}
MSS__VI void mss_v_scatter_rows(double* out, const int32_t* to, mss_v lo, mss_v hi) {
  mss__scatter4(out, to, lo);
  mss__scatter4(out, to + 8, hi);
}
MSS__VI void mss_v_stream(double* p, mss_v a) {
  const __m256d l = _mm512_castpd512_pd256(a), h = _mm512_extractf64x4_pd(a, 1);
  _mm_stream_pd(p, _mm256_castpd256_pd128(l));
  _mm_stream_pd(p + 2, _mm256_extractf128_pd(l, 1));
  _mm_stream_pd(p + 4, _mm256_castpd256_pd128(h));
  _mm_stream_pd(p + 6, _mm256_extractf128_pd(h, 1));
}
#endif

#if defined(MSS__X)
/* SSE2 and AVX2: the same operations at two widths; a mask is a vector of
 * all-ones or zero lanes */
MSS__VI mss_v mss_v_load(const double* p) { return MSS__X(loadu_pd)(p); }
MSS__VI void mss_v_store(double* p, mss_v a) { MSS__X(storeu_pd)(p, a); }
MSS__VI mss_v mss_v_set1(double a) { return MSS__X(set1_pd)(a); }
MSS__VI mss_v mss_v_add(mss_v a, mss_v b) { return MSS__X(add_pd)(a, b); }
MSS__VI mss_v mss_v_sub(mss_v a, mss_v b) { return MSS__X(sub_pd)(a, b); }
MSS__VI mss_v mss_v_mul(mss_v a, mss_v b) { return MSS__X(mul_pd)(a, b); }
MSS__VI mss_v mss_v_div(mss_v a, mss_v b) { return MSS__X(div_pd)(a, b); }
MSS__VI mss_v mss_v_sqrt(mss_v a) { return MSS__X(sqrt_pd)(a); }
MSS__VI mss_v mss_v_min(mss_v a, mss_v b) { return MSS__X(min_pd)(a, b); }
MSS__VI mss_v mss_v_and(mss_m m, mss_v a) { return MSS__X(and_pd)(m, a); }
MSS__VI mss_v mss_v_blend(mss_m m, mss_v a, mss_v b) {
  return MSS__X(or_pd)(MSS__X(andnot_pd)(m, a), MSS__X(and_pd)(m, b));
}
MSS__VI mss_m mss_m_or(mss_m a, mss_m b) { return MSS__X(or_pd)(a, b); }
MSS__VI mss_m mss_m_and(mss_m a, mss_m b) { return MSS__X(and_pd)(a, b); }
MSS__VI mss_m mss_m_none(void) { return MSS__X(setzero_pd)(); }
MSS__VI void mss_v_pair_sum(mss_v lo, mss_v hi, mss_v* slo, mss_v* shi) {
  *slo = mss_v_add(lo, mss__swap_pairs(lo));
  *shi = mss_v_add(hi, mss__swap_pairs(hi));
}
#if MSS__SIMD_TARGET == MSS__SIMD_SSE2
MSS__VI mss_m mss_m_gt(mss_v a, mss_v b) { return _mm_cmpgt_pd(a, b); }
MSS__VI mss_m mss_m_eq(mss_v a, mss_v b) { return _mm_cmpeq_pd(a, b); }
MSS__VI mss_m mss_m_ngt(mss_v a, mss_v b) { return _mm_cmpngt_pd(a, b); }
MSS__VI mss_m mss_m_nge(mss_v a, mss_v b) { return _mm_cmpnge_pd(a, b); }
MSS__VI mss_m mss_m_nle(mss_v a, mss_v b) { return _mm_cmpnle_pd(a, b); }
MSS__VI mss_m mss_m_nlt(mss_v a, mss_v b) { return _mm_cmpnlt_pd(a, b); }
MSS__VI mss_m mss_m_ne(mss_v a, mss_v b) { return _mm_cmpneq_pd(a, b); }
#else
MSS__VI mss_m mss_m_gt(mss_v a, mss_v b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
MSS__VI mss_m mss_m_eq(mss_v a, mss_v b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
MSS__VI mss_m mss_m_ngt(mss_v a, mss_v b) { return _mm256_cmp_pd(a, b, _CMP_NGT_UQ); }
MSS__VI mss_m mss_m_nge(mss_v a, mss_v b) { return _mm256_cmp_pd(a, b, _CMP_NGE_UQ); }
MSS__VI mss_m mss_m_nle(mss_v a, mss_v b) { return _mm256_cmp_pd(a, b, _CMP_NLE_UQ); }
MSS__VI mss_m mss_m_nlt(mss_v a, mss_v b) { return _mm256_cmp_pd(a, b, _CMP_NLT_UQ); }
MSS__VI mss_m mss_m_ne(mss_v a, mss_v b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
#endif
#undef MSS__X
#endif

/* ======================================================================= */
#elif MSS__SIMD_TARGET == MSS__SIMD_NEON
#include <arm_neon.h>
/* arm64: two lanes, natural order */
#define MSS_W 2
typedef float64x2_t mss_v;
typedef uint64x2_t mss_m;
typedef float64x2_t mss_r;
MSS__VI mss_v mss_v_load(const double* p) { return vld1q_f64(p); }
MSS__VI void mss_v_store(double* p, mss_v a) { vst1q_f64(p, a); }
MSS__VI mss_v mss_v_set1(double a) { return vdupq_n_f64(a); }
MSS__VI mss_v mss_v_add(mss_v a, mss_v b) { return vaddq_f64(a, b); }
MSS__VI mss_v mss_v_sub(mss_v a, mss_v b) { return vsubq_f64(a, b); }
MSS__VI mss_v mss_v_mul(mss_v a, mss_v b) { return vmulq_f64(a, b); }
MSS__VI mss_v mss_v_div(mss_v a, mss_v b) { return vdivq_f64(a, b); }
MSS__VI mss_v mss_v_sqrt(mss_v a) { return vsqrtq_f64(a); }
/* x86's rule: a < b ? a : b (b where either is NaN), not vminq's */
MSS__VI mss_v mss_v_min(mss_v a, mss_v b) { return vbslq_f64(vcltq_f64(a, b), a, b); }
MSS__VI mss_v mss_v_and(mss_m m, mss_v a) {
  return vreinterpretq_f64_u64(vandq_u64(m, vreinterpretq_u64_f64(a)));
}
MSS__VI mss_v mss_v_blend(mss_m m, mss_v a, mss_v b) { return vbslq_f64(m, b, a); }
MSS__VI mss_m mss__not(mss_m m) { return vreinterpretq_u64_u32(vmvnq_u32(vreinterpretq_u32_u64(m))); }
MSS__VI mss_m mss_m_gt(mss_v a, mss_v b) { return vcgtq_f64(a, b); }
MSS__VI mss_m mss_m_eq(mss_v a, mss_v b) { return vceqq_f64(a, b); }
MSS__VI mss_m mss_m_ngt(mss_v a, mss_v b) { return mss__not(vcgtq_f64(a, b)); }
MSS__VI mss_m mss_m_nge(mss_v a, mss_v b) { return mss__not(vcgeq_f64(a, b)); }
MSS__VI mss_m mss_m_nle(mss_v a, mss_v b) { return mss__not(vcleq_f64(a, b)); }
MSS__VI mss_m mss_m_nlt(mss_v a, mss_v b) { return mss__not(vcltq_f64(a, b)); }
MSS__VI mss_m mss_m_ne(mss_v a, mss_v b) { return mss__not(vceqq_f64(a, b)); }
MSS__VI mss_m mss_m_or(mss_m a, mss_m b) { return vorrq_u64(a, b); }
MSS__VI mss_m mss_m_and(mss_m a, mss_m b) { return vandq_u64(a, b); }
MSS__VI mss_m mss_m_none(void) { return vdupq_n_u64(0); }
MSS__VI int mss_m_any(mss_m m) { return (vgetq_lane_u64(m, 0) | vgetq_lane_u64(m, 1)) != 0; }
MSS__VI mss_m mss_m_bits(mss_v a) { return mss__not(vceqzq_u64(vreinterpretq_u64_f64(a))); }
MSS__VI mss_v mss_v_u8(const uint8_t* p) {
  const double d[2] = {(double)p[0], (double)p[1]};
  return vld1q_f64(d);
}
MSS__VI void mss_v_pair(double a, double b, mss_v* lo, mss_v* hi) {
  const double d[2] = {a, b};
  *lo = *hi = vld1q_f64(d);
}
MSS__VI void mss_v_spread(mss_v a, mss_v* lo, mss_v* hi) {
  *lo = vzip1q_f64(a, a);
  *hi = vzip2q_f64(a, a);
}
MSS__VI void mss_v_unzip(mss_v lo, mss_v hi, mss_v* xs, mss_v* ys) {
  *xs = vzip1q_f64(lo, hi);
  *ys = vzip2q_f64(lo, hi);
}
MSS__VI void mss_v_pair_sum(mss_v lo, mss_v hi, mss_v* slo, mss_v* shi) {
  *slo = vaddq_f64(lo, vextq_f64(lo, lo, 1));
  *shi = vaddq_f64(hi, vextq_f64(hi, hi, 1));
}
MSS__VI void mss_v_fold_min(mss_v lo, mss_v hi, double* mx, double* my) {
  const mss_v m = mss_v_min(lo, hi);
  *mx = vgetq_lane_f64(m, 0);
  *my = vgetq_lane_f64(m, 1);
}
MSS__VI mss_r mss_r_load(const double* p) { return vld1q_f64(p); }
MSS__VI void mss_r_store(double* p, mss_r r) { vst1q_f64(p, r); }
MSS__VI mss_r mss_r_add(mss_r a, mss_r b) { return vaddq_f64(a, b); }
MSS__VI mss_r mss_r_sub(mss_r a, mss_r b) { return vsubq_f64(a, b); }
MSS__VI void mss_v_stream(double* p, mss_v a) { vst1q_f64(p, a); }
MSS__VI void mss_stream_fence(void) {}

#else
#error "simd.h: unknown MSS__SIMD_TARGET"
#endif

#if MSS__SIMD_TARGET == MSS__SIMD_SSE2 || MSS__SIMD_TARGET == MSS__SIMD_NEON
/* Two lanes (SSE2, NEON): a vector is one row (mss_r is mss_v), and the
 * lanes of an unzipped group are in memory order. */
#if MSS__SIMD_TARGET == MSS__SIMD_NEON
MSS__VI void mss__row_add_sub(double* out, const int32_t* to, mss_r f) {
  double* qa = out + 2 * (size_t)to[0];
  double* qb = out + 2 * (size_t)to[1];
  mss_r_store(qa, mss_r_add(mss_r_load(qa), f));
  mss_r_store(qb, mss_r_sub(mss_r_load(qb), f));
}
#endif
MSS__VI mss_v mss_v_load_p(const double* p) { return mss_v_load(p); }
MSS__VI void mss_v_spread_p(mss_v a, mss_v* lo, mss_v* hi) { mss_v_spread(a, lo, hi); }
MSS__VI void mss_v_shift_rows(mss_v p0, mss_v p1, mss_v c0, mss_v c1, mss_v* b0, mss_v* b1) {
  (void)p0;
  (void)c1;
  *b0 = p1;
  *b1 = c0;
}
MSS__VI mss_r mss_v_last_row(mss_v lo, mss_v hi) {
  (void)lo;
  return hi;
}
MSS__VI void mss_v_gather_rows(const double* base, const int32_t* idx, int stride, mss_v* lo, mss_v* hi) {
  *lo = mss_r_load(base + 2 * (size_t)idx[0]);
  *hi = mss_r_load(base + 2 * (size_t)idx[stride]);
}
MSS__VI void mss_v_scatter_rows(double* out, const int32_t* to, mss_v lo, mss_v hi) {
  mss__row_add_sub(out, to, lo);
  mss__row_add_sub(out, to + 2, hi);
}
#endif

#endif

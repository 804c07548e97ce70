/* Stepping: the state check, the integrators' sub-step loops, and the
 * restore of the state before a step that went unstable. */
#include <math.h>
#include <string.h>
#include "world_internal.h"
#if defined(__SSE2__) && !defined(MSS_NO_SIMD)
#include <emmintrin.h>
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
/* the AVX-512 and AVX2 loops of the check and the integration (used where
 * the CPU has them, mss__simd_wide and mss__simd_avx2) */
#define MSS__WIDE 1
#endif
#endif

/* The check of every value a user can write through the state arrays, for
 * particles [i0, i1): it refreshes the inverse masses (0 for nailed
 * particles, which is what keeps them still in every integrator without a
 * branch) and, when keep is set, keeps the state in x0 / v0 for a step that
 * has to be undone and writes the external forces into f (the first half of
 * the first sub-step's force). One pass with no early exit, so the compiler
 * can vectorise it; the state itself is only read (x0, v0, f and the inverse
 * masses are scratch). */
/* The copy goes in streaming stores (past the cache: it is read back only
 * after a failed step) for a world of more than MSS__COPY_CACHED particles;
 * a smaller one's copy, 32 bytes a particle, at most 512 KiB, is stored
 * through the cache, which is faster while the whole state is in it. On an
 * AVX-512 machine (by hand) the check took 8% of a 100 x 100 step
 * through the cache against 13% in streaming stores, and 7% against 9% at
 * 128 x 128; at 180 x 180 and above the streaming stores were faster. */
#define MSS__COPY_CACHED 16384
typedef struct mss__check_job {
  mss_world* w;
  bool keep;
  uint64_t bad[MSS_THREADS_MAX];
  uint64_t moving_nail[MSS_THREADS_MAX]; /* a nailed particle with a velocity other than +0 */
} mss__check_job;

#if defined(MSS__WIDE)
/* The check, eight particles at a time in AVX-512 registers, where the CPU
 * has them: the particles' own values (mass, radius, flag) one per lane,
 * their rows (x, v) in two registers each; the same results as the scalar
 * loop: the same refusals, inverse masses, copies and external forces (the
 * same operations, lane by lane). Returns the first particle it left. */
__attribute__((target("avx512f"))) static int32_t mss__check_wide(const mss_world* w, int32_t i0, int32_t i1,
                                                                 bool keep, bool damped, bool stream,
                                                                 uint64_t* bad_out, uint64_t* moving_out) {
  const double* restrict x = w->s.x;
  const double* restrict v = w->s.v;
  const double* restrict mass = w->s.mass;
  const double* restrict radius = w->s.radius;
  const uint8_t* restrict nailed = w->s.nailed;
  double* restrict inv_mass = w->inv_mass;
  double* restrict x0 = w->x0;
  double* restrict v0 = w->v0;
  double* restrict f = w->f;
  const mss__limits lim = mss__limits_of(&w->s.def);
  const mss__external ext = mss__external_of(w);
  /* the lanes of the rows' unpacked halves: particles (0, 4, 1, 5, 2, 6, 3, 7) */
  const __m512i unpacked = _mm512_set_epi64(7, 3, 6, 2, 5, 1, 4, 0);
  const __m512i low = _mm512_set_epi64(3, 3, 2, 2, 1, 1, 0, 0), high = _mm512_set_epi64(7, 7, 6, 6, 5, 5, 4, 4);
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), two = _mm512_set1_pd(2.0);
  const __m512d gmax = _mm512_set1_pd(lim.gmax), dmax = _mm512_set1_pd(MSS__DBL_MAX), room = _mm512_set1_pd(lim.room);
  const __m512d cp = _mm512_set1_pd(ext.cp);
  const __m512d g = _mm512_set_pd(ext.gy, ext.gx, ext.gy, ext.gx, ext.gy, ext.gx, ext.gy, ext.gx);
  const __m512i flag_max = _mm512_set1_epi64(1);
  __mmask8 bad = 0, moving = 0;
  int32_t i;
  for (i = i0; i + 7 < i1; i += 8) {
    const __m512d X0 = _mm512_loadu_pd(x + 2 * i), X1 = _mm512_loadu_pd(x + 2 * i + 8);
    const __m512d V0 = _mm512_loadu_pd(v + 2 * i), V1 = _mm512_loadu_pd(v + 2 * i + 8);
    const __m512d m = _mm512_loadu_pd(mass + i), r = _mm512_loadu_pd(radius + i);
    const __m512d im = _mm512_div_pd(one, m); /* infinite for a subnormal mass */
    const __m512i nail = _mm512_cvtepu8_epi64(_mm_loadl_epi64((const __m128i*)(const void*)(nailed + i)));
    const __m512i u0 = _mm512_castpd_si512(V0), u1 = _mm512_castpd_si512(V1);
    /* q * 0 is 0 for finite q and NaN for NaN or infinity */
    const __m512d rows = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(X0, zero), _mm512_mul_pd(X1, zero)),
                                       _mm512_add_pd(_mm512_mul_pd(V0, zero), _mm512_mul_pd(V1, zero)));
    const __m512d own = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(m, zero), _mm512_mul_pd(r, zero)),
                                      _mm512_mul_pd(im, zero));
    bad |= _mm512_cmp_pd_mask(rows, zero, _CMP_NEQ_UQ) | _mm512_cmp_pd_mask(own, zero, _CMP_NEQ_UQ);
    /* m > 0, r >= 0 (NaN fails both), a flag 0 or 1, the weight, the fit in the box */
    bad |= _mm512_cmp_pd_mask(m, zero, _CMP_NGT_UQ) | _mm512_cmp_pd_mask(r, zero, _CMP_NGE_UQ);
    bad |= _mm512_cmpgt_epu64_mask(nail, flag_max);
    bad |= _mm512_cmp_pd_mask(_mm512_mul_pd(m, gmax), dmax, _CMP_NLE_UQ);
    bad |= _mm512_cmp_pd_mask(_mm512_mul_pd(two, r), room, _CMP_NLT_UQ);
    _mm512_storeu_pd(inv_mass + i, _mm512_maskz_mov_pd(_mm512_testn_epi64_mask(nail, nail), im));
    /* a nailed particle with a velocity other than +0: the bits of vx | vy
     * of each particle, in the unpacked lanes' order */
    {
      const __m512i pinned = _mm512_permutexvar_epi64(unpacked, nail);
      const __m512i speed = _mm512_or_si512(_mm512_unpacklo_epi64(u0, u1), _mm512_unpackhi_epi64(u0, u1));
      moving |= _mm512_test_epi64_mask(pinned, pinned) & _mm512_test_epi64_mask(speed, speed);
    }
    if (keep) {
      const __m512d q[4] = {X0, X1, V0, V1};
      double* const to[4] = {x0 + 2 * i, x0 + 2 * i + 8, v0 + 2 * i, v0 + 2 * i + 8};
      int c;
      for (c = 0; c < 4; c++) {
        if (stream) {
          /* streaming stores of the 16-byte rows, as the scalar loop */
          const __m256d lo = _mm512_castpd512_pd256(q[c]), hi = _mm512_extractf64x4_pd(q[c], 1);
          _mm_stream_pd(to[c], _mm256_castpd256_pd128(lo));
          _mm_stream_pd(to[c] + 2, _mm256_extractf128_pd(lo, 1));
          _mm_stream_pd(to[c] + 4, _mm256_castpd256_pd128(hi));
          _mm_stream_pd(to[c] + 6, _mm256_extractf128_pd(hi, 1));
        } else {
          _mm512_storeu_pd(to[c], q[c]);
        }
      }
      {
        const __m512d mg0 = _mm512_mul_pd(_mm512_permutexvar_pd(low, m), g);
        const __m512d mg1 = _mm512_mul_pd(_mm512_permutexvar_pd(high, m), g);
        _mm512_storeu_pd(f + 2 * i, damped ? _mm512_sub_pd(mg0, _mm512_mul_pd(cp, V0)) : mg0);
        _mm512_storeu_pd(f + 2 * i + 8, damped ? _mm512_sub_pd(mg1, _mm512_mul_pd(cp, V1)) : mg1);
      }
    }
  }
  *bad_out |= (uint64_t)(bad != 0);
  *moving_out |= (uint64_t)(moving != 0);
  return i;
}
#endif

#if defined(MSS__WIDE)
/* The same, four particles at a time in AVX2 registers, where the CPU has
 * AVX2 but not AVX-512 (mss__simd_avx2): the own values one per lane, the
 * rows in two registers each. Returns the first particle it left. */
__attribute__((target("avx2"))) static int32_t mss__check_avx2(const mss_world* w, int32_t i0, int32_t i1,
                                                              bool keep, bool damped, bool stream,
                                                              uint64_t* bad_out, uint64_t* moving_out) {
  const double* restrict x = w->s.x;
  const double* restrict v = w->s.v;
  const double* restrict mass = w->s.mass;
  const double* restrict radius = w->s.radius;
  const uint8_t* restrict nailed = w->s.nailed;
  double* restrict inv_mass = w->inv_mass;
  double* restrict x0 = w->x0;
  double* restrict v0 = w->v0;
  double* restrict f = w->f;
  const mss__limits lim = mss__limits_of(&w->s.def);
  const mss__external ext = mss__external_of(w);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0);
  const __m256d gmax = _mm256_set1_pd(lim.gmax), dmax = _mm256_set1_pd(MSS__DBL_MAX), room = _mm256_set1_pd(lim.room);
  const __m256d cp = _mm256_set1_pd(ext.cp);
  const __m256d g = _mm256_set_pd(ext.gy, ext.gx, ext.gy, ext.gx);
  const __m256i izero = _mm256_setzero_si256(), flag_max = _mm256_set1_epi64x(1);
  __m256d bad = zero;
  __m256i moving = izero;
  int32_t i;
  for (i = i0; i + 3 < i1; i += 4) {
    const __m256d X0 = _mm256_loadu_pd(x + 2 * i), X1 = _mm256_loadu_pd(x + 2 * i + 4);
    const __m256d V0 = _mm256_loadu_pd(v + 2 * i), V1 = _mm256_loadu_pd(v + 2 * i + 4);
    const __m256d m = _mm256_loadu_pd(mass + i), r = _mm256_loadu_pd(radius + i);
    const __m256d im = _mm256_div_pd(one, m); /* infinite for a subnormal mass */
    uint32_t nb;
    __m256i nail;
    memcpy(&nb, nailed + i, sizeof nb);
    nail = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128((int)nb));
    {
      /* q * 0 is 0 for finite q and NaN for NaN or infinity */
      const __m256d rows = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(X0, zero), _mm256_mul_pd(X1, zero)),
                                         _mm256_add_pd(_mm256_mul_pd(V0, zero), _mm256_mul_pd(V1, zero)));
      const __m256d own = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(m, zero), _mm256_mul_pd(r, zero)),
                                        _mm256_mul_pd(im, zero));
      bad = _mm256_or_pd(bad, _mm256_or_pd(_mm256_cmp_pd(rows, zero, _CMP_NEQ_UQ),
                                           _mm256_cmp_pd(own, zero, _CMP_NEQ_UQ)));
      /* m > 0, r >= 0 (NaN fails both), a flag 0 or 1, the weight, the fit in the box */
      bad = _mm256_or_pd(bad, _mm256_or_pd(_mm256_cmp_pd(m, zero, _CMP_NGT_UQ), _mm256_cmp_pd(r, zero, _CMP_NGE_UQ)));
      bad = _mm256_or_pd(bad, _mm256_castsi256_pd(_mm256_cmpgt_epi64(nail, flag_max)));
      bad = _mm256_or_pd(bad, _mm256_cmp_pd(_mm256_mul_pd(m, gmax), dmax, _CMP_NLE_UQ));
      bad = _mm256_or_pd(bad, _mm256_cmp_pd(_mm256_mul_pd(two, r), room, _CMP_NLT_UQ));
    }
    _mm256_storeu_pd(inv_mass + i, _mm256_and_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(nail, izero)), im));
    {
      /* a nailed particle with a velocity other than +0: the bits of vx | vy
       * of particles (0, 2, 1, 3), the unpacked lanes' order */
      const __m256i u0 = _mm256_castpd_si256(V0), u1 = _mm256_castpd_si256(V1);
      const __m256i speed = _mm256_or_si256(_mm256_unpacklo_epi64(u0, u1), _mm256_unpackhi_epi64(u0, u1));
      const __m256i still = _mm256_or_si256(_mm256_cmpeq_epi64(_mm256_permute4x64_epi64(nail, 0xD8), izero),
                                            _mm256_cmpeq_epi64(speed, izero));
      moving = _mm256_or_si256(moving, _mm256_xor_si256(still, _mm256_set1_epi64x(-1)));
    }
    if (keep) {
      const __m256d q[4] = {X0, X1, V0, V1};
      double* const to[4] = {x0 + 2 * i, x0 + 2 * i + 4, v0 + 2 * i, v0 + 2 * i + 4};
      int c;
      for (c = 0; c < 4; c++) {
        if (stream) {
          /* streaming stores of the 16-byte rows, as the scalar loop */
          _mm_stream_pd(to[c], _mm256_castpd256_pd128(q[c]));
          _mm_stream_pd(to[c] + 2, _mm256_extractf128_pd(q[c], 1));
        } else {
          _mm256_storeu_pd(to[c], q[c]);
        }
      }
      {
        const __m256d mg0 = _mm256_mul_pd(_mm256_permute4x64_pd(m, 0x50), g);
        const __m256d mg1 = _mm256_mul_pd(_mm256_permute4x64_pd(m, 0xFA), g);
        _mm256_storeu_pd(f + 2 * i, damped ? _mm256_sub_pd(mg0, _mm256_mul_pd(cp, V0)) : mg0);
        _mm256_storeu_pd(f + 2 * i + 4, damped ? _mm256_sub_pd(mg1, _mm256_mul_pd(cp, V1)) : mg1);
      }
    }
  }
  *bad_out |= (uint64_t)(_mm256_movemask_pd(bad) != 0);
  *moving_out |= (uint64_t)(!_mm256_testz_si256(moving, moving));
  return i;
}
#endif

/* One row (x and y) of the copy: in a streaming store where asked and the
 * CPU has them (the rows are 16-byte aligned), else through the cache. */
static inline void mss__copy_row(double* restrict to, const double* restrict from, bool stream) {
#if defined(__SSE2__) && !defined(MSS_NO_SIMD)
  if (stream) {
    _mm_stream_pd(to, _mm_loadu_pd(from));
    return;
  }
#else
  (void)stream;
#endif
  to[0] = from[0];
  to[1] = from[1];
}

/* keep, damped (ext.damped) and stream (the copy past the cache) are
 * constants of each instance */
static inline void mss__check_range(mss__check_job* job, int32_t part, int32_t i0, int32_t i1, bool keep,
                                    bool damped, bool stream) {
  const mss_world* w = job->w;
  const double* restrict x = w->s.x;
  const double* restrict v = w->s.v;
  const double* restrict mass = w->s.mass;
  const double* restrict radius = w->s.radius;
  const uint8_t* restrict nailed = w->s.nailed;
  double* restrict inv_mass = w->inv_mass;
  double* restrict x0 = w->x0;
  double* restrict v0 = w->v0;
  double* restrict f = w->f;
  const mss__limits lim = mss__limits_of(&w->s.def);
  const mss__external ext = mss__external_of(w);
  uint64_t bad = 0, moving = 0;
  int32_t i = i0;
#if defined(MSS__WIDE)
  if (i1 - i0 >= 8 && mss__simd_wide()) {
    i = mss__check_wide(w, i0, i1, keep, damped, stream, &bad, &moving);
  } else if (i1 - i0 >= 4 && mss__simd_avx2()) {
    i = mss__check_avx2(w, i0, i1, keep, damped, stream, &bad, &moving);
  }
#endif
  for (; i < i1; i++) {
    const double m = mass[i], r = radius[i];
    const uint8_t nail = nailed[i];
    const double im = 1.0 / m; /* infinite for a subnormal mass */
    /* positions and velocities finite; m finite and > 0 with a finite
     * inverse; r finite and >= 0 (NaN fails the comparisons); a flag 0 or 1 */
    /* q * 0 is 0 for finite q and NaN for NaN or infinity */
    const double probe = x[2 * i] * 0.0 + x[2 * i + 1] * 0.0 + v[2 * i] * 0.0 + v[2 * i + 1] * 0.0 + m * 0.0 +
                         r * 0.0 + im * 0.0;
    uint64_t ux, uy;
    bad |= (uint64_t)(probe != 0.0) | (uint64_t)!(m > 0.0) | (uint64_t)!(r >= 0.0) | (uint64_t)(nail > 1);
    /* what the settings can simulate (mss__limits_of): the weight, the fit in the box */
    bad |= (uint64_t)!mss__weight_ok(&lim, m) | (uint64_t)!mss__radius_fits(&lim, r);
    inv_mass[i] = nail ? 0.0 : im;
    memcpy(&ux, &v[2 * i], sizeof ux);
    memcpy(&uy, &v[2 * i + 1], sizeof uy);
    moving |= (uint64_t)(nail != 0) & (uint64_t)((ux | uy) != 0);
    if (keep) {
      mss__copy_row(x0 + 2 * i, x + 2 * i, stream);
      mss__copy_row(v0 + 2 * i, v + 2 * i, stream);
      f[2 * i] = damped ? m * ext.gx - ext.cp * v[2 * i] : m * ext.gx;
      f[2 * i + 1] = damped ? m * ext.gy - ext.cp * v[2 * i + 1] : m * ext.gy;
    }
  }
#if defined(__SSE2__) && !defined(MSS_NO_SIMD)
  if (keep && stream) _mm_sfence(); /* the streamed copy visible before the step goes on */
#endif
  job->bad[part] = bad;
  job->moving_nail[part] = moving;
}

MSS__CLONES static void mss__check_part(void* context, int32_t part, int32_t parts) {
  mss__check_job* job = context;
  int32_t i0, i1;
  const bool stream = job->w->s.n_particles > MSS__COPY_CACHED;
  mss__part_range(job->w->s.n_particles, part, parts, &i0, &i1);
  if (!job->keep) {
    mss__check_range(job, part, i0, i1, false, false, false);
  } else if (mss__external_of(job->w).damped) {
    if (stream) {
      mss__check_range(job, part, i0, i1, true, true, true);
    } else {
      mss__check_range(job, part, i0, i1, true, true, false);
    }
  } else if (stream) {
    mss__check_range(job, part, i0, i1, true, false, true);
  } else {
    mss__check_range(job, part, i0, i1, true, false, false);
  }
}

/* The check on the step's threads (mss__threads_prepare first): BAD_STATE
 * leaves the state untouched. *moving_nail: some nailed particle has a
 * velocity to be zeroed. */
static mss_result mss__check_state(mss_world* w, bool keep, bool* moving_nail) {
  mss__check_job job;
  uint64_t bad = 0, moving = 0;
  int32_t p;
  job.w = w;
  job.keep = keep;
  mss__threads_run(w, mss__check_part, &job);
  for (p = 0; p < w->step_threads; p++) {
    bad |= job.bad[p];
    moving |= job.moving_nail[p];
  }
  if (bad) return mss__refuse_bad_state(w, w);
  if (moving_nail) *moving_nail = moving != 0;
  return MSS_OK;
}

/* Every position and velocity finite, and so are each particle's kinetic
 * and gravity energies, m |v|^2 and m g . x: a state of infinite energy is
 * no state to step on. (With walls the springs' energy is then finite too:
 * mss__spring_fits bounds it; without walls a spring's energy is not looked
 * at.) */
typedef struct mss__finite_job {
  const mss_world* w;
  uint64_t bad[MSS_THREADS_MAX];
} mss__finite_job;

/* 0 for a particle that passes, NaN for one that does not (q * 0 is 0 for
 * finite q and NaN for NaN or infinity); the last sub-step of semi-implicit
 * Euler takes it in its integration (mss__semi_implicit_range), every other
 * step in a pass of its own. */
static inline double mss__finite_probe(double px, double py, double vx, double vy, double m, double gx, double gy) {
  return px * 0.0 + py * 0.0 + vx * 0.0 + vy * 0.0 + (m * (vx * vx + vy * vy)) * 0.0 + (m * (gx * px + gy * py)) * 0.0;
}

MSS__CLONES static void mss__finite_part(void* context, int32_t part, int32_t parts) {
  mss__finite_job* job = context;
  const mss_world* w = job->w;
  const double* restrict x = w->s.x;
  const double* restrict v = w->s.v;
  const double* restrict mass = w->s.mass;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  uint64_t bad = 0;
  int32_t i, i0, i1;
  mss__part_range(w->s.n_particles, part, parts, &i0, &i1);
  for (i = i0; i < i1; i++) {
    bad |= (uint64_t)(mss__finite_probe(x[2 * i], x[2 * i + 1], v[2 * i], v[2 * i + 1], mass[i], gx, gy) != 0.0);
  }
  job->bad[part] = bad;
}

static bool mss__state_finite(mss_world* w) {
  mss__finite_job job;
  uint64_t bad = 0;
  int32_t p;
  job.w = w;
  mss__threads_run(w, mss__finite_part, &job);
  for (p = 0; p < w->step_threads; p++) bad |= job.bad[p];
  return bad == 0;
}

/* The energy the scene holds above the lowest gravity potential it can
 * reach: kinetic + spring + (gravity - floor). The sources cannot raise it
 * (walls only take energy away), so a step that multiplies it is a runaway.
 * The floor puts every free particle at the lowest point it can reach: the
 * box corner furthest along g, or where it is if that is lower (a particle
 * placed outside the box); with no walls the fall is unbounded and the floor
 * is the lowest particle of the reference. The reference adds the work
 * gravity does over the scene's own size (the diagonal of the particles'
 * bounding box, at least 1 m), so a scene at rest on its floor, or level with
 * no walls, still has a scale to compare with. */
static double mss__available_energy_above(const mss_world* w, double floor) {
  mss_energy e;
  mss_world_energy(w, &e);
  return e.kinetic + e.spring + e.gravity - floor;
}

static double mss__available_energy(const mss_world* w) {
  return mss__available_energy_above(w, w->guard_floor);
}

/* The floor (lowest reachable gravity potential) of the scene now, and the
 * work gravity does over its size (its scale). */
static void mss__energy_floor(const mss_world* w, double* floor_out, double* scale_out) {
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  const double corner = -(gx * (gx > 0.0 ? w->s.def.walls.xmax : w->s.def.walls.xmin) +
                          gy * (gy > 0.0 ? w->s.def.walls.ymax : w->s.def.walls.ymin));
  double lowest = INFINITY, free_mass = 0.0, floor = 0.0;
  double bx0 = INFINITY, by0 = INFINITY, bx1 = -INFINITY, by1 = -INFINITY;
  int32_t i;
  for (i = 0; i < w->s.n_particles; i++) {
    const double u = -(gx * w->s.x[2 * i] + gy * w->s.x[2 * i + 1]);
    bx0 = mss__dmin(bx0, w->s.x[2 * i]);
    by0 = mss__dmin(by0, w->s.x[2 * i + 1]);
    bx1 = mss__dmax(bx1, w->s.x[2 * i]);
    by1 = mss__dmax(by1, w->s.x[2 * i + 1]);
    if (w->s.nailed[i]) continue;
    free_mass += w->s.mass[i];
    floor += w->s.mass[i] * fmin(corner, u);
    lowest = mss__dmin(lowest, u);
  }
  if (!w->s.def.has_walls) floor = free_mass > 0.0 ? free_mass * lowest : 0.0;
  *floor_out = floor;
  *scale_out = free_mass > 0.0 ? free_mass * hypot(gx, gy) * fmax(hypot(bx1 - bx0, by1 - by0), 1.0) : 0.0;
}

static void mss__guard_arm(mss_world* w) {
  double scale;
  mss__energy_floor(w, &w->guard_floor, &scale);
  w->guard_ref = mss__available_energy(w) + scale;
  w->guard_armed = true;
}

/* The integration loops run per particle, x and y together, so the compiler
 * keeps each particle's pair in one vector register. */
static void mss__substep_euler(mss_world* w, double h) {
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
  mss__walls_enforce(w, x, v, h, 1.0);
}

/* The smallest clearances of free particles to the four walls' contact
 * lines. A nailed particle counts as +infinity (its gap as -infinity): the
 * wall rule never moves one, so one resting at a wall (or a drag's anchor
 * outside the box) has the rule run for nothing, and keeps the waves off. */
typedef struct mss__clearance {
  double lox, loy, hix, hiy;
} mss__clearance;

#if defined(MSS__WIDE)
/* Four particles at a time in AVX-512 registers, where the CPU has them:
 * each particle's inverse mass, mass and radius spread over its two lanes.
 * Returns the first particle it left. The clearances' minima are exact
 * whatever the grouping (no lane can hold a NaN: min keeps the old value). */
__attribute__((target("avx512f"))) static int32_t mss__semi_implicit_quads(mss_world* w, double h, int32_t i0,
                                                                          int32_t i1, bool walls, mss__clearance* c,
                                                                          uint64_t* bad) {
  double* restrict x = w->s.x;
  double* restrict v = w->s.v;
  double* restrict f = w->f;
  const double* restrict im = w->inv_mass;
  const double* restrict r = w->s.radius;
  const double* restrict mass = w->s.mass;
  const uint8_t* restrict nailed = w->s.nailed;
  const __m512d nailed_gap = _mm512_set1_pd(-INFINITY); /* a nailed particle's gap */
  const mss__external ext = mss__external_of(w);
  const mss_walls b = w->s.def.walls;
  const __m512i spread = _mm512_set_epi64(3, 3, 2, 2, 1, 1, 0, 0);
  const __m512d hh = _mm512_set1_pd(h), cp = _mm512_set1_pd(ext.cp), eps = _mm512_set1_pd(w->s.def.contact_epsilon);
  const __m512d g = _mm512_set_pd(ext.gy, ext.gx, ext.gy, ext.gx, ext.gy, ext.gx, ext.gy, ext.gx);
  const __m512d bmin = _mm512_set_pd(b.ymin, b.xmin, b.ymin, b.xmin, b.ymin, b.xmin, b.ymin, b.xmin);
  const __m512d bmax = _mm512_set_pd(b.ymax, b.xmax, b.ymax, b.xmax, b.ymax, b.xmax, b.ymax, b.xmax);
  __m512d lo = _mm512_set_pd(c->loy, c->lox, c->loy, c->lox, c->loy, c->lox, c->loy, c->lox);
  __m512d hi = _mm512_set_pd(c->hiy, c->hix, c->hiy, c->hix, c->hiy, c->hix, c->hiy, c->hix);
  const double* gd = w->s.def.gravity;
  const __m512d gf = _mm512_set_pd(gd[1], gd[0], gd[1], gd[0], gd[1], gd[0], gd[1], gd[0]), zero = _mm512_setzero_pd();
  __mmask8 badk = 0;
  int32_t i;
#define MSS__SPREAD4(q) _mm512_permutexvar_pd(spread, _mm512_castpd256_pd512(_mm256_loadu_pd(q)))
  for (i = i0; i + 3 < i1; i += 4) {
    const __m512d hm = _mm512_mul_pd(hh, MSS__SPREAD4(im + i));
    const __m512d vn = _mm512_add_pd(_mm512_loadu_pd(v + 2 * i), _mm512_mul_pd(hm, _mm512_loadu_pd(f + 2 * i)));
    const __m512d xn = _mm512_add_pd(_mm512_loadu_pd(x + 2 * i), _mm512_mul_pd(hh, vn));
    const __m512d mm = MSS__SPREAD4(mass + i), mg = _mm512_mul_pd(mm, g);
    _mm512_storeu_pd(v + 2 * i, vn);
    _mm512_storeu_pd(x + 2 * i, xn);
    _mm512_storeu_pd(f + 2 * i, ext.damped ? _mm512_sub_pd(mg, _mm512_mul_pd(cp, vn)) : mg);
    if (bad) {
      /* mss__finite_probe, lane by lane: each particle's sums (vx^2 + vy^2,
       * gx x + gy y) in both its lanes, in either order (the same value) */
      const __m512d v2 = _mm512_mul_pd(vn, vn), gx = _mm512_mul_pd(gf, xn);
      const __m512d ke = _mm512_mul_pd(mm, _mm512_add_pd(v2, _mm512_permute_pd(v2, 0x55)));
      const __m512d pe = _mm512_mul_pd(mm, _mm512_add_pd(gx, _mm512_permute_pd(gx, 0x55)));
      badk |= _mm512_cmp_pd_mask(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(xn, zero), _mm512_mul_pd(vn, zero)),
                                               _mm512_add_pd(_mm512_mul_pd(ke, zero), _mm512_mul_pd(pe, zero))),
                                 zero, _CMP_NEQ_UQ);
    }
    if (walls) {
      uint32_t nb;
      __m512i nail;
      __m512d gap = _mm512_add_pd(MSS__SPREAD4(r + i), eps);
      memcpy(&nb, nailed + i, sizeof nb);
      nail = _mm512_permutexvar_epi64(spread, _mm512_cvtepu8_epi64(_mm_cvtsi32_si128((int)nb)));
      gap = _mm512_mask_blend_pd(_mm512_test_epi64_mask(nail, nail), gap, nailed_gap);
      lo = _mm512_min_pd(_mm512_sub_pd(xn, _mm512_add_pd(bmin, gap)), lo);
      hi = _mm512_min_pd(_mm512_sub_pd(_mm512_sub_pd(bmax, gap), xn), hi);
    }
  }
#undef MSS__SPREAD4
  {
    /* the four (x, y) pairs of each minimum folded into one */
    const __m256d lo4 = _mm256_min_pd(_mm512_castpd512_pd256(lo), _mm512_extractf64x4_pd(lo, 1));
    const __m256d hi4 = _mm256_min_pd(_mm512_castpd512_pd256(hi), _mm512_extractf64x4_pd(hi, 1));
    const __m128d lo2 = _mm_min_pd(_mm256_castpd256_pd128(lo4), _mm256_extractf128_pd(lo4, 1));
    const __m128d hi2 = _mm_min_pd(_mm256_castpd256_pd128(hi4), _mm256_extractf128_pd(hi4, 1));
    c->lox = _mm_cvtsd_f64(lo2);
    c->loy = _mm_cvtsd_f64(_mm_unpackhi_pd(lo2, lo2));
    c->hix = _mm_cvtsd_f64(hi2);
    c->hiy = _mm_cvtsd_f64(_mm_unpackhi_pd(hi2, hi2));
  }
  if (bad) *bad |= (uint64_t)(badk != 0);
  return i;
}
#endif

#if defined(MSS__WIDE)
/* The same, four particles at a time in two AVX2 registers of two
 * particles each, where the CPU has AVX2 but not AVX-512 (mss__simd_avx2):
 * the same operations lane by lane. Returns the first particle it left. */
static inline __attribute__((always_inline, target("avx2"))) int32_t mss__quads2(mss_world* w, double h, int32_t i0,
                                                                                  int32_t i1, const bool walls,
                                                                                  mss__clearance* c, uint64_t* bad,
                                                                                  const bool probe, const bool damped) {
  double* restrict x = w->s.x;
  double* restrict v = w->s.v;
  double* restrict f = w->f;
  const double* restrict im = w->inv_mass;
  const double* restrict r = w->s.radius;
  const double* restrict mass = w->s.mass;
  const uint8_t* restrict nailed = w->s.nailed;
  const __m256d nailed_gap = _mm256_set1_pd(-INFINITY);
  const mss__external ext = mss__external_of(w);
  const mss_walls b = w->s.def.walls;
  const __m256d hh = _mm256_set1_pd(h), cp = _mm256_set1_pd(ext.cp), eps = _mm256_set1_pd(w->s.def.contact_epsilon);
  const __m256d g = _mm256_set_pd(ext.gy, ext.gx, ext.gy, ext.gx);
  const __m256d bmin = _mm256_set_pd(b.ymin, b.xmin, b.ymin, b.xmin);
  const __m256d bmax = _mm256_set_pd(b.ymax, b.xmax, b.ymax, b.xmax);
  __m256d lo = _mm256_set_pd(c->loy, c->lox, c->loy, c->lox);
  __m256d hi = _mm256_set_pd(c->hiy, c->hix, c->hiy, c->hix);
  const double* gd = w->s.def.gravity;
  const __m256d gf = _mm256_set_pd(gd[1], gd[0], gd[1], gd[0]), zero = _mm256_setzero_pd();
  __m256d badv = zero;
  int32_t i;
  for (i = i0; i + 3 < i1; i += 4) {
    /* each particle's own values over its two lanes: particles (0, 0, 1, 1) and (2, 2, 3, 3) */
    const __m256d im4 = _mm256_loadu_pd(im + i), m4 = _mm256_loadu_pd(mass + i);
    const __m256d hms[2] = {_mm256_mul_pd(hh, _mm256_permute4x64_pd(im4, 0x50)),
                            _mm256_mul_pd(hh, _mm256_permute4x64_pd(im4, 0xFA))};
    const __m256d ms[2] = {_mm256_permute4x64_pd(m4, 0x50), _mm256_permute4x64_pd(m4, 0xFA)};
    __m256d gaps[2];
    int half;
    if (walls) {
      uint32_t nb;
      __m256i nail;
      const __m256d r4 = _mm256_loadu_pd(r + i);
      memcpy(&nb, nailed + i, sizeof nb);
      nail = _mm256_cmpgt_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128((int)nb)), _mm256_setzero_si256());
      gaps[0] = _mm256_blendv_pd(_mm256_add_pd(_mm256_permute4x64_pd(r4, 0x50), eps), nailed_gap,
                                 _mm256_castsi256_pd(_mm256_permute4x64_epi64(nail, 0x50)));
      gaps[1] = _mm256_blendv_pd(_mm256_add_pd(_mm256_permute4x64_pd(r4, 0xFA), eps), nailed_gap,
                                 _mm256_castsi256_pd(_mm256_permute4x64_epi64(nail, 0xFA)));
    }
    for (half = 0; half < 2; half++) {
      double* const xq = x + 2 * i + 4 * half;
      double* const vq = v + 2 * i + 4 * half;
      double* const fq = f + 2 * i + 4 * half;
      const __m256d vn = _mm256_add_pd(_mm256_loadu_pd(vq), _mm256_mul_pd(hms[half], _mm256_loadu_pd(fq)));
      const __m256d xn = _mm256_add_pd(_mm256_loadu_pd(xq), _mm256_mul_pd(hh, vn));
      const __m256d mg = _mm256_mul_pd(ms[half], g);
      _mm256_storeu_pd(vq, vn);
      _mm256_storeu_pd(xq, xn);
      _mm256_storeu_pd(fq, damped ? _mm256_sub_pd(mg, _mm256_mul_pd(cp, vn)) : mg);
      if (probe) {
        /* mss__finite_probe, lane by lane, as in the AVX-512 loop */
        const __m256d v2 = _mm256_mul_pd(vn, vn), gx = _mm256_mul_pd(gf, xn);
        const __m256d ke = _mm256_mul_pd(ms[half], _mm256_add_pd(v2, _mm256_permute_pd(v2, 0x5)));
        const __m256d pe = _mm256_mul_pd(ms[half], _mm256_add_pd(gx, _mm256_permute_pd(gx, 0x5)));
        badv = _mm256_or_pd(badv, _mm256_cmp_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(xn, zero),
                                                                            _mm256_mul_pd(vn, zero)),
                                                              _mm256_add_pd(_mm256_mul_pd(ke, zero),
                                                                            _mm256_mul_pd(pe, zero))),
                                                zero, _CMP_NEQ_UQ));
      }
      if (walls) {
        lo = _mm256_min_pd(_mm256_sub_pd(xn, _mm256_add_pd(bmin, gaps[half])), lo);
        hi = _mm256_min_pd(_mm256_sub_pd(_mm256_sub_pd(bmax, gaps[half]), xn), hi);
      }
    }
  }
  {
    const __m128d lo2 = _mm_min_pd(_mm256_castpd256_pd128(lo), _mm256_extractf128_pd(lo, 1));
    const __m128d hi2 = _mm_min_pd(_mm256_castpd256_pd128(hi), _mm256_extractf128_pd(hi, 1));
    c->lox = _mm_cvtsd_f64(lo2);
    c->loy = _mm_cvtsd_f64(_mm_unpackhi_pd(lo2, lo2));
    c->hix = _mm_cvtsd_f64(hi2);
    c->hiy = _mm_cvtsd_f64(_mm_unpackhi_pd(hi2, hi2));
  }
  if (probe) *bad |= (uint64_t)(_mm256_movemask_pd(badv) != 0);
  return i;
}

/* mss__quads2 with its options as constants, so no variant tests one per
 * particle (5% of a 100 x 100 step by hand: 2.90 against 3.05 ns per
 * spring-substep) */
__attribute__((target("avx2"))) static int32_t mss__semi_implicit_quads2(mss_world* w, double h, int32_t i0,
                                                                        int32_t i1, bool walls, mss__clearance* c,
                                                                        uint64_t* bad) {
  const bool damped = mss__external_of(w).damped;
#define MSS__QUADS2(walls_, probe_)                                         \
  (damped ? mss__quads2(w, h, i0, i1, walls_, c, bad, probe_, true)        \
          : mss__quads2(w, h, i0, i1, walls_, c, bad, probe_, false))
  if (walls) return bad ? MSS__QUADS2(true, true) : MSS__QUADS2(true, false);
  return bad ? MSS__QUADS2(false, true) : MSS__QUADS2(false, false);
#undef MSS__QUADS2
}
#endif

/* Semi-implicit Euler for particles [i0, i1), whose forces in f are
 * complete. The loop also writes each particle's external force at its new
 * velocity into f (mss__external_forces, the same expressions), the first
 * half of the next sub-step's force, so that sub-step needs no pass of its
 * own for it. With walls it also tracks each particle's clearance to them
 * (the minima go into c): the wall rule runs only when some particle
 * reaches one, so walls nobody touches cost little. Given bad (the step's
 * last sub-step), it also takes each particle's finite probe of the new
 * state (mss__finite_probe), a 1 in *bad for one that fails. Where the CPU
 * has AVX-512 the particles go four at a time (mss__semi_implicit_quads),
 * the rest one by one; both do the same operations. */
static inline void mss__semi_implicit_range(mss_world* w, double h, int32_t i0, int32_t i1, bool walls,
                                            mss__clearance* c, uint64_t* bad) {
  double* restrict x = w->s.x;
  double* restrict v = w->s.v;
  double* restrict f = w->f;
  const double* restrict im = w->inv_mass;
  const double* restrict r = w->s.radius;
  const double* restrict mass = w->s.mass;
  const uint8_t* restrict nailed = w->s.nailed;
  const mss__external ext = mss__external_of(w);
  const mss_walls b = w->s.def.walls;
  const double eps = w->s.def.contact_epsilon;
  const double gx = w->s.def.gravity[0], gy = w->s.def.gravity[1];
  double lox, loy, hix, hiy;
  uint64_t failed = 0;
  int32_t i = i0;
#if defined(MSS__WIDE)
  if (i1 - i0 >= 4 && mss__simd_wide()) {
    i = mss__semi_implicit_quads(w, h, i0, i1, walls, c, bad);
  } else if (i1 - i0 >= 4 && mss__simd_avx2()) {
    i = mss__semi_implicit_quads2(w, h, i0, i1, walls, c, bad);
  }
#endif
  lox = c->lox;
  loy = c->loy;
  hix = c->hix;
  hiy = c->hiy;
  for (; i < i1; i++) {
    const double hm = h * im[i];
    const double vx = v[2 * i] + hm * f[2 * i], vy = v[2 * i + 1] + hm * f[2 * i + 1];
    const double px = x[2 * i] + h * vx, py = x[2 * i + 1] + h * vy;
    v[2 * i] = vx;
    v[2 * i + 1] = vy;
    x[2 * i] = px;
    x[2 * i + 1] = py;
    f[2 * i] = ext.damped ? mass[i] * ext.gx - ext.cp * vx : mass[i] * ext.gx;
    f[2 * i + 1] = ext.damped ? mass[i] * ext.gy - ext.cp * vy : mass[i] * ext.gy;
    if (bad) failed |= (uint64_t)(mss__finite_probe(px, py, vx, vy, mass[i], gx, gy) != 0.0);
    if (walls) {
      const double gap = nailed[i] ? -INFINITY : r[i] + eps;
      lox = mss__dmin(lox, px - (b.xmin + gap));
      loy = mss__dmin(loy, py - (b.ymin + gap));
      hix = mss__dmin(hix, (b.xmax - gap) - px);
      hiy = mss__dmin(hiy, (b.ymax - gap) - py);
    }
  }
  c->lox = lox;
  c->loy = loy;
  c->hix = hix;
  c->hiy = hiy;
  if (bad) *bad |= failed;
}

typedef struct mss__semi_implicit_job {
  mss_world* w;
  double h;
  bool primed; /* f holds the external forces at the current velocities */
  bool probe;  /* this sub-step takes the finite probe (the step's last) */
  bool probed; /* the state is the probed one: finite says whether it passed */
  bool touched; /* the wall rule ran in some sub-step */
  bool finite;
  mss__clearance part[MSS_THREADS_MAX];
  uint64_t bad[MSS_THREADS_MAX];
} mss__semi_implicit_job;

/* One part of the plan's sub-step (one thread's): its springs in blocks
 * (of at most MSS__BLOCK springs), each followed by the integration of the interior particles
 * it completed, while their rows are in the cache. Each particle's force is
 * the one-pass scatter's sum, so neither the blocks nor the parts change a
 * bit (plan.c). */
static inline void mss__semi_implicit_block(mss_world* w, double h, int32_t g, bool walls, mss__clearance* c,
                                            uint64_t* probe) {
  const mss__plan* pl = &w->plan;
  int32_t k;
  mss__spring_segments(w, w->s.x, w->s.v, w->f, pl->parts > 1 ? pl->targets : NULL, pl->block_seg[g],
                       pl->block_seg[g + 1]);
  for (k = pl->block_iv[g]; k < pl->block_iv[g + 1]; k++) {
    if (walls) {
      mss__semi_implicit_range(w, h, pl->iv[2 * k], pl->iv[2 * k + 1], true, c, probe);
    } else {
      mss__semi_implicit_range(w, h, pl->iv[2 * k], pl->iv[2 * k + 1], false, c, probe);
    }
  }
}

MSS__CLONES static void mss__semi_implicit_part(void* context, int32_t part, int32_t parts) {
  mss__semi_implicit_job* job = context;
  mss_world* w = job->w;
  const mss__plan* pl = &w->plan;
  const bool walls = w->s.def.has_walls;
  mss__clearance c;
  uint64_t bad = 0;
  int32_t g;
  (void)parts;
  c.lox = c.loy = c.hix = c.hiy = INFINITY;
  mss__slots_clear(w, w->f, part);
  for (g = pl->part_block[part]; g < pl->part_block[part + 1]; g++) {
    mss__semi_implicit_block(w, job->h, g, walls, &c, job->probe ? &bad : NULL);
  }
  job->part[part] = c;
  job->bad[part] = bad;
}

/* A wave: count sub-steps of semi-implicit Euler (at most MSS__WAVE) in one
 * sweep over the blocks of a plan of one part, without the wall rule (which,
 * where some particle reaches a wall, runs over the whole state after a
 * sub-step): with walls, the clearances of its sub-steps are taken, and the
 * wave returns false where they say the rule would have run after one (the
 * caller then starts the step over, sub-step by sub-step). Sub-step q + 1
 * runs block g as soon as sub-step q has run the blocks that complete the
 * ends of its springs (block_need[g]), so each block's springs and particles
 * serve all the wave's sub-steps while they are in the cache, instead of one
 * sub-step per sweep over the whole state. Every block of every sub-step
 * reads and writes what it reads and writes sub-step by sub-step, so not a
 * bit changes: a spring reads its ends before their integration in its own
 * sub-step and after it in the sub-step before, and one sub-step at a time
 * sums into each particle's force. Sub-step q runs a block at most once per
 * round, so it stays at about its need behind sub-step q - 1 and the wave's
 * rows stay few. With last set, the last sub-step takes the finite probe
 * (*bad). On an AVX-512 machine (by hand) four sub-steps in flight gave
 * 1000 x 1000 3.3 to 3.6 ns per spring-substep (5.3 with one), eight 3.5:
 * the rows in flight outgrow the cache. */
#define MSS__WAVE MSS_WAVE_SUBSTEPS
MSS__CLONES static bool mss__semi_implicit_wave(mss_world* w, double h, int32_t count, bool last, uint64_t* bad) {
  const mss__plan* pl = &w->plan;
  const int32_t blocks = pl->part_block[1];
  const bool walls = w->s.def.has_walls;
  int32_t done[MSS__WAVE] = {0};
  mss__clearance c; /* the clearances of every sub-step of the wave */
  int32_t q;
  c.lox = c.loy = c.hix = c.hiy = INFINITY;
  while (done[count - 1] < blocks) {
    for (q = 0; q < count; q++) {
      const int32_t g = done[q];
      if (g < blocks && (q == 0 || pl->block_need[g] <= done[q - 1])) {
        mss__semi_implicit_block(w, h, g, walls, &c, last && q == count - 1 ? bad : NULL);
        done[q]++;
      }
    }
  }
  return mss__walls_untouched(w, c.lox, c.loy, c.hix, c.hiy);
}

/* A nailed particle has no velocity, whatever was written into it. */
static void mss__still_nails(mss_world* w) {
  double* restrict v = w->s.v;
  const uint8_t* restrict nailed = w->s.nailed;
  int32_t i;
  for (i = 0; i < w->s.n_particles; i++) {
    v[2 * i] = nailed[i] ? 0.0 : v[2 * i];
    v[2 * i + 1] = nailed[i] ? 0.0 : v[2 * i + 1];
  }
}

/* The sub-steps of semi-implicit Euler on one thread in waves (without
 * walls; with walls while no particle reaches one: see below); false when
 * a wave found the wall rule due, with the step not done. *asked: the last
 * sub-step before which the interrupt callback was asked (and said go on),
 * 0 for none, so that a step started over does not ask it twice. */
static bool mss__semi_implicit_waves(mss_world* w, double h, int32_t substeps, mss__semi_implicit_job* job,
                                     int32_t* s_out, int32_t* asked) {
  /* waves of up to MSS__WAVE sub-steps, each ending where the interrupt
   * callback is asked */
  const int32_t every = w->interrupt_fn ? w->interrupt_every : substeps;
  uint64_t bad = 0;
  int32_t s;
  if (!job->primed) mss__external_forces_threads(w, w->s.v, w->f);
  for (s = 0; s < substeps && !mss__interrupted(w, s);) {
    const int32_t count = mss__imin(mss__imin(substeps - s, MSS__WAVE), every - s % every);
    if (w->interrupt_fn && s > 0 && s % every == 0) *asked = s;
    if (!mss__semi_implicit_wave(w, h, count, s + count == substeps, &bad)) return false;
    s += count;
  }
  job->primed = true;
  job->probed = s == substeps;
  job->finite = bad == 0;
  *s_out = s;
  return true;
}

static void mss__clearance_merge(mss__clearance* c, const mss__clearance* part) {
  /* min is exact: the same clearances whatever the cut */
  c->lox = mss__dmin(c->lox, part->lox);
  c->loy = mss__dmin(c->loy, part->loy);
  c->hix = mss__dmin(c->hix, part->hix);
  c->hiy = mss__dmin(c->hiy, part->hiy);
}

/* One sub-step; last: the step's last, which takes the finite probe of the
 * state it leaves (job->probed and job->finite), unless the wall rule then
 * changes that state. */
static void mss__substep_semi_implicit(mss_world* w, double h, mss__semi_implicit_job* job, bool last) {
  const mss__plan* pl = &w->plan;
  const bool walls = w->s.def.has_walls;
  mss__clearance c;
  uint64_t bad = 0;
  int32_t p, k;
  if (!job->primed) mss__external_forces_threads(w, w->s.v, w->f);
  job->h = h;
  job->probe = last;
  mss__threads_run(w, mss__semi_implicit_part, job);
  c = job->part[0];
  for (p = 1; p < w->step_threads; p++) mss__clearance_merge(&c, &job->part[p]);
  for (p = 0; p < w->step_threads; p++) bad |= job->bad[p];
  /* the boundary particles, once every part is done */
  for (k = 0; k < pl->n_boundary; k++) {
    const int32_t i = pl->boundary[k];
    mss__forces_boundary(w, w->f, k);
    mss__semi_implicit_range(w, h, i, i + 1, walls, &c, last ? &bad : NULL);
  }
  job->primed = true;
  job->probed = last;
  job->finite = bad == 0;
  if (walls && (w->s.def.wall_contact == MSS_WALL_EXACT || !mss__walls_untouched(w, c.lox, c.loy, c.hix, c.hiy))) {
    mss__walls_contact(w, w->s.x, w->s.v, h, 1.0);
    job->touched = true;
    job->probed = false; /* the rule moved particles after the probe */
    /* the rule changed velocities: a point-damped external force is stale */
    if (w->s.def.point_damping > 0.0) job->primed = false;
  }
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
enum { MSS__VERLET_PLAIN, MSS__VERLET_POINT, MSS__VERLET_SPRING };

static int mss__verlet_kind(const mss_world* w) {
  if (w->s.def.spring_damping > 0.0) return MSS__VERLET_SPRING;
  return w->s.def.point_damping > 0.0 ? MSS__VERLET_POINT : MSS__VERLET_PLAIN;
}

static void mss__substep_verlet(mss_world* w, double h, int kind, const double* zero) {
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
      mss__walls_enforce(w, x, v, h, 0.5);
      mss__forces(w, x, v, f);
      for (i = 0; i < count; i++) v[i] += hh * f[i] * im[i >> 1];
      break;
    case MSS__VERLET_POINT:
      for (i = 0; i < count; i++) {
        const double fi = f[i] - cp * v[i];
        vt[i] = fi;
        v[i] += hh * fi * im[i >> 1];
        x[i] += h * v[i];
      }
      mss__walls_enforce(w, x, v, h, 0.5);
      for (i = 0; i < count; i++) vt[i] = v[i] + hh * vt[i] * im[i >> 1];
      mss__forces(w, x, zero, f);
      for (i = 0; i < count; i++) v[i] += hh * (f[i] - cp * vt[i]) * im[i >> 1];
      break;
    default:
      mss__forces(w, x, v, f);
      for (i = 0; i < count; i++) {
        v[i] += hh * f[i] * im[i >> 1];
        x[i] += h * v[i];
      }
      mss__walls_enforce(w, x, v, h, 0.5);
      for (i = 0; i < count; i++) vt[i] = v[i] + hh * f[i] * im[i >> 1];
      mss__forces(w, x, vt, f);
      for (i = 0; i < count; i++) v[i] += hh * f[i] * im[i >> 1];
      break;
  }
}

/* Classical RK4 on (x, v). Scratch: xt, vt (the stage state), sx, sv (the
 * weighted sums of the stage derivatives). */
static void mss__substep_rk4(mss_world* w, double h) {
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
  mss__walls_enforce(w, x, v, h, 1.0);
}

/* mss_world_step once its arguments passed, under the step's
 * floating-point modes (fp_modes.c) */
static mss_result mss__step_run(mss_world* w, double dt, int32_t substeps, double h) {
  const size_t bytes = 2 * (size_t)w->s.n_particles * sizeof(double);
  int32_t s;
  bool was_initial, exact, moving_nail = false;
  int32_t asked = 0; /* the callback already asked before sub-steps [1, asked] (a wave's trial) */
  bool probed = false, finite = false; /* the last sub-step's finite probe, where it took one */
  mss_result r;
  mss__threads_prepare(w);
  r = mss__check_state(w, true, &moving_nail);
  if (r != MSS_OK) return r;
  was_initial = w->has_initial;
  if (!w->has_initial) {
    r = mss_world_mark_initial(w);
    if (r != MSS_OK) return r;
  }
  if (w->guard_on && !w->guard_armed) mss__guard_arm(w);
  if (moving_nail) mss__still_nails(w);

  memset(&w->solver, 0, sizeof w->solver);
  w->solver.converged = true;
  exact = w->s.def.has_walls && w->s.def.wall_contact == MSS_WALL_EXACT;
  /* the exact wall contact needs each sub-step's start */
#define MSS__SUBSTEPS(call)                                                    \
  for (s = 0; s < substeps && (s <= asked || !mss__interrupted(w, s)); s++) { \
    if (exact) mss__walls_keep(w);                                             \
    call;                                                                      \
  }
  switch (w->s.def.integrator) {
    case MSS_EULER:
      MSS__SUBSTEPS(mss__substep_euler(w, h))
      break;
    case MSS_SEMI_IMPLICIT: {
      mss__semi_implicit_job job;
      job.w = w;
      job.primed = !moving_nail; /* the check's external forces, unless a velocity was zeroed since */
      job.probed = false;
      job.finite = false;
      /* In waves on one thread: without walls always; with walls of the
       * clamp rule, after a step that did not run the rule, as a trial: a
       * wave that finds the rule due (some particle reaching a wall) has
       * the step start over from the kept copy, sub-step by sub-step, and
       * so does the next step. The callback asked between waves of the
       * trial said go on, with the state of those sub-steps; the start over
       * does not ask it again there. Either way the bits are those of
       * sub-step by sub-step. */
      const bool waves = w->plan.parts == 1 && (!w->s.def.has_walls || (w->s.def.wall_contact == MSS_WALL_CLAMP &&
                                                                         !w->walls_touched));
      bool waved = false;
      job.touched = false;
      if (waves) {
        waved = mss__semi_implicit_waves(w, h, substeps, &job, &s, &asked);
        if (!waved) {
          /* the trial found the rule due: the state after the check again */
          memcpy(w->s.x, w->x0, bytes);
          memcpy(w->s.v, w->v0, bytes);
          if (moving_nail) mss__still_nails(w);
          job.primed = false;
        }
      }
      if (!waved) MSS__SUBSTEPS(mss__substep_semi_implicit(w, h, &job, s + 1 == substeps))
      w->walls_touched = job.touched;
      probed = job.probed;
      finite = job.finite;
      break;
    }
    case MSS_VERLET: {
      const int kind = mss__verlet_kind(w);
      /* a zero velocity for the point-damped force f(x, 0): the scratch's
       * second row, which no step writes while Verlet runs */
      double* zero = w->scratch + 2 * (size_t)w->s.particle_rows;
      if (kind == MSS__VERLET_POINT) {
        memset(zero, 0, 2 * (size_t)w->s.n_particles * sizeof(double));
        mss__forces(w, w->s.x, zero, w->f);
      } else if (kind == MSS__VERLET_PLAIN) {
        mss__forces(w, w->s.x, w->s.v, w->f);
      }
      MSS__SUBSTEPS(mss__substep_verlet(w, h, kind, zero))
      break;
    }
    case MSS_IMPLICIT:
      MSS__SUBSTEPS(mss__implicit_substep(w, h))
      break;
    case MSS_RK4:
      MSS__SUBSTEPS(mss__substep_rk4(w, h))
      break;
    default:
      return mss__refuse(w, MSS_ERR_BAD_INTEGRATOR, "integrator %d", (int)w->s.def.integrator);
  }
#undef MSS__SUBSTEPS

  if (s < substeps && mss__state_finite(w)) return mss__refuse_interrupted(w, dt, s, substeps);
  if (!(probed ? finite : mss__state_finite(w))) r = MSS_ERR_UNSTABLE;
  if (r == MSS_OK && !w->solver.converged) r = MSS_ERR_NOT_CONVERGED;
  if (r == MSS_OK && w->guard_on && mss__available_energy(w) > w->guard_factor * w->guard_ref + 1e-300) {
    r = MSS_ERR_UNSTABLE;
  }
  if (r != MSS_OK) {
    memcpy(w->s.x, w->x0, bytes);
    memcpy(w->s.v, w->v0, bytes);
    w->has_initial = was_initial; /* a failed first step records nothing */
    return mss__refuse_step(w, r, dt, substeps);
  }
  return r;
}

mss_result mss_world_step(mss_world* w, double dt, int32_t substeps) {
  double h;
  unsigned modes;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!mss__finite(dt) || !(dt > 0.0) || substeps < 1 || substeps > MSS_MAX_SUBSTEPS) {
    return mss__refuse_step(w, MSS_ERR_BAD_STEP, dt, substeps);
  }
  modes = mss__step_modes_enter(w);
  h = dt / substeps; /* in the step's modes too: the same h whatever the caller's rounding */
  r = h > 0.0 ? mss__step_run(w, dt, substeps, h) : mss__refuse_step(w, MSS_ERR_BAD_STEP, dt, substeps);
  mss__step_modes_leave(w, modes);
  return r;
}

/* The automatic step's check of a frame. The energy the scene holds above
 * its floor cannot rise within a frame (gravity is in it, damping and walls
 * take from it), so a rise is the integrator heating the scene: a frame the
 * estimate let through too coarse (springs compressed within it, a wall).
 * A frame may raise it by at most MSS__AUTO_GROWTH of the larger of its
 * value before and the reference (its value after the last edit, plus the
 * work gravity does over the scene's size), and never above
 * MSS__AUTO_CEILING times the reference; else it is taken back and run with
 * twice the sub-steps, up to the cap, past which the step is UNSTABLE. */
#define MSS__AUTO_GROWTH 0.05
#define MSS__AUTO_CEILING 2.0

/* mss_world_step_auto once its arguments passed, under the step's
 * floating-point modes (fp_modes.c) */
static mss_result mss__step_auto_run(mss_world* w, double dt, double safety, int32_t max_substeps,
                                     int32_t* out_substeps) {
  const size_t bytes = 2 * (size_t)w->s.n_particles * sizeof(double);
  double hmax, need, floor = 0.0, scale = 0.0, before;
  int32_t n;
  mss__threads_prepare(w);
  if (mss__check_state(w, false, NULL) != MSS_OK) return mss__refused(w, MSS_ERR_BAD_STATE);
  hmax = safety * mss__max_stable_dt(w, w->f);
  if (!(hmax > 0.0)) return mss__refuse_auto(w, MSS_ERR_SUBSTEP_CAP, dt, safety, max_substeps, hmax);
  need = ceil(dt / hmax);
  if (need > (double)max_substeps) return mss__refuse_auto(w, MSS_ERR_SUBSTEP_CAP, dt, safety, max_substeps, hmax);
  n = need < 1.0 ? 1 : (int32_t)need;
  /* ceil() of a rounded quotient can land one short: make sure h <= hmax */
  while (n < max_substeps && dt / n > hmax) n++;
  if (dt / n > hmax) return mss__refuse_auto(w, MSS_ERR_SUBSTEP_CAP, dt, safety, max_substeps, hmax);
  mss__energy_floor(w, &floor, &scale);
  before = mss__available_energy_above(w, floor);
  if (!w->auto_armed) {
    w->auto_ref = before + scale;
    w->auto_armed = true;
  }
  w->auto_last.estimated = n;
  w->auto_last.retries = 0;
  w->auto_last.reestimates = 0;
  w->auto_last.substeps = 0;
  for (;;) {
    const bool was_initial = w->has_initial;
    const mss_result r = mss_world_step(w, dt, n);
    double after;
    if (r != MSS_OK) return r;
    after = mss__available_energy_above(w, floor);
    w->auto_last.energy_ratio = before > 0.0 ? after / before : 1.0;
    if (after <= before + MSS__AUTO_GROWTH * mss__dmax(fabs(before), w->auto_ref) &&
        after <= MSS__AUTO_CEILING * w->auto_ref) {
      /* the estimate again, at the state the frame reached: springs
       * compressed within it may need a finer step than its start did */
      const double hend = safety * mss__max_stable_dt(w, w->f);
      if (n >= max_substeps || !(hend > 0.0) || dt / n <= hend) break;
      memcpy(w->s.x, w->x0, bytes);
      memcpy(w->s.v, w->v0, bytes);
      w->has_initial = was_initial;
      need = ceil(dt / hend);
      n = need >= (double)max_substeps ? max_substeps : (int32_t)need > n ? (int32_t)need : n + 1;
      w->auto_last.reestimates++;
      continue;
    }
    /* the frame heated the scene: take it back and run it finer */
    memcpy(w->s.x, w->x0, bytes);
    memcpy(w->s.v, w->v0, bytes);
    w->has_initial = was_initial;
    if (n >= max_substeps) return mss__refuse_step(w, MSS_ERR_UNSTABLE, dt, n);
    n = n > max_substeps / 2 ? max_substeps : 2 * n;
    w->auto_last.retries++;
  }
  w->auto_last.substeps = n;
  if (out_substeps) *out_substeps = n;
  return MSS_OK;
}

mss_result mss_world_step_auto(mss_world* w, double dt, double safety, int32_t max_substeps, int32_t* out_substeps) {
  unsigned modes;
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (!mss__finite(dt) || !(dt > 0.0)) return mss__refuse_auto(w, MSS_ERR_BAD_STEP, dt, safety, max_substeps, 0.0);
  if (!mss__finite(safety)) return mss__refuse_auto(w, MSS_ERR_NOT_FINITE, dt, safety, max_substeps, 0.0);
  if (!(safety > 0.0) || safety > 1.0 || max_substeps < 1 || max_substeps > MSS_MAX_SUBSTEPS) {
    return mss__refuse_auto(w, MSS_ERR_BAD_VALUE, dt, safety, max_substeps, 0.0);
  }
  modes = mss__step_modes_enter(w);
  r = mss__step_auto_run(w, dt, safety, max_substeps, out_substeps);
  mss__step_modes_leave(w, modes);
  return r;
}

mss_result mss_world_step_frame(mss_world* w, double dt, int32_t* out_substeps) {
  mss_result r;
  if (!w) return mss__refuse(w, MSS_ERR_NULL, NULL);
  if (w->s.def.auto_substeps) {
    return mss_world_step_auto(w, dt, MSS_AUTO_SAFETY_DEFAULT, MSS_AUTO_MAX_SUBSTEPS_DEFAULT, out_substeps);
  }
  r = mss_world_step(w, dt, w->s.def.substeps);
  if (r == MSS_OK && out_substeps) *out_substeps = w->s.def.substeps;
  return r;
}

mss_result mss_world_auto_info(const mss_world* w, mss_auto_info* out) {
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = w->auto_last;
  return MSS_OK;
}

mss_result mss_world_solver_info(const mss_world* w, mss_solver_info* out) {
  if (!w || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  *out = w->solver;
  return MSS_OK;
}

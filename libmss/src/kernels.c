/* SPDX-License-Identifier: MIT */
/* The hot kernels, written once over the vector type of simd.h and compiled
 * once per target (libmss/CMakeLists.txt: MSS__SIMD_TARGET, and
 * MSS__SIMD_SUFFIX for the name of the target's table). Each option of a
 * kernel (damping, walls, the probe, ...) is a constant of an instance, so
 * no instance tests one per spring or per particle.
 *
 * What keeps the bits: every lane computes the scalar target's expression,
 * operation for operation (simd.h: correctly rounded, nothing fused), and
 * the forces are added into their rows in spring order: a group's rows one
 * spring after another (gather), or, for a run, the a rows and the b rows of
 * the group in the order that gives each row its forces in spring order
 * (run, below). */
#include <math.h>
#include <stddef.h>
#include "kernels.h"
#include "simd.h"

#define MSS__CAT2(a, b) a##b
#define MSS__CAT(a, b) MSS__CAT2(a, b)
#define MSS__K(name) MSS__CAT(name##_, MSS__SIMD_SUFFIX)

#if defined(__GNUC__) || defined(__clang__)
#define MSS__BODY static inline __attribute__((always_inline))
#else
#define MSS__BODY static inline
#endif

/* ---- springs ----------------------------------------------------------------
 * Hooke springs: force on a is k (L - l) u, u the unit vector from a to b;
 * the negative on b. At L = 0 the direction is undefined and the force is 0
 * (for l = 0 it is exactly k (b - a), which is 0 there too). With damping,
 * c_s ((v_b - v_a) . u) u is added on a:
 *   s = k (L - l) / L  [+ c_s (dv . d) / L / L],  force on a = s d. */

/* The factor s of each spring of a group, from its rows' differences
 * (lanes in order P) and its values. */
MSS__BODY mss_v mss__factor(mss_v len, mss_v inv, mss_v kk, mss_v rr, mss_v dx, mss_v dy, mss_v cs, mss_v dv0,
                            mss_v dv1, const bool damped) {
  mss_v s = mss_v_mul(mss_v_mul(kk, mss_v_sub(len, rr)), inv);
  if (damped) {
    mss_v vx, vy;
    mss_v_unzip(dv0, dv1, &vx, &vy);
    s = mss_v_add(s, mss_v_mul(mss_v_mul(mss_v_mul(cs, mss_v_add(mss_v_mul(vx, dx), mss_v_mul(vy, dy))), inv), inv));
  }
  return s;
}

/* A group's geometry: its rows' differences d0, d1, their x and y parts in
 * order P, the lengths and their inverses (0 for a length 0). */
MSS__BODY void mss__geometry(mss_v d0, mss_v d1, mss_v* dx, mss_v* dy, mss_v* len, mss_v* inv) {
  mss_v_unzip(d0, d1, dx, dy);
  *len = mss_v_sqrt(mss_v_add(mss_v_mul(*dx, *dx), mss_v_mul(*dy, *dy)));
  *inv = mss_v_and(mss_m_gt(*len, mss_v_set1(0.0)), mss_v_div(mss_v_set1(1.0), *len));
}

/* Any springs: each group's ends gathered row by row, its forces scattered
 * spring by spring into the rows of a->to (with targets; else into the
 * ends, read through the same pointer). Every array is read through a
 * local pointer: the intrinsics' stores may alias anything, so a field of
 * *a read in the loop would be read again after each. */
MSS__BODY int32_t mss__gather(const mss__spring_args* a, int32_t j0, int32_t j1, const bool damped,
                              const bool targets) {
  const double* restrict x = a->x;
  const double* restrict v = a->v;
  double* restrict out = a->out;
  const int32_t* restrict ends = a->ends;
  const int32_t* restrict to = targets ? a->to : a->ends; /* the ends: one pointer for both */
  const double* restrict k = a->k;
  const double* restrict rest = a->rest;
  const mss_v cs = mss_v_set1(a->cs);
  int32_t j;
  for (j = j0; j + MSS_W <= j1; j += MSS_W) {
    const int32_t* e = ends + 2 * (size_t)j;
    mss_v a0, a1, b0, b1, d0, d1, dx, dy, len, inv, s, s0, s1, dv0, dv1;
    mss_v_gather_rows(x, e, 2, &a0, &a1);
    mss_v_gather_rows(x, e + 1, 2, &b0, &b1);
    d0 = mss_v_sub(b0, a0);
    d1 = mss_v_sub(b1, a1);
    mss__geometry(d0, d1, &dx, &dy, &len, &inv);
    dv0 = dv1 = d0;
    if (damped) {
      mss_v_gather_rows(v, e, 2, &a0, &a1);
      mss_v_gather_rows(v, e + 1, 2, &b0, &b1);
      dv0 = mss_v_sub(b0, a0);
      dv1 = mss_v_sub(b1, a1);
    }
    s = mss__factor(len, inv, mss_v_load_p(k + j), mss_v_load_p(rest + j), dx, dy, cs, dv0, dv1, damped);
    mss_v_spread_p(s, &s0, &s1);
    mss_v_scatter_rows(out, to + 2 * (size_t)j, mss_v_mul(s0, d0), mss_v_mul(s1, d1));
  }
  return j;
}

/* Rows q (2 MSS_W doubles) op= (f0, f1). */
#define MSS__RMW(q, op, f0, f1)                                 \
  do {                                                          \
    mss_v_store(q, op(mss_v_load(q), f0));                      \
    mss_v_store((q) + MSS_W, op(mss_v_load((q) + MSS_W), f1));  \
  } while (0)

/* A run: springs [j0, j1) with ends a0 + t and a0 + d + t (t = j - j0), their
 * rows contiguous, read and written a group at a time; with uniform, one
 * stiffness and one rest length for all (the plan's refresh checks it), held
 * in registers. Where the b rows of a group overlap its a rows (d < MSS_W)
 * the b rows are written first: a particle that is end b of spring t - d and
 * end a of spring t gets the two forces in spring order. For d = 1 (a chain:
 * each spring's end b is the next one's end a) the group's b forces are its
 * a forces shifted by one row, the row shifted out carried to the next
 * group, so each row is read and written once: (f - F[t - 1]) + F[t], the
 * same two operations in the same order. The loop starts each group's
 * square root and division one group ahead, behind the group before (the
 * same operations on the same values). */
MSS__BODY int32_t mss__run(const mss__spring_args* a, int32_t j0, int32_t j1, const bool damped, const bool uniform) {
  const double* restrict x = a->x;
  const double* restrict v = a->v;
  double* restrict out = a->out;
  const double* restrict k = a->k;
  const double* restrict rest = a->rest;
  const int32_t a0 = a->ends[2 * (size_t)j0], d = a->ends[2 * (size_t)j0 + 1] - a0;
  const mss_v cs = mss_v_set1(a->cs), zero = mss_v_set1(0.0);
  const mss_v ku = mss_v_set1(k[j0]), ru = mss_v_set1(rest[j0]);
  mss_v carry0 = zero, carry1 = zero; /* d = 1: the last group's forces, +0 before the first */
  mss_v d0 = zero, d1 = zero, ex = zero, ey = zero, len = zero, inv = zero;
  int32_t j = j0;
  if (j + MSS_W <= j1) {
    const size_t ra = 2 * (size_t)a0, rb = ra + 2 * (size_t)d;
    d0 = mss_v_sub(mss_v_load(x + rb), mss_v_load(x + ra));
    d1 = mss_v_sub(mss_v_load(x + rb + MSS_W), mss_v_load(x + ra + MSS_W));
    mss__geometry(d0, d1, &ex, &ey, &len, &inv);
  }
  for (; j + MSS_W <= j1; j += MSS_W) {
    const size_t ra = 2 * ((size_t)a0 + (size_t)(j - j0)), rb = ra + 2 * (size_t)d;
    const mss_v c0 = d0, c1 = d1, dx = ex, dy = ey, clen = len, cinv = inv;
    const mss_v kk = uniform ? ku : mss_v_load_p(k + j);
    const mss_v rr = uniform ? ru : mss_v_load_p(rest + j);
    mss_v s, s0, s1, f0, f1, dv0 = zero, dv1 = zero;
    if (j + 2 * MSS_W <= j1) {
      const size_t na = ra + 2 * MSS_W, nb = rb + 2 * MSS_W;
      d0 = mss_v_sub(mss_v_load(x + nb), mss_v_load(x + na));
      d1 = mss_v_sub(mss_v_load(x + nb + MSS_W), mss_v_load(x + na + MSS_W));
      mss__geometry(d0, d1, &ex, &ey, &len, &inv);
    }
    if (damped) {
      dv0 = mss_v_sub(mss_v_load(v + rb), mss_v_load(v + ra));
      dv1 = mss_v_sub(mss_v_load(v + rb + MSS_W), mss_v_load(v + ra + MSS_W));
    }
    s = mss__factor(clen, cinv, kk, rr, dx, dy, cs, dv0, dv1, damped);
    mss_v_spread_p(s, &s0, &s1);
    f0 = mss_v_mul(s0, c0);
    f1 = mss_v_mul(s1, c1);
    if (d == 1) {
      mss_v b0, b1;
      mss_v_shift_rows(carry0, carry1, f0, f1, &b0, &b1);
      mss_v_store(out + ra, mss_v_add(mss_v_sub(mss_v_load(out + ra), b0), f0));
      mss_v_store(out + ra + MSS_W, mss_v_add(mss_v_sub(mss_v_load(out + ra + MSS_W), b1), f1));
      carry0 = f0;
      carry1 = f1;
    } else if (d < MSS_W) {
      MSS__RMW(out + rb, mss_v_sub, f0, f1);
      MSS__RMW(out + ra, mss_v_add, f0, f1);
    } else {
      MSS__RMW(out + ra, mss_v_add, f0, f1);
      MSS__RMW(out + rb, mss_v_sub, f0, f1);
    }
  }
  if (d == 1 && j > j0) {
    /* the last group's last spring on its end b, the row after the group */
    double* q = out + 2 * ((size_t)a0 + (size_t)(j - j0));
    mss_r_store(q, mss_r_sub(mss_r_load(q), mss_v_last_row(carry0, carry1)));
  }
  return j;
}
#undef MSS__RMW

/* ---- the state check --------------------------------------------------------
 * Every value a user can write through the state arrays, for a group of
 * particles: positions and velocities finite; m finite and > 0 with a finite
 * inverse; r finite and >= 0 (NaN fails the comparisons); a flag 0 or 1; the
 * weight m g finite and the fit in the box 2 r < room (mss__limits). It
 * writes the inverse masses (0 for a nailed particle) and, with keep, the
 * copy of the state and the external forces into f. q * 0 is 0 for finite q
 * and NaN for NaN or infinity, so one sum of such products tests them all. */
MSS__BODY int32_t mss__check(const mss__particle_args* a, int32_t i0, int32_t i1, uint64_t* bad_out,
                             uint64_t* moving_out, const bool keep, const bool damped, const bool stream) {
  const mss_v zero = mss_v_set1(0.0), one = mss_v_set1(1.0), two = mss_v_set1(2.0);
  const mss_v gmax = mss_v_set1(a->gmax), dmax = mss_v_set1(1.7976931348623157e308), room = mss_v_set1(a->room);
  const mss_v cp = mss_v_set1(a->cp);
  mss_v g0, g1;
  const double* restrict x = a->x;
  const double* restrict v = a->v;
  const double* restrict mass = a->mass;
  const double* restrict radius = a->radius;
  const uint8_t* restrict nailed = a->nailed;
  double* restrict inv_mass = a->inv_mass;
  double* restrict x0 = a->x0;
  double* restrict v0 = a->v0;
  double* restrict f = a->f;
  mss_m bad = mss_m_none(), moving = mss_m_none();
  int32_t i;
  mss_v_pair(a->gx, a->gy, &g0, &g1);
  for (i = i0; i + MSS_W <= i1; i += MSS_W) {
    const size_t r = 2 * (size_t)i;
    const mss_v X0 = mss_v_load(x + r), X1 = mss_v_load(x + r + MSS_W);
    const mss_v V0 = mss_v_load(v + r), V1 = mss_v_load(v + r + MSS_W);
    const mss_v m = mss_v_load(mass + i), rad = mss_v_load(radius + i);
    const mss_v im = mss_v_div(one, m); /* infinite for a subnormal mass */
    const mss_v nail = mss_v_u8(nailed + i);
    const mss_v rows = mss_v_add(mss_v_add(mss_v_mul(X0, zero), mss_v_mul(X1, zero)),
                                 mss_v_add(mss_v_mul(V0, zero), mss_v_mul(V1, zero)));
    const mss_v own = mss_v_add(mss_v_add(mss_v_mul(m, zero), mss_v_mul(rad, zero)), mss_v_mul(im, zero));
    mss_v n0, n1;
    bad = mss_m_or(bad, mss_m_or(mss_m_ne(rows, zero), mss_m_ne(own, zero)));
    bad = mss_m_or(bad, mss_m_or(mss_m_ngt(m, zero), mss_m_nge(rad, zero)));
    bad = mss_m_or(bad, mss_m_gt(nail, one));
    bad = mss_m_or(bad, mss_m_nle(mss_v_mul(m, gmax), dmax));
    bad = mss_m_or(bad, mss_m_nlt(mss_v_mul(two, rad), room));
    mss_v_store(inv_mass + i, mss_v_and(mss_m_eq(nail, zero), im));
    /* a nailed particle with a velocity other than +0: the bits of its row */
    mss_v_spread(nail, &n0, &n1);
    moving = mss_m_or(moving, mss_m_or(mss_m_and(mss_m_gt(n0, zero), mss_m_bits(V0)),
                                       mss_m_and(mss_m_gt(n1, zero), mss_m_bits(V1))));
    if (keep) {
      mss_v m0, m1, mg0, mg1;
      if (stream) {
        /* past the cache: read back only after a failed step */
        mss_v_stream(x0 + r, X0);
        mss_v_stream(x0 + r + MSS_W, X1);
        mss_v_stream(v0 + r, V0);
        mss_v_stream(v0 + r + MSS_W, V1);
      } else {
        mss_v_store(x0 + r, X0);
        mss_v_store(x0 + r + MSS_W, X1);
        mss_v_store(v0 + r, V0);
        mss_v_store(v0 + r + MSS_W, V1);
      }
      mss_v_spread(m, &m0, &m1);
      mg0 = mss_v_mul(m0, g0);
      mg1 = mss_v_mul(m1, g1);
      mss_v_store(f + r, damped ? mss_v_sub(mg0, mss_v_mul(cp, V0)) : mg0);
      mss_v_store(f + r + MSS_W, damped ? mss_v_sub(mg1, mss_v_mul(cp, V1)) : mg1);
    }
  }
  if (keep && stream) mss_stream_fence(); /* the streamed copy visible before the step goes on */
  *bad_out |= (uint64_t)mss_m_any(bad);
  *moving_out |= (uint64_t)mss_m_any(moving);
  return i;
}

/* ---- semi-implicit Euler ------------------------------------------------------
 *   v' = v + h f / m,  x' = x + h v',  then f = m g - c_p v' (the first half of
 * the next sub-step's force). With walls, the clearances of free particles
 * to the walls' contact lines, min of x' - (xmin + r + eps) and (xmax - r -
 * eps) - x' (min is exact, whatever the grouping). With the probe, each
 * particle's x' * 0 + v' * 0 + (m |v'|^2) * 0 + (m g . x') * 0: NaN for a
 * state of infinite value or energy (each row's sums are the same in either
 * lane: x + y = y + x). */
MSS__BODY int32_t mss__integrate(const mss__particle_args* a, int32_t i0, int32_t i1, mss__clearance* c,
                                 uint64_t* bad_out, const bool walls, const bool probe, const bool damped) {
  const mss_v hh = mss_v_set1(a->h), cp = mss_v_set1(a->cp), eps = mss_v_set1(a->eps), zero = mss_v_set1(0.0);
  const mss_v nailed_gap = mss_v_set1(-INFINITY);
  mss_v g[2], gf[2], bmin[2], bmax[2], lo[2], hi[2];
  double* restrict x = a->x;
  double* restrict v = a->v;
  double* restrict f = a->f;
  const double* restrict im = a->inv_mass;
  const double* restrict mass = a->mass;
  const double* restrict radius = a->radius;
  const uint8_t* restrict nailed = a->nailed;
  mss_m bad = mss_m_none();
  int32_t i;
  mss_v_pair(a->gx, a->gy, &g[0], &g[1]);
  mss_v_pair(a->grav[0], a->grav[1], &gf[0], &gf[1]);
  mss_v_pair(a->walls.xmin, a->walls.ymin, &bmin[0], &bmin[1]);
  mss_v_pair(a->walls.xmax, a->walls.ymax, &bmax[0], &bmax[1]);
  mss_v_pair(c->lox, c->loy, &lo[0], &lo[1]);
  mss_v_pair(c->hix, c->hiy, &hi[0], &hi[1]);
  for (i = i0; i + MSS_W <= i1; i += MSS_W) {
    mss_v hm[2], ms[2], gap[2], vn[2], xn[2];
    int half;
    mss_v_spread(mss_v_load(im + i), &hm[0], &hm[1]);
    mss_v_spread(mss_v_load(mass + i), &ms[0], &ms[1]);
    if (walls) {
      mss_v r0, r1, n0, n1;
      mss_v_spread(mss_v_load(radius + i), &r0, &r1);
      mss_v_spread(mss_v_u8(nailed + i), &n0, &n1);
      gap[0] = mss_v_blend(mss_m_gt(n0, zero), mss_v_add(r0, eps), nailed_gap);
      gap[1] = mss_v_blend(mss_m_gt(n1, zero), mss_v_add(r1, eps), nailed_gap);
    }
    for (half = 0; half < 2; half++) {
      const size_t r = 2 * (size_t)i + (size_t)half * MSS_W;
      const mss_v mg = mss_v_mul(ms[half], g[half]);
      vn[half] = mss_v_add(mss_v_load(v + r), mss_v_mul(mss_v_mul(hh, hm[half]), mss_v_load(f + r)));
      xn[half] = mss_v_add(mss_v_load(x + r), mss_v_mul(hh, vn[half]));
      mss_v_store(v + r, vn[half]);
      mss_v_store(x + r, xn[half]);
      mss_v_store(f + r, damped ? mss_v_sub(mg, mss_v_mul(cp, vn[half])) : mg);
      if (walls) {
        lo[half] = mss_v_min(mss_v_sub(xn[half], mss_v_add(bmin[half], gap[half])), lo[half]);
        hi[half] = mss_v_min(mss_v_sub(mss_v_sub(bmax[half], gap[half]), xn[half]), hi[half]);
      }
    }
    if (probe) {
      mss_v v2[2], gx[2];
      for (half = 0; half < 2; half++) {
        v2[half] = mss_v_mul(vn[half], vn[half]);
        gx[half] = mss_v_mul(gf[half], xn[half]);
      }
      mss_v_pair_sum(v2[0], v2[1], &v2[0], &v2[1]);
      mss_v_pair_sum(gx[0], gx[1], &gx[0], &gx[1]);
      for (half = 0; half < 2; half++) {
        const mss_v ke = mss_v_mul(ms[half], v2[half]), pe = mss_v_mul(ms[half], gx[half]);
        const mss_v sum = mss_v_add(mss_v_add(mss_v_mul(xn[half], zero), mss_v_mul(vn[half], zero)),
                                    mss_v_add(mss_v_mul(ke, zero), mss_v_mul(pe, zero)));
        bad = mss_m_or(bad, mss_m_ne(sum, zero));
      }
    }
  }
  if (walls) {
    mss_v_fold_min(lo[0], lo[1], &c->lox, &c->loy);
    mss_v_fold_min(hi[0], hi[1], &c->hix, &c->hiy);
  }
  if (probe) *bad_out |= (uint64_t)mss_m_any(bad);
  return i;
}

/* ---- the instances and the table -------------------------------------------- */

#define MSS__GATHER(dm, tg)                                                                           \
  static int32_t MSS__K(mss__gather_##dm##tg)(const mss__spring_args* a, int32_t j0, int32_t j1) { \
    return mss__gather(a, j0, j1, dm, tg);                                                            \
  }
#define MSS__RUN(dm, un)                                                                           \
  static int32_t MSS__K(mss__run_##dm##un)(const mss__spring_args* a, int32_t j0, int32_t j1) { \
    return mss__run(a, j0, j1, dm, un);                                                            \
  }
#define MSS__CHECK(kp, dm, st)                                                                   \
  static int32_t MSS__K(mss__check_##kp##dm##st)(const mss__particle_args* a, int32_t i0, int32_t i1, \
                                                 uint64_t* bad, uint64_t* moving) {               \
    return mss__check(a, i0, i1, bad, moving, kp, dm, st);                                       \
  }
#define MSS__INTEGRATE(wl, pr, dm)                                                                   \
  static int32_t MSS__K(mss__integrate_##wl##pr##dm)(const mss__particle_args* a, int32_t i0, int32_t i1, \
                                                     mss__clearance* c, uint64_t* bad) {              \
    return mss__integrate(a, i0, i1, c, bad, wl, pr, dm);                                            \
  }
MSS__GATHER(0, 0)
MSS__GATHER(0, 1)
MSS__GATHER(1, 0)
MSS__GATHER(1, 1)
MSS__RUN(0, 0)
MSS__RUN(0, 1)
MSS__RUN(1, 0)
MSS__RUN(1, 1)
MSS__CHECK(0, 0, 0)
MSS__CHECK(0, 0, 1)
MSS__CHECK(0, 1, 0)
MSS__CHECK(0, 1, 1)
MSS__CHECK(1, 0, 0)
MSS__CHECK(1, 0, 1)
MSS__CHECK(1, 1, 0)
MSS__CHECK(1, 1, 1)
MSS__INTEGRATE(0, 0, 0)
MSS__INTEGRATE(0, 0, 1)
MSS__INTEGRATE(0, 1, 0)
MSS__INTEGRATE(0, 1, 1)
MSS__INTEGRATE(1, 0, 0)
MSS__INTEGRATE(1, 0, 1)
MSS__INTEGRATE(1, 1, 0)
MSS__INTEGRATE(1, 1, 1)

const mss__kernels MSS__K(mss__kernels) = {
    MSS__SIMD_TARGET,
    MSS_W,
    {{MSS__K(mss__gather_00), MSS__K(mss__gather_01)}, {MSS__K(mss__gather_10), MSS__K(mss__gather_11)}},
    {{MSS__K(mss__run_00), MSS__K(mss__run_01)}, {MSS__K(mss__run_10), MSS__K(mss__run_11)}},
    {{{MSS__K(mss__check_000), MSS__K(mss__check_001)}, {MSS__K(mss__check_010), MSS__K(mss__check_011)}},
     {{MSS__K(mss__check_100), MSS__K(mss__check_101)}, {MSS__K(mss__check_110), MSS__K(mss__check_111)}}},
    {{{MSS__K(mss__integrate_000), MSS__K(mss__integrate_001)},
      {MSS__K(mss__integrate_010), MSS__K(mss__integrate_011)}},
     {{MSS__K(mss__integrate_100), MSS__K(mss__integrate_101)},
      {MSS__K(mss__integrate_110), MSS__K(mss__integrate_111)}}},
};

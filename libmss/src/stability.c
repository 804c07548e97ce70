/* SPDX-License-Identifier: MIT */
/* Stable-step estimates. For every free particle i the Gershgorin bound on
 * the stiffness and damping rows gives
 *   omega_i^2 = (1 / m_i) sum_{springs at i} k (1 + free_j),
 *   gamma_i = (c_p + c_s sum_{springs at i} (1 + free_j)) / m_i
 * (gamma = 2 zeta omega for the model spring). Every mode of the scene has
 * omega^2 in [0, max_i omega_i^2] and gamma in [c_p / m_max, max_i gamma_i],
 * and the scene's limit is the integrator's least over that rectangle
 * (docs/physics.md, "The stable-step estimate"); for one (omega, gamma):
 *   semi-implicit Euler: a < 2 (sqrt(1 + zeta^2) - zeta)  <=>  h < 4 / (sqrt(4 w^2 + g^2) + g)
 *   velocity Verlet:     h < 2 / g and, when 4 w^2 >= 3 g^2, h < 4 / (g + sqrt(4 w^2 - 3 g^2))
 *   explicit Euler:      h <= g / w^2 (zeta <= 1),  h <= 4 / (g + sqrt(g^2 - 4 w^2)) (zeta >= 1)
 *   RK4:                 h |lambda| inside R(z) = 1 + z + ... + z^4/24's region along the
 *                        eigenvalue's ray (a table over zeta; 2 sqrt 2 undamped)
 *   implicit Euler:      unconditionally stable. */
#include <math.h>
#include <sched.h>
#include <string.h>
#include "world_internal.h"

/* RK4's stability region along the ray of a damped oscillator's
 * eigenvalues, lambda = omega (-zeta + i sqrt(1 - zeta^2)): the largest
 * h |lambda| with |R(h lambda)| <= 1, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24,
 * for zeta = k / 128, k = 0 .. 128 (computed by bisection on |R| = 1). It is
 * 2 sqrt 2 at zeta = 0, 2.9601 at its highest (zeta near 0.14), 2.6156 at
 * its lowest (zeta near 0.54), and 2.7853 (the real axis) at zeta = 1. */
#define MSS__RK4_TABLE_STEPS 128
static const double mss__rk4_radius[MSS__RK4_TABLE_STEPS + 1] = {
    2.8284271247461898, 2.8443484001607477, 2.8589730898022254, 2.8723854743724253,
    2.8846568460563415, 2.8958480866957417, 2.9060116284779802, 2.9151929710441946,
    2.9234318741998613, 2.9307633097035728, 2.9372182317652689, 2.9428242096314996,
    2.9476059543506592, 2.9515857638463556, 2.9547839047212539, 2.9572189450701942,
    2.9589080495336151, 2.9598672455518473, 2.9601116680660917, 2.9596557885950809,
    2.9585136335827986, 2.9566989960757146, 2.9542256440808514, 2.9511075283240968,
    2.9473589915257001, 2.9429949806966498, 2.9380312632996972, 2.9324846473803072,
    2.9263732049285314, 2.9197164967624727, 2.9125357961173322, 2.9048543068853707,
    2.8966973711059048, 2.8880926589014888, 2.879070332678932, 2.8696631761802101,
    2.8599066780320275, 2.8498390589872304, 2.8395012322744879, 2.8289366875640569,
    2.8181912911636595, 2.8073129982444334, 2.7963514771059739, 2.7853576505141064,
    2.7743831646172574, 2.7634798013597739, 2.7526988550704705, 2.7420904974186757,
    2.7317031567035266, 2.7215829371738374, 2.7117731017228999, 2.7023136370984822,
    2.6932409151878303, 2.6845874576139344, 2.6763818044972272, 2.6686484824226806,
    2.6614080618882583, 2.6546772910861658, 2.6484692908722285, 2.6427937951260394,
    2.6376574211852364, 2.6330639563724803, 2.6290146485267147, 2.6255084906270123,
    2.6225424918304832, 2.6201119293663049, 2.6182105776249327, 2.6168309123950024,
    2.6159642895107753, 2.6156010981894227, 2.6157308900876544, 2.6163424856284241,
    2.6174240594812326, 2.6189632072632274, 2.6209469955984366, 2.6233619976594102,
    2.6261943162441228, 2.6294295963306511, 2.6330530289175611, 2.6370493478096946,
    2.6414028208543114, 2.6460972369760989, 2.6511158902039385, 2.6564415617289532,
    2.6620565008826018, 2.6679424057752903, 2.6740804041898452, 2.6804510351797211,
    2.6870342316789202, 2.6938093042891094, 2.7007549262696715, 2.7078491196189303,
    2.7150692420002209, 2.7223919741357969, 2.729793307165612, 2.7372485293477107,
    2.7447322113629302, 2.7522181893792461, 2.7596795449303304, 2.7670885805682968,
    2.7744167901609837, 2.7816348226180292, 2.7887124377451178, 2.7956184528395247,
    2.8023206785493051, 2.8087858424197383, 2.8149794984404539, 2.820865920781511,
    2.8264079797635762, 2.8315669979441305, 2.836302584017643, 2.8405724420247358,
    2.8443321531491463, 2.8475349271632822, 2.8501313203836465, 2.8520689168501341,
    2.8532919694018077, 2.8537409974697354, 2.8533523388727682, 2.8520576538781897,
    2.8497833815660409, 2.8464501515445333, 2.8419721589383409, 2.8362565182347956,
    2.8292026233487837, 2.8207015590164404, 2.8106356348893673, 2.7988781517820134,
    2.7852935634052818};
/* The real-axis limit: |R(-x)| <= 1 for x <= 2.785293563405282. */
#define MSS__RK4_REAL 2.785293563405282

/* The smallest radius for zeta in [z0, z1] within [0, 1]: the smallest of
 * the entries around it, less 1e-5 of it (the curve dips up to 5e-6 below
 * that between entries). */
static double mss__rk4_ray_min(double z0, double z1) {
  int k0, k1, k;
  double r = INFINITY;
  /* into [0, 1] before the conversion, a NaN to the whole range: with an
   * infinite omega and gamma, gamma / (2 omega) is NaN, whose (int) was
   * undefined and read the table at INT_MIN (found by tests/fuzz/fuzz_api);
   * a value in range gives the same entries as before */
  z0 = z0 >= 0.0 ? mss__dmin(z0, 1.0) : 0.0;
  z1 = z1 <= 1.0 ? mss__dmax(z1, 0.0) : 1.0;
  k0 = (int)(z0 * MSS__RK4_TABLE_STEPS);
  k1 = (int)(z1 * MSS__RK4_TABLE_STEPS);
  if (k0 < 0) k0 = 0;
  if (k1 >= MSS__RK4_TABLE_STEPS) k1 = MSS__RK4_TABLE_STEPS - 1;
  if (k0 > k1) k0 = k1;
  for (k = k0; k <= k1 + 1; k++) r = mss__dmin(r, mss__rk4_radius[k]);
  return (1.0 - 1e-5) * r;
}

/* The integrator's limit over every mode the scene can have. A mode's
 * eigenvalue lambda solves lambda^2 + gamma lambda + omega^2 = 0 with
 * (omega^2, gamma) the Rayleigh quotients of its shape, so omega^2 lies in
 * [0, w2] (the Gershgorin bound) and gamma in [g_lo, g_hi] (the point
 * damping every mode gets at least, c_p over the heaviest mass, and the
 * damping rows' bound): the limit is the least over that rectangle, found
 * in closed form per integrator (docs/physics.md, 4.1). The slow modes of a
 * damped scene, omega near 0 and lambda near -gamma, bound h by themselves
 * (2 / gamma for the Eulers and Verlet, 2.785 / gamma for RK4). */
static double mss__spectrum_limit(mss_integrator integrator, double w2, double g_lo, double g_hi) {
  const double w = sqrt(w2);
  const double by_slow = g_hi > 0.0 ? 2.0 / g_hi : INFINITY; /* lambda = -gamma at omega = 0 */
  switch (integrator) {
    case MSS_SEMI_IMPLICIT:
      /* 4 / (sqrt(4 w^2 + g^2) + g) falls with both: the corner (w2, g_hi) */
      if (w2 == 0.0 && g_hi == 0.0) return INFINITY;
      return 4.0 / (sqrt(4.0 * w2 + g_hi * g_hi) + g_hi);
    case MSS_VERLET: {
      /* trace 2 - a^2 - b + a^2 b / 4 + b^2 / 2, det 1 - b + b^2 / 2 - a^2 b / 4
       * (a = w h, b = g h): Jury's 1 + D - T > 0 is b < 2, 1 + D + T > 0 is
       * a^2 < 4 - 2 b + b^2 (binding where 4 w^2 >= 3 g^2), and |D| < 1 then
       * holds. 4 / (g + sqrt(4 w^2 - 3 g^2)) falls with w^2; over g its
       * denominator is concave, largest at g = w / sqrt 3, so the least is at
       * that g clamped to the range */
      const double g_top = mss__dmin(g_hi, sqrt(4.0 * w2 / 3.0));
      double lim = by_slow;
      if (w2 > 0.0 && g_lo <= g_top) {
        const double g = mss__dmin(mss__dmax(w / sqrt(3.0), g_lo), g_top);
        const double q = 4.0 * w2 - 3.0 * g * g;
        lim = mss__dmin(lim, 4.0 / (g + sqrt(q > 0.0 ? q : 0.0)));
      }
      return lim;
    }
    case MSS_EULER:
      /* an underdamped mode needs h <= g / w^2, least at (w2, g_lo); an
       * overdamped one h <= 4 / (g + sqrt(g^2 - 4 w^2)), least at omega = 0 */
      if (w2 > 0.0 && g_lo < 2.0 * w) return mss__dmin(g_lo / w2, by_slow);
      return by_slow;
    case MSS_RK4: {
      /* an underdamped mode at ratio zeta needs h <= ray(zeta) / omega; with
       * omega = g / (2 zeta) that is 2 zeta ray(zeta) / g, which rises with
       * zeta (the table's zeta ray(zeta) grows by at least 0.008 an entry),
       * so for each g the least is at omega = w, zeta = g / (2 w); an
       * overdamped one needs h <= 2.785 / |lambda|, |lambda| <= g */
      double lim = g_hi > 0.0 ? (1.0 - 1e-12) * MSS__RK4_REAL / g_hi : INFINITY;
      if (w > 0.0 && g_lo < 2.0 * w) {
        lim = mss__dmin(lim, mss__rk4_ray_min(g_lo / (2.0 * w), mss__dmin(g_hi / (2.0 * w), 1.0)) / w);
      }
      return lim;
    }
    case MSS_IMPLICIT:
    default:
      return INFINITY;
  }
}

/* Gershgorin rows of the stiffness and damping matrices (divided by the
 * mass later): a spring (a, b) puts its block norm on a's diagonal, and once
 * more off the diagonal when b is free (a nailed b is no unknown), so
 * sk[a] = sum norm (1 + free_b) and sc[a] = sum (1 + free_b), the damping
 * row per unit c_s. A spring's stiffness block k [u u^T + t (I - u u^T)],
 * t = 1 - l / L, has norm k max(1, |t|): a spring compressed below half its
 * rest length is stiffer sideways than along itself, which is what makes a
 * folding chain blow up below the plain k bound. L is floored at l / 100. */
static void mss__row_sums(const mss_world* w, double* sk, double* sc) {
  const mss_scene* s = &w->s;
  int32_t j;
  memset(sk, 0, (size_t)w->s.n_particles * sizeof(double));
  memset(sc, 0, (size_t)w->s.n_particles * sizeof(double));
  for (j = 0; j < w->s.n_springs; j++) {
    const int32_t a = w->s.ends[2 * j], b = w->s.ends[2 * j + 1];
    const double len = mss__distance(s, a, b), rest = w->s.rest[j];
    const double t = rest > 0.0 ? 1.0 - rest / (len > 0.01 * rest ? len : 0.01 * rest) : 1.0;
    const double norm = w->s.k[j] * (fabs(t) > 1.0 ? fabs(t) : 1.0);
    const double wa = w->s.nailed[b] ? 1.0 : 2.0, wb = w->s.nailed[a] ? 1.0 : 2.0;
    sk[a] += norm * wa;
    sk[b] += norm * wb;
    sc[a] += wa;
    sc[b] += wb;
  }
}

/* The rows need 2 n doubles of working memory: a caller that may write the
 * world passes its force scratch; a reader takes the world's own rows,
 * allocated at creation, so no call allocates. Readers on several threads
 * take them one at a time (an atomic flag: one exchange and one store when
 * no other reader holds them, a yield while one does); the flag is the only
 * thing a reader writes, which is why the world is cast from const. */
static double* mss__rows_take(const mss_world* w) {
  mss_world* m = (mss_world*)w;
  while (__atomic_exchange_n(&m->stability_busy, 1, __ATOMIC_ACQUIRE)) sched_yield();
  return m->stability_rows;
}

static void mss__rows_give(const mss_world* w) {
  __atomic_store_n(&((mss_world*)w)->stability_busy, 0, __ATOMIC_RELEASE);
}

static double mss__omega_max(const mss_world* w, double* rows) {
  const double* sk = rows;
  double best = 0.0;
  int32_t i;
  mss__row_sums(w, rows, rows + w->s.n_particles);
  for (i = 0; i < w->s.n_particles; i++) {
    if (w->s.nailed[i]) continue;
    if (!(w->s.mass[i] > 0.0) || !mss__finite(w->s.mass[i])) return INFINITY;
    if (sk[i] / w->s.mass[i] > best) best = sk[i] / w->s.mass[i];
  }
  return sqrt(best);
}

double mss__max_stable_dt(const mss_world* w, double* rows) {
  const double* sk = rows;
  const double* sc = rows + w->s.n_particles;
  const double cp = w->s.def.point_damping, cs = w->s.def.spring_damping;
  double w2 = 0.0, g_hi = 0.0, heaviest = 0.0;
  int32_t i;
  if (w->s.def.integrator == MSS_IMPLICIT) return INFINITY;
  mss__row_sums(w, rows, rows + w->s.n_particles);
  for (i = 0; i < w->s.n_particles; i++) {
    const double m = w->s.mass[i];
    if (w->s.nailed[i]) continue;
    if (!(m > 0.0) || !mss__finite(m)) return 0.0; /* a bad mass written through the array */
    w2 = mss__dmax(w2, sk[i] / m);
    g_hi = mss__dmax(g_hi, (cp + cs * sc[i]) / m);
    heaviest = mss__dmax(heaviest, m);
  }
  if (heaviest == 0.0) return INFINITY; /* nothing free */
  return mss__spectrum_limit(w->s.def.integrator, w2, cp / heaviest, g_hi);
}

double mss_world_omega_max(const mss_world* w) {
  double* rows;
  double r;
  if (!w) return 0.0;
  rows = mss__rows_take(w);
  r = mss__omega_max(w, rows);
  mss__rows_give(w);
  return r;
}

double mss_world_max_stable_dt(const mss_world* w) {
  double* rows;
  double r;
  if (!w) return 0.0;
  if (w->s.def.integrator == MSS_IMPLICIT) return INFINITY;
  rows = mss__rows_take(w);
  r = mss__max_stable_dt(w, rows);
  mss__rows_give(w);
  return r;
}

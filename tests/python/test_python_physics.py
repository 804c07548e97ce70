# SPDX-License-Identifier: MIT
"""Physics through the Python bindings, each against a closed form.

The formulas are those of docs/physics.md (re-derived where noted).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from libmss_helpers import FRAME, one_spring, spring_lengths

import libmss

G = 9.8


def falling_particle(integrator: str, y0: float = 0.0) -> libmss.World:
    w = libmss.World(4, gravity=(0.0, -G), walls=None, integrator=integrator)
    w.add_particle(0.0, y0)
    return w


def test_free_fall_semi_implicit_matches_discrete_closed_form() -> None:
    """Semi-implicit Euler from rest: v_n = -g h n and y_n = y0 - g h^2 n (n + 1) / 2 (physics.md), to 1e-12."""
    h, y0 = 0.01, 0.5
    w = falling_particle("semi_implicit", y0)
    for n in range(1, 201):
        w.step(h)
        y_expected = y0 - G * h * h * n * (n + 1) / 2
        assert abs(w.positions[0, 1] - y_expected) <= 1e-12 * max(1.0, abs(y_expected))
        assert abs(w.velocities[0, 1] + G * h * n) <= 1e-12 * G * h * n
    assert w.positions[0, 0] == 0.0  # no force along x


def test_free_fall_substeps_are_steps_of_dt_over_n() -> None:
    """step(dt, N) is N sub-steps of h = dt / N: after one call y = y0 - g h^2 N (N + 1) / 2."""
    dt, substeps = 0.5, 50
    h = dt / substeps
    w = falling_particle("semi_implicit")
    assert w.step(dt, substeps) == substeps
    assert abs(w.positions[0, 1] + G * h * h * substeps * (substeps + 1) / 2) <= 1e-12


def test_free_fall_explicit_euler_matches_discrete_closed_form() -> None:
    """Explicit Euler from rest: y_n = y0 - g h^2 n (n - 1) / 2 (position uses the old velocity), to 1e-12."""
    h, y0 = 0.01, 0.5
    w = falling_particle("euler", y0)
    for n in range(1, 201):
        w.step(h)
        y_expected = y0 - G * h * h * n * (n - 1) / 2
        assert abs(w.positions[0, 1] - y_expected) <= 1e-12 * max(1.0, abs(y_expected))
        assert abs(w.velocities[0, 1] + G * h * n) <= 1e-12 * G * h * n


def crossing_period(xs: np.ndarray, h: float) -> float:
    """Mean period from the upward zero crossings of a sampled oscillation (linear interpolation)."""
    up = np.nonzero((xs[:-1] < 0.0) & (xs[1:] >= 0.0))[0]
    t = (up + xs[up] / (xs[up] - xs[up + 1])) * h
    return float((t[-1] - t[0]) / (len(t) - 1))


# Numerical period of each integrator for the undamped model spring, a = omega h:
#   semi-implicit and velocity Verlet: omega_h = (2 / h) asin(a / 2)      (physics.md)
#   explicit and implicit Euler:       the eigenvalues (1 +- i a)^(+-1) turn by atan(a) per step
#   RK4: phase error O(a^4), period equal to 2 pi / omega within 1e-8 at a = 2 pi 1e-3
NUMERICAL_PERIOD = {
    "semi_implicit": lambda w, h: 2 * math.pi * h / (2 * math.asin(w * h / 2)),
    "verlet": lambda w, h: 2 * math.pi * h / (2 * math.asin(w * h / 2)),
    "euler": lambda w, h: 2 * math.pi * h / math.atan(w * h),
    "implicit": lambda w, h: 2 * math.pi * h / math.atan(w * h),
    "rk4": lambda w, h: 2 * math.pi / w,
}


@pytest.mark.parametrize("integrator", sorted(NUMERICAL_PERIOD))
def test_spring_period_is_two_pi_sqrt_m_over_k_within_phase_error(integrator: str) -> None:
    """Period T = 2 pi sqrt(m / k) = 1 s for m = 1 kg, k = 4 pi^2 N/m; measured over 10 periods at
    h = 1 ms it equals the integrator's numerical period to 1e-7, which is within its phase error of T."""
    m, k, h = 1.0, 4 * math.pi**2, 1e-3
    omega = math.sqrt(k / m)
    w = one_spring(k, m, rest=1.0, stretch=0.01, integrator=integrator)
    xs = np.empty(10_500)
    for n in range(xs.size):
        w.step(h)
        xs[n] = w.positions[1, 0] - 1.0
    measured = crossing_period(xs, h)
    expected = NUMERICAL_PERIOD[integrator](omega, h)
    assert abs(measured - expected) <= 1e-7 * expected
    phase_error = {"semi_implicit": (omega * h) ** 2 / 24, "verlet": (omega * h) ** 2 / 24,
                   "euler": (omega * h) ** 2 / 3, "implicit": (omega * h) ** 2 / 3, "rk4": 1e-8}[integrator]
    assert abs(measured - 2 * math.pi * math.sqrt(m / k)) <= 1.1 * phase_error + 1e-7


def test_static_stretch_under_gravity_is_m_g_over_k() -> None:
    """A mass hanging from a nail settles at stretch m g / k (here 0.01 * 9.8 / 10 = 9.8 mm, with
    k = K / l = 1 / 0.1). Spring damping 0.2 N s/m (zeta = 0.32) settles it; the fixed point of
    the semi-implicit step has zero net force, so the stretch is exact to rounding."""
    m, rest = 0.01, 0.1
    w = libmss.World(4, gravity=(0.0, -G), walls=None, stiffness=1.0, spring_damping=0.2)
    w.add_particle(0.0, 0.0, mass=m, nailed=True)
    w.add_particle(0.0, -rest, mass=m)
    w.add_spring(0, 1)
    k = w.stiffnesses[0]
    assert k == 1.0 / rest
    for _ in range(600):
        w.step(FRAME, 10)
    stretch = -w.positions[1, 1] - rest
    assert abs(stretch - m * G / k) <= 1e-10


def test_explicit_euler_energy_grows_by_one_plus_omega_h_squared_each_step() -> None:
    """Undamped explicit Euler: E_{n+1} = (1 + (omega h)^2) E_n exactly (physics.md), here 1.01 at
    omega = 10 rad/s, h = 0.01 s; checked each step to 1e-12."""
    m, k, h = 1.0, 100.0, 0.01
    w = one_spring(k, m, rest=1.0, stretch=0.05, integrator="euler")
    growth = 1.0 + (math.sqrt(k / m) * h) ** 2
    energy = w.energy().total
    for _ in range(60):
        w.step(h)
        new = w.energy().total
        assert abs(new / energy - growth) <= 1e-12
        energy = new


@pytest.mark.parametrize("a", [0.5, 1.0, 1.9])
def test_semi_implicit_energy_stays_bounded_below_omega_h_two(a: float) -> None:
    """Undamped semi-implicit Euler with omega h = a < 2 conserves I = v^2 + w^2 x^2 - h w^2 x v exactly
    (physics.md), so the energy m (v^2 + w^2 x^2) / 2 stays in [I/(1 + a/2), I/(1 - a/2)] m / 2 forever.
    The energy guard is off: at a = 1.9 that bounded swing is 39x, past its factor 10."""
    m, k = 1.0, 100.0
    omega = math.sqrt(k / m)
    h = a / omega
    w = one_spring(k, m, rest=1.0, stretch=0.05)
    w.set_energy_guard(False)
    invariant = []
    energies = []
    for _ in range(20_000):
        w.step(h)
        x, v = w.positions[1, 0] - 1.0, w.velocities[1, 0]
        invariant.append(v * v + omega**2 * x * x - h * omega**2 * x * v)
        energies.append(w.energy().total)
    inv = np.array(invariant)
    assert np.ptp(inv) <= 1e-9 * inv[0]
    e = np.array(energies)
    assert e.min() >= 0.5 * m * inv[0] / (1 + a / 2) * (1 - 1e-9)
    assert e.max() <= 0.5 * m * inv[0] / (1 - a / 2) * (1 + 1e-9)


def test_semi_implicit_blows_up_just_above_omega_h_two() -> None:
    """At omega h = 2.05 the semi-implicit amplification matrix has a real eigenvalue below -1
    (|lambda| = 1.56): within 200 steps the energy passes 1e6 times its start (or the step reports
    UnstableError). The contrast to the bounded cases above."""
    m, k = 1.0, 100.0
    w = one_spring(k, m, rest=1.0, stretch=0.05)
    e0 = w.energy().total
    grew = False
    for _ in range(200):
        try:
            w.step(2.05 / 10.0)
        except libmss.UnstableError:
            grew = True
            break
        if w.energy().total > 1e6 * e0:
            grew = True
            break
    assert grew


def test_max_stable_dt_is_within_the_true_limit() -> None:
    """For one free mass on a nailed spring the true semi-implicit limit is h = 2 / omega; the
    Gershgorin estimate (2 / m) sum k counts the nailed end as free, so it must be at or below it."""
    m, k = 1.0, 100.0
    w = one_spring(k, m)
    assert 0.0 < w.max_stable_dt() <= 2.0 / math.sqrt(k / m)
    assert w.omega_max() >= math.sqrt(k / m)


def test_wall_rebound_speed_is_restitution_times_impact_speed() -> None:
    """Contact rule of the specification: the normal velocity into the floor becomes -e times itself
    and the tangent part is kept. Without gravity the impact speed is exact: (0.3, -2) -> (0.3, 2 e)."""
    e = 0.5
    w = libmss.World(4, gravity=(0.0, 0.0), walls=(-1.0, -1.0, 1.0, 1.0), restitution=e)
    w.add_particle(0.0, -0.9, radius=0.05, vx=0.3, vy=-2.0)
    for _ in range(100):
        w.step(0.001)
    assert w.velocities[0, 0] == 0.3
    assert w.velocities[0, 1] == 2.0 * e
    assert w.positions[0, 1] > -1.0 + 0.05


def test_bounce_height_ratio_is_restitution_squared() -> None:
    """A ball dropped from height H on a floor with restitution e rises to e^2 H, to first order in h
    (physics.md): at h = 0.1 ms, H = 1.5 m, e = 0.75 the apex ratio is 0.5625 within 1e-3."""
    e, r, h = 0.75, 0.02, 1e-4
    floor = -1.0 + r + 1e-6  # the resting height: ymin + radius + contact epsilon
    w = libmss.World(4, gravity=(0.0, -G), walls=(-1.0, -1.0, 1.0, 1.0), restitution=e)
    w.add_particle(0.0, floor + 1.5, radius=r)
    bounced = False
    apex = -math.inf
    for _ in range(200_000):
        w.step(h)
        vy = w.velocities[0, 1]
        if vy > 0:
            bounced = True
        if bounced:
            apex = max(apex, w.positions[0, 1])
            if vy < 0:
                break
    assert bounced
    assert abs((apex - floor) / 1.5 - e * e) <= 1e-3


@pytest.mark.parametrize("integrator", ["verlet", "rk4"])
def test_exact_wall_contact_bounces_to_restitution_squared_to_rounding(integrator: str) -> None:
    """With wall_contact="exact" the impact time is found inside the sub-step (physics.md 3.1):
    under Verlet and RK4, exact on free flight, a ball dropped from H = 1.5 m with e = 0.75 at a
    coarse h = 1/60 s rebounds to e^2 H, its apex y + v^2 / (2 g) taken from any step between the
    first two impacts, within 1e-12 relative (the clamp rule misses by percents at this h)."""
    e, r, h, H = 0.75, 0.02, 1 / 60, 1.5
    floor = -1.0 + r + 1e-6  # the contact line: ymin + radius + contact epsilon
    w = libmss.World(4, gravity=(0.0, -G), walls=(-1.0, -1.0, 1.0, 1.0), restitution=e,
                     integrator=integrator, wall_contact="exact")
    assert w.wall_contact == "exact"
    w.add_particle(0.0, floor + H, radius=r)
    t1 = math.sqrt(2 * H / G)
    t2 = t1 + 2 * e * math.sqrt(2 * G * H) / G
    checked = 0
    for n in range(1, int(t2 / h)):
        w.step(h)
        if n * h > t1:
            y, vy = w.positions[0, 1], w.velocities[0, 1]
            assert abs((y + vy * vy / (2 * G) - floor) / (e * e * H) - 1) <= 1e-12
            checked += 1
    assert checked > 20
    with pytest.raises(libmss.BadValueError, match="expected one of 'clamp', 'exact'"):
        w.wall_contact = "bounce"


@pytest.mark.parametrize("integrator", libmss.INTEGRATORS)
def test_nailed_particle_is_bit_identical_after_many_steps(integrator: str) -> None:
    """A nailed particle is left out of the integration: after 600 frames of the swinging default
    scene its position is the same bits and its velocity exactly zero, for every integrator (the
    energy guard off: explicit Euler's energy grows, and the nail must hold all the same)."""
    w = libmss.default_scene(integrator=integrator)
    w.set_energy_guard(False)
    before = w.positions[0].tobytes()
    for _ in range(600):
        w.step(FRAME, 10)
    assert w.positions[0].tobytes() == before
    assert np.all(w.velocities[0] == 0.0)
    assert not np.allclose(w.positions[1:], libmss.default_scene().positions[1:])  # the rest moved


def test_setting_stiffness_rescales_derived_springs_to_k_over_l() -> None:
    """k = K / l per derived edge, recomputed when K changes; an explicit stiffness stays as given."""
    w = libmss.World(10, walls=None, stiffness=1.0)
    for x in (0.0, 0.1, 0.3, 0.8):
        w.add_particle(x, 0.0)
    w.add_spring(0, 1)  # l = 0.1
    w.add_spring(1, 2)  # l = 0.2
    w.add_spring(2, 3)  # l = 0.5
    w.add_spring(0, 3, stiffness=7.0)  # explicit
    rest = w.rest_lengths.copy()
    np.testing.assert_allclose(rest, [0.1, 0.2, 0.5, 0.8], rtol=1e-15)
    for K in (3.0, 10.0, 0.1):
        w.stiffness = K
        assert w.stiffness == K
        assert np.array_equal(w.stiffnesses[:3], K / rest[:3])
        assert w.stiffnesses[3] == 7.0
    assert list(w.derived) == [True, True, True, False]
    w.set_spring(3)  # back to derived: k = K / l
    assert w.stiffnesses[3] == w.stiffness / rest[3]


@pytest.mark.parametrize("kind", ["point_damping", "spring_damping"])
def test_damping_decays_at_the_damped_rate(kind: str) -> None:
    """Model spring with damping c released from rest at A: its peaks, at omega_d t = 2 pi j, are
    exactly A exp(-zeta omega t) (physics.md). With m = 1, k = 100, c = 2 (zeta = 0.1) over 2 s that
    is about exp(-2); at h = 0.1 ms semi-implicit Euler matches it within 1%. With the other end
    nailed, point damping -c v and spring damping c ((v_j - v_i) . u) u are the same force."""
    m, k, c, h = 1.0, 100.0, 2.0, 1e-4
    w = one_spring(k, m, rest=1.0, stretch=0.1, **{kind: c})
    zeta_omega = c / (2 * m)
    xs = np.empty(20_001)
    xs[0] = 0.1
    for n in range(1, xs.size):
        w.step(h)
        xs[n] = w.positions[1, 0] - 1.0
    peaks = np.nonzero((xs[1:-1] > xs[:-2]) & (xs[1:-1] >= xs[2:]))[0] + 1
    t_last = peaks[-1] * h
    ratio = xs[peaks[-1]] / 0.1
    assert abs(ratio / math.exp(-zeta_omega * t_last) - 1.0) <= 0.01


def test_lengths_helper_matches_rest_lengths_at_creation(scene: libmss.World) -> None:
    """Rest length from the current distance: at creation every spring has L = l = 0.15 m (the
    default chain's spacing; l is the distance of the float positions -0.3 + 0.15 i, so 0.15 to
    a few ulps)."""
    np.testing.assert_allclose(spring_lengths(scene), scene.rest_lengths, rtol=1e-15)
    np.testing.assert_allclose(scene.rest_lengths, 0.15, rtol=1e-14)

# SPDX-License-Identifier: MIT
"""The stiff case (items 7 and 8): the default chain at K = 10 (l = 0.15 m, so
k = K / l = 66.7 N/m, m = 0.01 kg), no damping, 60 Hz frames. Gershgorin
bounds its fastest mode by omega_max = sqrt(max_i (2 / m_i) sum_j k_ij) =
sqrt(2 / 0.01 * 133.3) = 163.3 rad/s (an interior particle, two springs), so
one sub-step gives omega_max h = 2.72: beyond semi-implicit Euler's limit 2,
while explicit Euler is unstable at every h when undamped (docs/physics.md).
"Blew up" and "bounded" are judged against energy conservation: no spring can
stretch by more than sqrt(2 E_avail / k), E_avail the energy above the floor
(4 m g (0.6 + 0.98) = 0.619 J), i.e. beyond L / l = 1.91
(ref_runs.stiff_stretch_cap)."""

import math

import pytest

import ref_runs as R


def test_gershgorin_bound_and_the_substeps_it_asks_for():
    """omega_max = sqrt(4 k / m) = 163.3 rad/s for the K = 10 chain (both the
    scene's own sum and libmss's max_stable_dt = 2 / omega_max = 12.2 ms
    agree), so semi-implicit Euler needs n > omega_max dt / 2 = 1.36: n = 2
    sub-steps suffice (omega_max h = 1.36 < 2) and n = 1 does not (2.72)."""
    omega_max = math.sqrt(2.0 / R.MASS * 2.0 * R.STIFF_K / R.CHAIN_SPACING)
    sc = R.default_scene(K=R.STIFF_K)
    assert sc.omega_max() == pytest.approx(omega_max, rel=1e-12)
    n = R.substeps_needed(sc)
    assert n == 2
    w = sc.to_libmss("semi_implicit")
    assert w.max_stable_dt() == pytest.approx(2.0 / omega_max, rel=1e-12)
    assert R.FRAME_DT / n <= w.max_stable_dt() < R.FRAME_DT / (n - 1)


def test_box2d_stays_bounded_at_one_substep():
    """Box2D's springs are implicit soft constraints, stable at any
    omega h: with one sub-step (omega_max h = 2.72) the chain stays within
    the energy-conservation cap L / l <= 1.91 for 10 s."""
    b2 = R.stiff(R.BOX2D, substeps=1)
    assert b2["omega_max_h"] == pytest.approx(math.sqrt(2.0 / R.MASS * 2.0 * R.STIFF_K / R.CHAIN_SPACING) / 60.0)
    assert b2["seconds"] == pytest.approx(R.STIFF_SECONDS)
    assert b2["max_length_ratio"] <= b2["cap"]


@pytest.mark.parametrize("substeps", [1, 9])
def test_libmss_explicit_euler_blows_up(substeps):
    """Explicit Euler, undamped, multiplies each mode's energy by
    1 + (omega h)^2 every step (docs/physics.md): it blows up at 1 sub-step and,
    more slowly, at the report's 9: within 10 s some spring passes the
    energy-conservation cap (or libmss reports UnstableError)."""
    r = R.stiff(R.LIBMSS, "euler", substeps)
    assert r["max_stable_dt"] == 0.0  # libmss agrees: no stable h undamped
    assert r["unstable_error"] or r["max_length_ratio"] > r["cap"]


def test_libmss_semi_implicit_blows_up_at_one_substep():
    """Semi-implicit Euler at omega_max h = 2.72 > 2: its fastest mode's
    amplification exceeds 1 and the chain flies apart (past the cap)."""
    r = R.stiff(R.LIBMSS, "semi_implicit", 1)
    assert r["omega_max_h"] > 2.0
    assert r["unstable_error"] or r["max_length_ratio"] > r["cap"]


@pytest.mark.parametrize("substeps", [2, 9])
def test_libmss_semi_implicit_bounded_with_enough_substeps(substeps):
    """With n >= 2 sub-steps omega_max h < 2 and semi-implicit Euler is
    stable: the chain keeps swinging (no damping) but stays within the
    energy-conservation cap for 10 s, at n = 2 (the fewest, omega_max h =
    1.36) and at the report's n = 9 (0.30)."""
    r = R.stiff(R.LIBMSS, "semi_implicit", substeps)
    assert r["omega_max_h"] < 2.0
    assert not r["unstable_error"]
    assert r["max_length_ratio"] <= r["cap"]

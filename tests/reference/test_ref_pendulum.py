# SPDX-License-Identifier: MIT
"""Pendulum swing: a particle on a stiff spring (K = 10, l = 0.3 m, so
k = 33.3 N/m and the spring's own frequency is 12 times the swing's) is
released at rest, horizontal, and swings 90 degrees either side."""

import numpy as np
import pytest

import ref_runs as R


def test_stiff_pendulum_swings_with_the_same_period_in_both():
    """Physics: a rigid pendulum released at 90 degrees has the period
    4 sqrt(l / g) K(sin 45 deg) = 1.2976 s (exact, complete elliptic
    integral). The spring stretches under the tension (at most 3 m g / k at the
    bottom, epsilon = 3 m g / (k l) = 2.9% of l), which lengthens the period
    by a first-order amount in epsilon: each engine must lie in
    (T_rigid, T_rigid (1 + epsilon))."""
    mss = R.pendulum(R.LIBMSS)
    b2 = R.pendulum(R.BOX2D)
    assert mss["rigid"] == pytest.approx(2 * np.pi * np.sqrt(0.3 / 9.8) * 1.18034060, rel=1e-8)
    for r in (mss, b2):
        assert r["rigid"] < r["period"] < r["rigid"] * (1.0 + r["epsilon"])
    # libmss (semi-implicit Euler, no numerical damping) repeats its period
    # cycle after cycle to the crossing interpolation (2e-4 relative, as in
    # test_ref_spring.py).
    assert mss["drift"] < 2e-4 * mss["period"]
    # Box2D's soft step damps the spring's radial motion (omega^2 h = 3.5 /s),
    # which drains the swing through the tension and shortens this
    # large-amplitude period by `drift` (0.07%) every cycle; its first cycle
    # ends 1.25 cycles after the release, so it may differ from libmss's by
    # 1.25 drifts plus the two measurements.
    tol = 1.25 * b2["drift"] + 2 * 2e-4 * mss["period"]
    assert abs(mss["period"] - b2["period"]) < tol

# SPDX-License-Identifier: MIT
"""Bounce: a particle dropped from rest at (0, 0.8) onto the floor of the
default box (restitution e = 0.75) rebounds to e^2 = 0.5625 of each height."""

import numpy as np

import ref_runs as R


def test_rebound_heights_fall_by_e_squared_in_both():
    """Physics: a wall reverses the normal speed times e, so the rebound
    height is e^2 H (docs/physics.md), here over five bounces (1.78 m down to
    0.09 m). Tolerance: each engine's first-order error band, derived in
    ref_runs.bounce from its own step (semi-implicit Euler's exact free-flight
    invariant v^2 + 2 g y - g h v, and where each engine resolves the impact):
    libmss in [-(1 + 1/e), -(1/e - 1)] g h / v_n with h = 1/240 s, Box2D in
    [-(2 dt + (1 + 1/e) dt / 4), -(1 + 1/e) dt / 4] g / v_n with dt = 1/300 s
    (its restitution uses the speed at the start of the step); v_n is the
    impact speed sqrt(2 g H_n)."""
    mss = R.bounce(R.LIBMSS)
    b2 = R.bounce(R.BOX2D)
    assert mss["analytic"] == 0.5625
    for r in (mss, b2):
        assert len(r["ratios"]) == R.BOUNCE_COUNT
        assert np.all(r["band_low"] <= r["relative"]), (r["band_low"], r["relative"])
        assert np.all(r["relative"] <= r["band_high"]), (r["relative"], r["band_high"])
    # The two engines: each lies in its band, so they differ by at most the
    # wider of the two bands' spans.
    span = np.maximum(mss["band_high"] - mss["band_low"], b2["band_high"] - b2["band_low"])
    assert np.all(np.abs(mss["relative"] - b2["relative"]) <= span)

# SPDX-License-Identifier: MIT
"""Hanging equilibrium: the specification's default chain (K = 1, point
damping 0.01, item 5) swings down from its nail and settles to the same
straight vertical chain in libmss and in Box2D."""

import numpy as np
import pytest

import ref_runs as R

F32 = float(np.finfo(np.float32).eps)  # 1.19e-7


def test_hanging_chain_settles_to_the_static_equilibrium_in_both():
    """Physics: at rest each spring carries the particles below it, so spring
    s (joining s-1 and s) is stretched by (5 - s) m g / k, k = K / l = 6.67 N/m:
    the chain hangs at x = -0.3 (the nail's) from y = 0.6 down to y = -0.147
    (ref_runs.hanging_analytic, Hooke's law and static balance). Both engines
    settle there whatever their step, because a static state has no step
    error: libmss at its default 1 sub-step, Box2D at its 4."""
    mss = R.hanging_equilibrium(R.LIBMSS)
    b2 = R.hanging_equilibrium(R.BOX2D)
    ref = R.hanging_analytic()
    # 4 springs of l = 0.15 carrying 4 + 3 + 2 + 1 = 10 particle weights in all
    assert ref[-1, 1] == pytest.approx(0.6 - 4 * 0.15 - 10 * R.MASS * R.G / (1.0 / 0.15), abs=1e-15)
    # libmss: point damping makes every swing mode decay as exp(-gamma t / 2)
    # (gamma = c_p / m = 1 /s), so after 40 s the residue is e^-20 = 2e-9 of
    # the ~1 m initial swing (the free end starts 0.6 m right of the nail and
    # ends 0.75 m below it).
    mss_tol = 1e-8
    assert mss["max_error"] < mss_tol
    # Box2D: positions are float32 (ulp 6e-8 m at 0.6 m) and its spring
    # lengths are formed from them: a few ulps of 1 m.
    b2_tol = 4 * F32
    assert b2["max_error"] < b2_tol
    # the two engines: the sum of the two.
    assert np.max(np.abs(mss["positions"] - b2["positions"])) < mss_tol + b2_tol

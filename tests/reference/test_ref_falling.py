# SPDX-License-Identifier: MIT
"""The specification's falling item (item 9): the default chain (K = 1, point
damping 0.01) swings for 0.3 s, all its nails are removed, and it falls,
bounces on the floor and comes to rest there, inside the walls. Box2D starts
from the same state: the translator reads the libmss world at the release."""

import math

import numpy as np
import pytest

import ref_runs as R

F32 = float(np.finfo(np.float32).eps)  # 1.19e-7
# A resting Box2D contact (30 Hz soft contact) sinks by at most
# g / (2 pi 30)^2 = 0.28 mm.
BOX2D_SINK = R.G / (2 * np.pi * 30.0) ** 2


def box2d_stop_speed(h):
    """A float32 body at |x| < 1 m moves only if h |v| reaches half an ulp of
    its coordinates (ulp < F32 there): below F32 / (2 h) its position cannot
    change. Box2D's solvers leave such a residue in the velocities of bodies
    that no longer move (float32 rounding of the joint lengths they see: about
    1e-6 m/s for the folded chain the default scene lands as)."""
    return F32 / (2 * h)


def test_falling_chain_ends_at_rest_on_the_floor_inside_the_walls():
    """Physics: with point damping every motion dies out (gamma = c_p / m =
    1 /s, 30 s = 30 e-folds) and a frictionless floor holds the particles at
    y = -1 + r. libmss: every particle at y = -1 + r + eps exactly
    (eps = 1e-6, the contact epsilon), at rest on it (an impact no faster than
    the g h of a sub-step is a rest: normal speed 0); what moves is the folded
    chain ringing along the floor, its stretching modes decaying as
    exp(-gamma t / 2), under a micrometre by now, so every speed is under
    omega_max x 1 um, omega_max = 2 sqrt(k / m) = 51.6 rad/s (k = K / l = 6.67
    N/m): 5.2e-5 m/s (it was 0.0175 m/s while the floor bounced a resting
    particle every sub-step); Box2D: within its resting sink (0.28 mm) and
    truly at rest: not one coordinate changed over the last 5 s, and every
    speed is under the float32 stop speed F32 / (2 h) = 1.4e-5 m/s (the
    float32 residue the solver leaves in a stopped body's velocity)."""
    mss = R.falling(R.LIBMSS)
    b2 = R.falling(R.BOX2D)
    np.testing.assert_allclose(mss["final"][:, 1], R.WALLS[1] + R.RADIUS + 1e-6, rtol=0, atol=1e-12)
    assert mss["max_overlap"] <= 0.0
    assert mss["final_motion"] < 1e-6  # the ringing, under a micrometre
    assert mss["max_speed"] <= 2.0 * math.sqrt((1.0 / 0.15) / 0.01) * 1e-6
    np.testing.assert_allclose(b2["final"][:, 1], R.WALLS[1] + R.RADIUS, rtol=0, atol=BOX2D_SINK)
    assert b2["max_overlap"] <= BOX2D_SINK
    assert b2["final_motion"] == 0.0
    assert b2["max_speed"] < box2d_stop_speed(b2["h"])


def test_falling_chain_final_centre_of_mass_matches():
    """Physics: horizontally the centre of mass feels only the point damping
    (frictionless floor, internal springs): dV/dt = -gamma V, so with no
    side-wall contact it stops at x_r + V_r / gamma (x_r, V_r at the release:
    -0.0498 m, V_r = -0.511 m/s), in each engine's own discretisation:
    libmss (v *= 1 - gamma h) x_r + V_r (1 - gamma h) / gamma, Box2D
    (v /= 1 + gamma h) exactly x_r + V_r / gamma. Vertically it rests on the
    floor: -1 + r."""
    mss = R.falling(R.LIBMSS)
    b2 = R.falling(R.BOX2D)
    # the premise: no circle came near a side wall (0.60 m away at closest)
    assert mss["min_side_gap"] > 0.0 and b2["min_side_gap"] > 0.0
    # libmss: float64, 29000 sub-steps: rounding only
    assert mss["com"][0] == pytest.approx(mss["predicted_x"], abs=1e-9)
    # Box2D: a float32 body stops moving once h |v| is under half an ulp of
    # its x (ulp < 1.2e-7 for |x| < 1 m), losing up to ulp / (2 h gamma)
    b2_tol = F32 / (2 * b2["h"] * b2["gamma"])
    assert b2["com"][0] == pytest.approx(b2["predicted_x"], abs=b2_tol)
    # So the engines differ by the damping discretisation, |V_r| h = 2.1 mm,
    # plus Box2D's float32 loss.
    dx_tol = abs(mss["release_vx"]) * mss["h"] + b2_tol
    assert abs(mss["com"][0] - b2["com"][0]) <= dx_tol
    # and vertically by the contact epsilon plus Box2D's resting sink
    assert abs(mss["com"][1] - b2["com"][1]) <= 1e-6 + BOX2D_SINK

# SPDX-License-Identifier: MIT
"""The stable-step estimate against the true limit, the spectral radius of the one-step map.

bench/spectrum.py builds each integrator's one-step map as a dense matrix from the scene's
linearised stiffness, damping and masses (its docstring gives the formulas); the first test
checks that matrix against the library's own step by finite differences, so the map is the
library's integrator. The estimate (World.max_stable_dt) must never exceed the true limit,
for chains, tensioned chains, grids and the single spring at damping ratios 0 to 10, point
and spring damping, for every integrator. The table of estimate / true limit is printed
(pytest -s).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from spectrum import INTEGRATORS, RADIUS_TOL, RATIOS, SCENES, build, radius, step_map, system, true_limit  # noqa: E402

@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_the_map_is_the_librarys_step(integrator):
    """The dense map equals the library's step linearised by central differences (eps 1e-7 m
    and m/s), on the damped grid with both kinds of damping, to 1e-6 of its largest entry."""
    w = build("grid", integrator, 0.7, "point")
    w.spring_damping = 0.05
    F = system(w)
    h = 0.002
    free = np.flatnonzero(~w.nailed)
    x0, v0 = w.positions.copy(), w.velocities.copy()
    n = 2 * len(free)
    J = np.zeros((2 * n, 2 * n))
    eps = 1e-7
    for col in range(2 * n):
        out = []
        for sign in (1.0, -1.0):
            x, v = x0.copy(), v0.copy()
            target = x if col < n else v
            p, axis = divmod(col % n, 2)
            target[free[p], axis] += sign * eps
            w.positions[:] = x
            w.velocities[:] = v
            w.step(h, 1)
            out.append(np.concatenate([w.positions[free].ravel(), w.velocities[free].ravel()]))
        J[:, col] = (out[0] - out[1]) / (2 * eps)
    w.positions[:], w.velocities[:] = x0, v0
    expected = step_map(F, integrator, h)
    assert np.max(abs(J - expected)) <= 1e-6 * np.max(abs(expected))


@pytest.mark.parametrize("kind", ("point", "spring"))
@pytest.mark.parametrize("scene", tuple(SCENES))
def test_estimate_never_above_the_true_limit(scene, kind):
    """For every integrator and damping ratio 0 to 10: the spectral radius at the estimate is
    <= 1 (the estimate is never above the true limit); explicit Euler's estimate of 0
    (undamped) is right, its map grows at any h (with spring damping only, 0 is below the
    limit: the mode across a spring at rest is undamped but has no stiffness); implicit
    Euler's infinite estimate is right at h = 10 s (with point damping)."""
    rows = []
    for integrator in INTEGRATORS:
        for ratio in RATIOS:
            w = build(scene, integrator, ratio, kind)
            F = system(w)
            est = w.max_stable_dt()
            if est == np.inf:
                # an undamped mode of no stiffness (across a spring at rest) makes eigenvalue 1
                # a double root that a dense solver resolves to about sqrt(1e-16 |map|) only,
                # 2e-5 at h = 10 s: checked where point damping separates the roots
                if kind == "point" and ratio > 0.0:
                    assert radius(F, integrator, 10.0) <= 1.0 + RADIUS_TOL, (integrator, ratio)
                rows.append((integrator, ratio, est, np.inf))
                continue
            if est == 0.0:
                # no step known stable: never above the limit; undamped explicit Euler grows at any h
                if ratio == 0.0:
                    assert radius(F, integrator, 1e-4) > 1.0, (integrator, ratio)
                rows.append((integrator, ratio, 0.0, true_limit(F, integrator, 1e-5)))
                continue
            rho = radius(F, integrator, est * (1 - 1e-9))
            limit = true_limit(F, integrator, 0.5 * est)
            rows.append((integrator, ratio, est, limit))
            assert rho <= 1.0 + RADIUS_TOL, f"{integrator} ratio {ratio}: radius {rho} at the estimate {est}"
    print(f"\n{scene}, {kind} damping: integrator, ratio, estimate (s), true limit (s), estimate / limit")
    for integrator, ratio, est, limit in rows:
        share = est / limit if 0 < limit < np.inf else float("nan")
        print(f"  {integrator:14s} {ratio:5.1f} {est:12.6g} {limit:12.6g} {share:8.4f}")

# SPDX-License-Identifier: MIT
"""The stable-step estimate against the true limit, the spectral radius of the one-step map.

For a scene at rest (no gravity, no walls) the step is, to first order, a linear map of the
state (x, v). The test builds that map as a dense matrix from the scene's linearised
stiffness K (a 2x2 block k [u u^T + t (I - u u^T)], t = 1 - l / L, per spring), damping C
(c_p I plus c_s u u^T per spring) and masses M, for each integrator's own formulas:

    explicit Euler    x' = x + h v,  v' = v + h a(x, v)
    semi-implicit     v' = v + h a(x, v),  x' = x + h v'
    velocity Verlet   v1 = v + h/2 a(x, v), x' = x + h v1, vt = v1 + h/2 a(x, v), v' = v1 + h/2 a(x', vt)
    RK4               R(hF) = I + hF + (hF)^2/2 + (hF)^3/6 + (hF)^4/24
    implicit Euler    (I - hF)^-1

with a(x, v) = -M^-1 (K x + C v) and F the first-order system's matrix. The map is checked
against the library's own step by finite differences, so the matrices are the library's
integrators. The true limit is the largest h whose spectral radius stays <= 1 (found by
bisection); the estimate (World.max_stable_dt) must never exceed it, for chains, tensioned
chains, grids and the single spring at damping ratios 0 to 10, point and spring damping,
for every integrator. The table of estimate / true limit is printed (pytest -s).
"""

import numpy as np
import pytest

import libmss

INTEGRATORS = ("euler", "semi_implicit", "verlet", "rk4", "implicit")
RATIOS = (0.0, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0)
M, K, REST = 0.01, 50.0, 0.1  # the particles and springs of every scene
RADIUS_TOL = 1e-7  # spectral radius above 1 by more than this: unstable (eigenvalues to ~1e-8 at a double root)


def single():
    """One particle on a spring from a nail, at rest."""
    return [(0.0, 0.0, True), (REST, 0.0, False)], [(0, 1, REST)]


def chain(stretch=1.0):
    """10 springs from a nail; stretch > 1 puts a second nail at the far end, the springs at stretch x rest."""
    n = 10
    parts = [(i * REST * stretch, 0.0, i == 0 or (stretch != 1.0 and i == n)) for i in range(n + 1)]
    return parts, [(i, i + 1, REST) for i in range(n)]


def grid():
    """5 x 5 particles, structural and shear springs, the top corners nailed, at rest."""
    n = 5
    parts = [(c * REST, -r * REST, r == 0 and c in (0, n - 1)) for r in range(n) for c in range(n)]
    springs = []
    for r in range(n):
        for c in range(n):
            i = r * n + c
            if c + 1 < n:
                springs.append((i, i + 1, REST))
            if r + 1 < n:
                springs.append((i, i + n, REST))
            if c + 1 < n and r + 1 < n:
                springs.append((i, i + n + 1, REST * np.sqrt(2)))
            if c > 0 and r + 1 < n:
                springs.append((i, i + n - 1, REST * np.sqrt(2)))
    return parts, springs


SCENES = {"single spring": single, "chain": chain, "tensioned chain": lambda: chain(1.3), "grid": grid}


def build(scene, integrator, ratio, kind):
    """The world, and the damping coefficient giving `ratio` for one spring k on a mass m."""
    parts, springs = SCENES[scene]()
    c = 2.0 * ratio * np.sqrt(K * M)
    w = libmss.World(
        capacity=len(parts), spring_capacity=len(springs), gravity=(0.0, 0.0), has_walls=False,
        integrator=integrator, point_damping=c if kind == "point" else 0.0,
        spring_damping=c if kind == "spring" else 0.0,
    )
    for x, y, nailed in parts:
        w.add_particle(x, y, mass=M, nailed=nailed)
    for a, b, rest in springs:
        w.add_spring(a, b, stiffness=K, rest_length=rest)
    return w


def system(w):
    """F of the free particles' first-order system (x, v)' = F (x, v), linearised at the state."""
    free = np.flatnonzero(~w.nailed)
    index = {p: k for k, p in enumerate(free)}
    n = 2 * len(free)
    stiff, damp = np.zeros((n, n)), np.eye(n) * w.point_damping
    x = w.positions
    for (a, b), k, rest in zip(w.springs, w.stiffnesses, w.rest_lengths):
        d = x[b] - x[a]
        length = np.hypot(*d)
        u = d / length
        uu = np.outer(u, u)
        block = k * (uu + (1.0 - rest / length) * (np.eye(2) - uu))
        for p, q in ((a, b), (b, a)):
            if p not in index:
                continue
            i = 2 * index[p]
            stiff[i:i + 2, i:i + 2] += block
            damp[i:i + 2, i:i + 2] += w.spring_damping * uu
            if q in index:
                j = 2 * index[q]
                stiff[i:i + 2, j:j + 2] -= block
                damp[i:i + 2, j:j + 2] -= w.spring_damping * uu
    inv_m = 1.0 / np.repeat(w.masses[free], 2)
    F = np.zeros((2 * n, 2 * n))
    F[:n, n:] = np.eye(n)
    F[n:, :n] = -inv_m[:, None] * stiff
    F[n:, n:] = -inv_m[:, None] * damp
    return F


def step_map(F, integrator, h):
    """The one-step map of each integrator on the linear system (x, v)' = F (x, v)."""
    n = F.shape[0] // 2
    I2 = np.eye(2 * n)
    A_x, A_v = F[n:, :n], F[n:, n:]  # a = A_x x + A_v v
    if integrator == "euler":
        return I2 + h * F
    if integrator == "rk4":
        hF = h * F
        return I2 + hF + hF @ hF / 2 + hF @ hF @ hF / 6 + hF @ hF @ hF @ hF / 24
    if integrator == "implicit":
        return np.linalg.inv(I2 - h * F)
    Ix, O = np.eye(n), np.zeros((n, n))
    acc = np.hstack([A_x, A_v])  # a(x, v) as a row block on (x, v)
    if integrator == "semi_implicit":
        v1 = np.hstack([O, Ix]) + h * acc
        x1 = np.hstack([Ix, O]) + h * v1
        return np.vstack([x1, v1])
    # velocity Verlet, kick-drift-kick with v~ for the damping in the last kick
    v1 = np.hstack([O, Ix]) + 0.5 * h * acc
    x1 = np.hstack([Ix, O]) + h * v1
    vt = v1 + 0.5 * h * acc
    v2 = v1 + 0.5 * h * (A_x @ x1 + A_v @ vt)
    return np.vstack([x1, v2])


def radius(F, integrator, h):
    return max(abs(np.linalg.eigvals(step_map(F, integrator, h))))


def true_limit(F, integrator, start):
    """The largest h with spectral radius <= 1 + RADIUS_TOL: up from `start` by 5% until
    unstable, then bisection to 1e-4."""
    lo, hi = 0.0, start
    while radius(F, integrator, hi) <= 1.0 + RADIUS_TOL:
        lo, hi = hi, hi * 1.05
        if hi > 100 * start:
            return np.inf
    while hi - lo > 1e-4 * hi:
        mid = 0.5 * (lo + hi)
        if radius(F, integrator, mid) <= 1.0 + RADIUS_TOL:
            lo = mid
        else:
            hi = mid
    return lo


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

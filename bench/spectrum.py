# SPDX-License-Identifier: MIT
"""The stable-step estimate against the true limit, the spectral radius of the one-step map
(docs/physics.md, 4.1). tests/python/test_stable_step_spectrum.py holds the estimate to it;
bench/run.py prints the ratios in docs/benchmarks.md section 7.

For a scene at rest (no gravity, no walls) the step is, to first order, a linear map of the
state (x, v). It is built here as a dense matrix from the scene's linearised stiffness K (a
2x2 block k [u u^T + t (I - u u^T)], t = 1 - l / L, per spring), damping C (c_p I plus
c_s u u^T per spring) and masses M, for each integrator's own formulas:

    explicit Euler    x' = x + h v,  v' = v + h a(x, v)
    semi-implicit     v' = v + h a(x, v),  x' = x + h v'
    velocity Verlet   v1 = v + h/2 a(x, v), x' = x + h v1, vt = v1 + h/2 a(x, v), v' = v1 + h/2 a(x', vt)
    RK4               R(hF) = I + hF + (hF)^2/2 + (hF)^3/6 + (hF)^4/24
    implicit Euler    (I - hF)^-1

with a(x, v) = -M^-1 (K x + C v) and F the first-order system's matrix. The true limit is the
largest h whose spectral radius stays <= 1 (found by bisection).
"""

from __future__ import annotations

from typing import List

import numpy as np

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


def true_limit(F, integrator, start, rel=1e-4):
    """The largest h with spectral radius <= 1 + RADIUS_TOL: up from `start` by 5% until
    unstable, then bisection to a relative `rel`; inf when still stable at 100 x start."""
    lo, hi = 0.0, start
    while radius(F, integrator, hi) <= 1.0 + RADIUS_TOL:
        lo, hi = hi, hi * 1.05
        if hi > 100 * start:
            return np.inf
    while hi - lo > rel * hi:
        mid = 0.5 * (lo + hi)
        if radius(F, integrator, mid) <= 1.0 + RADIUS_TOL:
            lo = mid
        else:
            hi = mid
    return lo


def network_limits() -> List[dict]:
    """For each scene (one spring on a nail, a chain of 10 springs from a nail, the same chain
    stretched 1.3 x between two nails, a 5 x 5 grid with shear springs: 0.01 kg, k = 50 N/m,
    rest 0.1 m, no gravity, no walls), damping kind (point or spring) and explicit integrator:
    the least and the largest ratio of max_stable_dt to the true limit over damping ratios
    0, 0.1, 0.5, 1, 2, 5 and 10 (c = 2 zeta sqrt(k m)), where both are finite and positive (the
    true limit by bisection to 1e-9: a ratio above 1 by more would be a limit the estimate overstates)."""
    rows = []
    for scene in SCENES:
        for kind in ("point", "spring"):
            for integrator in ("euler", "semi_implicit", "verlet", "rk4"):
                ratios = []
                for ratio in RATIOS:
                    w = build(scene, integrator, ratio, kind)
                    est = w.max_stable_dt()
                    if not 0.0 < est < np.inf:
                        continue
                    limit = true_limit(system(w), integrator, 0.5 * est, 1e-9)
                    if 0.0 < limit < np.inf:
                        ratios.append(est / limit)
                rows.append({"scene": scene, "damping": kind, "integrator": integrator,
                             "least": min(ratios) if ratios else float("nan"),
                             "largest": max(ratios) if ratios else float("nan"), "cases": len(ratios)})
    return rows

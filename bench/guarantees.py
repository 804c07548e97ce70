# SPDX-License-Identifier: MIT
"""What the stability and accuracy guarantees measure to (docs/physics.md states them; the tests
in tests/c/test_stability.c and tests/c/test_physics.c hold them): the observed order of each
integrator on closed-form problems, each integrator's predicted stable step against the true
limit of its one-step map, automatic sub-steps on the hard cases, and implicit Euler's solves.
bench/run.py calls these and writes the tables into docs/benchmarks.md."""

from __future__ import annotations

import math
from typing import Callable, Dict, List

import numpy as np

import libmss

INTEGRATORS = ["euler", "semi_implicit", "verlet", "implicit", "rk4"]
M, K = 0.01, 1.0  # kg, N/m: the course's mass on a spring of 1 N/m (omega = 10 rad/s)


def _oscillator(integrator: str, zeta: float, kind: str = "point") -> libmss.World:
    """A particle of mass M on a spring of stiffness K and rest length 0 to a nail at the origin,
    along x: exactly the linear oscillator x'' = -(K/M) x - (c/M) x' (a rest-length-0 spring is
    linear), with damping ratio zeta from point or spring damping."""
    c = 2.0 * zeta * math.sqrt(K * M)
    w = libmss.World(capacity=2, walls=None, gravity=(0.0, 0.0), integrator=integrator,
                     point_damping=c if kind == "point" else 0.0, spring_damping=c if kind == "spring" else 0.0)
    w.add_particle(0.0, 0.0, nailed=True)
    w.add_particle(1.0, 0.0, mass=M)
    w.add_spring(0, 1, stiffness=K, rest_length=0.0)
    return w


def _exact_oscillator(zeta: float, t: float) -> float:
    """x(t) from x(0) = 1, v(0) = 0 for x'' + 2 zeta w x' + w^2 x = 0, w = sqrt(K/M)."""
    w0 = math.sqrt(K / M)
    if zeta < 1.0:
        wd = w0 * math.sqrt(1.0 - zeta * zeta)
        return math.exp(-zeta * w0 * t) * (math.cos(wd * t) + zeta * w0 / wd * math.sin(wd * t))
    if zeta == 1.0:
        return math.exp(-w0 * t) * (1.0 + w0 * t)
    r1 = -w0 * (zeta - math.sqrt(zeta * zeta - 1.0))
    r2 = -w0 * (zeta + math.sqrt(zeta * zeta - 1.0))
    a = r2 / (r2 - r1)
    return a * math.exp(r1 * t) + (1.0 - a) * math.exp(r2 * t)


EXACT = 1e-12  # m: an error this small at every h is rounding: the method is exact there


def _order(error: Callable[[float], float], h: float, halvings: int = 4) -> float:
    """The slope of log error against log h over h, h/2, ... h/2^halvings (a least-squares fit:
    a bounce's error wobbles with where the impact falls in a sub-step); inf when every error
    is at rounding level."""
    hs = [h / 2.0 ** k for k in range(halvings + 1)]
    es = [error(x) for x in hs]
    if max(es) < EXACT:
        return math.inf
    es = [max(e, 1e-300) for e in es]
    return float(np.polyfit(np.log(hs), np.log(es), 1)[0])


def _run(w: libmss.World, t: float, h: float) -> None:
    """Steps w through t seconds in sub-steps of h (t / h of them)."""
    w.step(t, int(round(t / h)))


def observed_orders() -> List[dict]:
    """Observed order (the slope of log error against log h, h = 1/64 to 1/1024 s) at T = 1 s, for each integrator on: the
    undamped oscillator, the damped one (zeta = 0.2, point damping, and spring damping), free fall
    (g = -9.8), and a bounce (a particle dropped 0.5 m onto the floor, e = 0.75, position at
    T = 0.6 s, after the first bounce) with each wall contact. "exact": exact to rounding
    (every error below 1e-12 m)."""
    t_end, h = 1.0, 1.0 / 64.0
    rows = []
    for integ in INTEGRATORS:
        row: Dict[str, object] = {"integrator": integ}

        def osc(zeta: float, kind: str) -> Callable[[float], float]:
            def err(hh: float) -> float:
                w = _oscillator(integ, zeta, kind)
                _run(w, t_end, hh)
                return abs(float(w.positions[1, 0]) - _exact_oscillator(zeta, t_end))
            return err

        row["undamped"] = _order(osc(0.0, "point"), h)
        row["damped (point)"] = _order(osc(0.2, "point"), h)
        row["damped (spring)"] = _order(osc(0.2, "spring"), h)

        def fall(hh: float) -> float:
            w = libmss.World(capacity=1, walls=None, integrator=integ)
            w.add_particle(0.0, 0.0)
            _run(w, t_end, hh)
            return abs(float(w.positions[0, 1]) - 0.5 * -9.8 * t_end ** 2)

        row["free fall"] = _order(fall, h)
        for contact in ("clamp", "exact"):
            def bounce(hh: float, contact: str = contact) -> float:
                w = libmss.World(capacity=1, integrator=integ, wall_contact=contact, restitution=0.75,
                                 contact_epsilon=0.0, walls=(-1.0, -1.0, 1.0, 1.0))
                w.add_particle(0.0, -0.5, radius=0.0)
                _run(w, 0.6, hh)
                g, e, drop = 9.8, 0.75, 0.5
                t1 = math.sqrt(2.0 * drop / g)  # the impact
                v1 = e * g * t1  # the rebound speed
                dt = 0.6 - t1
                exact = -1.0 + v1 * dt - 0.5 * g * dt * dt
                return abs(float(w.positions[0, 1]) - exact)
            row[f"bounce ({contact})"] = _order(bounce, h)
        rows.append(row)
    return rows


def _spectral_radius(integ: str, zeta: float, h: float) -> float:
    """The one-step map of the linear oscillator at sub-step h: its columns are one step from
    (x, v) = (1, 0) and (0, 1); its spectral radius decides stability."""
    cols = []
    for x0, v0 in ((1.0, 0.0), (0.0, 1.0)):
        w = _oscillator(integ, zeta)
        w.positions[1] = (x0, 0.0)
        w.velocities[1] = (v0, 0.0)
        try:
            w.step(h, 1)
        except libmss.UnstableError:
            return math.inf
        cols.append((float(w.positions[1, 0]), float(w.velocities[1, 0])))
    m = np.array(cols).T
    return float(max(abs(np.linalg.eigvals(m))))


def stability_limits(zetas=(0.0, 0.3, 0.5, 0.54, 1.0, 2.0)) -> List[dict]:
    """For each explicit integrator and damping ratio: the predicted stable step
    (max_stable_dt) and the true limit, the largest h with spectral radius <= 1 + 1e-12, found by
    bisection to a relative 1e-9 ("none stable": undamped explicit Euler, where no h is)."""
    rows = []
    for integ in ("euler", "semi_implicit", "verlet", "rk4"):
        for zeta in zetas:
            w = _oscillator(integ, zeta)
            pred = w.max_stable_dt()
            lo, hi = 0.0, 10.0
            if _spectral_radius(integ, zeta, 1e-6) > 1.0 + 1e-12:
                true = 0.0
            else:
                lo = 1e-6
                while hi / lo > 1.0 + 1e-9:
                    mid = math.sqrt(lo * hi)
                    if _spectral_radius(integ, zeta, mid) <= 1.0 + 1e-12:
                        lo = mid
                    else:
                        hi = mid
                true = lo
            rows.append({"integrator": integ, "zeta": zeta, "predicted": pred, "true": true,
                         "ratio": (pred / true) if true > 0 else (0.0 if pred == 0 else math.inf)})
    return rows


def _energy(w: libmss.World) -> float:
    return float(w.energy().total)


def _hard_cases() -> Dict[str, Callable[[], libmss.World]]:
    def default(integ: str = "semi_implicit") -> Callable[[], libmss.World]:
        def make() -> libmss.World:
            w = libmss.default_scene()
            w.integrator = integ
            return w
        return make

    def stiff_ratio() -> libmss.World:
        # a chain whose springs' stiffnesses span 1e4 (0.1 to 1000 N/m)
        w = libmss.World(capacity=16, gravity=(0.0, -9.8))
        w.add_particle(-0.6, 0.5, nailed=True)
        for i in range(1, 6):
            w.add_particle(-0.6 + 0.15 * i, 0.5)
            w.add_spring(i - 1, i, stiffness=0.1 * 10 ** (4 * (i - 1) / 4))
        return w

    def mass_ratio() -> libmss.World:
        w = libmss.World(capacity=4)
        w.add_particle(0.0, 0.5, mass=0.01)
        w.add_particle(0.2, 0.5, mass=10.0)
        w.add_spring(0, 1, stiffness=100.0)
        return w

    def cloth() -> libmss.World:
        w = libmss.benchmark_grid(10)
        w.has_walls = False
        w.point_damping = 0.0
        w.spring_damping = 0.0
        return w

    def damped_chain() -> libmss.World:
        # 10 springs of 50 N/m from a nail, 0.01 kg, rest 0.1 m, point damping at ratio 2
        w = libmss.World(capacity=16, walls=(-2.5, -2.5, 2.5, 2.5), point_damping=2.0 * 2.0 * math.sqrt(50.0 * 0.01))
        for i in range(11):
            w.add_particle(-1.0 + 0.1 * i, 1.5, nailed=i == 0)
        for i in range(10):
            w.add_spring(i, i + 1, stiffness=50.0)
        return w

    return {"default scene": default(), "default scene, verlet": default("verlet"),
            "default scene, rk4": default("rk4"), "stiffness ratio 1e4": stiff_ratio,
            "mass ratio 1000": mass_ratio, "undamped 10 x 10 cloth, no walls": cloth,
            "chain damped at ratio 2": damped_chain}


def auto_hard_cases(frames: int = 600) -> List[dict]:
    """step(dt, "auto") on each hard case (bench/guarantees.py _hard_cases: the default scene;
    a chain from a nail whose 5 springs' stiffnesses span 0.1 to 1000 N/m; two free particles
    of 0.01 and 10 kg on a spring of 100 N/m; the 10 x 10 benchmark grid undamped without
    walls; a chain of 10 springs of 50 N/m, 0.01 kg, rest 0.1 m, from a nail, point damping at
    ratio 2, in a 5 m box; gravity 9.8 m/s^2 in all; each row names its integrator), 600 frames
    (10 s at 1/60) at frames of 1/20, 1/60 and 1/240 s: the largest rise of the total energy
    over its start, relative to it (the scenes have no source of energy, so a rise is the
    integrator's error, which the automatic step bounds: at most 5% a frame and twice its
    reference undamped, and no rise beyond rounding damped, docs/physics.md), the most
    sub-steps a frame used, the reruns (World.auto_info: after a frame heated the scene, or
    when the estimate at the frame's end asked for a finer step), and the frames that ended
    UNSTABLE."""
    rows = []
    for name, make in _hard_cases().items():
        for hz in (20, 60, 240):
            w = make()
            integrator = w.integrator
            e0 = _energy(w)
            emax, most, retries, unstable = e0, 0, 0, 0
            for _ in range(frames):
                try:
                    w.step(1.0 / hz, "auto")
                except libmss.UnstableError:
                    unstable += 1
                info = w.auto_info()
                most = max(most, info.substeps)
                retries += info.retries + info.reestimates
                emax = max(emax, _energy(w))
            scale = max(abs(e0), 1e-300)
            rows.append({"case": name, "integrator": integrator, "frame": f"1/{hz}",
                         "energy_max_over_start": (emax - e0) / scale,
                         "most_substeps": most, "retries": retries, "unstable": unstable})
    return rows


def _hanging_cloth(n: int, k: float) -> libmss.World:
    """An n x n cloth 1 m wide, structural springs derived from K (k = K / l), the top row
    nailed, gravity, no walls: K sets every spring's stiffness."""
    w = libmss.World(capacity=n * n, spring_capacity=2 * n * (n - 1), walls=None, stiffness=k,
                     integrator="implicit")
    step = 1.0 / (n - 1)
    xy = np.array([(-0.5 + j * step, 0.5 - i * step) for i in range(n) for j in range(n)])
    w.add_particles(xy)
    w.nailed[:n] = True
    ends = [(i * n + j, i * n + j + 1) for i in range(n) for j in range(n - 1)]
    ends += [(i * n + j, (i + 1) * n + j) for i in range(n - 1) for j in range(n)]
    w.add_springs(np.array(ends, dtype=np.int32))
    return w


def implicit_solves(frames: int = 3) -> List[dict]:
    """Implicit Euler, one sub-step per 1/60 s frame, on hanging cloths (_hanging_cloth), at rest
    and with every free particle given 1 cm/s in a random direction (numpy's default_rng(1)):
    the most Newton and CG iterations a step took, the CG cap, the largest change of mechanical
    energy a step made (J; never above 0 beyond rounding without walls), and whether every step
    converged (w.solver_info(); a step that does not raises and is undone)."""
    rows = []
    for n, k in ((100, 2.5e3), (100, 1e5), (100, 1e6), (150, 1e4)):
        for speed in (0.0, 0.01):
            w = _hanging_cloth(n, k)
            if speed > 0.0:
                angle = np.random.default_rng(1).uniform(0.0, 2.0 * np.pi, n * n)
                free = ~w.nailed
                w.velocities[free] = speed * np.stack([np.cos(angle), np.sin(angle)], axis=1)[free]
            most, newton, change, ok = 0, 0, -math.inf, True
            for _ in range(frames):
                try:
                    w.step(1.0 / 60.0, 1)
                except libmss.UnstableError:
                    ok = False
                info = w.solver_info()
                most = max(most, info.iterations)
                newton = max(newton, info.newton_iterations)
                change = max(change, info.energy_change)
                ok = ok and bool(info.converged)
            rows.append({"grid": f"{n} x {n}", "K": k, "speed": speed, "newton": newton, "iterations": most,
                         "cap": w.solver_info().max_iterations, "energy_change": change, "converged": ok})
    return rows

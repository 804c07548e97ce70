# SPDX-License-Identifier: MIT
"""Work-precision and stability runs for bench/run.py.

Work-precision: three scenes with exact answers (spring, chain, bounce), each
run for every libmss integrator and for Box2D at several sub-step counts per
60 Hz frame, error against the exact answer, cost measured.
``work_precision_method`` writes the method, from the constants below and the
sub-step counts of the run, into docs/benchmarks.md (section 3).

Stability map: the default scene (libmss.default_scene()), for each integrator
and sub-step count n, the largest K that survives ``STAB_SECONDS`` simulated
seconds of 60 Hz frames with the energy guard at ``STAB_GUARD``x (bisection on
log K), against the K at which w.max_stable_dt() equals the sub-step
(bisection too); docs/benchmarks.md, section 4. The formulas behind both
(integrators, stable-step estimate, energy guard): docs/physics.md.
"""

from __future__ import annotations

import math
import time
from typing import Callable, Dict, List, Optional

import numpy as np

import libmss
from libmss import box2d  # the Box2D translator, shared with the reference suite

DT = 1.0 / 60.0
# every integrator of the library, by the core's names
INTEGRATORS = libmss.INTEGRATORS
G = 9.8  # gravity of the chain and bounce scenes, m/s^2
MASS, RADIUS = libmss.DEFAULT_PARTICLE_MASS, libmss.DEFAULT_PARTICLE_RADIUS  # the chain's and bounce's particles
CONTACT_EPSILON = libmss.World(1).contact_epsilon  # libmss's default: a resting particle's gap beyond its radius
BLOW_UP_DISTANCE = 1e3  # m: a particle this far away means the run blew up


# ---- the scenes ----------------------------------------------------------------

SPRING_HZ, SPRING_ZETA, SPRING_A, SPRING_M, SPRING_T = 2.0, 0.1, 0.1, 1.0, 5.0


def spring_scene() -> box2d.Scene:
    k = SPRING_M * (2 * math.pi * SPRING_HZ) ** 2
    c = SPRING_ZETA * 2 * math.sqrt(k * SPRING_M)
    return box2d.Scene.build(
        [(0.0, 0.0), (1.0 + SPRING_A, 0.0)], [(0, 1)], masses=SPRING_M, radii=RADIUS, nailed=[0],
        stiffnesses=[k], rest_lengths=[1.0], gravity=(0.0, 0.0), spring_damping=c)


def spring_exact(times: np.ndarray) -> np.ndarray:
    w = 2 * math.pi * SPRING_HZ
    z = SPRING_ZETA
    wd = w * math.sqrt(1 - z * z)
    u = SPRING_A * np.exp(-z * w * times) * (np.cos(wd * times) + z / math.sqrt(1 - z * z) * np.sin(wd * times))
    out = np.zeros((len(times), 2, 2))
    out[:, 1, 0] = 1.0 + u
    return out


CHAIN_N, CHAIN_T = 10, 2.0
CHAIN_L, CHAIN_K, CHAIN_C_S = 0.1, 1.0, 0.005  # spacing (m), K (N: k = K / l), spring damping (N s/m)
CHAIN_REF_SUBSTEPS = 2048


def chain_scene() -> box2d.Scene:
    pos = [(CHAIN_L * i, 0.0) for i in range(CHAIN_N + 1)]
    springs = [(i, i + 1) for i in range(CHAIN_N)]
    return box2d.Scene.build(pos, springs, masses=MASS, radii=RADIUS, nailed=[0], stiffness=CHAIN_K,
                             gravity=(0.0, -G), spring_damping=CHAIN_C_S)


BOUNCE_H = (0.4, 0.8, 1.2, 1.6)
BOUNCE_E, BOUNCE_R, BOUNCE_T = 0.75, RADIUS, 1.5
BOUNCE_FLOOR = 0.0


def bounce_scene() -> box2d.Scene:
    pos = [(-0.6 + 0.4 * i, BOUNCE_FLOOR + BOUNCE_R + CONTACT_EPSILON + h) for i, h in enumerate(BOUNCE_H)]
    return box2d.Scene.build(pos, [], masses=MASS, radii=BOUNCE_R, gravity=(0.0, -G),
                             walls=(-1.0, BOUNCE_FLOOR, 1.0, 3.0), restitution=BOUNCE_E)


def bounce_error(traj: np.ndarray, vel: np.ndarray, is_box2d: bool) -> float:
    """RMS over particles of (rebound height / (e^2 H) - 1), rebound from the
    first frame after the first bounce that is clear of the floor."""
    g = G
    errs = []
    for p, h0 in enumerate(BOUNCE_H):
        gap0 = BOUNCE_R + (0.0 if is_box2d else CONTACT_EPSILON)  # where each engine keeps a resting particle
        y = traj[:, p, 1] - BOUNCE_FLOOR - gap0
        vy = vel[:, p, 1]
        bounced = np.nonzero(vy > 0.0)[0]
        if len(bounced) == 0:
            return math.inf
        after = [f for f in range(bounced[0], len(y)) if vy[f] > 0.0 and y[f] > 0.05 * h0]
        if not after:
            return math.inf
        f = after[0]
        rebound = y[f] + vy[f] ** 2 / (2 * g)
        errs.append(rebound / (BOUNCE_E ** 2 * h0) - 1.0)
    return float(np.sqrt(np.mean(np.square(errs))))


# ---- running an engine on a scene ---------------------------------------------

def run_libmss(scene: box2d.Scene, integrator: str, substeps: int, seconds: float):
    """Returns (positions per frame (F+1, n, 2), velocities, step seconds, blew_up);
    after a blow-up the seconds are extrapolated from the frames that ran."""
    w = scene.to_libmss(integrator)
    # No energy guard here (turned off: it is on by default): with no walls its
    # floor is the lowest particle at the reference, so a chain that starts
    # level has little energy to compare with. A blow-up is a non-finite state
    # (the step raises UnstableError) or a particle 1 km away.
    w.set_energy_guard(False)
    frames = int(round(seconds / DT))
    pos = np.empty((frames + 1, scene.n, 2))
    vel = np.empty((frames + 1, scene.n, 2))
    pos[0] = w.positions
    vel[0] = w.velocities
    step = w.step
    clock = time.perf_counter
    spent = 0.0
    for f in range(1, frames + 1):
        t0 = clock()
        try:
            step(DT, substeps)
        except libmss.UnstableError:
            return pos, vel, spent / max(f - 1, 1) * frames, True
        spent += clock() - t0
        pos[f] = w.positions
        vel[f] = w.velocities
        if np.abs(pos[f]).max() > BLOW_UP_DISTANCE:
            return pos, vel, spent / f * frames, True
    return pos, vel, spent, False


def run_box2d(scene: box2d.Scene, substeps: int, seconds: float):
    b = box2d.Box2DScene(scene, substeps=substeps)
    frames = int(round(seconds / DT))
    pos = np.empty((frames + 1, scene.n, 2))
    vel = np.empty((frames + 1, scene.n, 2))
    pos[0] = b.positions
    vel[0] = b.velocities
    step = b.world.step
    clock = time.perf_counter
    spent = 0.0
    for f in range(1, frames + 1):
        t0 = clock()
        step(DT, substeps)
        spent += clock() - t0
        pos[f] = b.positions
        vel[f] = b.velocities
        if not np.all(np.isfinite(pos[f])) or np.abs(pos[f]).max() > BLOW_UP_DISTANCE:
            return pos, vel, spent / f * frames, True
    return pos, vel, spent, False


def chain_reference(substeps: int = CHAIN_REF_SUBSTEPS) -> np.ndarray:
    pos, _, _, bad = run_libmss(chain_scene(), "rk4", substeps, CHAIN_T)
    assert not bad
    return pos


def rms_error(pos: np.ndarray, exact: np.ndarray, scale: float) -> float:
    d = np.linalg.norm(pos - exact, axis=2)
    return float(np.sqrt(np.mean(d * d)) / scale)


def work_precision(libmss_substeps: List[int], box2d_substeps: List[int], repeats: int,
                   progress: Callable[[str], None], ref_substeps: int = CHAIN_REF_SUBSTEPS) -> Dict[str, dict]:
    """Every scene, every engine: {'scene': {'rows': [...], 'notes': {...}}}."""
    out: Dict[str, dict] = {}
    # the scenes and how each is scored
    progress(f"work-precision: chain reference (RK4, {ref_substeps} and {ref_substeps // 2} sub-steps)")
    ref = chain_reference(ref_substeps)
    ref_half = chain_reference(ref_substeps // 2)
    ref_check = rms_error(ref_half, ref, 1.0)
    spring_times = np.arange(int(round(SPRING_T / DT)) + 1) * DT
    scenes = {
        "spring": (spring_scene, SPRING_T, lambda p, v, b2: rms_error(p, spring_exact(spring_times), SPRING_A)),
        "chain": (chain_scene, CHAIN_T, lambda p, v, b2: rms_error(p, ref, CHAIN_L * CHAIN_N)),
        "bounce": (bounce_scene, BOUNCE_T, lambda p, v, b2: bounce_error(p, v, b2)),
    }
    for name, (make, seconds, score) in scenes.items():
        rows = []
        configs = [("libmss", i, n) for i in INTEGRATORS for n in libmss_substeps]
        configs += [("box2d", "box2d", n) for n in box2d_substeps]
        progress(f"work-precision: {name}: {len(configs)} runs x {repeats}")
        for engine, integ, n in configs:
            costs = []
            err = math.inf
            bad = False
            for _ in range(repeats):
                if engine == "libmss":
                    p, v, spent, bad = run_libmss(make(), integ, n, seconds)
                else:
                    p, v, spent, bad = run_box2d(make(), n, seconds)
                costs.append(spent / seconds)
                err = math.inf if bad else score(p, v, engine == "box2d")
            rows.append({"engine": engine, "integrator": integ, "substeps": n, "error": err,
                         "cost": min(costs), "cost_spread": max(costs) / min(costs) if min(costs) > 0 else math.nan, "blew_up": bad})
        out[name] = {"rows": rows, "seconds": seconds}
    out["chain"]["reference_check"] = ref_check
    out["chain"]["reference_substeps"] = ref_substeps
    return out


def wp_goal(rows: List[dict]) -> List[dict]:
    """For every Box2D point: the cheapest libmss run (any integrator) with an
    error at most Box2D's, and the cost ratio Box2D / libmss (> 1: libmss cheaper)."""
    res = []
    mss = [r for r in rows if r["engine"] == "libmss" and math.isfinite(r["error"])]
    for b in rows:
        if b["engine"] != "box2d" or not math.isfinite(b["error"]):
            continue
        ok = [r for r in mss if r["error"] <= b["error"]]
        best = min(ok, key=lambda r: r["cost"]) if ok else None
        res.append({"box2d_substeps": b["substeps"], "box2d_error": b["error"], "box2d_cost": b["cost"],
                    "libmss": None if best is None else f"{best['integrator']} x{best['substeps']}",
                    "libmss_error": None if best is None else best["error"],
                    "libmss_cost": None if best is None else best["cost"],
                    "ratio": None if best is None else b["cost"] / best["cost"]})
    return res


def work_precision_method(libmss_substeps: List[int], box2d_substeps: List[int], repeats: int,
                          ref_substeps: int) -> List[str]:
    """The method of ``work_precision`` called with these arguments, as
    markdown for the report: a paragraph, one item per scene, a paragraph.
    Every number comes from this module's constants or the arguments."""
    def counts(ns: List[int]) -> str:
        return ", ".join(str(n) for n in ns)

    k_chain = CHAIN_K / CHAIN_L
    return [
        f"Three scenes with exact answers, each run for every libmss integrator ({', '.join(INTEGRATORS)}) at "
        f"{counts(libmss_substeps)} sub-steps per {1 / DT:.0f} Hz frame and for Box2D at {counts(box2d_substeps)}; "
        "error against the exact answer; cost measured: wall-clock seconds of the step calls per simulated second, "
        + ("from one run" if repeats == 1 else f"the smallest of {repeats} runs")
        + " (each engine is called once per frame from "
        "Python, so both pay one Python call per frame; the state is read between the timed calls).",
        "",
        f"- spring: one particle of {SPRING_M:g} kg on a damped spring to a nail, no gravity ({SPRING_HZ:g} Hz, "
        f"damping ratio {SPRING_ZETA:g}, {SPRING_A:g} m initial stretch), {SPRING_T:g} s; error is the RMS over "
        "every frame of the distance to the analytic solution, divided by the initial stretch.",
        f"- chain: a nail and {CHAIN_N} particles of {MASS:g} kg on springs of k = {k_chain:g} N/m (K = {CHAIN_K:g}, "
        f"l = {CHAIN_L:g} m) with spring damping c_s = {CHAIN_C_S:g} N s/m, in a row held out "
        f"horizontally, falling and swinging for {CHAIN_T:g} s under gravity {G:g}, no walls; the reference is the "
        f"same scene under RK4 with {ref_substeps} sub-steps per frame (checked against {ref_substeps // 2}); error "
        "is the RMS over every frame and particle of the distance to the reference, divided by the chain's length "
        f"({CHAIN_L * CHAIN_N:g} m).",
        f"- bounce: {len(BOUNCE_H)} particles (radius {BOUNCE_R:g} m) dropped from "
        f"{', '.join(f'{h:g}' for h in BOUNCE_H)} m onto a floor of restitution {BOUNCE_E:g}, {BOUNCE_T:g} s; after "
        "the first bounce the rebound height implied by the first frame clear of the floor (gap + v^2 / 2 g) "
        "should be e^2 H; error is the RMS over the particles of (rebound / (e^2 H) - 1).",
        "",
        "A run that blows up (a non-finite state, which libmss reports as UnstableError, or a particle "
        f"{BLOW_UP_DISTANCE:g} m away) gets error inf. (The energy guard is not used here: without walls its floor "
        "is the lowest particle at the start, so the level chain has no energy to compare with.)",
    ]


# ---- stability map -------------------------------------------------------------

STAB_SECONDS = 5.0
STAB_GUARD = 10.0  # the energy guard's factor: blow-up = non-finite or energy over this times its start
STAB_LO, STAB_HI = 1e-3, 1e7  # the range of K searched, N


def _stable(integrator: str, substeps: int, K: float, seconds: float) -> bool:
    w = libmss.default_scene(stiffness=K, integrator=integrator)
    w.set_energy_guard(True, STAB_GUARD)
    try:
        libmss._libmss._step_loop(w, DT, substeps, int(round(seconds / DT)))
    except libmss.UnstableError:
        return False
    return bool(np.all(np.isfinite(w.positions)))


def _bisect_log(pred: Callable[[float], bool], lo: float, hi: float, iters: int) -> Optional[float]:
    """Largest K in [lo, hi] with pred true, assuming pred true below and false above;
    None when pred(lo) is false, hi when pred(hi) is true."""
    if not pred(lo):
        return None
    if pred(hi):
        return hi
    a, b = math.log(lo), math.log(hi)
    for _ in range(iters):
        m = 0.5 * (a + b)
        if pred(math.exp(m)):
            a = m
        else:
            b = m
    return math.exp(a)


def predicted_K(integrator: str, substeps: int, lo: float, hi: float, iters: int) -> Optional[float]:
    h = DT / substeps

    def ok(K: float) -> bool:
        w = libmss.default_scene(stiffness=K, integrator=integrator)
        return w.max_stable_dt() >= h

    return _bisect_log(ok, lo, hi, iters)


def stability_map(substeps: List[int], iters: int, progress: Callable[[str], None],
                  lo: float = STAB_LO, hi: float = STAB_HI, seconds: float = STAB_SECONDS) -> List[dict]:
    rows = []
    for integ in INTEGRATORS:
        progress(f"stability: {integ}: sub-steps {substeps}")
        for n in substeps:
            meas = _bisect_log(lambda K: _stable(integ, n, K, seconds), lo, hi, iters)
            pred = predicted_K(integ, n, lo, hi, iters + 10)
            rows.append({"integrator": integ, "substeps": n, "measured": meas, "predicted": pred,
                         "lo": lo, "hi": hi, "iters": iters, "predicted_iters": iters + 10})
    return rows

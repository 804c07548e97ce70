# SPDX-License-Identifier: MIT
"""Scene runners: each one runs one scene in one engine and measures one
behaviour. The pytest suite (test_ref_*.py) and the report (report.py ->
README.md) both call these functions, so the report shows exactly what the
tests check.

Engines: ``"libmss"`` (the library under test, through its Python package)
and ``"box2d"`` (the same scene translated by libmss.box2d.Box2DScene).
Every runner is cached, so a scene that several tests look at runs once.
Runners return plain dicts of floats / arrays; nobody may modify them.
"""

from __future__ import annotations

import functools
import math
from typing import Dict, Optional

import numpy as np

from libmss.box2d import BOX2D_SUBSTEPS, Box2DScene, Scene, box2d_spring_mode

LIBMSS = "libmss"
BOX2D = "box2d"
ENGINES = (LIBMSS, BOX2D)

FRAME_DT = 1.0 / 60.0  # the course's frame rate
G = 9.8
MASS = 0.01  # the course's particle mass (kg)
RADIUS = 0.02  # and radius (m)
WALLS = (-4.0 / 3.0, -1.0, 4.0 / 3.0, 1.0)  # the default scene's box (aspect 4:3)
RESTITUTION = 0.75
# The default chain (libmss's mss_world_add_default_chain, mss.h "The default
# scene"): particle 0 nailed at CHAIN_NAIL, CHAIN_FREE free particles
# CHAIN_SPACING m apart to its right, springs i-(i+1) of rest length
# CHAIN_SPACING and k = K / l.
CHAIN_FREE = 4
CHAIN_N = CHAIN_FREE + 1
CHAIN_SPACING = 0.15
CHAIN_NAIL = (-0.3, 0.6)


# ---- scenes -------------------------------------------------------------------


def default_scene(K: float = 1.0, point_damping: float = 0.0, spring_damping: float = 0.0) -> Scene:
    """The specification's default scene, built here independently of
    libmss.default_scene (test_ref_translator.py checks they agree): particle
    0 nailed at (-0.3, 0.6), particles 1..4 at (-0.3 + 0.15 i, 0.6) (the same
    double expression as the C builder), springs i-(i+1) with k = K / l."""
    positions = [(CHAIN_NAIL[0] + CHAIN_SPACING * i, CHAIN_NAIL[1]) for i in range(CHAIN_N)]
    springs = [(i, i + 1) for i in range(CHAIN_N - 1)]
    return Scene.build(
        positions, springs, masses=MASS, radii=RADIUS, nailed=[0], stiffness=K,
        gravity=(0.0, -G), walls=WALLS, restitution=RESTITUTION,
        point_damping=point_damping, spring_damping=spring_damping,
    )


# One mass hanging on a spring from a nail: K = 1, l = 0.5 -> k = 2 N/m,
# omega = sqrt(k / m) = 14.14 rad/s, T = 0.444 s, static stretch m g / k = 4.9 cm.
SPRING_K = 1.0
SPRING_L = 0.5


def spring_scene(c_s: float) -> Scene:
    """Released at rest at the rest length, so it oscillates about the static
    stretch with amplitude m g / k. No walls."""
    return Scene.build(
        [(0.0, 0.0), (0.0, -SPRING_L)], [(0, 1)], masses=MASS, radii=RADIUS, nailed=[0],
        stiffness=SPRING_K, gravity=(0.0, -G), walls=None, spring_damping=c_s,
    )


def spring_constants() -> Dict[str, float]:
    k = SPRING_K / SPRING_L
    omega = math.sqrt(k / MASS)
    return {"k": k, "m": MASS, "omega": omega, "stretch": MASS * G / k}


def c_s_for_zeta(zeta: float) -> float:
    c = spring_constants()
    return 2.0 * zeta * math.sqrt(c["k"] * c["m"])


# ---- engines ------------------------------------------------------------------


class Sim:
    """One engine running one scene at a fixed frame dt and sub-step count."""

    def __init__(self, scene: Scene, engine: str, dt: float = FRAME_DT, substeps: Optional[int] = None,
                 integrator: str = "semi_implicit"):
        self.engine = engine
        self.dt = dt
        if engine == LIBMSS:
            self.substeps = 1 if substeps is None else substeps
            self.world = scene.to_libmss(integrator)
        elif engine == BOX2D:
            self.substeps = BOX2D_SUBSTEPS if substeps is None else substeps
            self.world = Box2DScene(scene, substeps=self.substeps)
        else:
            raise ValueError(engine)
        self.scene = scene
        self.time = 0.0

    @property
    def h(self) -> float:
        return self.dt / self.substeps

    def step(self) -> None:
        self.world.step(self.dt, self.substeps)
        self.time += self.dt

    @property
    def positions(self) -> np.ndarray:
        return np.array(self.world.positions, dtype=float)

    @property
    def velocities(self) -> np.ndarray:
        return np.array(self.world.velocities, dtype=float)

    def record(self, seconds: float):
        """Steps for `seconds`; returns t (F+1,), positions (F+1, n, 2)."""
        frames = int(round(seconds / self.dt))
        t = self.time + self.dt * np.arange(frames + 1)
        pos = np.empty((frames + 1, self.scene.n, 2))
        pos[0] = self.positions
        for f in range(frames):
            self.step()
            pos[f + 1] = self.positions
        return t, pos


# ---- signal measurements -----------------------------------------------------


def upward_crossings(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Times where x goes from < 0 to >= 0, linearly interpolated."""
    i = np.nonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    return t[i] + (t[i + 1] - t[i]) * (-x[i]) / (x[i + 1] - x[i])


def period_from_crossings(t: np.ndarray, x: np.ndarray, cycles: Optional[int] = None) -> float:
    """Mean spacing of upward zero crossings (a least-squares line through
    crossing time against crossing number)."""
    c = upward_crossings(t, x)
    if cycles is not None:
        c = c[: cycles + 1]
    if len(c) < 3:
        raise AssertionError(f"only {len(c)} upward crossings: no period")
    return float(np.polyfit(np.arange(len(c)), c, 1)[0])


def peaks(t: np.ndarray, x: np.ndarray):
    """Local maxima of x, refined by a parabola through the three samples."""
    i = np.nonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
    y0, y1, y2 = x[i - 1], x[i], x[i + 1]
    off = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2)
    dt = t[1] - t[0]
    return t[i] + off * dt, y1 - 0.25 * (y0 - y2) * off


def decay_rate(t: np.ndarray, x: np.ndarray, floor: float) -> float:
    """Envelope decay rate sigma (1/s) of an oscillation x about 0: slope of
    log(peak) against peak time, over the peaks larger than `floor`."""
    tp, ap = peaks(t, x)
    keep = ap > floor
    tp, ap = tp[keep], ap[keep]
    if len(tp) < 3:
        raise AssertionError("too few peaks to fit an envelope")
    return float(-np.polyfit(tp, np.log(ap), 1)[0])


def semi_implicit_mode(omega: float, sigma: float, h: float) -> Dict[str, float]:
    """The numerical frequency and decay rate of semi-implicit Euler (damping
    explicit) on x'' = -omega^2 x - 2 sigma x', from the eigenvalues of its
    amplification matrix (docs/physics.md): v' = v + h (-omega^2 x - 2 sigma v),
    x' = x + h v'."""
    M = np.array([[1.0 - (omega * h) ** 2, h * (1.0 - 2.0 * sigma * h)],
                  [-h * omega ** 2, 1.0 - 2.0 * sigma * h]])
    lam = np.linalg.eigvals(M)[0]
    return {"omega": abs(math.atan2(lam.imag, lam.real)) / h, "sigma": -math.log(abs(lam)) / h,
            "period": 2.0 * math.pi * h / abs(math.atan2(lam.imag, lam.real))}


# ---- 1. hanging equilibrium ---------------------------------------------------

HANG_SECONDS = 40.0
HANG_POINT_DAMPING = 0.01  # the report's c_p: gamma = c_p / m = 1 /s


def hanging_analytic() -> np.ndarray:
    """A chain hanging straight down from the nail: spring s (joining s-1
    and s) carries the (5 - s) particles below it, so it is stretched by
    (5 - s) m g / k (k = K / l = 6.67 N/m); x = -0.3, the nail's."""
    k = 1.0 / CHAIN_SPACING
    y = [CHAIN_NAIL[1]]
    for s in range(1, CHAIN_N):
        y.append(y[-1] - (CHAIN_SPACING + (CHAIN_N - s) * MASS * G / k))
    return np.column_stack([np.full(CHAIN_N, CHAIN_NAIL[0]), np.array(y)])


@functools.lru_cache(maxsize=None)
def hanging_equilibrium(engine: str) -> Dict:
    """The default scene with point damping 0.01 swings down and settles;
    positions after HANG_SECONDS. libmss at its default 1 sub-step: the
    equilibrium of either integrator does not depend on h."""
    sim = Sim(default_scene(K=1.0, point_damping=HANG_POINT_DAMPING), engine, substeps=None if engine == BOX2D else 1)
    sim.record(HANG_SECONDS)
    p = sim.positions
    ref = hanging_analytic()
    return {"positions": p, "analytic": ref, "max_error": float(np.max(np.abs(p - ref))),
            "max_speed": float(np.max(np.abs(sim.velocities))), "substeps": sim.substeps}


# ---- 2. spring period ---------------------------------------------------------

PERIOD_SECONDS = 3.0
PERIOD_ZETAS = (0.0, 0.2)
# omega h = 0.039 (libmss, 6 sub-steps of 1/60 s) and 0.015 (Box2D, 16): at
# its default 4 sub-steps (omega h = 0.059) Box2D's damped period is 2.0%
# long at zeta = 0.2 (a first-order error of its soft step), so the period
# comparison gives it 16 sub-steps.
PERIOD_SUBSTEPS = {LIBMSS: 6, BOX2D: 16}
PERIOD_CYCLES = 4  # crossings fitted (the damped one has decayed to 0.4% after 4)


def discrete_mode(engine: str, omega: float, zeta: float, h: float) -> Dict[str, float]:
    """What the engine's own step predicts for x'' = -omega^2 x - 2 zeta
    omega x': semi-implicit Euler's amplification matrix for libmss, the
    soft-step model for Box2D."""
    if engine == LIBMSS:
        return semi_implicit_mode(omega, zeta * omega, h)
    return box2d_spring_mode(omega, zeta, h)


@functools.lru_cache(maxsize=None)
def spring_period(engine: str, zeta: float, substeps: Optional[int] = None) -> Dict:
    """Period of the hanging spring (released at rest at its rest length),
    from the upward zero crossings of its displacement from m g / k."""
    c = spring_constants()
    n = PERIOD_SUBSTEPS[engine] if substeps is None else substeps
    sim = Sim(spring_scene(c_s_for_zeta(zeta)), engine, substeps=n)
    t, pos = sim.record(PERIOD_SECONDS)
    x = pos[:, 1, 1] - (-SPRING_L - c["stretch"])
    T = period_from_crossings(t, x, cycles=PERIOD_CYCLES)
    omega_d = c["omega"] * math.sqrt(1.0 - zeta ** 2)
    return {"period": T, "analytic": 2.0 * math.pi / omega_d, "omega_h": c["omega"] * sim.h, "h": sim.h,
            "substeps": n, "discrete": discrete_mode(engine, c["omega"], zeta, sim.h)["period"]}


# ---- 3. damped decay ----------------------------------------------------------

DECAY_SECONDS = 4.0
DECAY_C_S = 0.01  # the report's c_s: sigma = c_s / (2 m) = 0.5 /s, zeta = 0.035
DECAY_FLOOR = 1e-3  # smallest peak fitted, relative to the first (float32: 6e-8 m is 1.2e-3 of it)
DECAY_SUBSTEPS = {LIBMSS: 3, BOX2D: BOX2D_SUBSTEPS}  # omega h = 0.079 and 0.059


@functools.lru_cache(maxsize=None)
def damped_decay(engine: str, c_s: float = DECAY_C_S) -> Dict:
    """Envelope decay rate of the hanging spring with spring damping c_s,
    fitted to the displacement peaks above DECAY_FLOOR of the first."""
    c = spring_constants()
    zeta = c_s / (2.0 * math.sqrt(c["k"] * c["m"]))
    sim = Sim(spring_scene(c_s), engine, substeps=DECAY_SUBSTEPS[engine])
    t, pos = sim.record(DECAY_SECONDS)
    x = pos[:, 1, 1] - (-SPRING_L - c["stretch"])
    rate = decay_rate(t, x, floor=DECAY_FLOOR * c["stretch"])
    return {"rate": rate, "analytic": zeta * c["omega"], "zeta": zeta, "omega": c["omega"], "h": sim.h,
            "omega_h": c["omega"] * sim.h, "discrete": discrete_mode(engine, c["omega"], zeta, sim.h)["sigma"],
            # leading-order dissipation of Box2D's soft step (two backward-Euler-like passes)
            "soft_step_rate": c["omega"] ** 2 * sim.h}


# ---- 4. bounce ----------------------------------------------------------------

BOUNCE_SECONDS = 5.0
BOUNCE_COUNT = 5
# libmss: 4 sub-steps of a 60 Hz frame (walls every sub-step, h = 1/240 s).
# Box2D: 300 Hz steps of 4 sub-steps: restitution acts once per step, and at
# 300 Hz the fastest fall (5.9 m/s) moves 2 cm per step, so its speculative
# contact (2 cm) always exists before the impact.
BOUNCE_SETTINGS = {LIBMSS: (FRAME_DT, 4), BOX2D: (1.0 / 300.0, BOX2D_SUBSTEPS)}


@functools.lru_cache(maxsize=None)
def bounce(engine: str) -> Dict:
    """One particle dropped from rest at (0, 0.8) on the floor of the default
    box (e = 0.75): apex heights above its resting height y = -1 + r, and
    each rebound ratio H_{n+1} / H_n against e^2.

    Error band (first order in the step; derived for each engine):
    semi-implicit Euler's free flight conserves E = v^2 + 2 g y - g h v
    exactly, and its apex is E / (2 g) (+ g h^2 / 8, the same every time).
      libmss: the particle is found p in [0, h v] below the floor, put back at
        the floor and given -e v, so H_{n+1} / H_n / e^2 - 1
        = (p - (1 + 1/e) h v / 2) / H_n, in [-(1 + 1/e), -(1/e - 1)] g h / v_n.
      Box2D (sub-step h_b = dt / 4): its speculative contact stops the body at
        the floor and, after the step, restitution gives it e times the normal
        speed at the step's start, when the body was y_s in [0, v dt] higher,
        so the ratio / e^2 - 1 = -(y_s + (1 + 1/e) h_b v / 2) / H_n, in
        [-(2 dt + (1 + 1/e) h_b), -(1 + 1/e) h_b] g / v_n.
    v_n = sqrt(2 g H_n) is the impact speed."""
    dt, n = BOUNCE_SETTINGS[engine]
    scene = Scene.build([(0.0, 0.8)], [], masses=MASS, radii=RADIUS, gravity=(0.0, -G), walls=WALLS,
                        restitution=RESTITUTION)
    sim = Sim(scene, engine, dt=dt, substeps=n)
    t, pos = sim.record(BOUNCE_SECONDS)
    height = pos[:, 0, 1] - (WALLS[1] + RADIUS)
    _, apex = peaks(t, height)
    heights = np.concatenate([[height[0]], apex[:BOUNCE_COUNT]])
    ratios = heights[1:] / heights[:-1]
    v = np.sqrt(2.0 * G * heights[:-1])
    e = RESTITUTION
    if engine == LIBMSS:
        h = dt / n
        low, high = -(1.0 + 1.0 / e) * G * h / v, -(1.0 / e - 1.0) * G * h / v
    else:
        hb = dt / n
        low, high = -(2.0 * dt + (1.0 + 1.0 / e) * hb) * G / v, -(1.0 + 1.0 / e) * hb * G / v
    return {"heights": heights, "ratios": ratios, "analytic": e ** 2, "relative": ratios / e ** 2 - 1.0,
            "band_low": low, "band_high": high, "dt": dt, "substeps": n}


# ---- 5. pendulum --------------------------------------------------------------

PEND_L = 0.3
PEND_K = 10.0  # k = K / l = 33.3 N/m; spring omega = 57.7 rad/s, 12x the swing's
PEND_SECONDS = 7.0
# omega_spring h = 0.096 (libmss) and 0.060 (Box2D): Box2D's soft step damps
# the spring's radial motion at omega^2 h = 3.5 /s, which drains the swing
# through its coupling (the tension follows the swing), so its large-amplitude
# period shortens cycle by cycle; the comparison uses the first cycle.
PEND_SUBSTEPS = {LIBMSS: 10, BOX2D: 16}


def pendulum_scene() -> Scene:
    return Scene.build([(0.0, 0.0), (PEND_L, 0.0)], [(0, 1)], masses=MASS, radii=RADIUS, nailed=[0],
                       stiffness=PEND_K, gravity=(0.0, -G), walls=None)


def rigid_pendulum_period(length: float, theta0: float) -> float:
    """Exact large-amplitude period 4 sqrt(l/g) K(sin(theta0/2)), K the
    complete elliptic integral of the first kind (by the AGM)."""
    kk = math.sin(theta0 / 2.0)
    a, b = 1.0, math.sqrt(1.0 - kk * kk)
    for _ in range(40):
        a, b = 0.5 * (a + b), math.sqrt(a * b)
    return 4.0 * math.pi * math.sqrt(length / G) / (2.0 * a)


def all_crossings(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Times where x changes sign (either way), linearly interpolated."""
    i = np.nonzero(np.signbit(x[:-1]) != np.signbit(x[1:]))[0]
    return t[i] + (t[i + 1] - t[i]) * (-x[i]) / (x[i + 1] - x[i])


@functools.lru_cache(maxsize=None)
def pendulum(engine: str) -> Dict:
    """A stiff-spring pendulum released at rest, horizontal (90 degrees), at
    its rest length. The swing's period per cycle, from the crossings of x = 0
    (cycle i spans crossings 2i to 2i + 2)."""
    sim = Sim(pendulum_scene(), engine, substeps=PEND_SUBSTEPS[engine])
    t, pos = sim.record(PEND_SECONDS)
    d = pos[:, 1] - pos[:, 0]
    L = np.hypot(d[:, 0], d[:, 1])
    c = all_crossings(t, d[:, 0])
    cycles = c[2::2] - c[:-2:2]
    k = PEND_K / PEND_L
    return {
        "period": float(cycles[0]),
        "cycles": cycles,
        "drift": float(np.max(np.abs(np.diff(cycles)))),  # largest change from one cycle to the next
        "rigid": rigid_pendulum_period(PEND_L, math.pi / 2.0),
        # the stretch ratio: tension peaks at 3 m g at the bottom of a 90 degree swing
        "epsilon": 3.0 * MASS * G / (k * PEND_L),
        "max_stretch": float(L.max() - PEND_L),
        "h": sim.h,
        "omega_h": math.sqrt(k / MASS) * sim.h,
    }


# ---- 6. falling item ----------------------------------------------------------

FALL_RELEASE = 0.3  # s of swinging (libmss) before the nails are removed
FALL_SECONDS = 30.0
FALL_SUBSTEPS = 4  # libmss sub-steps, the same h as Box2D's 4
FALL_STILL = 5.0  # s at the end of the run over which the final motion is measured


@functools.lru_cache(maxsize=None)
def falling_release_scene() -> Scene:
    """The default scene (K = 1, c_p = 0.01) swung for FALL_RELEASE s in
    libmss, then all nails removed: the state both engines start from (the
    translator reads the libmss world), so they fall from the same state."""
    w = default_scene(K=1.0, point_damping=HANG_POINT_DAMPING).to_libmss()
    for _ in range(int(round(FALL_RELEASE / FRAME_DT))):
        w.step(FRAME_DT, FALL_SUBSTEPS)
    w.remove_all_nails()
    return Scene.from_libmss(w)


@functools.lru_cache(maxsize=None)
def falling(engine: str) -> Dict:
    """Falls, bounces on the floor, settles. Horizontally the centre of mass
    feels only the point damping (the floor is frictionless, the springs are
    internal): dV/dt = -gamma V with gamma = c_p / m, so while no particle
    touches a side wall it ends at x_r + V_r / gamma, in each engine's own
    discretisation of the damping:
      libmss (v *= 1 - gamma h, then x += h v): x_r + V_r (1 - gamma h) / gamma,
      Box2D  (v /= 1 + gamma h, then x += h v): x_r + V_r / gamma."""
    scene = falling_release_scene()
    gamma = scene.point_damping / MASS
    x_r = float(scene.positions[:, 0].mean())
    v_r = float(scene.velocities[:, 0].mean())
    sim = Sim(scene, engine, substeps=FALL_SUBSTEPS if engine == LIBMSS else None)
    t, pos = sim.record(FALL_SECONDS)
    com = pos[-1].mean(axis=0)
    xmin, ymin, xmax, ymax = WALLS
    h = sim.h
    predicted = x_r + v_r * ((1.0 - gamma * h) if engine == LIBMSS else 1.0) / gamma
    final = pos[-1]
    return {
        "com": com,
        "predicted_x": predicted,
        "continuous_x": x_r + v_r / gamma,
        "release_vx": v_r,
        "gamma": gamma,
        "floor_y": ymin + RADIUS,
        # closest approach of a circle to a side wall over the whole run
        "min_side_gap": min(float(pos[:, :, 0].min()) - xmin, xmax - float(pos[:, :, 0].max())) - RADIUS,
        "max_speed": float(np.max(np.hypot(*sim.velocities.T))),
        # how far any particle moved over the last FALL_STILL s (0: the positions no longer change)
        "final_motion": float(np.max(np.abs(pos[-1] - pos[-1 - int(round(FALL_STILL / sim.dt))]))),
        # libmss's resting contact: each sub-step gravity takes a particle at
        # rest into the floor at g h, which the wall rule treats as a rest (an
        # impact no faster than g h): its normal speed becomes 0, its position
        # r + eps. What is left is the horizontal motion's exp(-gamma t) residue.
        "rest_speed": 0.0,
        "final": final,
        # how far the worst circle reaches past a wall (negative: inside)
        "max_overlap": float(max(np.max(xmin - (final[:, 0] - RADIUS)), np.max(final[:, 0] + RADIUS - xmax),
                                 np.max(ymin - (final[:, 1] - RADIUS)), np.max(final[:, 1] + RADIUS - ymax))),
        "h": h,
    }


# ---- 7. the stiff case --------------------------------------------------------

STIFF_K = 10.0
STIFF_SECONDS = 10.0


def stiff_stretch_cap() -> float:
    """Energy conservation caps any spring's stretch: 1/2 k dL^2 cannot exceed
    the energy available above the floor, E0 - sum m g (ymin + r). Returns the
    largest L / l that allows."""
    sc = default_scene(K=STIFF_K)
    free = ~sc.nailed
    e0 = sc.energy(sc.positions, sc.velocities)["total"]
    e_floor = float(np.sum(sc.masses[free] * G * (WALLS[1] + RADIUS)))
    k = STIFF_K / CHAIN_SPACING
    return 1.0 + math.sqrt(2.0 * (e0 - e_floor) / k) / CHAIN_SPACING


@functools.lru_cache(maxsize=None)
def stiff(engine: str, integrator: str = "semi_implicit", substeps: int = 1) -> Dict:
    """The default scene at K = 10 (k = 66.7 N/m), no damping, 10 s at 60 Hz.
    Measures the largest L / l reached and whether libmss raised UnstableError."""
    scene = default_scene(K=STIFF_K)
    sim = Sim(scene, engine, substeps=substeps, integrator=integrator)
    out = {"omega_max": scene.omega_max(), "h": sim.h, "omega_max_h": scene.omega_max() * sim.h}
    errors = ()  # Box2D reports nothing; it is judged by the stretch alone
    if engine == LIBMSS:
        import libmss

        errors = (libmss.UnstableError,)  # raised when the state went non-finite (state restored)
        out["max_stable_dt"] = float(sim.world.max_stable_dt())
    unstable_error = False
    max_ratio = 0.0
    frames = int(round(STIFF_SECONDS / FRAME_DT))
    for _ in range(frames):
        try:
            sim.step()
        except errors:
            unstable_error = True
            break
        p = sim.positions
        d = p[scene.springs[:, 1]] - p[scene.springs[:, 0]]
        max_ratio = max(max_ratio, float(np.max(np.hypot(d[:, 0], d[:, 1]) / scene.rest_lengths)))
    out.update({"unstable_error": unstable_error, "max_length_ratio": max_ratio,
                "cap": stiff_stretch_cap(), "seconds": sim.time})
    return out


def substeps_needed(scene: Scene, dt: float = FRAME_DT) -> int:
    """The fewest sub-steps that keep omega_max h < 2 (semi-implicit Euler's
    undamped limit, docs/physics.md)."""
    return int(math.floor(scene.omega_max() * dt / 2.0)) + 1

# SPDX-License-Identifier: MIT
"""Rollouts: many worlds at once, for bench/run.py (section 8 of docs/benchmarks.md).

Two batches, each stepped by every peer, trajectories per second:

(a) "random": ``libmss.random_systems(10^4, particles=5)`` (random spring systems in
    a box, bindings/libmss/_systems.py), each world with ``substeps = 1`` stepped
    5000 frames of 1 ms, every 100th state kept;
(b) "default": 256 variations of ``libmss.default_scene()`` (a 16 x 16 grid of
    stiffness K and point damping c_p, ``params``), 600 frames of 1/60 s, every
    state kept.

Peers (each returns the kept positions and velocities, (B, T', n, 2)):

- ``libmss.rollout(..., threads=1)`` and ``threads=0`` (one thread per core);
- numpy: the vectorised step loop a user would write, one world at a time
  (``np.add.at`` scatter of the spring forces, the wall rule with ``np.where``);
- Python loop: a copy of each world (``copy.deepcopy``, its params set), a Python
  loop of ``World.step(dt)``, the kept states copied out;
- numba: the step loop of one world under ``@njit`` (fastmath off), serial over the
  worlds or ``parallel=True`` with ``prange`` over the worlds;
- warp: NVIDIA Warp's CPU device, one launch over all worlds per frame (a thread
  per world: bench/warp_rollouts.py), replayed from ``wp.Launch`` objects.

numpy, numba and warp compute semi-implicit Euler as libmss does (docs/physics.md
1.3, 2.0 and 3, libmss/src/walls.c): f = m g - c_p v, the springs' Hooke and
damping forces (k = K / l for derived springs, read from the worlds), v += (h / m) f,
x += h v, then the clamp wall rule (push out to r + eps, the normal speed reversed
times the restitution unless no faster than g h, Coulomb friction). numba and warp
add the springs' forces in libmss's plan order (sorted by d = b - a, then a, for
worlds below 256 particles: one chunk, libmss/src/plan.c), numpy in its own order.
The physics check compares every kept position with the rollout's. Then Dask: the default
scene's variations on a LocalCluster of one worker process and of two (bench/rollout_dask.py).

Slow peers are timed on a subset of the trajectories (``TIMED``) and reported per
trajectory: the worlds are independent, so a rate is a rate.
"""

from __future__ import annotations

import copy
import gc
import os
import time
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

import libmss
import goals_table
import rollout_dask
from peers import Unavailable, _need

# ---- the two batches --------------------------------------------------------------

RANDOM = {"count": 10_000, "particles": 5, "seed": 0, "dt": 0.001, "frames": 5000, "every": 100}
DEFAULT = {"count": 256, "dt": 1.0 / 60.0, "frames": 600, "every": 1,
           "stiffness": (0.5, 2.0), "point_damping": (0.0, 0.02)}  # K (N) geometric, c_p (N s/m) linear
QUICK = {"random": {"count": 200, "frames": 500}, "default": {"count": 64, "frames": 120}}

PEERS = ("rollout_1", "rollout_0", "rollout_whole", "c_loop", "numpy", "python", "numba", "numba_par", "warp")
LABEL = {"rollout_1": "libmss.rollout, threads=1", "rollout_0": "libmss.rollout, threads=0 (all cores)",
         "rollout_whole": "libmss.rollout, threads=0, the whole batch",
         "c_loop": "C++ loop of mss_world_step (reference: no goal)",
         "numpy": "numpy, one world at a time", "python": "Python loop of World.step", "numba": "numba (serial)",
         "numba_par": "numba (parallel, prange over worlds)", "warp": "warp (CPU, one launch per frame)"}
# trajectories timed per run (the first ones of the batch), full and --quick
TIMED = {
    "random": {"rollout_1": 1000, "rollout_0": 1000, "rollout_whole": RANDOM["count"], "c_loop": 200, "numpy": 8, "python": 100, "numba": 1000, "numba_par": 1000,
               "warp": 1000},
    "default": {"rollout_1": 256, "rollout_0": 256, "rollout_whole": DEFAULT["count"], "c_loop": 256, "numpy": 16, "python": 64, "numba": 256, "numba_par": 256,
                "warp": 256},
}
QUICK_TIMED = {"rollout_1": 50, "rollout_0": 50, "rollout_whole": 10 ** 6, "c_loop": 10, "numpy": 2, "python": 10, "numba": 50, "numba_par": 50, "warp": 50}
ROUNDS, QUICK_ROUNDS = 5, 2
THREAD_ROUNDS, QUICK_THREAD_ROUNDS = 7, 2  # the threads ratio: rollout on 1 and 2 threads, interleaved

# Goals (targets, not measurements): the rollout against each peer, trajectories per second.
# "one": libmss.rollout on one thread, "all": on every core; the peer as it runs (numpy, the Python
# loop and warp's CPU device on one core, numba parallel on every core).
GOALS = [("numpy", "one", 1000.0, None), ("python", "one", 20.0, "random"), ("numba_par", "all", 2.0, None),
         ("warp", "one", 3.0, None)]
GOAL_THREADS = 1.8  # rollout on 2 threads over 1, batch (a)

# numba and warp add the springs in libmss's order: the same bits in practice (the table says where);
# numpy adds them in another order: rounding, which a moving system may grow over the run. Relative to
# the largest displacement of any particle from its start.
TOLERANCE = 1e-6


def _load() -> float:
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")


class Batch:
    """One batch: the rollout's arguments (``source``, ``params``) and, for the peers,
    every trajectory's world with its params set (``worlds``) and its arrays padded to
    the largest particle and spring count; springs in libmss's plan order."""

    def __init__(self, name: str, dt: float, frames: int, every: int, source, params: Optional[dict],
                 worlds: List[libmss.World], what: str):
        self.name, self.dt, self.frames, self.every, self.what = name, dt, frames, every, what
        self.source, self.params, self.worlds = source, params, worlds
        self.count = len(worlds)
        for w in worlds:
            if (w.integrator, w.wall_contact, w.auto_substeps) != ("semi_implicit", "clamp", False):
                raise ValueError("the peers implement semi-implicit Euler, clamp walls, fixed sub-steps only")
        B = self.count
        n = max(w.particle_count for w in worlds)
        m = max(max(w.spring_count for w in worlds), 1)
        self.n, self.kept = n, frames // every + 1
        self.pcount = np.array([w.particle_count for w in worlds], dtype=np.int32)
        self.scount = np.array([w.spring_count for w in worlds], dtype=np.int32)
        self.x = np.zeros((B, n, 2))
        self.v = np.zeros((B, n, 2))
        self.mass = np.ones((B, n))
        self.inv_m = np.zeros((B, n))
        self.gap = np.zeros((B, n))
        self.free = np.zeros((B, n), dtype=np.int32)
        self.ends = np.zeros((B, m, 2), dtype=np.int32)
        self.k = np.zeros((B, m))
        self.rest = np.zeros((B, m))
        self.grav = np.zeros((B, 2))
        self.world = np.zeros((B, 5))  # c_p, c_s, e, mu, has_walls
        self.walls = np.zeros((B, 4))
        self.substeps = np.array([w.substeps for w in worlds], dtype=np.int32)
        for b, w in enumerate(worlds):
            c, s = w.particle_count, w.spring_count
            nailed = np.asarray(w.nailed, dtype=bool)
            self.x[b, :c] = w.positions
            self.v[b, :c] = w.velocities
            self.mass[b, :c] = w.masses
            self.inv_m[b, :c] = np.where(nailed, 0.0, 1.0 / np.asarray(w.masses))
            self.gap[b, :c] = np.asarray(w.radii) + w.contact_epsilon
            self.free[b, :c] = ~nailed
            ends = np.sort(np.asarray(w.springs, dtype=np.int64), axis=1)  # a < b: the force is negated exactly
            if c >= 256:
                raise ValueError("the peers take libmss's order for worlds of one chunk (below 256 particles)")
            order = np.lexsort((ends[:, 0], ends[:, 1] - ends[:, 0]))  # by d = b - a, then a
            self.ends[b, :s] = ends[order]
            self.k[b, :s] = np.asarray(w.stiffnesses)[order]
            self.rest[b, :s] = np.asarray(w.rest_lengths)[order]
            self.grav[b] = w.gravity
            self.world[b] = (w.point_damping, w.spring_damping, w.restitution, w.friction, float(w.has_walls))
            self.walls[b] = w.walls

    def part(self, count: int) -> Tuple[object, Optional[dict]]:
        """The rollout's arguments for the first `count` trajectories."""
        params = None if self.params is None else {k: v[:count] for k, v in self.params.items()}
        source = self.source if params is not None else self.source[:count]
        return source, params


def random_batch(count: int, frames: int) -> Batch:
    c = RANDOM
    worlds = libmss.random_systems(count, particles=c["particles"], seed=c["seed"])
    for w in worlds:
        w.substeps = 1
        w.set_energy_guard(False)  # as bench/run.py TIMED_FLAGS: the peers check nothing
    what = (f"`libmss.random_systems({count}, particles={c['particles']}, seed={c['seed']})` (random spring systems "
            f"in a box, bindings/libmss/_systems.py), `substeps = 1`, {frames} frames of "
            f"{c['dt'] * 1e3:g} ms, every {c['every']}th state kept, a list of worlds")
    return Batch("random", c["dt"], frames, c["every"], worlds, None, worlds, what)


def default_batch(count: int, frames: int) -> Batch:
    c = DEFAULT
    side = int(round(count ** 0.5))
    assert side * side == count, "the default-scene batch is a square grid of (K, c_p)"
    k_lo, k_hi = c["stiffness"]
    c_lo, c_hi = c["point_damping"]
    K, C = np.meshgrid(np.geomspace(k_lo, k_hi, side), np.linspace(c_lo, c_hi, side), indexing="ij")
    params = {"stiffness": K.ravel(), "point_damping": C.ravel()}
    src = libmss.default_scene()
    src.set_energy_guard(False)
    worlds = []
    for b in range(count):
        w = copy.deepcopy(src)
        w.stiffness = float(params["stiffness"][b])
        w.point_damping = float(params["point_damping"][b])
        worlds.append(w)
    what = (f"{count} variations of `libmss.default_scene()`: params stiffness K in {side} values from {k_lo:g} to "
            f"{k_hi:g} N (geometric) times point damping c_p in {side} from {c_lo:g} to {c_hi:g} N s/m, {frames} "
            f"frames of 1/{1 / c['dt']:.0f} s ({src.substeps} sub-step), every state kept, one world and params")
    return Batch("default", c["dt"], frames, c["every"], src, params, worlds, what)


# ---- the peers ----------------------------------------------------------------------

def _timed(fn: Callable[[], object]) -> Tuple[float, object]:
    gc_was = gc.isenabled()
    gc.disable()
    try:
        start = time.perf_counter()
        out = fn()
        return time.perf_counter() - start, out
    finally:
        if gc_was:
            gc.enable()


def run_rollout(batch: Batch, count: int, threads: int):
    """libmss.rollout on the first `count` trajectories: positions, velocities and the
    trajectories whose status is not 0 (with their messages)."""
    source, params = batch.part(count)
    r = libmss.rollout(source, batch.frames, dt=batch.dt, every=batch.every, threads=threads, params=params)
    bad = np.flatnonzero(np.asarray(r.status) != 0)
    return r.positions, r.velocities, [(int(b), r.messages[b]) for b in bad[:3]] + ([] if bad.size <= 3 else
                                                                                  [(-1, f"{bad.size} in all")])


def _copy(batch: Batch, b: int) -> libmss.World:
    """Trajectory b's world: a copy of its source with its params set."""
    if batch.params is None:
        return copy.deepcopy(batch.source[b])
    w = copy.deepcopy(batch.source)
    for name, values in batch.params.items():
        setattr(w, name, float(values[b]))
    return w


def run_python(batch: Batch, count: int, c_loop: bool = False):
    """A copy of each world, its params set, World.step(dt) in a Python loop, the kept states
    copied. c_loop: the C++ loop of mss_world_step (libmss._libmss._step_loop, the world's
    sub-steps) for the frames between two kept states instead, one call per kept state."""
    from libmss import _libmss

    X = np.full((count, batch.kept, batch.n, 2), np.nan)
    V = np.full_like(X, np.nan)
    every, dt = batch.every, batch.dt
    for b in range(count):
        w = _copy(batch, b)
        c = w.particle_count
        X[b, 0, :c] = w.positions
        V[b, 0, :c] = w.velocities
        if c_loop:
            for t in range(1, batch.kept):
                _libmss._step_loop(w, dt, w.substeps, every)
                X[b, t, :c] = w.positions
                V[b, t, :c] = w.velocities
            continue
        step = w.step
        for f in range(1, batch.frames + 1):
            step(dt)
            if f % every == 0:
                X[b, f // every, :c] = w.positions
                V[b, f // every, :c] = w.velocities
    return X, V


def numpy_world(batch: Batch, b: int):
    """One world's run in numpy, vectorised over its particles and springs, as a user would write it."""
    c, s = int(batch.pcount[b]), int(batch.scount[b])
    x, v = batch.x[b, :c].copy(), batch.v[b, :c].copy()
    mg = batch.mass[b, :c, None] * batch.grav[b]
    im = batch.inv_m[b, :c, None]
    a, e_ = batch.ends[b, :s, 0], batch.ends[b, :s, 1]
    k, rest = batch.k[b, :s], batch.rest[b, :s]
    cp, cs, e, mu, walls = batch.world[b]
    free = batch.free[b, :c, None] != 0
    gap = batch.gap[b, :c, None]
    lo, hi = batch.walls[b, :2] + gap, batch.walls[b, 2:] - gap
    nsub = int(batch.substeps[b])
    h = batch.dt / nsub
    g = batch.grav[b]
    room = 1.0 + 1e-9
    rest_lo, rest_hi = room * h * np.maximum(-g, 0.0), room * h * np.maximum(g, 0.0)
    X = np.full((batch.kept, batch.n, 2), np.nan)
    V = np.full_like(X, np.nan)
    X[0, :c], V[0, :c] = x, v
    for fr in range(1, batch.frames + 1):
        for _ in range(nsub):
            f = mg - cp * v if cp > 0.0 else mg.copy()
            d = x[e_] - x[a]
            length = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])
            inv = np.divide(1.0, length, out=np.zeros_like(length), where=length > 0.0)
            sc = k * (length - rest) * inv
            if cs > 0.0:
                dv = v[e_] - v[a]
                sc += cs * (dv[:, 0] * d[:, 0] + dv[:, 1] * d[:, 1]) * inv * inv
            fs = sc[:, None] * d
            np.add.at(f, a, fs)
            np.subtract.at(f, e_, fs)
            v += (h * im) * f
            x += h * v
            if walls:
                before = v.copy()
                out = free & (x < lo)
                v = np.where(out & (v < 0.0), np.where(-v <= rest_lo, 0.0, e * -v), v)
                x = np.where(out, lo, x)
                out = free & (x > hi)
                v = np.where(out & (v > 0.0), np.where(v <= rest_hi, 0.0, -e * v), v)
                x = np.where(out, hi, x)
                if mu > 0.0:
                    take = mu * np.abs(v - before)[:, ::-1]  # the floor brakes x, the side walls y
                    v = np.where(take > 0.0, np.where(np.abs(v) <= take, 0.0, v - np.sign(v) * take), v)
        if fr % batch.every == 0:
            X[fr // batch.every, :c], V[fr // batch.every, :c] = x, v
    return X, V


def run_numpy(batch: Batch, count: int):
    out = [numpy_world(batch, b) for b in range(count)]
    return np.stack([o[0] for o in out]), np.stack([o[1] for o in out])


_NUMBA = None


def _numba_funcs():
    """The one-world loop and its serial and parallel drivers, compiled once per process."""
    global _NUMBA
    if _NUMBA is not None:
        return _NUMBA
    numba = _need("numba", "numba")
    from numba import njit, prange

    @njit(cache=False, fastmath=False)
    def wall_axis(q, u, lo, hi, e, rest_lo, rest_hi):
        before = u
        if q < lo:
            if u < 0.0:
                u = 0.0 if -u <= rest_lo else e * -u
            q = lo
        if q > hi:
            if u > 0.0:
                u = 0.0 if u <= rest_hi else -e * u
            q = hi
        return q, u, abs(u - before)

    @njit(cache=False, fastmath=False)
    def friction(t, mu, dvn):
        take = mu * dvn
        if take <= 0.0:
            return t
        return 0.0 if abs(t) <= take else (t - take if t > 0.0 else t + take)

    @njit(cache=False, fastmath=False)
    def one(b, x, v, f, pcount, scount, ends, k, rest, mass, inv_m, gap, free, grav, world, walls, substeps, dt,
            frames, every, out_x, out_v):
        n, m = pcount[b], scount[b]
        gx, gy = grav[b, 0], grav[b, 1]
        cp, cs, e, mu, has_walls = world[b, 0], world[b, 1], world[b, 2], world[b, 3], world[b, 4]
        nsub = substeps[b]
        h = dt / nsub
        room = 1.0 + 1e-9
        rxl, rxh = room * h * max(-gx, 0.0), room * h * max(gx, 0.0)
        ryl, ryh = room * h * max(-gy, 0.0), room * h * max(gy, 0.0)
        for i in range(n):
            for d in range(2):
                out_x[b, 0, i, d] = x[b, i, d]
                out_v[b, 0, i, d] = v[b, i, d]
        for fr in range(1, frames + 1):
            for _ in range(nsub):
                for i in range(n):
                    if cp > 0.0:
                        f[b, i, 0] = mass[b, i] * gx - cp * v[b, i, 0]
                        f[b, i, 1] = mass[b, i] * gy - cp * v[b, i, 1]
                    else:
                        f[b, i, 0] = mass[b, i] * gx
                        f[b, i, 1] = mass[b, i] * gy
                for j in range(m):
                    a, c = ends[b, j, 0], ends[b, j, 1]
                    dx = x[b, c, 0] - x[b, a, 0]
                    dy = x[b, c, 1] - x[b, a, 1]
                    length = np.sqrt(dx * dx + dy * dy)
                    inv = 1.0 / length if length > 0.0 else 0.0
                    s = k[b, j] * (length - rest[b, j]) * inv
                    if cs > 0.0:
                        s += cs * ((v[b, c, 0] - v[b, a, 0]) * dx + (v[b, c, 1] - v[b, a, 1]) * dy) * inv * inv
                    f[b, a, 0] += s * dx
                    f[b, a, 1] += s * dy
                    f[b, c, 0] -= s * dx
                    f[b, c, 1] -= s * dy
                for i in range(n):
                    hm = h * inv_m[b, i]
                    v[b, i, 0] += hm * f[b, i, 0]
                    v[b, i, 1] += hm * f[b, i, 1]
                    x[b, i, 0] += h * v[b, i, 0]
                    x[b, i, 1] += h * v[b, i, 1]
                if has_walls > 0.0:
                    for i in range(n):
                        if free[b, i] == 0:
                            continue
                        g = gap[b, i]
                        qx, ux, dvx = wall_axis(x[b, i, 0], v[b, i, 0], walls[b, 0] + g, walls[b, 2] - g, e, rxl, rxh)
                        qy, uy, dvy = wall_axis(x[b, i, 1], v[b, i, 1], walls[b, 1] + g, walls[b, 3] - g, e, ryl, ryh)
                        if mu > 0.0:
                            ux = friction(ux, mu, dvy)
                            uy = friction(uy, mu, dvx)
                        x[b, i, 0], x[b, i, 1], v[b, i, 0], v[b, i, 1] = qx, qy, ux, uy
            if fr % every == 0:
                t = fr // every
                for i in range(n):
                    for d in range(2):
                        out_x[b, t, i, d] = x[b, i, d]
                        out_v[b, t, i, d] = v[b, i, d]

    @njit(cache=False, fastmath=False)
    def serial(B, x, v, f, pcount, scount, ends, k, rest, mass, inv_m, gap, free, grav, world, walls, substeps, dt,
               frames, every, out_x, out_v):
        for b in range(B):
            one(b, x, v, f, pcount, scount, ends, k, rest, mass, inv_m, gap, free, grav, world, walls, substeps, dt,
                frames, every, out_x, out_v)

    @njit(cache=False, fastmath=False, parallel=True)
    def parallel(B, x, v, f, pcount, scount, ends, k, rest, mass, inv_m, gap, free, grav, world, walls, substeps, dt,
                 frames, every, out_x, out_v):
        for b in prange(B):
            one(b, x, v, f, pcount, scount, ends, k, rest, mass, inv_m, gap, free, grav, world, walls, substeps, dt,
                frames, every, out_x, out_v)

    _NUMBA = (numba, serial, parallel)
    return _NUMBA


class NumbaPeer:
    def __init__(self, batch: Batch, parallel: bool):
        self.numba, serial, par = _numba_funcs()
        self.fn = par if parallel else serial
        self.threads = self.numba.get_num_threads() if parallel else 1
        self.batch = batch
        try:
            self.run(min(2, batch.count), frames=2)  # compiles (once per process)
        except Exception as e:  # noqa: BLE001 (a numba that cannot compile here)
            raise Unavailable(f"numba {self.numba.__version__}: compiling failed ({type(e).__name__}: {e})"
                              .splitlines()[0]) from e

    def run(self, count: int, frames: Optional[int] = None):
        bt = self.batch
        frames = bt.frames if frames is None else frames
        kept = frames // bt.every + 1
        x, v = bt.x[:count].copy(), bt.v[:count].copy()
        X = np.full((count, kept, bt.n, 2), np.nan)
        V = np.full_like(X, np.nan)
        self.fn(count, x, v, np.zeros_like(x), bt.pcount, bt.scount, bt.ends, bt.k, bt.rest, bt.mass, bt.inv_m,
                bt.gap, bt.free, bt.grav, bt.world, bt.walls, bt.substeps, bt.dt, frames, bt.every, X, V)
        return X, V


def _quiet_warp():
    """warp-lang without its greeting and CUDA-driver warning (log_level in Warp 1.19, quiet before)."""
    wp = _need("warp", "warp-lang")
    if hasattr(wp, "LOG_ERROR"):
        wp.config.log_level = wp.LOG_ERROR
    wp.config.quiet = True
    return wp


class WarpPeer:
    """Warp's CPU device: the batch's arrays on it once, one ``frame`` launch over all
    worlds per frame (bench/warp_rollouts.py), recorded once (``record_cmd=True``) and
    replayed with ``Launch.launch()``; a run loads the start state, replays the frames
    and copies the recording out."""

    def __init__(self, batch: Batch, count: int):
        self.wp = wp = _quiet_warp()
        self.batch, self.count = batch, count
        try:
            wp.init()
            from warp_rollouts import frame

            dev = self.device = "cpu"
            bt, B = batch, count

            def arr(a, dtype):
                return wp.array(np.ascontiguousarray(a[:B]), dtype=dtype, device=dev)

            f64, i32 = wp.float64, wp.int32
            self.x = arr(bt.x.reshape(bt.count, -1), f64)
            self.v = arr(bt.v.reshape(bt.count, -1), f64)
            self.done = wp.zeros(B, dtype=i32, device=dev)
            self.out_x = wp.zeros((B, bt.kept, 2 * bt.n), dtype=f64, device=dev)
            self.out_v = wp.zeros((B, bt.kept, 2 * bt.n), dtype=f64, device=dev)
            inputs = [self.x, self.v, wp.zeros((B, 2 * bt.n), dtype=f64, device=dev), arr(bt.pcount, i32),
                      arr(bt.scount, i32), arr(bt.ends, i32), arr(bt.k, f64), arr(bt.rest, f64), arr(bt.mass, f64),
                      arr(bt.inv_m, f64), arr(bt.gap, f64), arr(bt.free, i32), arr(bt.grav, f64), arr(bt.world, f64),
                      arr(bt.walls, f64), arr(bt.substeps, i32), wp.float64(bt.dt), wp.int32(bt.every), self.done,
                      self.out_x, self.out_v]
            self._keep = inputs  # the launch holds raw pointers to these
            self.launch = wp.launch(frame, dim=B, inputs=inputs, device=dev, record_cmd=True)
            self.run()  # compiles the kernel (once per machine: Warp's kernel cache), loads it
        except Unavailable:
            raise
        except Exception as e:  # noqa: BLE001 (any failure of the package here is the peer's absence)
            raise Unavailable(f"warp-lang {getattr(wp, '__version__', '?')}: the CPU launch failed "
                              f"({type(e).__name__}: {e})".splitlines()[0]) from e

    def run(self):
        wp, bt, B = self.wp, self.batch, self.count
        self.x.assign(bt.x[:B].reshape(B, -1))
        self.v.assign(bt.v[:B].reshape(B, -1))
        self.done.zero_()
        for out, start in ((self.out_x, bt.x), (self.out_v, bt.v)):
            init = np.full((B, bt.kept, 2 * bt.n), np.nan)
            init[:, 0] = start[:B].reshape(B, -1)  # the start state; the frames' slots filled by the launches
            out.assign(init)
        launch = self.launch.launch
        for _ in range(bt.frames):
            launch()
        wp.synchronize_device(self.device)
        shape = (B, bt.kept, bt.n, 2)
        return self.out_x.numpy().reshape(shape), self.out_v.numpy().reshape(shape)


# ---- measuring -----------------------------------------------------------------------

def _pad_nan(batch: Batch, X: np.ndarray, count: int) -> np.ndarray:
    """The padding rows NaN (the peers that step padded arrays leave the start there)."""
    X = X.copy()
    for b in range(count):
        X[b, :, batch.pcount[b]:] = np.nan
    return X


def compare(batch: Batch, ref: np.ndarray, got: np.ndarray) -> dict:
    """Every kept position of `got` against `ref` on the trajectories both have (the first
    ones): the largest difference, relative to the largest displacement of any particle from
    its start."""
    count = min(got.shape[0], ref.shape[0])
    got = got[:count]
    ref, got = _pad_nan(batch, ref[:count], count), _pad_nan(batch, got, count)
    disp = float(np.nanmax(np.abs(ref - ref[:, :1])))
    diff = float(np.nanmax(np.abs(got - ref)))
    same_nan = bool(np.array_equal(np.isnan(got), np.isnan(ref)))
    return {"trajectories": count, "max_diff": diff, "displacement": disp, "rel": diff / disp,
            "ok": same_nan and diff / disp < TOLERANCE, "bits": same_nan and diff == 0.0}


def build_peers(batch: Batch, timed: Dict[str, int], progress: Callable[[str], None]):
    """The runners of every peer on this batch, and the reason for each that cannot run."""
    runners: Dict[str, Callable[[], Tuple[np.ndarray, np.ndarray]]] = {}
    missing: Dict[str, str] = {}
    build: Dict[str, float] = {}
    if hasattr(libmss, "rollout"):
        runners["rollout_1"] = lambda: run_rollout(batch, timed["rollout_1"], 1)
        runners["rollout_0"] = lambda: run_rollout(batch, timed["rollout_0"], 0)
        if timed["rollout_whole"] > timed["rollout_0"]:  # the whole batch in one call, where the rows above time part
            runners["rollout_whole"] = lambda: run_rollout(batch, timed["rollout_whole"], 0)
    else:
        missing["rollout_1"] = missing["rollout_0"] = "not available in this build (no libmss.rollout)"
        if timed["rollout_whole"] > timed["rollout_0"]:
            missing["rollout_whole"] = missing["rollout_0"]
    runners["numpy"] = lambda: run_numpy(batch, timed["numpy"])
    runners["python"] = lambda: run_python(batch, timed["python"])
    runners["c_loop"] = lambda: run_python(batch, timed["c_loop"], c_loop=True)
    for name, make in (("numba", lambda: NumbaPeer(batch, False)), ("numba_par", lambda: NumbaPeer(batch, True)),
                       ("warp", lambda: WarpPeer(batch, timed["warp"]))):
        t0 = time.perf_counter()
        try:
            peer = make()
        except Unavailable as e:
            missing[name] = f"not available: {e}"
            progress(f"rollouts {batch.name}: {LABEL[name]}: {missing[name]}")
            continue
        build[name] = time.perf_counter() - t0
        runners[name] = (lambda p=peer: p.run()) if name == "warp" else (lambda p=peer, c=timed[name]: p.run(c))
    return runners, missing, build


def measure_batch(batch: Batch, timed: Dict[str, int], rounds: int, progress: Callable[[str], None]) -> dict:
    progress(f"rollouts {batch.name}: building the peers ({batch.count} trajectories)")
    runners, missing, build = build_peers(batch, timed, progress)
    for name in ("numba_par",):
        if name in runners:
            build["numba_par_threads"] = _numba_funcs()[0].get_num_threads()
    samples: Dict[str, List[float]] = {p: [] for p in runners}  # seconds per trajectory
    outputs: Dict[str, np.ndarray] = {}
    failed: Dict[str, list] = {}  # the rollout's trajectories of status != 0
    order = list(runners)
    load_start = _load()
    for r in range(rounds):
        progress(f"rollouts {batch.name}: round {r + 1}/{rounds}")
        for name in order[r % len(order):] + order[:r % len(order)]:  # rotate the order each round
            seconds, out = _timed(runners[name])
            samples[name].append(seconds / timed[name])
            outputs[name] = out[0]
            if len(out) > 2 and out[2]:
                failed[name] = out[2]
    check = {}
    ref_name = "rollout_1" if "rollout_1" in outputs else "python"
    ref = outputs[ref_name]
    for name, X in outputs.items():
        if name != ref_name:
            check[name] = compare(batch, ref, X)
    return {"what": batch.what, "count": batch.count, "frames": batch.frames, "dt": batch.dt, "every": batch.every,
            "kept": batch.kept, "particles": int(batch.pcount.max()), "springs": int(batch.scount.max()),
            "timed": {p: timed[p] for p in runners}, "samples": samples, "missing": missing, "build_s": build,
            "check": check, "failed": failed, "reference": ref_name, "rounds": rounds, "load_start": load_start, "load_end": _load()}


def measure_threads(batch: Batch, count: int, rounds: int, progress: Callable[[str], None]) -> dict:
    """libmss.rollout on 1 and on 2 threads, interleaved, the same trajectories; the kept states
    compared bit for bit across the two."""
    if not hasattr(libmss, "rollout"):
        return {"missing": "not available in this build (no libmss.rollout)"}
    samples: Dict[int, List[float]] = {1: [], 2: []}
    out = {}
    load_start = _load()
    for r in range(rounds):
        progress(f"rollouts threads: round {r + 1}/{rounds}")
        for T in ((1, 2) if r % 2 == 0 else (2, 1)):
            seconds, (X, V, _) = _timed(lambda: run_rollout(batch, count, T))
            samples[T].append(seconds / count)
            out[T] = (X, V)
    same = all(np.array_equal(out[1][i], out[2][i], equal_nan=True) for i in (0, 1))
    return {"count": count, "rounds": rounds, "samples": samples, "bits_equal": same, "load_start": load_start,
            "load_end": _load(), "cores": os.cpu_count()}


def measure(quick: bool, progress: Callable[[str], None], rounds: Optional[int] = None) -> dict:
    """Both batches, every peer, `rounds` interleaved rounds each; then the threads ratio."""
    t0 = time.perf_counter()
    rounds = rounds or (QUICK_ROUNDS if quick else ROUNDS)
    ra, rb = dict(RANDOM), dict(DEFAULT)
    if quick:
        ra.update(QUICK["random"])
        rb.update(QUICK["default"])
    progress(f"rollouts: generating {ra['count']} random systems and {rb['count']} default-scene variations")
    batches = [random_batch(ra["count"], ra["frames"]), default_batch(rb["count"], rb["frames"])]
    res: dict = {"quick": quick, "batches": {}}
    for batch in batches:
        timed = {p: min(QUICK_TIMED[p] if quick else TIMED[batch.name][p], batch.count) for p in PEERS}
        res["batches"][batch.name] = measure_batch(batch, timed, rounds, progress)
    a = batches[0]
    res["threads"] = measure_threads(a, min(QUICK_TIMED["rollout_1"] if quick else TIMED["random"]["rollout_1"],
                                            a.count), QUICK_THREAD_ROUNDS if quick else THREAD_ROUNDS, progress)
    progress("rollouts: Dask, one worker process against two")
    res["dask"] = rollout_dask.measure(quick, rounds)
    res["elapsed_s"] = time.perf_counter() - t0
    res["goals"] = goals(res)
    return res


# ---- the report -------------------------------------------------------------------------

def _ratio(d: dict, fast: str, slow: str) -> Optional[float]:
    s = d["samples"]
    if not s.get(fast) or not s.get(slow):
        return None
    return min(s[slow]) / min(s[fast])


def goals(res: dict) -> List[dict]:
    g = []
    for name, d in res["batches"].items():
        for peer, side, target, only in GOALS:
            if only is not None and only != name:
                continue
            fast = "rollout_1" if side == "one" else "rollout_0"
            who = "one thread" if side == "one" else "all cores"
            goal = f"rollouts ({name}): libmss.rollout ({who}) faster than {LABEL[peer]}"
            ratio = _ratio(d, fast, peer)
            if ratio is None:
                why = d["missing"].get(fast) or d["missing"].get(peer, "not run")
                g.append({"goal": goal, "target": f">= {target:g}x", "measured": "-", "met": None,
                          "note": why.removeprefix("not available: "), "key": f"rollout_{name}_{peer}"})
                continue
            ok = d["check"].get(peer, {}).get("ok", True)
            note = ""
            if ratio < target:
                frames = d["frames"]
                need, have = min(d["samples"][peer]) / target / frames, min(d["samples"][fast]) / frames
                note = (f"missed by {target / ratio:.2f}x: needs {need * 1e9:.0f} ns per world-frame, takes "
                        f"{have * 1e9:.0f}")
            if not ok:
                note = (note + "; " if note else "") + "the peer fails the physics check"
            g.append({"goal": goal, "target": f">= {target:g}x", "measured": f"{ratio:.3g}x", "met": ratio >= target,
                      "note": note, "key": f"rollout_{name}_{peer}"})
    th = res["threads"]
    goal = "rollouts (random): libmss.rollout on 2 threads faster than on 1, the same bits"
    if "missing" in th:
        g.append({"goal": goal, "target": f">= {GOAL_THREADS:g}x", "measured": "-", "met": None,
                  "note": th["missing"].removeprefix("not available: "), "key": "rollout_threads"})
    else:
        up = min(th["samples"][1]) / min(th["samples"][2])
        g.append({"goal": goal, "target": f">= {GOAL_THREADS:g}x",
                  "measured": f"{up:.2f}x" + ("" if th["bits_equal"] else ", bits differ"),
                  "met": up >= GOAL_THREADS and th["bits_equal"],
                  "note": "" if up >= GOAL_THREADS else f"missed by {GOAL_THREADS / up:.2f}x", "key": "rollout_threads"})
    if "dask" in res:
        g.append(rollout_dask.goal(res["dask"]))
    return g


def _spread(v: Sequence[float]) -> float:
    return max(v) / min(v)


HEADING = "## 8. Rollouts: many worlds at once"


def write_section(w: Callable[[str], None], res: dict) -> None:
    """The section of docs/benchmarks.md, line by line through w."""
    w(HEADING)
    w("")
    w("bench/rollouts.py (`bench/run.py --only rollouts` runs this section alone"
      + (", here in **--quick** mode: a smoke test, not a measurement" if res["quick"] else "")
      + f"; it took {res['elapsed_s']:.0f} s). Trajectories per second for two batches, every peer in the same "
      "interleaved rounds (rotating order), libmss with the energy guard off as in section 1. Peers: "
      "**libmss.rollout** on one thread and on all cores (`threads=0`: a world on one thread, the worlds spread over "
      "the threads); **numpy**, the vectorised step loop a user would write, one world at a time (`np.add.at` "
      "scatter, the wall rule with `np.where`); **Python loop**, a copy of each world (its params set) stepped by "
      "`World.step(dt)` in a Python loop, the kept states copied out; **numba**, one world's step loop under "
      "`@njit` (fastmath off), serial over the worlds or `parallel=True` with `prange` over the worlds (on numba's "
      "default thread count); **warp**, Warp's CPU device, one launch over all worlds per frame (a thread per world, "
      "bench/warp_rollouts.py), replayed from its `wp.Launch` object. numpy, numba and warp compute semi-implicit "
      "Euler with libmss's forces and clamp wall rule (restitution, the rest speed g h, Coulomb friction; "
      "docs/physics.md, libmss/src/walls.c), k = K / l read from the worlds; numba and warp add the spring forces in "
      "libmss's plan order. Slow peers are timed on the first trajectories of the batch (the column 'timed'); "
      "each run's time is divided by its trajectory count: the worlds are independent; ns / world-frame divides it "
      "again by the frames (of one sub-step each in both batches). A timed run goes from the "
      "start states to the kept states in numpy arrays: for libmss.rollout the call (its copies of the worlds, the "
      "stepping, the result arrays), for the Python loop the copies, the steps and the copying out (and the same for "
      "the C++ loop, a reference without a goal: one `_libmss._step_loop` call per kept state, which steps the "
      "frames between two kept states in C++ with `mss_world_step`, libmss's own per-frame cost), for numpy and "
      "numba the output arrays and the stepping, for warp loading the start states, the launches and copying the "
      "recording out (Warp runs a CPU launch's threads one after another, on one core). Untimed: making the worlds "
      "and the peers' padded arrays, compiling (numba, warp) and recording warp's launch. Goals: libmss.rollout on "
      "one thread against the peers that run on one core (numpy, the Python loop, warp), on all cores against numba "
      "parallel.")
    w("")
    for name, d in res["batches"].items():
        label = {"random": "(a) random spring systems", "default": "(b) the default scene, varied"}[name]
        w(f"**{label}**: {d['what']}; at most {d['particles']} particles and {d['springs']} springs a world, "
          f"{d['kept']} kept states. {d['rounds']} rounds; load average (1 min) {d['load_start']:.2f} at the start, "
          f"{d['load_end']:.2f} at the end, on {os.cpu_count()} cores.")
        w("")
        w("| batch | peer | timed | ms / trajectory: min | median | spread | trajectories / s | "
          "ns / world-frame | rollout (1 thread) / peer | rollout (all cores) / peer |")
        w("|---|---|---|---|---|---|---|---|---|---|")
        for p in PEERS:
            if p not in d["samples"] and p not in d["missing"]:
                continue  # the whole batch where the rows above time all of it
            label_p = LABEL[p]
            if p == "numba_par" and "numba_par_threads" in d["build_s"]:
                label_p = f"numba (parallel, {d['build_s']['numba_par_threads']} threads, prange over worlds)"
            if p in d["missing"]:
                w(f"| {name} | {label_p} | - | - | - | - | - | - | {d['missing'][p]} | |")
                continue
            s = d["samples"][p]
            r1, r0 = _ratio(d, "rollout_1", p), _ratio(d, "rollout_0", p)
            cells = ["-" if r is None else f"{r:.3g}x" for r in (r1, r0)]
            if not d["check"].get(p, {}).get("ok", True):
                cells = [f"({c}: not the same physics)" for c in cells]
            w(f"| {name} | {label_p} | {d['timed'][p]} | {min(s) * 1e3:.4g} | {float(np.median(s)) * 1e3:.4g} | "
              f"{_spread(s):.2f} | {1.0 / min(s):.4g} | {min(s) / d['frames'] * 1e9:.0f} | {cells[0]} | {cells[1]} |")
        w("")
        ref = LABEL[d["reference"]]
        w(f"Same physics ({name}): every kept position of each peer against {ref} on the same trajectories, the "
          f"largest difference relative to the largest displacement of any particle from its start; passes below "
          f"{TOLERANCE:g}.")
        w("")
        w("| batch | peer | trajectories | max difference | relative | |")
        w("|---|---|---|---|---|---|")
        for p, c in d["check"].items():
            verdict = ("bit for bit" if c["bits"] else "passes") if c["ok"] else "FAILS"
            w(f"| {name} | {LABEL[p]} | {c['trajectories']} | {c['max_diff']:.2e} m | {c['rel']:.1e} | {verdict} |")
        w("")
        for p, bad in d["failed"].items():
            w(f"{LABEL[p]}: trajectories with status != 0 (index, message): "
              + "; ".join(f"{b}: {msg}" for b, msg in bad) + ".")
            w("")
        if d["build_s"]:
            w("Build times (numba's and warp's include compiling, once per process; warp caches its kernels): "
              + ", ".join(f"{LABEL[p]} {t:.1f} s" for p, t in d["build_s"].items() if p in LABEL) + ".")
            w("")
    th = res["threads"]
    if "missing" in th:
        w(f"Threads: {th['missing']}.")
    else:
        a, b = th["samples"][1], th["samples"][2]
        w(f"**Threads**: `libmss.rollout` on the first {th['count']} trajectories of (a), threads=1 and threads=2 "
          f"alternating over {th['rounds']} rounds; load average (1 min) {th['load_start']:.2f} at the start, "
          f"{th['load_end']:.2f} at the end, on {th['cores']} cores. 1 thread: {min(a) * 1e3:.4g} ms per trajectory "
          f"(spread {_spread(a):.2f}), 2 threads: {min(b) * 1e3:.4g} (spread {_spread(b):.2f}): "
          f"{min(a) / min(b):.2f}x (ratio of the minima); the kept states on the two thread counts "
          + ("equal bit for bit." if th["bits_equal"] else "DIFFER."))
    w("")
    if "dask" in res:
        rollout_dask.write(w, res["dask"])
        w("")
    goals_table.write(w, res["goals"], "rollout goal")

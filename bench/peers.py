"""The throughput scene and the engines that run it, for bench/run.py.

The scene is the benchmark grid, ``libmss.benchmark_grid`` (its definition, in
bindings/libmss/_scenes.py, with every parameter named once; bench/grid.c
builds the same world in C, checked bit for bit by tests/bench). ``Grid``
reads its arrays from that world for the peers that rebuild it elsewhere.
docs/benchmarks.md (written by bench/run.py) describes it.

Peers, each with ``run(frames) -> seconds`` (the state carries on from run to
run) and ``probe() -> (x, y)`` (the bottom-left particle, the physics check):

- ``LibmssPython``: libmss through its Python bindings, one ``World.step(dt, 4)``
  call per frame from a Python loop (``run_c_loop`` times the same frames with
  the C++-side ``_libmss._step_loop``, for the per-call overhead).
- ``NumpyGrid``: the same semi-implicit Euler written here in numpy, float64,
  vectorised, with the spring forces scattered by ``np.bincount``.
- ``Box2DGrid``: Box2D v3 through pyb2d3, translated by the rules of
  ``libmss.box2d`` (dynamic fixed-rotation bodies with a circle of the
  particle's radius that touches nothing, static bodies for nails, distance
  joints with enable_spring, hertz and damping ratio from each spring's m_eff,
  sleeping and continuous collision off, restitution threshold 0, the speed cap
  raised); one ``world.step(dt, 4)`` per frame, single threaded (no thread
  pool), float32. Built here from the translator's rule functions but without
  its per-body Python bookkeeping, and in an order that keeps one island, so a
  million bodies build in reasonable time. Observed with pyb2d3 0.11.1 (not
  re-measured by run.py): Box2D stops applying the distance joints to the two
  nails (static bodies; kinematic ones too) once the world holds more than
  65536 bodies (fine at 250 x 250, free fall below the nails at 300 x 300), so
  the physics check fails from 316 x 316 on.
"""

from __future__ import annotations

import gc
import time
from typing import Tuple

import numpy as np

from libmss import box2d
from libmss._scenes import BENCHMARK_GRID_FRAME_DT as DT
from libmss._scenes import BENCHMARK_GRID_SUBSTEPS as SUBSTEPS
from libmss._scenes import benchmark_grid


class Grid:
    """The benchmark grid's arrays (float64, int32), read from
    ``benchmark_grid(n)`` (with spring damping, without walls)."""

    def __init__(self, n: int):
        w = benchmark_grid(n)
        self.n = n
        self.count = w.particle_count
        self.positions = np.array(w.positions, dtype=np.float64)
        self.masses = np.array(w.masses, dtype=np.float64)
        self.radii = np.array(w.radii, dtype=np.float64)
        self.nailed = np.array(w.nailed, dtype=bool)
        self.ends = np.array(w.springs, dtype=np.int32)
        self.springs = w.spring_count
        self.stiffnesses = np.array(w.stiffnesses, dtype=np.float64)
        self.rest_lengths = np.array(w.rest_lengths, dtype=np.float64)
        self.gravity = tuple(w.gravity)
        self.restitution = w.restitution
        self.spring_damping = w.spring_damping
        assert self.springs == 2 * n * (n - 1)
        self.probe_index = (n - 1) * n  # the bottom-left particle, as grid.c --position


def _timed(fn, frames: int) -> float:
    gc_was = gc.isenabled()
    gc.disable()
    try:
        start = time.perf_counter()
        fn(frames)
        return time.perf_counter() - start
    finally:
        if gc_was:
            gc.enable()


class _WorldPeer:
    """A peer whose `world.step(dt, substeps)` advances one frame."""

    world: object

    def _loop(self, frames: int) -> None:
        step = self.world.step
        for _ in range(frames):
            step(DT, SUBSTEPS)

    def run(self, frames: int) -> float:
        return _timed(self._loop, frames)


class LibmssPython(_WorldPeer):
    name = "libmss (Python)"

    def __init__(self, grid: Grid, damping: bool = True, walls: bool = False):
        self.grid = grid
        self.world = benchmark_grid(grid.n, damping=damping, walls=walls)
        self.world.step(DT, SUBSTEPS)  # the untimed first frame, as grid.c

    def run_c_loop(self, frames: int) -> float:
        from libmss import _libmss

        return _timed(lambda f: _libmss._step_loop(self.world, DT, SUBSTEPS, f), frames)

    def probe(self) -> Tuple[float, float]:
        p = self.world.positions[self.grid.probe_index]
        return float(p[0]), float(p[1])

    def positions(self) -> np.ndarray:
        return np.array(self.world.positions, dtype=np.float64)


class NumpyGrid:
    """Semi-implicit Euler in numpy (float64): structure of arrays, one
    ``np.bincount`` per end and axis to scatter the spring forces."""

    name = "numpy"

    def __init__(self, grid: Grid, damping: bool = True):
        self.grid = grid
        self.n = grid.count
        self.x = grid.positions[:, 0].copy()
        self.y = grid.positions[:, 1].copy()
        self.vx = np.zeros(self.n)
        self.vy = np.zeros(self.n)
        self.inv_m = np.where(grid.nailed, 0.0, 1.0 / grid.masses)
        self.gx = grid.masses * grid.gravity[0]
        self.gy = grid.masses * grid.gravity[1]
        self.a = grid.ends[:, 0].astype(np.intp)
        self.b = grid.ends[:, 1].astype(np.intp)
        self.k = grid.stiffnesses.copy()
        self.rest = grid.rest_lengths.copy()
        self.c = grid.spring_damping if damping else 0.0
        self._substeps(DT / SUBSTEPS, SUBSTEPS)  # the untimed first frame

    def _substeps(self, h: float, count: int) -> None:
        a, b, n = self.a, self.b, self.n
        x, y, vx, vy = self.x, self.y, self.vx, self.vy
        for _ in range(count):
            dx = x[b] - x[a]
            dy = y[b] - y[a]
            length = np.sqrt(dx * dx + dy * dy)
            inv = np.divide(1.0, length, out=np.zeros_like(length), where=length > 0.0)
            s = self.k * (length - self.rest) * inv
            if self.c > 0.0:
                s += self.c * ((vx[b] - vx[a]) * dx + (vy[b] - vy[a]) * dy) * inv * inv
            fx = s * dx
            fy = s * dy
            ax = (self.gx + np.bincount(a, fx, n) - np.bincount(b, fx, n)) * self.inv_m
            ay = (self.gy + np.bincount(a, fy, n) - np.bincount(b, fy, n)) * self.inv_m
            vx += h * ax
            vy += h * ay
            x += h * vx
            y += h * vy

    def _loop(self, frames: int) -> None:
        for _ in range(frames):
            self._substeps(DT / SUBSTEPS, SUBSTEPS)

    def run(self, frames: int) -> float:
        return _timed(self._loop, frames)

    def probe(self) -> Tuple[float, float]:
        i = self.grid.probe_index
        return float(self.x[i]), float(self.y[i])

    def positions(self) -> np.ndarray:
        return np.stack([self.x, self.y], axis=1)


class Box2DGrid(_WorldPeer):
    name = "Box2D (pyb2d3)"

    def __init__(self, grid: Grid, damping: bool = True):
        import pyb2d3 as b2d  # for its batch of bodies; the rules come from libmss.box2d

        self.grid = grid
        # every particle, spring and nail of the grid is alike: one shape
        # definition, and one joint definition per kind of spring
        m, r, k, length = grid.masses[0], grid.radii[0], grid.stiffnesses[0], grid.rest_lengths[0]
        for a, v in ((grid.masses, m), (grid.radii, r), (grid.stiffnesses, k), (grid.rest_lengths, length)):
            assert np.all(a == v), "Box2DGrid builds a uniform grid only"
        self.world = box2d.make_world(grid.gravity)
        material = box2d.surface_material(grid.restitution)
        sd, circle = box2d.particle_shape(m, r, material)
        c = grid.spring_damping if damping else 0.0
        # Between two free bodies, or from a nail (m_eff is then the free body's mass).
        joint_defs = {}
        for nail_end in (False, True):
            hertz, zeta = box2d.spring_joint(float(k), box2d.effective_mass(m, m, nail_end, False), c)
            joint_defs[nail_end] = box2d.distance_joint_def(float(length), hertz, zeta)
        n = grid.n
        nailed = grid.nailed.tolist()
        self.bodies = []
        self.batch = b2d.Bodies()
        # Each body is created with its springs to the left and upper
        # neighbours (the grid's springs, as pairs (lower index, higher)), so
        # a new body always joins the one big island: creating all bodies
        # first and then the joints merges a million small islands, which is
        # quadratic in Box2D v3.1 (19 s at 316 x 316, against 1.3 s this way).
        for p, (x, y) in enumerate(grid.positions.tolist()):
            if nailed[p]:
                body = self.world.create_static_body(position=(x, y))
            else:
                body = self.world.create_dynamic_body(position=(x, y), fixed_rotation=True, enable_sleep=False)
                body.create_shape(sd, circle)
            self.bodies.append(body)
            self.batch.append(body.id)
            i, j = divmod(p, n)
            for q in ((p - 1,) if j > 0 else ()) + ((p - n,) if i > 0 else ()):
                jd = joint_defs[nailed[p] or nailed[q]]
                jd.body_a = self.bodies[q]
                jd.body_b = body
                self.world.create_distance_joint(jd)
        box2d.check_body_mass(self.bodies[n], grid.masses[n])
        self.world.step(DT, SUBSTEPS)  # the untimed first frame

    def probe(self) -> Tuple[float, float]:
        p = self.batch.get_positions()[self.grid.probe_index]
        return float(p[0]), float(p[1])

    def positions(self) -> np.ndarray:
        return np.asarray(self.batch.get_positions(), dtype=np.float64)

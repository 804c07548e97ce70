"""The throughput scene and the engines that run it, for bench/run.py.

The grid scene (the shared design notes, design/benchmarks.md, "The scene used for
throughput"), exactly as bench/grid.c builds it: an n x n grid, spacing 1 m,
row-major with the top row first (particle i n + j at (j, -i)), structural
springs only, in grid.c's order (for each particle its right then its lower
neighbour), each 5 Hz with damping ratio 0.1 for particle mass 0.19635 kg
(k = m_eff (2 pi 5)^2, m_eff = m / 2, c_s = 2 zeta sqrt(k m_eff)), gravity
(0, -10), the two top corners nailed, no walls, 60 Hz frames of 4 sub-steps,
semi-implicit Euler.

Peers, each with ``run(frames) -> seconds`` (the state carries on from run to
run) and ``probe() -> (x, y)`` (the bottom-left particle, the physics check):

- ``LibmssPython``: libmss through its Python bindings, one ``World.step(dt, 4)``
  call per frame from a Python loop (``run_c_loop`` times the same frames with
  the C++-side ``_libmss._step_loop``, for the per-call overhead).
- ``NumpyGrid``: the same semi-implicit Euler written here in numpy, float64,
  vectorised, with the spring forces scattered by ``np.bincount``.
- ``Box2DGrid``: Box2D v3.1 through pyb2d3, translated as
  libmss.box2d does it (dynamic fixed-rotation bodies with a
  circle of the particle's radius that touches nothing, static bodies for
  nails, distance joints with enable_spring, hertz and damping ratio from each
  spring's m_eff, sleeping and continuous collision off, restitution threshold
  0, the speed cap raised); one ``world.step(dt, 4)`` per frame, single
  threaded (no thread pool), float32. Built here with the same rules but
  without the translator's per-body Python bookkeeping, so a million bodies
  build in reasonable time.
"""

from __future__ import annotations

import gc
import math
import time
from typing import Tuple

import numpy as np

MASS = 0.19635
HZ = 5.0
ZETA = 0.1
RADIUS = 0.02  # libmss's default particle radius, which grid.c keeps
GRAVITY = (0.0, -10.0)
DT = 1.0 / 60.0
SUBSTEPS = 4
M_EFF = MASS / 2.0
K = M_EFF * (2.0 * math.pi * HZ) ** 2
C_S = ZETA * 2.0 * math.sqrt(K * M_EFF)


class Grid:
    """The scene's arrays (float64, int32), the same as bench/grid.c's."""

    def __init__(self, n: int):
        self.n = n
        self.count = n * n
        i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        self.positions = np.stack([j.ravel(), -i.ravel()], axis=1).astype(np.float64)
        self.masses = np.full(self.count, MASS)
        self.nailed = np.zeros(self.count, dtype=bool)
        self.nailed[0] = self.nailed[n - 1] = True
        idx = np.arange(self.count).reshape(n, n)
        # right neighbour (j + 1 < n) then lower neighbour (i + 1 < n), per particle
        right = np.full((n, n, 2), -1, dtype=np.int64)
        right[:, :-1, 0] = idx[:, :-1]
        right[:, :-1, 1] = idx[:, 1:]
        down = np.full((n, n, 2), -1, dtype=np.int64)
        down[:-1, :, 0] = idx[:-1, :]
        down[:-1, :, 1] = idx[1:, :]
        both = np.stack([right, down], axis=2).reshape(-1, 2)
        self.ends = both[both[:, 0] >= 0].astype(np.int32)
        self.springs = len(self.ends)
        assert self.springs == 2 * n * (n - 1)
        self.stiffnesses = np.full(self.springs, K)
        self.rest_lengths = np.ones(self.springs)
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
        import libmss

        self._libmss = libmss
        n = grid.n
        self.grid = grid
        self.world = libmss.World(
            grid.count,
            spring_capacity=max(grid.springs, 1),
            gravity=GRAVITY,
            walls=(-1.0, -3.0 * n, float(n), 1.0) if walls else None,
            restitution=0.5,
            spring_damping=C_S if damping else 0.0,
        )
        self.world.add_particles(grid.positions, mass=MASS, radius=RADIUS, nailed=grid.nailed)
        self.world.add_springs(grid.ends, stiffness=grid.stiffnesses)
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
        self.gx = grid.masses * GRAVITY[0]
        self.gy = grid.masses * GRAVITY[1]
        self.a = grid.ends[:, 0].astype(np.intp)
        self.b = grid.ends[:, 1].astype(np.intp)
        self.k = grid.stiffnesses.copy()
        self.rest = grid.rest_lengths.copy()
        self.c = C_S if damping else 0.0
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


# Box2D collision categories, as libmss.box2d: particles touch walls only.
CAT_WALL = 0x0001
CAT_PARTICLE = 0x0002
MAX_LINEAR_SPEED = 1.0e5


class Box2DGrid(_WorldPeer):
    name = "Box2D (pyb2d3)"

    def __init__(self, grid: Grid, damping: bool = True):
        import pyb2d3 as b2d

        self.grid = grid
        self.world = b2d.World(gravity=GRAVITY, restitution_threshold=0.0, maximum_linear_speed=MAX_LINEAR_SPEED)
        self.world.sleeping_enabled = False
        self.world.continuous_enabled = False
        material = b2d.surface_material(restitution=0.5, friction=0.0)
        sd = b2d.shape_def(density=MASS / (math.pi * RADIUS * RADIUS))
        sd.material = material
        sd.filter = b2d.make_filter(category_bits=CAT_PARTICLE, mask_bits=CAT_WALL)
        circle = b2d.circle(radius=RADIUS)
        c = C_S if damping else 0.0
        # One joint definition per kind of spring: between two free bodies,
        # or from a nail (m_eff is then the free body's mass).
        joint_defs = {}
        for nail_end, m_eff in ((False, M_EFF), (True, MASS)):
            joint_defs[nail_end] = b2d.distance_joint_def(
                local_anchor_a=(0.0, 0.0),
                local_anchor_b=(0.0, 0.0),
                length=1.0,
                enable_spring=True,
                hertz=math.sqrt(K / m_eff) / (2.0 * math.pi),
                damping_ratio=c / (2.0 * math.sqrt(K * m_eff)),
                enable_limit=False,
                enable_motor=False,
                collide_connected=False,
            )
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
        if not math.isclose(self.bodies[n].mass, MASS, rel_tol=1e-6):
            raise AssertionError("Box2D body mass differs from the particle mass")
        self.world.step(DT, SUBSTEPS)  # the untimed first frame

    def probe(self) -> Tuple[float, float]:
        p = self.batch.get_positions()[self.grid.probe_index]
        return float(p[0]), float(p[1])

    def positions(self) -> np.ndarray:
        return np.asarray(self.batch.get_positions(), dtype=np.float64)

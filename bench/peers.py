# SPDX-License-Identifier: MIT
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

Peers from optional packages (each constructor raises ``Unavailable``, with
the reason, when its package is missing or fails here):

- ``WarpGrid``: NVIDIA Warp (warp-lang) on its CPU device, float64, the
  kernels of bench/warp_kernels.py; a frame's launches recorded once and
  replayed as a CPU graph or as ``wp.Launch`` objects.
- ``NumbaGrid``: the same loops under numba ``@njit``, serial or
  ``parallel=True`` with ``prange``.
- ``PymunkGrid``: Chipmunk2D through pymunk, ``DampedSpring`` per spring.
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
        self.world.set_energy_guard(False)  # timed as the peers run: no check (bench/run.py TIMED_FLAGS)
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


# ---- peers from other packages (each optional) ------------------------------------
#
# Each constructor raises Unavailable when its package is missing or does not
# work here; bench/run.py then prints the reason in the peer's column.

class Unavailable(RuntimeError):
    """A peer's package is missing, or fails on this machine: the message says which."""


def _need(module: str, dist: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as e:
        raise Unavailable(f"{dist} not installed") from e
    except Exception as e:  # noqa: BLE001 (a package that fails at import)
        raise Unavailable(f"{dist} fails to import ({type(e).__name__}: {e})".splitlines()[0]) from e


class WarpGrid:
    """NVIDIA Warp on its CPU device, float64 (wp.vec2d): three kernels per
    sub-step (external force, springs scattered with atomic adds, integration),
    twelve launches per frame, recorded once and replayed.

    replay="launch": the twelve ``wp.launch(..., record_cmd=True)`` Launch
    objects, replayed with ``Launch.launch()`` from a Python loop (Warp's own
    way of launching without re-packing the arguments). replay="graph": the
    frame captured once with ``wp.ScopedCapture(device="cpu")`` and replayed
    with ``wp.capture_launch`` (Warp 1.15 and later replay CPU captures in C++;
    earlier versions capture on CUDA only): Unavailable where the capture
    fails. Warp's CPU kernels run their threads one after another, so the
    atomic adds are plain adds in spring order."""

    def __init__(self, grid: Grid, replay: str = "graph", damping: bool = True):
        wp = _need("warp", "warp-lang")
        self.wp = wp
        self.name = f"warp ({'CPU graph' if replay == 'graph' else 'Launch replay'})"
        self.grid = grid
        # no greeting on stdout, no CUDA-driver warning (Warp 1.19 has log_level, older ones quiet)
        if hasattr(wp, "LOG_ERROR"):
            wp.config.log_level = wp.LOG_ERROR
        wp.config.quiet = True
        try:
            wp.init()
            from warp_kernels import external, integrate, springs
            dev = self.device = "cpu"
            self.x = wp.array(grid.positions, dtype=wp.vec2d, device=dev)
            self.v = wp.zeros(grid.count, dtype=wp.vec2d, device=dev)
            self.f = wp.zeros(grid.count, dtype=wp.vec2d, device=dev)
            m = wp.array(grid.masses, dtype=wp.float64, device=dev)
            inv_m = wp.array(np.where(grid.nailed, 0.0, 1.0 / grid.masses), dtype=wp.float64, device=dev)
            ends = wp.array(grid.ends, dtype=wp.int32, device=dev)
            k = wp.array(grid.stiffnesses, dtype=wp.float64, device=dev)
            rest = wp.array(grid.rest_lengths, dtype=wp.float64, device=dev)
            self._keep = (m, inv_m, ends, k, rest)  # the launches hold raw pointers to these
            g = wp.vec2d(*grid.gravity)
            h = wp.float64(DT / SUBSTEPS)
            c = wp.float64(grid.spring_damping if damping else 0.0)
            self.launches = []
            for _ in range(SUBSTEPS):
                self.launches.append(wp.launch(external, dim=grid.count, inputs=[self.f, m, g], device=dev,
                                               record_cmd=True))
                self.launches.append(wp.launch(springs, dim=grid.springs,
                                               inputs=[self.x, self.v, ends, k, rest, c, self.f], device=dev,
                                               record_cmd=True))
                self.launches.append(wp.launch(integrate, dim=grid.count, inputs=[self.x, self.v, self.f, inv_m, h],
                                               device=dev, record_cmd=True))
            self._frame = self._launch_frame
            if replay == "graph":
                # the capture records the frame without running it
                with wp.ScopedCapture(device=dev) as capture:
                    self._launch_frame()
                self.graph = capture.graph
                self._frame = self._graph_frame
        except Unavailable:
            raise
        except Exception as e:  # noqa: BLE001 (any failure of the package here is the peer's absence)
            raise Unavailable(f"warp-lang {getattr(wp, '__version__', '?')}: {replay} replay failed on the CPU "
                              f"device ({type(e).__name__}: {e})".splitlines()[0]) from e
        self._frame()  # the untimed first frame
        wp.synchronize_device(dev)

    def _launch_frame(self) -> None:
        for launch in self.launches:
            launch.launch()

    def _graph_frame(self) -> None:
        self.wp.capture_launch(self.graph)

    def _loop(self, frames: int) -> None:
        frame = self._frame
        for _ in range(frames):
            frame()
        self.wp.synchronize_device(self.device)

    def run(self, frames: int) -> float:
        return _timed(self._loop, frames)

    def positions(self) -> np.ndarray:
        return np.asarray(self.x.numpy(), dtype=np.float64).reshape(-1, 2)

    def probe(self) -> Tuple[float, float]:
        p = self.positions()[self.grid.probe_index]
        return float(p[0]), float(p[1])


_NUMBA_FUNCS = None


def _numba_funcs():
    """The serial and the parallel sub-step loops, compiled once per process
    (fastmath off: IEEE float64 as libmss)."""
    global _NUMBA_FUNCS
    if _NUMBA_FUNCS is not None:
        return _NUMBA_FUNCS
    numba = _need("numba", "numba")
    from numba import njit, prange

    @njit(cache=False, fastmath=False)
    def serial(x, v, f, gf, inv_m, ends, k, rest, c, h, substeps, frames):
        n = x.shape[0]
        for _ in range(frames * substeps):
            for i in range(n):
                f[i, 0] = gf[i, 0]
                f[i, 1] = gf[i, 1]
            for s in range(ends.shape[0]):
                a = ends[s, 0]
                b = ends[s, 1]
                dx = x[b, 0] - x[a, 0]
                dy = x[b, 1] - x[a, 1]
                length = np.sqrt(dx * dx + dy * dy)
                inv = 1.0 / length if length > 0.0 else 0.0
                sc = k[s] * (length - rest[s]) * inv + c * ((v[b, 0] - v[a, 0]) * dx + (v[b, 1] - v[a, 1]) * dy) * inv * inv
                f[a, 0] += sc * dx
                f[a, 1] += sc * dy
                f[b, 0] -= sc * dx
                f[b, 1] -= sc * dy
            for i in range(n):
                v[i, 0] += h * inv_m[i] * f[i, 0]
                v[i, 1] += h * inv_m[i] * f[i, 1]
                x[i, 0] += h * v[i, 0]
                x[i, 1] += h * v[i, 1]

    @njit(cache=False, fastmath=False, parallel=True)
    def parallel(x, v, sf, gf, inv_m, ends, k, rest, c, h, substeps, frames, start, incident, sign):
        # race-free: the spring forces into sf (one row per spring), then each
        # particle gathers its springs' forces (CSR start/incident, sign +1 at
        # the first end, -1 at the second)
        n = x.shape[0]
        for _ in range(frames * substeps):
            for s in prange(ends.shape[0]):
                a = ends[s, 0]
                b = ends[s, 1]
                dx = x[b, 0] - x[a, 0]
                dy = x[b, 1] - x[a, 1]
                length = np.sqrt(dx * dx + dy * dy)
                inv = 1.0 / length if length > 0.0 else 0.0
                sc = k[s] * (length - rest[s]) * inv + c * ((v[b, 0] - v[a, 0]) * dx + (v[b, 1] - v[a, 1]) * dy) * inv * inv
                sf[s, 0] = sc * dx
                sf[s, 1] = sc * dy
            for i in prange(n):
                fx = gf[i, 0]
                fy = gf[i, 1]
                for j in range(start[i], start[i + 1]):
                    fx += sign[j] * sf[incident[j], 0]
                    fy += sign[j] * sf[incident[j], 1]
                v[i, 0] += h * inv_m[i] * fx
                v[i, 1] += h * inv_m[i] * fy
                x[i, 0] += h * v[i, 0]
                x[i, 1] += h * v[i, 1]

    _NUMBA_FUNCS = (numba, serial, parallel)
    return _NUMBA_FUNCS


class NumbaGrid:
    """The same semi-implicit Euler compiled by numba, float64, fastmath off,
    arrays of (x, y) rows. parallel=False: one ``@njit`` loop over the springs
    scattering into a force array, as libmss. parallel=True:
    ``@njit(parallel=True)`` with ``prange`` over the springs (forces into a
    per-spring array) and over the particles (each gathers its springs' forces
    in spring order), on numba's default thread count (the machine's cores).
    The first construction in a process compiles (seconds, untimed)."""

    def __init__(self, grid: Grid, parallel: bool = False, damping: bool = True):
        numba, self._serial, self._parallel = _numba_funcs()
        self.parallel = parallel
        self.threads = numba.get_num_threads() if parallel else 1
        self.name = f"numba (parallel, {self.threads} threads)" if parallel else "numba (serial)"
        self.grid = grid
        self.x = grid.positions.copy()
        self.v = np.zeros_like(self.x)
        self.gf = grid.masses[:, None] * np.asarray(grid.gravity, dtype=np.float64)[None, :]
        self.inv_m = np.where(grid.nailed, 0.0, 1.0 / grid.masses)
        self.ends = grid.ends.astype(np.int64)
        self.k = grid.stiffnesses.copy()
        self.rest = grid.rest_lengths.copy()
        self.c = float(grid.spring_damping if damping else 0.0)
        self.h = DT / SUBSTEPS
        if parallel:
            self.sf = np.zeros((grid.springs, 2))
            ends_flat = self.ends.reshape(-1)  # a0 b0 a1 b1 ...
            order = np.argsort(ends_flat, kind="stable")  # per particle, its springs in spring order
            self.incident = (order // 2).astype(np.int64)
            self.sign = np.where(order % 2 == 0, 1.0, -1.0)
            self.start = np.zeros(grid.count + 1, dtype=np.int64)
            np.cumsum(np.bincount(ends_flat, minlength=grid.count), out=self.start[1:])
        else:
            self.f = np.zeros_like(self.x)
        try:
            self._loop(1)  # compiles (the first time in the process); the untimed first frame
        except Exception as e:  # noqa: BLE001 (a numba that cannot compile here)
            raise Unavailable(f"numba {numba.__version__}: compiling failed ({type(e).__name__}: {e})"
                              .splitlines()[0]) from e

    def _loop(self, frames: int) -> None:
        if self.parallel:
            self._parallel(self.x, self.v, self.sf, self.gf, self.inv_m, self.ends, self.k, self.rest, self.c,
                           self.h, SUBSTEPS, frames, self.start, self.incident, self.sign)
        else:
            self._serial(self.x, self.v, self.f, self.gf, self.inv_m, self.ends, self.k, self.rest, self.c, self.h,
                         SUBSTEPS, frames)

    def run(self, frames: int) -> float:
        return _timed(self._loop, frames)

    def positions(self) -> np.ndarray:
        return self.x.copy()

    def probe(self) -> Tuple[float, float]:
        p = self.x[self.grid.probe_index]
        return float(p[0]), float(p[1])


class PymunkGrid:
    """Chipmunk2D through pymunk: a body per free particle (the grid's mass,
    infinite moment: no rotation, no shape: nothing collides), the space's
    static body for the two nails (each spring to a nail anchored at the
    nail's position), a ``DampedSpring`` per spring (rest length, stiffness k
    and damping c_s of the grid), the grid's gravity, 4 ``space.step(dt / 4)``
    per frame, the space's defaults otherwise (10 solver iterations, no
    sleeping, no velocity damping), single threaded. Chipmunk's model differs
    from libmss's in two ways, which bench/run.py's tolerance for it is
    derived from (PYMUNK_TOLERANCE there)."""

    name = "pymunk (Chipmunk2D)"

    def __init__(self, grid: Grid, damping: bool = True):
        pymunk = _need("pymunk", "pymunk")
        self.grid = grid
        self.space = space = pymunk.Space()
        space.gravity = tuple(float(g) for g in grid.gravity)
        c = float(grid.spring_damping if damping else 0.0)
        self.bodies = []
        nailed = grid.nailed.tolist()
        for p, (x, y) in enumerate(grid.positions.tolist()):
            if nailed[p]:
                self.bodies.append(None)
                continue
            body = pymunk.Body(float(grid.masses[p]), float("inf"))
            body.position = (x, y)
            self.bodies.append(body)
        space.add(*[b for b in self.bodies if b is not None])
        pos = grid.positions.tolist()
        joints = []
        for s, (a, b) in enumerate(grid.ends.tolist()):
            ba, bb = self.bodies[a], self.bodies[b]
            aa = bb_anchor = (0.0, 0.0)
            if ba is None:
                ba, aa = space.static_body, tuple(pos[a])
            if bb is None:
                bb, bb_anchor = space.static_body, tuple(pos[b])
            joints.append(pymunk.DampedSpring(ba, bb, aa, bb_anchor, float(grid.rest_lengths[s]),
                                              float(grid.stiffnesses[s]), c))
        space.add(*joints)
        self.h = DT / SUBSTEPS
        self._loop(1)  # the untimed first frame

    def _loop(self, frames: int) -> None:
        step, h = self.space.step, self.h
        for _ in range(frames * SUBSTEPS):
            step(h)

    def run(self, frames: int) -> float:
        return _timed(self._loop, frames)

    def positions(self, lead: bool = False) -> np.ndarray:
        """Every particle's position (nails where they are). lead: x + h v
        instead, Chipmunk's state one position update ahead (see
        PYMUNK_TOLERANCE in bench/run.py)."""
        out = self.grid.positions.copy()
        for p, body in enumerate(self.bodies):
            if body is not None:
                x, y = body.position
                if lead:
                    vx, vy = body.velocity
                    x, y = x + self.h * vx, y + self.h * vy
                out[p] = (x, y)
        return out

    def probe(self) -> Tuple[float, float]:
        p = self.positions()[self.grid.probe_index]
        return float(p[0]), float(p[1])

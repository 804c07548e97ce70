# SPDX-License-Identifier: MIT
"""Ready-made scenes: a chain, a rope, a cloth grid, the default scene and
the benchmark grid.

Each builder adds its particles with one ``World.add_particles`` call and its
springs with one ``World.add_springs`` call; each call is all-or-none. The
particles go first, so if the springs are then refused (CapacityError: the
spring capacity is too small) the particles stay: size the world first.
"""

from __future__ import annotations

from typing import Iterable, Optional, Sequence, Tuple, Union

import math

import numpy as np

from ._libmss import DEFAULT_PARTICLE_MASS, DEFAULT_PARTICLE_RADIUS, World

#: The default scene's window aspect ratio (width / height): walls x in [-4/3, 4/3].
DEFAULT_ASPECT = 4.0 / 3.0

Vec2 = Tuple[float, float]


def _relative(indices: Iterable[int], n: int, what: str) -> np.ndarray:
    """Indices into a run of n new particles, negative ones from the end."""
    rel = np.asarray(list(indices), dtype=np.int64).reshape(-1)
    if rel.size and (rel.min() < -n or rel.max() >= n):
        raise IndexError(f"{what} holds an index outside the {n} new particles")
    return np.where(rel < 0, rel + n, rel)


def _add(
    world: World,
    positions: np.ndarray,
    nailed: np.ndarray,
    ends_local: np.ndarray,
    mass: float,
    radius: float,
    stiffness: Optional[float],
) -> np.ndarray:
    """Add particles then springs (ends given relative to the first new particle)."""
    first = world.add_particles(positions, mass=mass, radius=radius, nailed=nailed).start
    if len(ends_local):
        world.add_springs(np.asarray(ends_local, dtype=np.int64) + first, stiffness=stiffness)
    return np.arange(first, first + len(positions), dtype=np.int64)


def add_chain(
    world: World,
    n: int,
    start: Vec2 = (0.0, 0.0),
    spacing: Vec2 = (0.1, 0.0),
    *,
    mass: float = DEFAULT_PARTICLE_MASS,
    radius: float = DEFAULT_PARTICLE_RADIUS,
    nail: Iterable[int] = (0,),
    stiffness: Optional[float] = None,
) -> np.ndarray:
    """Add a chain of n particles at ``start + i * spacing`` joined i-(i+1).

    mass (kg) and radius (m) default to the course's particle (0.01 kg, 0.02 m).
    nail: positions in the chain to nail (negative from the end); default the first.
    stiffness: k in N/m for every spring, or None for k = K / l.
    Returns the particle indices (int64 array of length n).
    """
    if n < 1:
        raise ValueError("a chain needs at least one particle")
    i = np.arange(n, dtype=np.float64)[:, None]
    positions = np.asarray(start, dtype=np.float64) + i * np.asarray(spacing, dtype=np.float64)
    nailed = np.zeros(n, dtype=bool)
    nailed[_relative(nail, n, "nail")] = True
    ends = np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)
    return _add(world, positions, nailed, ends, mass, radius, stiffness)


def add_rope(
    world: World,
    start: Vec2,
    end: Vec2,
    segments: int,
    *,
    mass: float = DEFAULT_PARTICLE_MASS,
    radius: float = DEFAULT_PARTICLE_RADIUS,
    nail: Iterable[int] = (0,),
    bend: bool = True,
    stiffness: Optional[float] = None,
) -> np.ndarray:
    """Add a rope of ``segments`` equal pieces from ``start`` to ``end`` (segments + 1 particles).

    Structural springs join neighbours i-(i+1); with ``bend`` springs also join
    i-(i+2), which resist folding (a chain bends freely, a rope less so).
    nail: positions along the rope to nail (negative from the end); default the start.
    stiffness: k in N/m for every spring, or None for k = K / l.
    Returns the particle indices (int64 array of length segments + 1).
    """
    if segments < 1:
        raise ValueError("a rope needs at least one segment")
    n = segments + 1
    t = np.linspace(0.0, 1.0, n)[:, None]
    a = np.asarray(start, dtype=np.float64)
    b = np.asarray(end, dtype=np.float64)
    positions = a + t * (b - a)
    nailed = np.zeros(n, dtype=bool)
    nailed[_relative(nail, n, "nail")] = True
    pieces = [np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)]
    if bend and n > 2:
        pieces.append(np.stack([np.arange(n - 2), np.arange(2, n)], axis=1))
    return _add(world, positions, nailed, np.concatenate(pieces), mass, radius, stiffness)


def add_cloth(
    world: World,
    columns: int,
    rows: int,
    origin: Vec2 = (0.0, 0.0),
    spacing: float = 0.1,
    *,
    mass: float = DEFAULT_PARTICLE_MASS,
    radius: float = DEFAULT_PARTICLE_RADIUS,
    structural: bool = True,
    shear: bool = True,
    bend: bool = False,
    nail: Union[str, None, Sequence[Tuple[int, int]]] = "top_corners",
    stiffness: Optional[float] = None,
) -> np.ndarray:
    """Add a cloth grid of ``rows x columns`` particles, ``spacing`` m apart.

    Row 0 is the top row at ``origin`` (its left end); rows go down (y decreases),
    columns go right. Springs: ``structural`` joins horizontal and vertical
    neighbours (2 r c - r - c springs), ``shear`` both diagonals of every cell,
    ``bend`` every second neighbour along rows and columns.
    nail: "top_corners", "top_row", None, or a sequence of (row, column).
    stiffness: k in N/m for every spring, or None for k = K / l.
    Returns the particle indices as a (rows, columns) int64 array.
    """
    if columns < 1 or rows < 1:
        raise ValueError("a cloth needs at least one row and one column")
    idx = np.arange(rows * columns, dtype=np.int64).reshape(rows, columns)
    r, c = np.meshgrid(np.arange(rows), np.arange(columns), indexing="ij")
    x0, y0 = origin
    positions = np.stack([x0 + c.ravel() * spacing, y0 - r.ravel() * spacing], axis=1).astype(np.float64)

    nailed = np.zeros((rows, columns), dtype=bool)
    if nail == "top_corners":
        nailed[0, 0] = nailed[0, -1] = True
    elif nail == "top_row":
        nailed[0, :] = True
    elif nail is not None and not isinstance(nail, str):
        for row, col in nail:
            nailed[row, col] = True
    elif nail is not None:
        raise ValueError("nail must be 'top_corners', 'top_row', None or a sequence of (row, column)")

    def pairs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.stack([a.ravel(), b.ravel()], axis=1)

    pieces = []
    if structural:
        pieces += [pairs(idx[:, :-1], idx[:, 1:]), pairs(idx[:-1, :], idx[1:, :])]
    if shear:
        pieces += [pairs(idx[:-1, :-1], idx[1:, 1:]), pairs(idx[:-1, 1:], idx[1:, :-1])]
    if bend:
        pieces += [pairs(idx[:, :-2], idx[:, 2:]), pairs(idx[:-2, :], idx[2:, :])]
    ends = np.concatenate(pieces) if pieces else np.zeros((0, 2), dtype=np.int64)
    first = _add(world, positions, nailed.ravel(), ends, mass, radius, stiffness)[0]
    return idx + first


def default_scene(capacity: int = 1000, **world_options: object) -> World:
    """The specification's default scene, identical in C, Python and the viewer.

    Walls (-4/3, -1, 4/3, 1) (aspect 4/3), restitution 0.75, gravity (0, -9.8),
    K = 1, semi-implicit Euler, no damping, and the library's default chain
    (``World.add_default_chain``): particle 0 nailed at (-0.3, 0.6), particles
    1..4 of 0.01 kg and radius 0.02 m at (-0.3 + 0.15 i, 0.6), held out
    horizontally so the chain swings and bounces, springs i-(i+1) with k = K / l.
    ``world_options`` override World's keyword arguments (e.g. point_damping).
    The scene is recorded as the initial one, so ``initialize()`` brings it back.
    """
    options: dict = dict(
        gravity=(0.0, -9.8),
        walls=(-DEFAULT_ASPECT, -1.0, DEFAULT_ASPECT, 1.0),
        restitution=0.75,
        stiffness=1.0,
        integrator="semi_implicit",
    )
    options.update(world_options)
    world = World(capacity, **options)
    world.add_default_chain()
    world.mark_initial()
    return world


# ---- the benchmark grid ------------------------------------------------------
# One definition of the scene every benchmark runs (bench/: the C program, the
# Python, numpy and Box2D peers, the call-overhead script); bench/grid.c builds
# the same world in C and tests/bench checks the two bit for bit.

#: Particle mass of the benchmark grid, kg.
BENCHMARK_GRID_MASS = 0.19635
#: Natural frequency of each spring for the two-body effective mass m / 2, Hz.
BENCHMARK_GRID_HZ = 5.0
#: Damping ratio of each spring (for the same effective mass).
BENCHMARK_GRID_DAMPING_RATIO = 0.1
#: Distance between neighbours, m (also every spring's rest length).
BENCHMARK_GRID_SPACING = 1.0
#: Gravity, m/s^2.
BENCHMARK_GRID_GRAVITY = (0.0, -10.0)
#: Wall restitution (the walls are off unless asked for, and never touched).
BENCHMARK_GRID_RESTITUTION = 0.5
#: The benchmarks step 60 Hz frames of 4 sub-steps.
BENCHMARK_GRID_FRAME_DT = 1.0 / 60.0
BENCHMARK_GRID_SUBSTEPS = 4
_M_EFF = BENCHMARK_GRID_MASS / 2.0  # a spring between two free particles
_OMEGA = 2.0 * math.pi * BENCHMARK_GRID_HZ
#: Every spring's k, N/m: m_eff omega^2, m_eff = m / 2, omega = 2 pi f (the
#: same floating-point expressions as bench/grid.c, so the same bits).
BENCHMARK_GRID_STIFFNESS = _M_EFF * _OMEGA * _OMEGA
#: The world's spring damping c_s, N s/m: 2 zeta sqrt(k m_eff).
BENCHMARK_GRID_SPRING_DAMPING = BENCHMARK_GRID_DAMPING_RATIO * 2.0 * math.sqrt(BENCHMARK_GRID_STIFFNESS * _M_EFF)


def benchmark_grid_walls(n: int) -> Tuple[float, float, float, float]:
    """The box of ``benchmark_grid(n, walls=True)``: x in [-1, n], y in [-3 n, 1]
    (in units of the spacing), which the falling, swinging grid never touches,
    so walls cost their check and nothing else."""
    s = BENCHMARK_GRID_SPACING
    return (-1.0 * s, -3.0 * n * s, float(n) * s, 1.0 * s)


def benchmark_grid(
    n: int, *, damping: bool = True, walls: bool = False, integrator: str = "semi_implicit"
) -> World:
    """The benchmark grid: an n x n grid of particles, the scene of bench/ and docs/benchmarks.md.

    Particles of mass ``BENCHMARK_GRID_MASS`` and the default radius,
    ``BENCHMARK_GRID_SPACING`` apart, row-major with the top row first
    (particle i n + j at (j, -i) times the spacing); the two top corners
    nailed. Structural springs only, 2 n (n - 1) of them, in the order of the
    particles, each particle's right neighbour then its lower one (so the two
    ends of neighbouring springs sit close in memory); each has the spacing
    as rest length and k = ``BENCHMARK_GRID_STIFFNESS`` (``BENCHMARK_GRID_HZ``
    for m_eff = m / 2). Gravity ``BENCHMARK_GRID_GRAVITY``, restitution
    ``BENCHMARK_GRID_RESTITUTION``. The benchmarks step it in frames of
    ``BENCHMARK_GRID_FRAME_DT`` with ``BENCHMARK_GRID_SUBSTEPS`` sub-steps.

    damping: spring damping ``BENCHMARK_GRID_SPRING_DAMPING`` (damping ratio
    ``BENCHMARK_GRID_DAMPING_RATIO``), else none. walls: the box
    ``benchmark_grid_walls(n)``, else none. integrator: a name of
    ``libmss.INTEGRATORS``. The world's capacity is exactly n^2 particles and
    2 n (n - 1) springs (at least 1). It is bit for bit the world bench/grid.c
    builds (tests/bench/test_bench_scene.py checks it).
    """
    if n < 1:
        raise ValueError("the benchmark grid needs n >= 1")
    springs = 2 * n * (n - 1)
    world = World(
        n * n,
        spring_capacity=max(springs, 1),
        gravity=BENCHMARK_GRID_GRAVITY,
        walls=benchmark_grid_walls(n) if walls else None,
        restitution=BENCHMARK_GRID_RESTITUTION,
        integrator=integrator,
        spring_damping=BENCHMARK_GRID_SPRING_DAMPING if damping else 0.0,
    )
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    # integer -i, so the top row gets y = +0.0 (not -0.0), as in C
    positions = np.stack([j.ravel(), -i.ravel()], axis=1) * BENCHMARK_GRID_SPACING
    nailed = np.zeros(n * n, dtype=bool)
    nailed[0] = nailed[n - 1] = True
    idx = np.arange(n * n, dtype=np.int64).reshape(n, n)
    # for each particle: (p, right neighbour) if any, then (p, lower neighbour) if any
    right = np.full((n, n, 2), -1, dtype=np.int64)
    right[:, :-1, 0] = idx[:, :-1]
    right[:, :-1, 1] = idx[:, 1:]
    down = np.full((n, n, 2), -1, dtype=np.int64)
    down[:-1, :, 0] = idx[:-1, :]
    down[:-1, :, 1] = idx[1:, :]
    ends = np.stack([right, down], axis=2).reshape(-1, 2)
    ends = ends[ends[:, 0] >= 0]
    world.add_particles(positions, mass=BENCHMARK_GRID_MASS, radius=DEFAULT_PARTICLE_RADIUS, nailed=nailed)
    if springs:
        world.add_springs(ends, stiffness=BENCHMARK_GRID_STIFFNESS)
    return world

# SPDX-License-Identifier: MIT
"""Random spring systems in a box: the data sets of the graph-network physics
papers (5 to 50 particles joined by springs, moving in a box), as libmss worlds.

>>> import libmss
>>> systems = libmss.random_systems(3, particles=5, seed=1)
>>> [w.particle_count for w in systems]
[5, 5, 5]
>>> all(w.inside_walls() for w in systems)
True
>>> systems[0].scene_text() == libmss.random_systems(1, seed=1)[0].scene_text()
True
"""

from __future__ import annotations

import math
import numbers
from typing import List, Optional, Sequence, Tuple, Union

import numpy as np

from ._libmss import DEFAULT_PARTICLE_RADIUS, World

#: Springs per particle of ``random_systems`` (the spanning tree's n - 1 and a few extra).
SPRINGS_PER_PARTICLE = 1.2
#: Standard deviation of each velocity component of ``random_systems``, m/s.
SPEED = 0.5
#: The range a rest length is drawn from, as a factor of the spring's initial length.
REST_SCALE = (0.8, 1.2)


def _count(value: object, name: str, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"random_systems: {name} must be an integer, got {value!r}")
    if value < least:
        raise ValueError(f"random_systems: {name} must be >= {least}, got {value!r}")
    return int(value)


def _finite(value: object, name: str, least: float = 0.0) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value < least:
        raise ValueError(f"random_systems: {name} must be a finite number >= {least:g}, got {value!r}")
    return float(value)


def _particle_range(particles: Union[int, Sequence[int]]) -> Tuple[int, int]:
    if isinstance(particles, numbers.Integral) and not isinstance(particles, bool):
        n = _count(particles, "particles", 2)
        return n, n
    try:
        lo, hi = particles  # type: ignore[misc]
    except (TypeError, ValueError):
        raise TypeError(f"random_systems: particles must be an integer or a (lo, hi) pair, got {particles!r}") from None
    lo, hi = _count(lo, "particles' lo", 2), _count(hi, "particles' hi", 2)
    if hi < lo:
        raise ValueError(f"random_systems: particles (lo, hi) needs lo <= hi, got {particles!r}")
    return lo, hi


def _edges(rng: np.random.Generator, n: int, springs: int) -> np.ndarray:
    """A connected graph on n nodes: a random spanning tree (each node, in a
    random order, joined to a uniformly chosen node before it), then
    ``springs - (n - 1)`` further distinct pairs drawn uniformly from the rest;
    each row (a, b) with a < b."""
    order = rng.permutation(n)
    parents = order[(rng.random(n - 1) * np.arange(1, n)).astype(np.int64)]
    tree = np.stack([order[1:], parents], axis=1)
    tree.sort(axis=1)
    a, b = np.triu_indices(n, 1)
    taken = np.zeros((n, n), dtype=bool)
    taken[tree[:, 0], tree[:, 1]] = True
    free = np.flatnonzero(~taken[a, b])
    extra = rng.choice(free, size=springs - (n - 1), replace=False)
    return np.concatenate([tree, np.stack([a[extra], b[extra]], axis=1)]).astype(np.int64)


def random_systems(
    count: int,
    particles: Union[int, Tuple[int, int]] = 5,
    seed: int = 0,
    *,
    springs_per_particle: float = SPRINGS_PER_PARTICLE,
    speed: float = SPEED,
    rest_scale: Tuple[float, float] = REST_SCALE,
    margin: Optional[float] = None,
    **world_options: object,
) -> List[World]:
    """``count`` random spring systems in a box, each its own World.

    Each system has ``particles`` particles (an int, or a (lo, hi) range drawn
    from uniformly, both ends included) of the default mass and radius
    (``DEFAULT_PARTICLE_MASS``, ``DEFAULT_PARTICLE_RADIUS``), placed uniformly
    in the world's walls shrunk by ``margin`` on every side (default twice the
    radius; it must be larger than the radius), with velocities whose x and y
    are normal with standard deviation ``speed`` (m/s). The springs form a
    connected graph: a random spanning tree and then distinct random pairs,
    ``round(springs_per_particle * n)`` springs in all (at least n - 1, at most
    every pair); each has a rest length of its initial length times
    uniform(``rest_scale``), so the system moves, and k = K / l (derived, K the
    world's ``stiffness``). Everything else is the World's default (walls,
    gravity, restitution, no damping, ...) unless ``world_options`` (World
    keywords, e.g. ``walls``, ``gravity``, ``substeps``) say otherwise; each
    world has exactly the capacity its system needs and is marked initial.

    Deterministic: system i comes from ``numpy.random.default_rng(seed)``'s
    i-th spawned stream, so it is the same whatever ``count`` is.

    Raises TypeError or ValueError, naming the value, for count < 1,
    particles < 2 (or lo > hi), a negative or non-finite speed or
    springs_per_particle, a rest_scale outside 0 < lo <= hi, or a margin at or
    below the radius or too large for the walls.
    """
    count = _count(count, "count", 1)
    lo, hi = _particle_range(particles)
    per = _finite(springs_per_particle, "springs_per_particle")
    speed = _finite(speed, "speed")
    try:
        s_lo, s_hi = (float(s) for s in rest_scale)
    except (TypeError, ValueError):
        raise TypeError(f"random_systems: rest_scale must be a (lo, hi) pair, got {rest_scale!r}") from None
    if not (0.0 < s_lo <= s_hi < math.inf):
        raise ValueError(f"random_systems: rest_scale needs 0 < lo <= hi, got {rest_scale!r}")
    radius = DEFAULT_PARTICLE_RADIUS
    margin = 2.0 * radius if margin is None else _finite(margin, "margin")
    if not margin > radius:
        raise ValueError(f"random_systems: margin must be larger than the particle radius {radius:g} m, got {margin!r}")
    streams = np.random.default_rng(seed).spawn(count)
    worlds = []
    for rng in streams:
        n = int(rng.integers(lo, hi, endpoint=True))
        springs = min(max(int(round(per * n)), n - 1), n * (n - 1) // 2)
        world = World(n, spring_capacity=springs, **world_options)
        xmin, ymin, xmax, ymax = world.walls
        if xmax - xmin <= 2.0 * margin or ymax - ymin <= 2.0 * margin:
            raise ValueError(f"random_systems: margin {margin!r} leaves no room inside the walls {world.walls}")
        low = np.array([xmin + margin, ymin + margin])
        positions = low + rng.random((n, 2)) * (np.array([xmax - margin, ymax - margin]) - low)
        velocities = rng.normal(0.0, speed, (n, 2))
        ends = _edges(rng, n, springs)
        length = np.linalg.norm(positions[ends[:, 1]] - positions[ends[:, 0]], axis=1)
        world.add_particles(positions, velocities=velocities)
        world.add_springs(ends, rest_length=length * rng.uniform(s_lo, s_hi, springs))
        world.mark_initial()
        worlds.append(world)
    return worlds

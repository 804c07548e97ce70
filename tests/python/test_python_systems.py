# SPDX-License-Identifier: MIT
"""libmss.random_systems (bindings/libmss/_systems.py): random spring systems in
a box, the data sets of graph-network physics papers. Each test checks one
promise of its docstring: determinism from the seed, a connected spring graph,
the particles inside the walls, the library's defaults, and arguments refused
with their value named."""

from __future__ import annotations

import re

import numpy as np
import pytest

import libmss
from libmss import _systems

DEFAULTS = {row["name"]: row["default"] for row in libmss.SETTINGS}


def components(n: int, ends: np.ndarray) -> int:
    """The number of connected components of the graph on n nodes with edges `ends` (union-find)."""
    parent = list(range(n))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in ends.tolist():
        parent[root(a)] = root(b)
    return len({root(i) for i in range(n)})


def test_same_seed_gives_the_same_scenes() -> None:
    """Expected: two calls with seed 7 give equal scene_text() for every one of the 20 systems (the
    docstring: deterministic from numpy.random.default_rng(seed)); scene files hold every double
    exactly (docs/scene-format.md), so equal text is the same world to the last bit."""
    a = libmss.random_systems(20, particles=(5, 50), seed=7)
    b = libmss.random_systems(20, particles=(5, 50), seed=7)
    assert [w.scene_text() for w in a] == [w.scene_text() for w in b]


def test_different_seeds_give_different_scenes() -> None:
    """Expected: seeds 0 and 1 give different scene_text() for each of the 10 systems (continuous
    random positions never coincide)."""
    a = libmss.random_systems(10, seed=0)
    b = libmss.random_systems(10, seed=1)
    assert all(x.scene_text() != y.scene_text() for x, y in zip(a, b))
    assert len({w.scene_text() for w in a}) == 10  # and the systems of one call differ from each other


def test_system_i_does_not_depend_on_count() -> None:
    """Expected: system 3 of count=4 equals system 3 of count=50 (the docstring: system i comes from
    the i-th spawned stream of the seed, whatever count is)."""
    assert libmss.random_systems(4, seed=5)[3].scene_text() == libmss.random_systems(50, seed=5)[3].scene_text()


def test_springs_form_a_connected_graph_without_duplicates() -> None:
    """Expected for each of 200 systems of 2 to 50 particles: one connected component, no spring
    joining a particle to itself, no pair twice, and round(1.2 n) springs clamped to [n - 1,
    n (n - 1) / 2] (the docstring; 1.2 is _systems.SPRINGS_PER_PARTICLE)."""
    assert _systems.SPRINGS_PER_PARTICLE == 1.2
    for w in libmss.random_systems(200, particles=(2, 50), seed=11):
        n = w.particle_count
        ends = np.sort(np.asarray(w.springs), axis=1)
        assert components(n, ends) == 1
        assert np.all(ends[:, 0] != ends[:, 1])
        assert len({tuple(e) for e in ends.tolist()}) == len(ends)
        assert w.spring_count == min(max(round(1.2 * n), n - 1), n * (n - 1) // 2)


def test_particles_inside_the_walls_with_the_margin() -> None:
    """Expected: every particle of 100 systems at least the margin (default 2 x the radius, the
    docstring) inside the default walls, libmss.SETTINGS' (-1, -1, 1, 1), and inside_walls() true;
    with walls (-3, -2, 3, 2) and margin 0.5 every particle is in [-2.5, 2.5] x [-1.5, 1.5]."""
    margin = 2 * libmss.DEFAULT_PARTICLE_RADIUS
    xmin, ymin, xmax, ymax = DEFAULTS["walls"]
    assert (xmin, ymin, xmax, ymax) == (-1.0, -1.0, 1.0, 1.0)
    for w in libmss.random_systems(100, particles=(5, 50), seed=2):
        p = np.asarray(w.positions)
        assert tuple(w.walls) == (xmin, ymin, xmax, ymax) and w.inside_walls()
        assert np.all(p >= [xmin + margin, ymin + margin]) and np.all(p <= [xmax - margin, ymax - margin])
    for w in libmss.random_systems(20, seed=2, walls=(-3.0, -2.0, 3.0, 2.0), margin=0.5):
        p = np.asarray(w.positions)
        assert np.all(np.abs(p) <= [2.5, 1.5])


def test_the_library_defaults_and_derived_springs() -> None:
    """Expected: every particle of the library's default mass and radius (DEFAULT_PARTICLE_MASS,
    DEFAULT_PARTICLE_RADIUS: 0.01 kg, 0.02 m), restitution, gravity, damping and stiffness K at
    libmss.SETTINGS' defaults (0.75, (0, -9.8), 0, 0, 1), nothing nailed, every spring derived
    (k = K / l, docs/physics.md 1.4), and each rest length its initial length times a factor in
    [0.8, 1.2] (_systems.REST_SCALE)."""
    assert _systems.REST_SCALE == (0.8, 1.2)
    for w in libmss.random_systems(50, particles=(5, 20), seed=4):
        assert np.all(np.asarray(w.masses) == libmss.DEFAULT_PARTICLE_MASS)
        assert np.all(np.asarray(w.radii) == libmss.DEFAULT_PARTICLE_RADIUS)
        for name in ("restitution", "gravity", "point_damping", "spring_damping", "stiffness"):
            assert getattr(w, name) == DEFAULTS[name], name
        assert not np.any(np.asarray(w.nailed))
        assert np.all(np.asarray(w.derived))
        p, ends = np.asarray(w.positions), np.asarray(w.springs)
        scale = np.asarray(w.rest_lengths) / np.linalg.norm(p[ends[:, 1]] - p[ends[:, 0]], axis=1)
        assert np.all((scale >= 0.8) & (scale <= 1.2))


def test_velocities_are_normal_with_the_speed_as_std() -> None:
    """Expected: over 2000 systems of 5 particles (20000 velocity components) the components have
    mean 0 and standard deviation 0.5 m/s (_systems.SPEED) within 0.02, about 6 standard errors of
    each (0.5 / sqrt(20000) = 0.0035 for the mean, 0.5 / sqrt(40000) = 0.0025 for the std); with
    speed=0 every velocity is 0."""
    v = np.concatenate([np.asarray(w.velocities) for w in libmss.random_systems(2000, seed=9)]).ravel()
    assert v.size == 20000
    assert abs(v.mean()) < 0.02 and abs(v.std() - 0.5) < 0.02
    assert all(not np.any(np.asarray(w.velocities)) for w in libmss.random_systems(5, speed=0.0))


def test_particle_range_covers_both_ends() -> None:
    """Expected: with particles=(3, 6) every count is in [3, 6] and, over 200 systems, each of 3, 4, 5
    and 6 occurs (the docstring: both ends included; each has probability 1/4, so missing one has
    probability about 4 (3/4)^200, below 1e-24)."""
    counts = {w.particle_count for w in libmss.random_systems(200, particles=(3, 6), seed=6)}
    assert counts == {3, 4, 5, 6}


def test_the_systems_step() -> None:
    """Expected: 5 systems stepped 1000 frames of 1 ms (the benchmark's steps) stay finite and
    inside their walls (the wall rule keeps every particle in the box, docs/physics.md 3)."""
    for w in libmss.random_systems(5, seed=3):
        w.substeps = 1
        for _ in range(1000):
            w.step(0.001)
        assert np.all(np.isfinite(np.asarray(w.positions))) and w.inside_walls()


@pytest.mark.parametrize("kwargs, error, named", [
    ({"count": 0}, ValueError, "count must be >= 1, got 0"),
    ({"count": 2.5}, TypeError, "count must be an integer, got 2.5"),
    ({"count": 1, "particles": 1}, ValueError, "particles must be >= 2, got 1"),
    ({"count": 1, "particles": (6, 5)}, ValueError, "lo <= hi, got (6, 5)"),
    ({"count": 1, "particles": (1, 5)}, ValueError, "particles' lo must be >= 2, got 1"),
    ({"count": 1, "particles": "five"}, TypeError, "got 'five'"),
    ({"count": 1, "speed": -1.0}, ValueError, "speed must be a finite number >= 0, got -1.0"),
    ({"count": 1, "speed": float("nan")}, ValueError, "speed must be a finite number >= 0, got nan"),
    ({"count": 1, "springs_per_particle": -0.5}, ValueError, "springs_per_particle must be a finite number >= 0, got -0.5"),
    ({"count": 1, "rest_scale": (1.2, 0.8)}, ValueError, "rest_scale needs 0 < lo <= hi, got (1.2, 0.8)"),
    ({"count": 1, "margin": 0.01}, ValueError, "larger than the particle radius 0.02 m, got 0.01"),
    ({"count": 1, "margin": 1.5}, ValueError, "margin 1.5 leaves no room inside the walls"),
])
def test_bad_arguments_are_refused_with_the_value_named(kwargs, error, named) -> None:
    """Expected: the error class and a message naming the refused value (the docstring's Raises)."""
    with pytest.raises(error, match="^random_systems: .*" + re.escape(named)):
        libmss.random_systems(**kwargs)

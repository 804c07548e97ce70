# SPDX-License-Identifier: MIT
"""Scenes and helpers shared by the Python tests (a distinct name: tests/ has other suites)."""

from __future__ import annotations

import numpy as np

import libmss

#: The default scene's frame step: 60 Hz (the course's frame rate).
FRAME = 1.0 / 60.0


def one_spring(k: float, m: float, rest: float = 1.0, stretch: float = 0.0, integrator: str = "semi_implicit",
               **options: object) -> libmss.World:
    """A mass m on a spring k: particle 0 nailed at the origin, particle 1 at (rest + stretch, 0).

    No gravity and no walls unless given, so the free particle moves along x
    only and the model problem of docs/physics.md (section 1.7) holds with
    omega = sqrt(k / m) (the other end never moves).
    """
    settings: dict = dict(gravity=(0.0, 0.0), walls=None, integrator=integrator)
    settings.update(options)
    w = libmss.World(10, **settings)
    w.add_particle(0.0, 0.0, mass=m, nailed=True)
    w.add_particle(rest + stretch, 0.0, mass=m)
    w.add_spring(0, 1, stiffness=k, rest_length=rest)
    return w


def spring_lengths(w: libmss.World) -> np.ndarray:
    """Current length L of every spring, m."""
    ends = w.springs
    p = w.positions
    return np.linalg.norm(p[ends[:, 1]] - p[ends[:, 0]], axis=1)

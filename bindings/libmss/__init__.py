# SPDX-License-Identifier: MIT
"""libmss: a small, fast, exact 2D mass-spring simulation library (Python bindings).

The C core is compiled into the private extension ``libmss._libmss``; this
package re-exports it and adds ready-made scene builders, and
:func:`random_systems`, random spring systems in a box.

>>> import libmss
>>> w = libmss.default_scene()          # the specification's hanging chain
>>> w.step(1 / 60, substeps=1)
1
>>> w.positions.shape                   # a no-copy view of the C array
(5, 2)

Errors: every C status code is raised as a subclass of :class:`Error` with the
C library's message, which names what was refused and its value (the text of
``w.last_error`` and :func:`last_error`): :class:`BadValueError` (also a ``ValueError``),
:class:`BadIndexError` (also an ``IndexError``), :class:`CapacityError`,
:class:`UnstableError`, :class:`StateError` (also a ``RuntimeError``),
:class:`OutOfMemoryError` (also a ``MemoryError``), and for scene files
:class:`SceneFormatError` (also a ``ValueError``) and :class:`SceneFileError`
(also an ``OSError``).

Settings: every row of the C library's settings table is a ``World()``
keyword and a property of the same name; :data:`SETTINGS` lists them with
their defaults (the course's values) and ranges.

Running: ``w.run(frames, dt, substeps)`` steps and records positions, velocities,
energies and sub-steps as numpy arrays (a :class:`Recording`); ``libmss.plot``
draws worlds, energies and animations (matplotlib, the ``libmss[plot]`` extra).
Many worlds at once: ``libmss.rollout(world, frames, ...)`` steps B copies (from B starting
states, or B settings: ``params``) or B worlds on every core, or on a Dask cluster
(``client=``), into numpy arrays (a :class:`Rollout`); ``libmss.dataset`` streams them to disk.
Pickle, ``copy`` and ``deepcopy`` carry a whole world bit for bit: its scene and settings,
its initial scene and its backup (docs/python.md, "Copies and pickles").

Scene files: ``w.save(path)`` and ``libmss.load(path)`` (docs/scene-format.md).
Edit history: ``w.undo()`` / ``w.redo()``. The specification's B and U are
``w.backup()`` / ``w.restore_backup()``, and its I is ``w.restore_initial()``.
"""

from ._libmss import (
    DEFAULT_PARTICLE_MASS,
    DEFAULT_PARTICLE_RADIUS,
    FRAME_DT_DEFAULT,
    INTEGRATORS,
    MAX_SUBSTEPS,
    SETTINGS,
    AutoInfo,
    BadIndexError,
    BadValueError,
    CapacityError,
    Energy,
    Error,
    HistoryInfo,
    OutOfMemoryError,
    ParticleRemoval,
    SceneFileError,
    SceneFormatError,
    SolverInfo,
    StateError,
    UnstableError,
    World,
    __version__,
    last_error,
    load,
    load_text,
    result_message,
)
from . import dataset
from ._rollout import Rollout, rollout
from ._run import Recording
from ._scenes import (
    DEFAULT_ASPECT,
    add_chain,
    add_cloth,
    add_rope,
    benchmark_grid,
    benchmark_grid_walls,
    default_scene,
)
from ._systems import random_systems

__all__ = [
    "DEFAULT_ASPECT",
    "DEFAULT_PARTICLE_MASS",
    "DEFAULT_PARTICLE_RADIUS",
    "FRAME_DT_DEFAULT",
    "INTEGRATORS",
    "SETTINGS",
    "BadIndexError",
    "BadValueError",
    "CapacityError",
    "AutoInfo",
    "Energy",
    "HistoryInfo",
    "SolverInfo",
    "Recording",
    "Rollout",
    "Error",
    "OutOfMemoryError",
    "ParticleRemoval",
    "SceneFileError",
    "SceneFormatError",
    "StateError",
    "UnstableError",
    "World",
    "__version__",
    "add_chain",
    "add_cloth",
    "add_rope",
    "benchmark_grid",
    "benchmark_grid_walls",
    "dataset",
    "default_scene",
    "random_systems",
    "load",
    "load_text",
    "result_message",
    "rollout",
    "last_error",
    "MAX_SUBSTEPS",
]


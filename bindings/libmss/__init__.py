"""libmss: a small, fast, exact 2D mass-spring simulation library (Python bindings).

The C core is compiled into the private extension ``libmss._libmss``; this
package re-exports it and adds ready-made scene builders.

>>> import libmss
>>> w = libmss.default_scene()          # the specification's hanging chain
>>> w.step(1 / 60, substeps=1)
1
>>> w.positions.shape                   # a no-copy view of the C array
(8, 2)

Errors: every C status code is raised as a subclass of :class:`Error` with the
C library's message: :class:`BadValueError` (also a ``ValueError``),
:class:`BadIndexError` (also an ``IndexError``), :class:`CapacityError`,
:class:`UnstableError`, :class:`StateError` (also a ``RuntimeError``) and
:class:`OutOfMemoryError` (also a ``MemoryError``).
"""

from ._libmss import (
    DEFAULT_PARTICLE_MASS,
    DEFAULT_PARTICLE_RADIUS,
    INTEGRATORS,
    BadIndexError,
    BadValueError,
    CapacityError,
    Energy,
    Error,
    OutOfMemoryError,
    StateError,
    UnstableError,
    World,
    __version__,
    result_message,
)
from ._scenes import (
    DEFAULT_ASPECT,
    add_chain,
    add_cloth,
    add_rope,
    default_scene,
)

__all__ = [
    "DEFAULT_ASPECT",
    "DEFAULT_PARTICLE_MASS",
    "DEFAULT_PARTICLE_RADIUS",
    "INTEGRATORS",
    "BadIndexError",
    "BadValueError",
    "CapacityError",
    "Energy",
    "Error",
    "OutOfMemoryError",
    "StateError",
    "UnstableError",
    "World",
    "__version__",
    "add_chain",
    "add_cloth",
    "add_rope",
    "default_scene",
    "result_message",
]

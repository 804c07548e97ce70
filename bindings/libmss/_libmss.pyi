"""Type stubs of the compiled core libmss._libmss (see its docstrings for the physics)."""

import os
from typing import Dict, Literal, NamedTuple, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._run import Recording

__version__: str
INTEGRATORS: Tuple[str, ...]
DEFAULT_PARTICLE_MASS: float
DEFAULT_PARTICLE_RADIUS: float
SETTINGS: Tuple[Dict[str, object], ...]

IntegratorName = Literal["semi_implicit", "modified_euler", "euler", "verlet", "implicit", "rk4"]
WallContactName = Literal["clamp", "exact"]
Walls = Tuple[float, float, float, float]
ArrayLike = npt.ArrayLike

class Error(Exception):
    """Base class of every libmss error; `code` and `name` are the C status code."""

    code: int
    name: str

class BadValueError(Error, ValueError): ...
class BadIndexError(Error, IndexError): ...
class CapacityError(Error): ...
class UnstableError(Error): ...
class StateError(Error, RuntimeError): ...
class OutOfMemoryError(Error, MemoryError): ...
class SceneFormatError(Error, ValueError): ...
class SceneFileError(Error, OSError): ...

PathLike = Union[str, "os.PathLike[str]"]

def result_message(code: int) -> str: ...

class Energy:
    """Energies of a world's state in J."""

    @property
    def kinetic(self) -> float: ...
    @property
    def gravity(self) -> float: ...
    @property
    def spring(self) -> float: ...
    @property
    def total(self) -> float: ...

class ParticleRemoval(NamedTuple):
    """What World.remove_particle moved: one row per index before the call, holding its new index or -1."""

    particle_map: npt.NDArray[np.int32]
    spring_map: npt.NDArray[np.int32]

class World:
    """A 2D mass-spring world of fixed capacity (SI units)."""

    # one keyword per row of the settings table (libmss.SETTINGS), with C's defaults;
    # tests/python/test_python_settings.py checks this list against the table
    def __init__(
        self,
        capacity: Optional[int] = None,
        *,
        particle_capacity: int = 1024,
        spring_capacity: Optional[int] = None,
        gravity: Tuple[float, float] = (0.0, -9.8),
        has_walls: bool = True,
        walls: Optional[Walls] = (-1.0, -1.0, 1.0, 1.0),
        restitution: float = 0.75,
        contact_epsilon: float = 1e-6,
        friction: float = 0.0,
        wall_contact: WallContactName = "clamp",
        integrator: IntegratorName = "semi_implicit",
        point_damping: float = 0.0,
        spring_damping: float = 0.0,
        stiffness: float = 1.0,
        drag_stiffness: float = 5.0,
        substeps: int = 1,
        auto_substeps: bool = False,
        threads: int = 1,
    ) -> None: ...
    # counts and capacities
    @property
    def particle_count(self) -> int: ...
    @property
    def spring_count(self) -> int: ...
    @property
    def capacity(self) -> int: ...
    # state views: no copy, writable; assigning writes in place
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @positions.setter
    def positions(self, value: ArrayLike) -> None: ...
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...
    @velocities.setter
    def velocities(self, value: ArrayLike) -> None: ...
    @property
    def masses(self) -> npt.NDArray[np.float64]: ...
    @masses.setter
    def masses(self, value: ArrayLike) -> None: ...
    @property
    def radii(self) -> npt.NDArray[np.float64]: ...
    @radii.setter
    def radii(self, value: ArrayLike) -> None: ...
    @property
    def nailed(self) -> npt.NDArray[np.bool_]: ...
    @nailed.setter
    def nailed(self, value: ArrayLike) -> None: ...
    # spring views: read-only
    @property
    def springs(self) -> npt.NDArray[np.int32]: ...
    @property
    def rest_lengths(self) -> npt.NDArray[np.float64]: ...
    @property
    def stiffnesses(self) -> npt.NDArray[np.float64]: ...
    @property
    def derived(self) -> npt.NDArray[np.bool_]: ...
    # settings: one property per row of the settings table (the capacities read-only)
    @property
    def particle_capacity(self) -> int: ...
    @property
    def spring_capacity(self) -> int: ...
    gravity: Tuple[float, float]
    has_walls: bool
    walls: Optional[Walls]
    restitution: float
    contact_epsilon: float
    friction: float
    wall_contact: str
    integrator: str
    point_damping: float
    spring_damping: float
    stiffness: float
    drag_stiffness: float
    substeps: int
    auto_substeps: bool
    threads: int
    def set_energy_guard(self, on: bool = True, factor: float = 10.0) -> None: ...
    # building
    def add_particle(
        self,
        x: float,
        y: float,
        mass: float = 0.01,
        radius: float = 0.02,
        nailed: bool = False,
        vx: float = 0.0,
        vy: float = 0.0,
    ) -> int: ...
    def add_particles(
        self,
        positions: ArrayLike,
        velocities: Optional[ArrayLike] = None,
        mass: Optional[ArrayLike] = 0.01,
        radius: Optional[ArrayLike] = 0.02,
        nailed: Optional[ArrayLike] = False,
    ) -> range: ...
    def add_spring(
        self, i: int, j: int, stiffness: Optional[float] = None, rest_length: Optional[float] = None
    ) -> int: ...
    def add_springs(
        self, ends: ArrayLike, stiffness: Optional[ArrayLike] = None, rest_length: Optional[ArrayLike] = None
    ) -> range: ...
    def set_spring(self, s: int, rest_length: Optional[float] = None, stiffness: Optional[float] = None) -> None: ...
    # removing (one edit each; what stays keeps its order, indices above move down)
    def remove_particle(self, i: int) -> ParticleRemoval:
        """Remove particle i and every spring attached to it; the maps give each old index's new one, or -1.

        Raises BadIndexError (naming i and the count) and StateError while dragging."""
    def remove_spring(self, j: int) -> npt.NDArray[np.int32]:
        """Remove spring j; returns spring_map (old index -> new index, or -1).

        Raises BadIndexError (naming j and the count) and StateError while dragging."""
    # stepping
    def step(
        self,
        dt: float,
        substeps: Union[int, Literal["auto"], None] = None,
        *,
        safety: float = 0.9,
        max_substeps: int = 1000,
    ) -> int: ...
    def run(
        self,
        frames: int,
        dt: float = ...,
        substeps: Union[int, Literal["auto"]] = 1,
        *,
        record: Tuple[str, ...] = ...,
        every: int = 1,
        progress: bool = False,
        safety: Optional[float] = None,
        max_substeps: Optional[int] = None,
    ) -> Recording: ...
    def max_stable_dt(self) -> float: ...
    def omega_max(self) -> float: ...
    def solver_info(self) -> Dict[str, Union[int, float, bool]]: ...
    # editing
    def pick(self, x: float, y: float, radius: float = 0.25) -> Optional[int]: ...
    def pick_spring(self, x: float, y: float, radius: float = 0.25) -> Optional[int]:
        """The spring whose segment is nearest (x, y) within radius m (ties: the lower index), or None."""
    def nail(self, i: int) -> None: ...
    def unnail(self, i: int) -> None: ...
    def toggle_nail(self, i: int) -> None: ...
    def remove_all_nails(self) -> None: ...
    def begin_drag(self, i: int, x: float, y: float) -> None: ...
    def drag_to(self, x: float, y: float) -> None: ...
    def end_drag(self) -> None: ...
    @property
    def drag_target(self) -> Optional[int]: ...
    def backup(self) -> None: ...
    def restore_backup(self) -> None: ...
    @property
    def has_backup(self) -> bool: ...
    def add_default_chain(self) -> int: ...
    def mark_initial(self) -> None: ...
    def restore_initial(self) -> None: ...
    def initialize(self) -> None:
        """Deprecated: restore_initial()."""
    # observing
    def energy(self) -> Energy: ...
    def state_hash(self) -> int: ...
    def inside_walls(self) -> bool: ...
    # scene files
    def save(self, path: PathLike) -> None: ...
    def scene_text(self) -> str: ...
    def load_into(self, path: PathLike) -> None: ...
    # edit history
    def undo(self) -> None: ...
    def redo(self) -> None: ...
    def undo_edit(self) -> None:
        """Deprecated: undo()."""
    def redo_edit(self) -> None:
        """Deprecated: redo()."""
    def clear_history(self) -> None: ...
    def set_history_limits(self, max_levels: int = 256, max_bytes: int = 67108864) -> None: ...
    @property
    def history_recording(self) -> bool: ...
    @history_recording.setter
    def history_recording(self, on: bool) -> None: ...
    @property
    def history(self) -> Dict[str, Union[int, bool]]: ...

def load(path: PathLike) -> World: ...
def load_text(text: str) -> World: ...
def _step_loop(world: World, dt: float, substeps: int, count: int) -> None: ...

# SPDX-License-Identifier: MIT
"""Every C error path, raised as a Python exception with the C message, and the world unchanged.

The header's promise: "on any error the world is left exactly as it was". Each case compares
w.state_hash() (mss_world_hash: counts, every state and spring array, parameters, drag, backup)
before and after the failing call.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import pytest

import libmss

Case = Callable[[libmss.World], object]


def dragging(w: libmss.World) -> libmss.World:
    """Dragging the chain's end, particle 4; the anchor becomes particle 5."""
    w.begin_drag(4, 0.9, 0.9)
    return w


def full(w: libmss.World) -> libmss.World:
    """A world at its capacity of 5 particles and 4 springs (the default scene, exactly)."""
    return libmss.default_scene(capacity=5, spring_capacity=4)


def nan_velocity(w: libmss.World) -> libmss.World:
    """A NaN written through the velocity view, which C cannot stop; step must refuse it."""
    w.velocities[3, 1] = np.nan
    return w


# (id, setup, failing call, exception class, C name)
CASES = [
    # particles
    ("particle mass 0", None, lambda w: w.add_particle(0, 0, mass=0.0), libmss.BadValueError, "MSS_ERR_BAD_MASS"),
    ("particle mass nan", None, lambda w: w.add_particle(0, 0, mass=np.nan), libmss.BadValueError, "MSS_ERR_BAD_MASS"),
    ("particle radius < 0", None, lambda w: w.add_particle(0, 0, radius=-1.0), libmss.BadValueError,
     "MSS_ERR_BAD_RADIUS"),
    ("particle x nan", None, lambda w: w.add_particle(np.nan, 0), libmss.BadValueError, "MSS_ERR_NOT_FINITE"),
    ("particle vy inf", None, lambda w: w.add_particle(0, 0, vy=np.inf), libmss.BadValueError,
     "MSS_ERR_NOT_FINITE"),
    ("particle world full", full, lambda w: w.add_particle(0, 0), libmss.CapacityError, "MSS_ERR_FULL"),
    ("particle while dragging", dragging, lambda w: w.add_particle(0, 0), libmss.StateError,
     "MSS_ERR_DRAG_ACTIVE"),
    ("particles one bad mass", None, lambda w: w.add_particles([[0, 0], [1, 1]], mass=[1.0, -1.0]),
     libmss.BadValueError, "MSS_ERR_BAD_MASS"),
    ("particles over capacity", full, lambda w: w.add_particles(np.zeros((2, 2))), libmss.CapacityError,
     "MSS_ERR_FULL"),
    # springs
    ("spring index -1", None, lambda w: w.add_spring(-1, 2), libmss.BadIndexError, "MSS_ERR_BAD_INDEX"),
    ("spring index 5", None, lambda w: w.add_spring(0, 5), libmss.BadIndexError, "MSS_ERR_BAD_INDEX"),
    ("spring index 2**40", None, lambda w: w.add_spring(0, 2**40), libmss.BadIndexError, "MSS_ERR_BAD_INDEX"),
    ("spring self", None, lambda w: w.add_spring(3, 3), libmss.BadValueError, "MSS_ERR_SELF_SPRING"),
    ("spring duplicate", None, lambda w: w.add_spring(1, 2), libmss.BadValueError, "MSS_ERR_DUPLICATE"),
    ("spring duplicate reversed", None, lambda w: w.add_spring(2, 1), libmss.BadValueError, "MSS_ERR_DUPLICATE"),
    ("spring negative rest", None, lambda w: w.add_spring(0, 2, rest_length=-0.1), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    ("spring negative k", None, lambda w: w.add_spring(0, 2, stiffness=-1.0), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    ("spring nan rest", None, lambda w: w.add_spring(0, 2, rest_length=np.nan), libmss.BadValueError,
     "MSS_ERR_NOT_FINITE"),
    ("spring zero length derived", None, lambda w: w.add_spring(0, 2, rest_length=0.0), libmss.BadValueError,
     "MSS_ERR_ZERO_LENGTH"),
    ("spring world full", full, lambda w: w.add_spring(0, 2), libmss.CapacityError, "MSS_ERR_FULL"),
    ("spring while dragging", dragging, lambda w: w.add_spring(0, 2), libmss.StateError, "MSS_ERR_DRAG_ACTIVE"),
    ("springs duplicate in batch", None, lambda w: w.add_springs([[0, 2], [2, 0]]), libmss.BadValueError,
     "MSS_ERR_DUPLICATE"),
    ("springs one bad index", None, lambda w: w.add_springs([[0, 2], [0, 99]]), libmss.BadIndexError,
     "MSS_ERR_BAD_INDEX"),
    ("springs over capacity", full, lambda w: w.add_springs([[0, 2]]), libmss.CapacityError, "MSS_ERR_FULL"),
    ("set_spring index", None, lambda w: w.set_spring(4, rest_length=0.1), libmss.BadIndexError,
     "MSS_ERR_BAD_INDEX"),
    ("set_spring negative rest", None, lambda w: w.set_spring(0, rest_length=-1.0), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    # parameters
    ("stiffness 0", None, lambda w: setattr(w, "stiffness", 0.0), libmss.BadValueError, "MSS_ERR_BAD_VALUE"),
    ("stiffness nan", None, lambda w: setattr(w, "stiffness", np.nan), libmss.BadValueError, "MSS_ERR_NOT_FINITE"),
    ("point damping < 0", None, lambda w: setattr(w, "point_damping", -0.01), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    ("spring damping inf", None, lambda w: setattr(w, "spring_damping", np.inf), libmss.BadValueError,
     "MSS_ERR_NOT_FINITE"),
    ("restitution > 1", None, lambda w: setattr(w, "restitution", 1.5), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    ("walls inverted", None, lambda w: setattr(w, "walls", (1.0, 1.0, -1.0, -1.0)), libmss.BadValueError,
     "MSS_ERR_BAD_WALLS"),
    ("walls nan", None, lambda w: setattr(w, "walls", (np.nan, -1.0, 1.0, 1.0)), libmss.BadValueError,
     "MSS_ERR_BAD_WALLS"),
    ("integrator unknown", None, lambda w: setattr(w, "integrator", "leapfrog"), libmss.BadValueError,
     "MSS_ERR_BAD_INTEGRATOR"),
    ("gravity nan", None, lambda w: setattr(w, "gravity", (0.0, np.nan)), libmss.BadValueError,
     "MSS_ERR_NOT_FINITE"),
    ("contact epsilon < 0", None, lambda w: setattr(w, "contact_epsilon", -1e-3), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    ("drag stiffness 0", None, lambda w: setattr(w, "drag_stiffness", 0.0), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    # k D^2 = 3e307 * 8 overflows in the default box (D = 2 sqrt(2) m)
    ("drag stiffness energy", None, lambda w: setattr(w, "drag_stiffness", 3e307), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    ("energy guard factor 1", None, lambda w: w.set_energy_guard(True, 1.0), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    # stepping
    ("step dt 0", None, lambda w: w.step(0.0), libmss.BadValueError, "MSS_ERR_BAD_STEP"),
    ("step dt < 0", None, lambda w: w.step(-0.01), libmss.BadValueError, "MSS_ERR_BAD_STEP"),
    ("step dt nan", None, lambda w: w.step(np.nan), libmss.BadValueError, "MSS_ERR_BAD_STEP"),
    ("step substeps 0", None, lambda w: w.step(0.01, 0), libmss.BadValueError, "MSS_ERR_BAD_STEP"),
    ("step substeps 2**40", None, lambda w: w.step(0.01, 2**40), libmss.BadValueError, "MSS_ERR_BAD_STEP"),
    ("step auto safety 0", None, lambda w: w.step(0.01, "auto", safety=0.0), libmss.BadValueError,
     "MSS_ERR_BAD_VALUE"),
    ("step auto cap", None, lambda w: w.step(10.0, "auto", max_substeps=2), libmss.UnstableError,
     "MSS_ERR_SUBSTEP_CAP"),
    ("step bad state", nan_velocity, lambda w: w.step(0.01), libmss.BadValueError, "MSS_ERR_BAD_STATE"),
    ("step auto bad state", nan_velocity, lambda w: w.step(0.01, "auto"), libmss.BadValueError,
     "MSS_ERR_BAD_STATE"),
    # editing
    ("pick radius < 0", None, lambda w: w.pick(0, 0, -1.0), libmss.BadValueError, "MSS_ERR_BAD_VALUE"),
    ("pick nan", None, lambda w: w.pick(np.nan, 0, 0.1), libmss.BadValueError, "MSS_ERR_NOT_FINITE"),
    ("nail index", None, lambda w: w.nail(5), libmss.BadIndexError, "MSS_ERR_BAD_INDEX"),
    ("unnail index", None, lambda w: w.unnail(-1), libmss.BadIndexError, "MSS_ERR_BAD_INDEX"),
    ("toggle index", None, lambda w: w.toggle_nail(100), libmss.BadIndexError, "MSS_ERR_BAD_INDEX"),
    ("nail the drag anchor", dragging, lambda w: w.unnail(5), libmss.StateError, "MSS_ERR_DRAG_ANCHOR"),
    ("begin drag twice", dragging, lambda w: w.begin_drag(3, 0, 0), libmss.StateError, "MSS_ERR_DRAG_ACTIVE"),
    ("begin drag index", None, lambda w: w.begin_drag(5, 0, 0), libmss.BadIndexError, "MSS_ERR_BAD_INDEX"),
    ("begin drag nan", None, lambda w: w.begin_drag(3, np.nan, 0), libmss.BadValueError, "MSS_ERR_NOT_FINITE"),
    ("drag_to without drag", None, lambda w: w.drag_to(0, 0), libmss.StateError, "MSS_ERR_NO_DRAG"),
    ("drag_to nan", dragging, lambda w: w.drag_to(0, np.inf), libmss.BadValueError, "MSS_ERR_NOT_FINITE"),
    ("end_drag without drag", None, lambda w: w.end_drag(), libmss.StateError, "MSS_ERR_NO_DRAG"),
    ("undo before backup", None, lambda w: w.restore_backup(), libmss.StateError, "MSS_ERR_NO_BACKUP"),
    ("backup while dragging", dragging, lambda w: w.backup(), libmss.StateError, "MSS_ERR_DRAG_ACTIVE"),
    ("undo while dragging", dragging, lambda w: w.restore_backup(), libmss.StateError, "MSS_ERR_DRAG_ACTIVE"),
    ("initialize while dragging", dragging, lambda w: w.restore_initial(), libmss.StateError, "MSS_ERR_DRAG_ACTIVE"),
]

BUILTIN = {libmss.BadValueError: ValueError, libmss.BadIndexError: IndexError, libmss.StateError: RuntimeError,
           libmss.CapacityError: libmss.Error, libmss.UnstableError: libmss.Error}


@pytest.mark.parametrize("setup, call, kind, name", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_error_raises_with_the_c_message_and_leaves_the_world_unchanged(
    scene: libmss.World, setup, call: Case, kind: type, name: str
) -> None:
    """Each C status code becomes its exception class (a libmss.Error, and ValueError / IndexError /
    RuntimeError where that fits) whose message starts with mss_result_string's text; code and name
    are the C ones; the world hash is the same before and after."""
    w = setup(scene) if setup else scene
    before = w.state_hash()
    with pytest.raises(kind) as info:
        call(w)
    error = info.value
    assert isinstance(error, libmss.Error) and isinstance(error, BUILTIN[kind])
    assert error.name == name
    assert str(error).startswith(libmss.result_message(error.code))
    assert w.state_hash() == before


def test_unstable_step_restores_the_state_before_the_call() -> None:
    """UnstableError keeps the state from before the failing step (MSS_ERR_UNSTABLE): a stiff spring
    (omega h = 10 / 6 * 1e2 >> 2) with the energy guard on; hash and arrays equal the pre-step ones."""
    w = libmss.World(4, gravity=(0.0, 0.0), walls=None)
    w.add_particle(0.0, 0.0, mass=0.01, nailed=True)
    w.add_particle(0.1, 0.0, mass=0.01, vx=1.0)
    w.add_spring(0, 1, stiffness=1e6)
    w.set_energy_guard(True, 10.0)
    w.mark_initial()
    before = w.state_hash()
    with pytest.raises(libmss.UnstableError) as info:
        w.step(1 / 60)
    assert info.value.name == "MSS_ERR_UNSTABLE"
    assert w.state_hash() == before
    assert w.positions[1].tolist() == [0.1, 0.0] and w.velocities[1].tolist() == [1.0, 0.0]


def test_first_step_that_fails_leaves_the_world_unchanged() -> None:
    """The same failing step on a world never stepped nor marked: the header promises the world is
    left exactly as it was on any error, which includes whether an initial scene is recorded
    (mss_world_step records it on the first step; the hash covers that flag)."""
    w = libmss.World(4, gravity=(0.0, 0.0), walls=None)
    w.add_particle(0.0, 0.0, mass=0.01, nailed=True)
    w.add_particle(0.1, 0.0, mass=0.01, vx=1.0)
    w.add_spring(0, 1, stiffness=1e6)
    w.set_energy_guard(True, 10.0)
    before = w.state_hash()
    with pytest.raises(libmss.UnstableError):
        w.step(1 / 60)
    assert w.state_hash() == before


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"capacity": 0}, "MSS_ERR_BAD_VALUE"),
        ({"capacity": -5}, "MSS_ERR_BAD_VALUE"),
        ({"capacity": 2**40}, "MSS_ERR_BAD_VALUE"),
        ({"spring_capacity": -1}, "MSS_ERR_BAD_VALUE"),
        ({"restitution": -0.1}, "MSS_ERR_BAD_VALUE"),
        ({"stiffness": 0.0}, "MSS_ERR_BAD_VALUE"),
        ({"point_damping": -1.0}, "MSS_ERR_BAD_VALUE"),
        ({"walls": (0.0, 0.0, 0.0, 1.0)}, "MSS_ERR_BAD_WALLS"),
        ({"gravity": (np.inf, 0.0)}, "MSS_ERR_NOT_FINITE"),
        ({"integrator": "midpoint"}, "MSS_ERR_BAD_INTEGRATOR"),
        ({"drag_stiffness": 3e307}, "MSS_ERR_BAD_VALUE"),
    ],
)
def test_world_creation_errors(kwargs: dict, name: str) -> None:
    """mss_world_create's checks (capacity in [1, 2^31/4], restitution in [0, 1], K > 0, damping >= 0,
    walls with xmin < xmax and ymin < ymax, finite values, a known integrator, and with walls a drag
    stiffness whose energy k D^2 in the box, D its diagonal, stays finite: 3e307 * 8 does not) as
    BadValueError."""
    with pytest.raises(libmss.BadValueError) as info:
        libmss.World(**kwargs)
    assert info.value.name == name
    assert str(info.value).startswith(libmss.result_message(info.value.code))


def test_python_level_type_errors() -> None:
    """Arguments of the wrong type are TypeErrors before C is called: substeps must be an int or
    'auto', integrator a string, ends integers, walls four numbers or None."""
    w = libmss.default_scene()
    with pytest.raises(TypeError):
        w.step(0.01, "fast")
    with pytest.raises(TypeError):
        w.integrator = 1  # type: ignore[assignment]
    with pytest.raises(TypeError):
        w.add_springs([[0.5, 2.0]])
    with pytest.raises(TypeError):
        w.walls = (1.0, 2.0)  # type: ignore[assignment]
    with pytest.raises(ValueError):
        w.add_particles(np.zeros((3, 3)))


def test_error_hierarchy_is_catchable_by_base_and_builtin() -> None:
    """libmss.Error catches every libmss error; the builtin bases make ordinary handlers work."""
    assert issubclass(libmss.BadValueError, ValueError)
    assert issubclass(libmss.BadIndexError, IndexError)
    assert issubclass(libmss.StateError, RuntimeError)
    assert issubclass(libmss.OutOfMemoryError, MemoryError)
    for cls in (libmss.BadValueError, libmss.BadIndexError, libmss.CapacityError, libmss.UnstableError,
                libmss.StateError, libmss.OutOfMemoryError):
        assert issubclass(cls, libmss.Error) and cls.__module__ == "libmss"
    assert not issubclass(libmss.CapacityError, ValueError)
    assert libmss.result_message(9) == "the world is full: create it with a larger capacity"


def test_error_message_with_bytes_from_a_file_still_raises_the_libmss_error(tmp_path):
    """A scene file line holding bytes that are not UTF-8 is quoted in the C
    message; the binding decodes it leniently, so the caller gets
    SceneFormatError (with its code), not a UnicodeDecodeError (found in review)."""
    path = tmp_path / "bad.mss"
    path.write_bytes(b"mss-scene 1\nfoo\xe9\xff 1\nend\n")
    with pytest.raises(libmss.SceneFormatError) as info:
        libmss.load(str(path))
    assert info.value.name == "MSS_ERR_FILE_FORMAT"
    assert ":2:" in str(info.value)


def test_add_particles_none_means_the_default_and_bad_flags_are_refused():
    """None for mass, radius or nailed means the default, as for velocities
    (a NaN from None used to nail every particle); a nailed flag that is not
    0 / 1 is refused and adds nothing (found in review)."""
    w = libmss.World(10)
    w.add_particles([[0.0, 0.0], [0.1, 0.0]], mass=None, radius=None, nailed=None)
    assert list(w.nailed) == [False, False]
    assert list(w.masses) == [libmss.DEFAULT_PARTICLE_MASS] * 2  # the course's 0.01 kg
    assert list(w.radii) == [libmss.DEFAULT_PARTICLE_RADIUS] * 2  # and 0.02 m
    before = w.state_hash()
    with pytest.raises(ValueError):
        w.add_particles([[0.2, 0.0]], nailed=0.5)
    assert w.state_hash() == before


def test_non_numbers_and_huge_counts_get_clear_errors_and_change_nothing():
    """Non-numbers for gravity or walls raise TypeError naming the setting, and a
    sub-step count past int64 is a BadValueError like any other bad count, not
    pybind11's RuntimeError (found in review); the world is unchanged."""
    w = libmss.World(10)
    w.add_particle(0.0, 0.5)
    before = w.state_hash()
    with pytest.raises(TypeError, match="gravity"):
        w.gravity = "ab"
    with pytest.raises(TypeError, match="gravity"):
        w.gravity = (1.0, None)
    with pytest.raises(TypeError, match="walls"):
        w.walls = (0.0, 0.0, "a", 1.0)
    with pytest.raises(libmss.BadValueError):
        w.step(0.01, 2**70)
    assert w.state_hash() == before

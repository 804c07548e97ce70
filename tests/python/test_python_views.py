# SPDX-License-Identifier: MIT
"""The numpy views of the C arrays: no copy, writable where the C API allows it, never dangling.

The C header promises state arrays that never move (capacity fixed at creation); the binding
gives each view the owning World as its numpy base.
"""

from __future__ import annotations

import gc
import weakref

import numpy as np
import pytest

import libmss

WRITABLE = {"positions": (2, np.float64), "velocities": (2, np.float64), "masses": (1, np.float64),
            "radii": (1, np.float64), "nailed": (1, np.bool_)}
READ_ONLY = {"springs": (2, np.int32), "rest_lengths": (1, np.float64), "stiffnesses": (1, np.float64),
             "derived": (1, np.bool_)}


@pytest.mark.parametrize("name", sorted({**WRITABLE, **READ_ONLY}))
def test_views_are_zero_copy_with_the_world_as_base(scene: libmss.World, name: str) -> None:
    """Every view borrows the C memory (OWNDATA false), is C-contiguous with the C type, and its base
    is the World itself, so it keeps the world alive; two reads share memory."""
    cols, dtype = {**WRITABLE, **READ_ONLY}[name]
    view = getattr(scene, name)
    rows = scene.particle_count if name in WRITABLE else scene.spring_count
    assert view.shape == ((rows, 2) if cols == 2 else (rows,))
    assert view.dtype == dtype
    assert not view.flags.owndata and view.flags.c_contiguous
    assert view.base is scene
    assert np.shares_memory(view, getattr(scene, name))
    assert view.flags.writeable == (name in WRITABLE)


def test_writes_through_positions_reach_c(scene: libmss.World) -> None:
    """A write into the view is a write into the C state: the C hash, the C energy (gravity
    potential m g y of particle 3 rises by 0.01 * 9.8 * 0.1) and the next step all see it."""
    before_hash = scene.state_hash()
    before = scene.energy().gravity
    scene.positions[3, 1] += 0.1
    assert scene.state_hash() != before_hash
    assert abs(scene.energy().gravity - before - 0.01 * 9.8 * 0.1) <= 1e-12
    scene.positions[0] = (0.2, 0.5)  # move the nailed particle by hand
    scene.step(1 / 60)
    assert scene.positions[0].tolist() == [0.2, 0.5]


def test_assigning_an_attribute_writes_in_place(scene: libmss.World) -> None:
    """w.velocities = array copies into the C array (as MuJoCo's bindings do), it does not rebind."""
    view = scene.velocities
    scene.velocities = np.full((5, 2), 0.5)
    assert np.all(view == 0.5)
    scene.masses = 0.02  # broadcast
    assert np.all(scene.masses == 0.02)
    with pytest.raises(ValueError):
        scene.positions = np.zeros((3, 2))  # wrong shape


def test_views_stay_valid_after_del_world() -> None:
    """A view keeps its world alive: after `del w` and a collection, the view still reads the state
    and writes to it; the world is freed only when the last view goes."""
    w = libmss.default_scene()
    positions = w.positions
    springs = w.springs
    ref = weakref.ref(w)
    expected = positions.copy()
    del w
    gc.collect()
    assert ref() is not None
    assert np.array_equal(positions, expected)
    positions[1, 0] = 0.123
    assert positions.base.positions[1, 0] == 0.123
    assert springs.tolist() == [[i, i + 1] for i in range(4)]
    del positions, springs
    gc.collect()
    assert ref() is None


def test_view_shape_follows_particle_count_on_a_fresh_read(scene: libmss.World) -> None:
    """Particles added later show up only in a fresh attribute read; the old view keeps its shape,
    stays valid and shares the same memory (capacity is fixed, nothing moves). The default scene
    has 5 particles and 4 springs."""
    old = scene.positions
    scene.add_particle(-0.3, -0.3)
    scene.add_particles([[0.1, 0.1], [0.2, 0.2]])
    new = scene.positions
    assert old.shape == (5, 2) and new.shape == (8, 2) and scene.particle_count == 8
    assert np.shares_memory(old, new) and old.__array_interface__["data"] == new.__array_interface__["data"]
    assert new[7].tolist() == [0.2, 0.2]
    scene.add_spring(5, 6)
    assert scene.springs.shape == (5, 2) and scene.rest_lengths.shape == (5,)


def test_read_only_views_refuse_writes(scene: libmss.World) -> None:
    """Spring arrays change only through the functions (the header says so): numpy refuses writes
    and refuses to turn the flag back on."""
    with pytest.raises(ValueError):
        scene.rest_lengths[0] = 1.0
    with pytest.raises(ValueError):
        scene.springs.flags.writeable = True
    with pytest.raises(AttributeError):
        scene.stiffnesses = np.ones(4)  # type: ignore[misc]


def test_nan_written_into_a_view_is_refused_by_step(scene: libmss.World) -> None:
    """C cannot stop a NaN written through a view, so step checks the state first: BadValueError
    (a ValueError) with the C message of MSS_ERR_BAD_STATE naming the particle and its values (the
    position (0.3, 0.6) of the default scene's particle 4, the NaN written here), nothing moved;
    fixed, it steps again."""
    scene.velocities[4, 0] = np.nan
    before = scene.state_hash()
    with pytest.raises(ValueError) as info:
        scene.step(1 / 60)
    assert isinstance(info.value, libmss.BadValueError) and info.value.name == "MSS_ERR_BAD_STATE"
    assert str(info.value) == libmss.result_message(info.value.code) + (
        " (particle 4: position (0.3, 0.6), velocity (nan, 0), written through a state array)"
    )
    assert str(info.value) == scene.last_error
    assert scene.state_hash() == before
    scene.velocities[4, 0] = 0.0
    assert scene.step(1 / 60) == 1


@pytest.mark.parametrize(
    "field, value",
    [("positions", np.inf), ("masses", 0.0), ("masses", -1.0), ("radii", -0.1), ("radii", np.nan)],
)
def test_bad_values_written_into_views_are_refused_by_step(scene: libmss.World, field: str, value: float) -> None:
    """Any invalid state (infinite position, mass <= 0, negative or NaN radius) written through a view
    makes step raise BadValueError (MSS_ERR_BAD_STATE) and leaves the world as it was."""
    view = getattr(scene, field)
    view[2] = value
    before = scene.state_hash()
    with pytest.raises(libmss.BadValueError):
        scene.step(1 / 60)
    assert scene.state_hash() == before


def test_nailed_view_is_a_writable_bool_view(scene: libmss.World) -> None:
    """Writing True into nailed fixes a particle for the next steps like nail() does (here the
    chain's end, particle 4)."""
    scene.nailed[4] = True
    scene.velocities[4] = (1.0, 1.0)  # written by hand: step zeroes a nailed particle's velocity
    before = scene.positions[4].copy()
    for _ in range(60):
        scene.step(1 / 60)
    assert np.array_equal(scene.positions[4], before)
    assert np.all(scene.velocities[4] == 0.0)

# SPDX-License-Identifier: MIT
"""Pickle, copy and deepcopy carry a whole World: the scene and settings, the initial scene (or the
creation settings) and the backup, so the copy equals the original bit for bit, hashes equal and
restores what the original restores (docs/python.md, "Copies and pickles"); a state of the old
one-element form still unpickles, a bad one raises ValueError; file names may be bytes or str that
are not UTF-8 (the file system's own bytes, os.fsencode); a bad index names itself and the count."""

from __future__ import annotations

import copy
import os
import pickle

import numpy as np
import pytest

import libmss


def stepped() -> libmss.World:
    w = libmss.default_scene()
    w.spring_damping = 0.01
    for _ in range(30):
        w.step(1 / 60, 3)
    return w


@pytest.mark.parametrize("clone", [lambda w: pickle.loads(pickle.dumps(w)), copy.copy, copy.deepcopy])
def test_a_copy_is_the_same_scene_bit_for_bit_and_steps_the_same(clone) -> None:
    """Expected: the same scene text now, and the same positions after 30 more frames of both."""
    w = stepped()
    c = clone(w)
    assert c is not w and c.scene_text() == w.scene_text()
    for _ in range(30):
        w.step(1 / 60, 3)
        c.step(1 / 60, 3)
    assert np.array_equal(c.positions, w.positions) and np.array_equal(c.velocities, w.velocities)
    c.positions[0, 0] += 1.0  # no shared memory
    assert not np.array_equal(c.positions, w.positions)


CLONES = [lambda w: pickle.loads(pickle.dumps(w)), copy.copy, copy.deepcopy]


def with_backup_and_initial() -> libmss.World:
    """The stepped default scene (its first step marked the initial scene) with a backup taken,
    then stepped on: scene, backup and initial scene all differ."""
    w = stepped()
    w.backup()
    for _ in range(10):
        w.step(1 / 60, 3)
    return w


@pytest.mark.parametrize("clone", CLONES)
def test_a_copy_hashes_and_restores_as_the_original(clone) -> None:
    """Expected (docs/python.md, "Copies and pickles"): the copy's state_hash() equals the
    original's; after restore_backup() on both, and again after restore_initial() on both, the
    hashes are equal too and the positions the same bits; the initial scene is the 5-particle chain."""
    w = with_backup_and_initial()
    c = clone(w)
    assert c.state_hash() == w.state_hash()
    assert c.has_backup
    w.restore_backup()
    c.restore_backup()
    assert c.state_hash() == w.state_hash()
    w.restore_initial()
    c.restore_initial()
    assert c.state_hash() == w.state_hash()
    assert c.particle_count == 5 and np.array_equal(c.positions, w.positions)


@pytest.mark.parametrize("clone", CLONES)
def test_a_copy_keeps_the_creation_settings(clone) -> None:
    """A world never stepped has no initial scene: restore_initial() empties it and restores the
    settings it was created with (World.restore_initial). Expected on the copy too: gravity back
    to the creation value (0, -9.8) from (0, -1), no particles, and the original's hash."""
    w = libmss.World()
    w.add_particle(0.1, 0.2)
    w.gravity = (0.0, -1.0)
    c = clone(w)
    w.restore_initial()
    c.restore_initial()
    assert c.gravity == (0.0, -9.8) and c.particle_count == 0
    assert c.state_hash() == w.state_hash()


def test_a_copy_takes_a_drag_as_it_is_and_a_pickle_leaves_it_out() -> None:
    """Expected (World.__copy__ and docs/python.md): during a drag of particle 4, copy.copy is
    dragging 4 with the original's hash; a pickle, which goes through the scene text, has no drag
    (drag_target None) and the 5 particles without the anchor."""
    w = with_backup_and_initial()
    w.begin_drag(4, 0.5, 0.2)
    c = copy.copy(w)
    assert c.drag_target == 4 and c.state_hash() == w.state_hash()
    p = pickle.loads(pickle.dumps(w))
    assert p.drag_target is None and p.particle_count == 5


def test_a_copy_steps_with_the_originals_bits_in_the_automatic_step() -> None:
    """Expected (World.__copy__: the automatic step's reference is copied): 20 automatic frames
    (substeps='auto') of a copy give the original's positions, velocities and hash bit for bit."""
    w = with_backup_and_initial()
    c = copy.deepcopy(w)
    for _ in range(20):
        w.step(1 / 60, "auto")
        c.step(1 / 60, "auto")
    assert np.array_equal(c.positions, w.positions) and np.array_equal(c.velocities, w.velocities)
    assert c.state_hash() == w.state_hash()


def test_the_state_of_the_old_form_still_unpickles() -> None:
    """Expected: a state (scene text,), the form pickles had before version 2, gives a World with
    that scene text, and no backup (that form did not carry one)."""
    w = with_backup_and_initial()
    old = libmss.World.__new__(libmss.World)
    old.__setstate__((w.scene_text().encode(),))
    assert old.scene_text() == w.scene_text() and not old.has_backup


def test_the_state_is_versioned() -> None:
    """Expected: (2, scene text, initial scene text, initial marked, (positions, velocities)),
    the initial marked True after a step (it marks the initial scene), the backup as two (5, 2)
    float64 arrays equal to the positions and velocities at backup()."""
    w = stepped()
    w.backup()
    x, v = w.positions.copy(), w.velocities.copy()
    w.step(1 / 60, 3)
    version, scene, initial, marked, backup = w.__getstate__()
    assert version == 2 and scene == w.scene_text().encode() and marked is True
    assert initial.startswith(b"# libmss scene")
    assert np.array_equal(backup[0], x) and np.array_equal(backup[1], v) and backup[0].dtype == np.float64
    assert libmss.default_scene().__getstate__()[4] is None


def bad_states():
    w = with_backup_and_initial()
    _, scene, initial, _, (x, v) = w.__getstate__()
    _, small, small_initial, _, _ = libmss.World(particle_capacity=2, spring_capacity=2).__getstate__()
    return [
        ((3, scene, initial, True, None), "got \\(3,"),
        ((2, scene, initial, True), "got \\(2,"),
        ((2, 5, initial, True, None), "its scene text is a int, not bytes"),
        ((2, scene, initial, 1, None), "initial marked flag must be True or False"),
        ((2, scene, initial, True, (x,)), "the backup must be None or \\(positions, velocities\\)"),
        ((2, scene, initial, True, (np.zeros((5, 3)), v)), "the backup's positions must be a float array of shape"),
        ((2, scene, initial, True, (x, v[:3])), "the backup has 5 positions and 3 velocities"),
        ((2, scene, initial, True, (x, np.full((5, 2), np.nan))), "particle 0: its velocity \\(nan, nan\\) is not finite"),
        ((2, scene, b"not a scene", True, None), "scene text:1"),
        ((2, scene, initial, False, None), "the creation settings hold no scene"),
        ((2, small, initial, True, None), "5 particles do not fit in this world, which holds at most 2"),
        ((2, small, small_initial, False, (np.zeros((3, 2)), np.zeros((3, 2)))), "a backup of 3 particles: must be 0 to the particle capacity 2"),
    ]


@pytest.mark.parametrize("state, message", bad_states())
def test_a_bad_state_raises_value_error_naming_what_is_wrong(state, message) -> None:
    """Expected: ValueError (or a libmss error that is one) whose message matches `message`: the
    item that is wrong and its value, or the C library's sentence naming the line or the count."""
    fresh = libmss.World.__new__(libmss.World)
    with pytest.raises(ValueError, match=message):
        fresh.__setstate__(state)


@pytest.mark.parametrize("state, message", [(5, "got 5 \\(int\\)"), (b"# libmss scene", "got b'# libmss scene' \\(bytes\\)"),
                                            ([b"x"], "got \\[b'x'\\] \\(list\\)")])
def test_a_state_that_is_not_a_tuple_is_named(state, message) -> None:
    """Expected: ValueError naming the pickled form and what came instead, with its type (0038018:
    pybind11's TypeError "incompatible constructor arguments")."""
    fresh = libmss.World.__new__(libmss.World)
    with pytest.raises(ValueError, match=message):
        fresh.__setstate__(state)


def test_setstate_on_a_live_world_is_refused_naming_the_call() -> None:
    """Expected: TypeError naming World.__setstate__ and a live world, and the world as it was
    (its hash and particle count); 0038018 returned None and kept the world, dropping the state
    without a word. Pickle itself calls __setstate__ only on World.__new__'s empty instance, which
    still takes it (the same hash as the original)."""
    w = libmss.World()
    w.add_particle(0.0, 0.0)
    other = stepped()
    before = w.state_hash()
    with pytest.raises(TypeError, match="World.__setstate__ called on a live world"):
        w.__setstate__(other.__getstate__())
    assert w.state_hash() == before and w.particle_count == 1
    fresh = libmss.World.__new__(libmss.World)
    fresh.__setstate__(other.__getstate__())
    assert fresh.state_hash() == other.state_hash()
    with pytest.raises(TypeError, match="World.__setstate__ called on a live world"):
        fresh.__setstate__(w.__getstate__())


@pytest.mark.parametrize("name", [b"bytes-name.mss", os.fsdecode(b"not-utf8-\xff.mss")])
def test_file_names_in_the_file_systems_bytes(tmp_path, name) -> None:
    w = stepped()
    path = os.path.join(os.fsencode(tmp_path), name) if isinstance(name, bytes) else os.path.join(tmp_path, name)
    w.save(path)
    assert libmss.load(path).scene_text() == w.scene_text()


def test_a_bad_index_names_the_index_and_the_count() -> None:
    w = libmss.default_scene()
    with pytest.raises(libmss.BadIndexError, match="particle 7: the world has 5, numbered from 0"):
        w.nail(7)
    with pytest.raises(libmss.BadIndexError, match="spring 9: the world has 4"):
        w.set_spring(9, stiffness=1.0)
    with pytest.raises(libmss.BadIndexError, match="particle -1: the world has 5"):
        w.add_spring(-1, 2)

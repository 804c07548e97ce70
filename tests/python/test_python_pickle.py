# SPDX-License-Identifier: MIT
"""Pickle, copy and deepcopy carry a World through its scene text (what a scene file holds), so
the copy equals the original bit for bit; file names may be bytes or str that are not UTF-8 (the
file system's own bytes, os.fsencode); a bad index names itself and the count."""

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

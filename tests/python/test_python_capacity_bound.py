# SPDX-License-Identifier: MIT
"""One capacity bound (libmss.SETTINGS' particle_capacity and spring_capacity rows, C's
MSS_MAX_CAPACITY and MSS_SCENE_MAX_CAPACITY: 2^24 each; docs/scene-format.md): the same for
World(), scene files of both versions and pickles. Issue 26 found version 2 files and pickles
taking 536870911 (2^29 - 1), whose spring arrays reserved 42 GiB from a 1.3 KB file. Expected:
2^24 is taken, 2^24 + 1 and 536870911 are refused naming the value, by every way in."""

from __future__ import annotations

import re

import numpy as np
import pytest

import libmss

BOUND = 2**24


def rows() -> dict:
    return {row["name"]: row for row in libmss.SETTINGS}


def test_the_settings_table_gives_the_bound() -> None:
    assert rows()["particle_capacity"]["max"] == BOUND
    assert rows()["spring_capacity"]["max"] == BOUND


@pytest.mark.parametrize("name", ["particle_capacity", "spring_capacity"])
def test_world_takes_the_bound_and_refuses_above(name) -> None:
    assert getattr(libmss.World(**{name: BOUND}), name) == BOUND
    with pytest.raises(libmss.BadValueError, match=f"{BOUND + 1}"):
        libmss.World(**{name: BOUND + 1})


def as_version(text: str, version: int) -> str:
    """The current scene text as a file of an older version writes it: no contact settings, no group
    field on the particle lines, no obstacles section (version 3 added them; docs/scene-format.md)."""
    text = re.sub(r"^mss-scene \d+$", f"mss-scene {version}", text, flags=re.M)
    if version < 3:
        text = re.sub(r"^(collisions|contact_passes|obstacle_capacity) .*\n", "", text, flags=re.M)
        text = re.sub(r"^(p(?: \S+){7}) \S+$", r"\1", text, flags=re.M)
        text = re.sub(r"^obstacles 0\n", "", text, flags=re.M)
        text = re.sub(r"^# p x y vx vy mass radius nailed group$", "# p x y vx vy mass radius nailed", text, flags=re.M)
    return text


def scene_text_with(name: str, value: int, version: int) -> str:
    text = libmss.default_scene().scene_text()
    text = re.sub(r"^checksum .*\n", "", text, flags=re.M)  # a file without its checksum loads (edited by hand)
    text = as_version(text, version)
    if version >= 2:
        return re.sub(rf"^{name} .*$", f"{name} {value}", text, flags=re.M)
    text = re.sub(r"^particle_capacity .*\n", "", text, flags=re.M)
    springs = value if name == "spring_capacity" else 4096
    particles = value if name == "particle_capacity" else 1024
    return re.sub(r"^spring_capacity .*$", f"capacity {particles} {springs}", text, flags=re.M)


def test_the_older_versions_texts_are_of_that_version() -> None:
    """as_version makes a text an older reader wrote: it loads to the default scene (its particles,
    springs and settings but the capacities), with no groups and no obstacles."""
    here = libmss.default_scene()
    for version in (1, 2):
        old = scene_text_with("particle_capacity", 1024, version)
        assert f"\nmss-scene {version}\n" in old and "obstacles" not in old and "collisions" not in old
        back = libmss.load_text(old)
        for name in ("positions", "velocities", "masses", "radii", "nailed", "groups", "springs", "rest_lengths"):
            np.testing.assert_array_equal(getattr(back, name), getattr(here, name), err_msg=name)
        assert back.obstacle_count == 0 and back.stiffness == here.stiffness and back.walls == here.walls


@pytest.mark.parametrize("version", [1, 2, 3])
@pytest.mark.parametrize("name", ["particle_capacity", "spring_capacity"])
def test_scene_files_of_every_version_and_pickles_have_the_same_bound(name, version) -> None:
    assert getattr(libmss.load_text(scene_text_with(name, BOUND, version)), name) == BOUND
    for value in (BOUND + 1, 536870911):
        with pytest.raises(libmss.Error, match=f"{value}") as e:
            libmss.load_text(scene_text_with(name, value, version))
        assert isinstance(e.value, (libmss.SceneFormatError, libmss.BadValueError))
        fresh = libmss.World.__new__(libmss.World)  # what pickle.loads does with a World's state
        with pytest.raises(libmss.Error, match=f"{value}"):
            fresh.__setstate__((scene_text_with(name, value, version).encode(),))

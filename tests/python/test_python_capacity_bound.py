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


def resident_mb() -> float:
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise AssertionError("no VmRSS line")


@pytest.mark.skipif(not __import__("os").path.exists("/proc/self/status"), reason="needs Linux's /proc")
def test_a_tiny_file_of_the_largest_capacity_commits_only_what_it_uses() -> None:
    """A 1 KB scene of 2 particles and 1 spring with both capacities 2^24 and collisions on: its load
    reserves address space for the capacity (about 5.6 GB here) but the memory it makes resident,
    after the load and 10 frames, stays below 32 MB (measured: 0.3-0.5 MB; docs/scene-format.md).
    0038018's contact grid cleared slots for the whole capacity at every sub-step: +256 MB
    resident (2^26 int32 slots), and a capacity-sized clearing per sub-step."""
    w = libmss.World(walls=None)
    w.add_particle(0.0, 0.0)
    w.add_particle(0.05, 0.0)
    w.add_spring(0, 1)
    text = w.scene_text()
    text = re.sub(r"^particle_capacity \d+$", f"particle_capacity {BOUND}", text, flags=re.M)
    text = re.sub(r"^spring_capacity \d+$", f"spring_capacity {BOUND}", text, flags=re.M)
    text = re.sub(r"^collisions \d+$", "collisions 1", text, flags=re.M)
    text = re.sub(r"^checksum .*\n", "", text, flags=re.M)
    before = resident_mb()
    big = libmss.load_text(text)
    assert big.particle_capacity == BOUND and big.spring_capacity == BOUND and big.collisions
    for _ in range(10):
        big.step(1 / 60, 4)
    assert resident_mb() - before < 32

# SPDX-License-Identifier: MIT
"""Scene files from Python: World.save(path) and libmss.load(path) give back
every array bit for bit; a bad file raises an error that names its line and
changes nothing; a failed save leaves the old file as it was."""

import os

import numpy as np
import pytest

import libmss


def varied_world() -> libmss.World:
    w = libmss.World(40, spring_capacity=60, gravity=(0.1, -9.81), walls=(-1.5, -1.0, 1.5, 1.25),
                     restitution=1 / 3, integrator="rk4", point_damping=0.01, spring_damping=0.02, stiffness=1.7)
    xy = np.array([[-1.0 + 0.17 * i + 1e-13 * i, 0.5 - 0.3 / (i + 1)] for i in range(10)])
    v = np.array([[0.1 * i, -1.0 / (i + 3)] for i in range(10)])
    v[3, 0] = -0.0
    v[4, 1] = 5e-324  # a subnormal
    w.add_particles(xy, velocities=v, mass=[0.01 * (1 + i % 3) + 1e-17 for i in range(10)],
                    radius=0.02, nailed=[i % 4 == 0 for i in range(10)])
    for i in range(9):
        w.add_spring(i, i + 1, stiffness=None if i % 2 else 3.0 + i / 7)
    w.add_spring(0, 9, rest_length=0.0, stiffness=2.0)
    return w


def assert_same_scene(a: libmss.World, b: libmss.World) -> None:
    for name in ("positions", "velocities", "masses", "radii", "nailed", "springs", "rest_lengths",
                 "stiffnesses", "derived"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert x.tobytes() == y.tobytes(), name  # bit for bit, -0.0 and subnormals included
    for name in ("gravity", "walls", "restitution", "integrator", "point_damping", "spring_damping", "stiffness",
                 "contact_epsilon", "drag_stiffness", "capacity", "spring_capacity"):
        assert getattr(a, name) == getattr(b, name), name


def test_save_and_load_round_trip_every_array_bit_for_bit(tmp_path):
    w = varied_world()
    path = tmp_path / "scene.mss"
    w.save(path)  # os.PathLike
    back = libmss.load(str(path))
    assert_same_scene(w, back)
    assert not (tmp_path / "scene.mss.tmp").exists()
    # both step to the same states: the same whole-world hash (after the first
    # step both have recorded their initial scene)
    for _ in range(20):
        w.step(1 / 60, 4)
        back.step(1 / 60, 4)
    assert back.state_hash() == w.state_hash()


def test_scene_text_and_load_text(tmp_path):
    w = varied_world()
    w.walls = None
    text = w.scene_text()
    assert text.startswith("# libmss scene") and "\nmss-scene 3\n" in text and text.endswith("end\n")
    back = libmss.load_text(text)
    assert_same_scene(w, back)
    assert back.scene_text() == text


def test_load_into_keeps_the_world_and_is_one_undoable_edit(tmp_path):
    src = varied_world()
    path = tmp_path / "src.mss"
    src.save(path)
    w = libmss.default_scene()
    before = w.state_hash()
    w.load_into(path)
    assert w.capacity == 1000 and w.particle_count == 10
    assert w.positions.tobytes() == src.positions.tobytes()
    w.undo()
    assert w.state_hash() == before


BAD = [
    ("truncated", "mss-scene 1\nparticles 2\np 0 0 0 0 1 0 0\n", libmss.SceneFormatError, ":4:", "truncated"),
    ("unknown version", "mss-scene 7\n", libmss.SceneFormatError, ":1:", "version 7"),
    ("nan", "mss-scene 1\nparticles 1\np nan 0 0 0 1 0 0\nsprings 0\nend\n", libmss.BadValueError, ":3:",
     "not a finite number"),
    ("infinite", "mss-scene 1\ngravity 0 -inf\nparticles 0\nsprings 0\nend\n", libmss.BadValueError, ":2:",
     "not a finite number"),
    ("negative mass", "mss-scene 1\nparticles 1\np 0 0 0 0 -2 0 0\nsprings 0\nend\n", libmss.BadValueError, ":3:",
     "mass -2 must be > 0"),
    ("spring end out of range", "mss-scene 1\nparticles 2\np 0 0 0 0 1 0 0\np 1 0 0 0 1 0 0\nsprings 1\n"
     "s 0 2 1 derived\nend\n", libmss.BadIndexError, ":6:", "end 2 is not a particle"),
    ("self spring", "mss-scene 1\nparticles 2\np 0 0 0 0 1 0 0\np 1 0 0 0 1 0 0\nsprings 1\ns 1 1 1 derived\n"
     "end\n", libmss.BadValueError, ":6:", "to itself"),
    ("duplicate spring", "mss-scene 1\nparticles 2\np 0 0 0 0 1 0 0\np 1 0 0 0 1 0 0\nsprings 2\n"
     "s 0 1 1 derived\ns 1 0 1 3\nend\n", libmss.BadValueError, ":7:", "again"),
    ("over capacity", "mss-scene 1\ncapacity 1 4\nparticles 2\np 0 0 0 0 1 0 0\np 1 0 0 0 1 0 0\nsprings 0\n"
     "end\n", libmss.CapacityError, ":3:", "capacity 1"),
    ("absurd size", "mss-scene 1\nparticles 99999999999\n", libmss.SceneFormatError, ":2:", "outside"),
]


@pytest.mark.parametrize("name,text,exc,line,what", BAD, ids=[b[0] for b in BAD])
def test_a_bad_file_names_its_line_and_changes_nothing(tmp_path, name, text, exc, what, line):
    path = tmp_path / "bad.mss"
    path.write_text(text)
    with pytest.raises(exc) as info:
        libmss.load(path)
    assert f"bad.mss{line}" in str(info.value) and what in str(info.value)
    assert isinstance(info.value.code, int) and info.value.name.startswith("MSS_ERR_")
    # into an existing world: the same error, the world untouched (there the
    # file's capacity line does not apply, the world's capacity does)
    w = libmss.World(1 if name == "over capacity" else 8, walls=None)
    w.add_particle(0.25, 0.5, vx=1.0)
    w.step(1 / 60)
    before = w.state_hash()
    with pytest.raises(exc) as info:
        w.load_into(path)
    assert f"bad.mss{line}" in str(info.value)
    assert w.state_hash() == before


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(libmss.SceneFileError) as info:
        libmss.load(tmp_path / "nope.mss")
    assert isinstance(info.value, OSError) and "nope.mss" in str(info.value)


def test_a_failed_save_leaves_the_old_file_intact(tmp_path):
    path = tmp_path / "keep.mss"
    path.write_text("the old file\n")
    w = libmss.default_scene()
    # an invalid state: nothing is written
    w.positions[1, 0] = np.nan
    with pytest.raises(libmss.BadValueError, match="particle 1"):
        w.save(path)
    assert path.read_text() == "the old file\n"
    w.positions[1, 0] = 0.0
    # the temporary file cannot be created (its directory is a file): the error gives errno's
    # words and nothing is touched
    with pytest.raises(libmss.SceneFileError, match="Not a directory.*was not touched"):
        w.save(path / "inside.mss")
    assert path.read_text() == "the old file\n"
    # the old fixed temporary name is taken: no matter, each save makes a fresh one
    (tmp_path / "keep.mss.tmp").mkdir()
    w.save(path)
    assert libmss.load(path).particle_count == w.particle_count

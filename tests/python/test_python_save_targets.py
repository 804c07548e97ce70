# SPDX-License-Identifier: MIT
"""What a save writes and where (docs/scene-format.md, "Saving safely"; issue 26):

- a path holding a NUL is refused with ValueError naming it, as Python's own open() refuses it
  (C would stop at the NUL and write a shorter name);
- a file name as long as the file system takes (255 bytes here: os.pathconf's PC_NAME_MAX)
  saves, although its temporary name would be longer: that name is cut to fit;
- a world edited through the numpy views into a state its settings cannot simulate is refused
  at save with BadValueError naming the particle and the value, and the file on disk keeps its
  bytes (the loader would refuse what it wrote);
- a target that is not a regular file (a FIFO, a socket, a directory, a device) is refused by
  name and left as it is; a replaced file keeps its permissions but the setuid and setgid bits."""

from __future__ import annotations

import os
import pickle
import socket
import stat

import pytest

import libmss

NUL_PATHS = ["a\x00b.mss", b"a\x00b.mss"]


@pytest.mark.parametrize("name", NUL_PATHS, ids=["str", "bytes"])
def test_a_nul_in_a_path_is_refused_naming_it(tmp_path, monkeypatch, name) -> None:
    monkeypatch.chdir(tmp_path)
    w = libmss.default_scene()
    for call in (w.save, libmss.load, w.load_into):
        with pytest.raises(ValueError, match=r"path .*a\\x00b\.mss.* holds a NUL character"):
            call(name)
    assert os.listdir(tmp_path) == []  # "a" was not written


def test_a_nul_inside_a_path_like_is_refused(tmp_path) -> None:
    w = libmss.default_scene()
    with pytest.raises(ValueError, match="holds a NUL character"):
        w.save(tmp_path / "d\x00x.mss")
    assert os.listdir(tmp_path) == []


def test_a_file_name_as_long_as_the_file_system_takes_saves(tmp_path) -> None:
    longest = os.pathconf(tmp_path, "PC_NAME_MAX")
    w = libmss.default_scene()
    for n in (longest - 10, longest):
        path = tmp_path / ("n" * (n - 4) + ".mss")
        w.save(path)
        assert libmss.load(path).scene_text() == w.scene_text()
        w.save(path)  # a second save replaces it, and sweeps nothing it should keep
    assert len(os.listdir(tmp_path)) == 2  # no temporary file left


UNSIMULATABLE = [
    ("masses", 1e308, "particle 1 is invalid (its mass 1e+308: its weight m g overflows at gravity 9.8"),
    ("radii", 1e308, "particle 1 is invalid (its radius 1e+308: 2 (r + contact_epsilon) must be below"),
    ("radii", 1.0, "particle 1 is invalid (its radius 1: 2 (r + contact_epsilon) must be below the box's "
                   "smaller side 2"),
]


@pytest.mark.parametrize(("view", "value", "named"), UNSIMULATABLE)
def test_a_state_the_loader_would_refuse_is_refused_at_save(tmp_path, view, value, named) -> None:
    """The default scene: gravity 9.8 m/s^2, walls 2 m high (contact_epsilon 1e-6), so a mass of
    1e308 has an infinite weight and a radius of 1 m leaves no room (2 (1 + 1e-6) > 2)."""
    w = libmss.default_scene()
    path = tmp_path / "keep.mss"
    path.write_text("the old file\n")
    getattr(w, view)[1] = value
    with pytest.raises(libmss.BadValueError) as e:
        w.save(path)
    assert named in str(e.value)
    with pytest.raises(libmss.BadValueError, match="particle 1 is invalid"):
        w.scene_text()
    with pytest.raises(libmss.BadValueError, match="particle 1 is invalid"):
        pickle.dumps(w)
    assert path.read_text() == "the old file\n"
    assert os.listdir(tmp_path) == ["keep.mss"]


def _fifo(path) -> None:
    os.mkfifo(path)


def _socket(path) -> None:
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.bind(str(path))
    s.close()


@pytest.mark.parametrize(("make", "kind"), [(_fifo, "a FIFO"), (_socket, "a socket"), (os.mkdir, "a directory")])
def test_a_target_that_is_not_a_regular_file_is_refused_by_name(tmp_path, make, kind) -> None:
    path = tmp_path / "target"
    make(path)
    mode = os.lstat(path).st_mode
    with pytest.raises(libmss.SceneFileError, match=f"cannot save .*target: it is {kind}, not a regular file"):
        libmss.default_scene().save(path)
    assert os.lstat(path).st_mode == mode
    assert os.listdir(tmp_path) == ["target"]


def test_a_device_is_never_replaced(tmp_path) -> None:
    """A character device of its own (the numbers of /dev/null, made in the test's directory,
    so that a failing save replaces nothing the machine needs): as root, the rename of the
    temporary file would have replaced the node with a regular file."""
    path = tmp_path / "null"
    try:
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    except PermissionError:
        pytest.skip("making a device node needs root")
    before = os.lstat(path)
    with pytest.raises(libmss.SceneFileError, match="null: it is a character device, not a regular file"):
        libmss.default_scene().save(path)
    after = os.lstat(path)
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino


def test_a_replaced_file_loses_its_setuid_and_setgid_bits(tmp_path) -> None:
    path = tmp_path / "scene.mss"
    path.write_text("old\n")
    os.chmod(path, 0o6750)
    libmss.default_scene().save(path)
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o750

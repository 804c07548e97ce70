# SPDX-License-Identifier: MIT
"""libmss.dataset: a zarr store of rollouts, written chunk by chunk, that dask.array reads, that
regenerates bit for bit from its stored scenes, that refuses an existing path, and that a
full disk leaves marked incomplete with its earlier chunks intact."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import libmss

zarr = pytest.importorskip("zarr")

STIFFNESS = np.linspace(0.5, 4.0, 10)


def write_sweep(path, **options) -> str:
    w = libmss.default_scene()
    return libmss.dataset.write(path, w, 60, every=5, params={"stiffness": STIFFNESS}, chunk=4,
                                record=("positions", "velocities", "energy"), seed=11, generator="a sweep", **options)


def test_the_store_holds_the_rollout_and_regenerates_bit_for_bit(tmp_path) -> None:
    """10 worlds in chunks of 4: expected the stored arrays equal libmss.rollout's for the same
    call (the reference run), the attributes as written (complete, 3 chunks, seed), and
    regenerate() from the stored scenes equal bit for bit."""
    path = write_sweep(tmp_path / "sweep.zarr")
    ref = libmss.rollout(libmss.default_scene(), 60, every=5, params={"stiffness": STIFFNESS},
                         record=("positions", "velocities", "energy"))
    root = libmss.dataset.open(path)
    for name in ("positions", "velocities", "energy", "status", "frames_done", "particle_counts"):
        assert np.array_equal(root[name][:], getattr(ref, name)), name
    assert np.array_equal(root["times"][:], ref.times)
    a = root.attrs
    assert (a["complete"], a["chunks_written"], a["seed"], a["generator"], a["frames"], a["every"]) == (
        True, 3, 11, "a sweep", 60, 5)
    assert a["libmss_version"] == libmss.__version__
    again = libmss.dataset.regenerate(path)
    assert np.array_equal(again.positions, root["positions"][:]) and np.array_equal(again.energy, root["energy"][:])
    assert [w.stiffness for w in libmss.dataset.worlds(path, [0, 9])] == [STIFFNESS[0], STIFFNESS[9]]


def test_dask_array_reads_it_chunked(tmp_path) -> None:
    """Expected: dask.array.from_zarr gives the stored positions, in chunks of 4 worlds."""
    da = pytest.importorskip("dask.array")
    path = write_sweep(tmp_path / "sweep.zarr")
    a = da.from_zarr(os.fspath(path), component="positions")
    assert a.chunks[0] == (4, 4, 2)
    assert np.array_equal(a.compute(), libmss.dataset.open(path)["positions"][:])


def test_an_existing_path_is_refused_unless_overwrite(tmp_path) -> None:
    """Expected: FileExistsError for an existing dataset (unless overwrite=True, which replaces
    it) and, even with overwrite=True, for a path that is no libmss dataset, which is left as
    it was."""
    path = write_sweep(tmp_path / "sweep.zarr")
    with pytest.raises(FileExistsError, match="exists: pass overwrite=True"):
        write_sweep(path)
    write_sweep(path, overwrite=True)
    assert libmss.dataset.open(path).attrs["complete"]
    other = tmp_path / "notes"
    other.mkdir()
    (other / "keep.txt").write_text("mine")
    with pytest.raises(FileExistsError, match="is not a libmss dataset"):
        write_sweep(other, overwrite=True)
    assert (other / "keep.txt").read_text() == "mine"


def test_bad_arguments_leave_no_store(tmp_path) -> None:
    """frames -1, chunk 0 and an unknown record: expected the error naming the value and no
    store made."""
    w = libmss.default_scene()
    path = tmp_path / "bad.zarr"
    with pytest.raises(libmss.BadValueError, match="frames -1"):
        libmss.dataset.write(path, w, -1)
    with pytest.raises(ValueError, match="chunk 0"):
        libmss.dataset.write(path, w, 10, chunk=0)
    with pytest.raises(ValueError, match="cannot record 'speed'"):
        libmss.dataset.write(path, w, 10, record=("speed",))
    assert not path.exists()


def full_disk_starts(w: libmss.World) -> np.ndarray:
    """12 starts: the first 4 the scene's own (a chunk of 4 equal trajectories, which compress to
    half), the other 8 moved by noise."""
    rng = np.random.default_rng(3)
    starts = np.repeat(w.positions[None], 12, 0)
    starts[4:] += rng.normal(0, 0.01, (8, 5, 2))
    starts[:, 0] = w.positions[0]
    return starts


def test_a_full_disk_leaves_the_written_chunks_marked_incomplete(tmp_path) -> None:
    """A file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored: writes past it fail with EFBIG, as on a
    full disk) that the first chunk's positions fit (about 76 KB compressed) and the second's
    (about 150 KB) do not: expected OSError naming the path and chunk 2, the store marked
    complete=False with chunks_written 1 and that chunk equal to the rollout's, and open()
    refusing it unless allow_incomplete."""
    path = tmp_path / "full.zarr"
    script = textwrap.dedent(f"""
        import resource, signal, sys
        import libmss
        from test_python_dataset import full_disk_starts
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        w = libmss.default_scene()
        starts = full_disk_starts(w)
        resource.setrlimit(resource.RLIMIT_FSIZE, (110_000, 110_000))
        try:
            libmss.dataset.write({os.fspath(path)!r}, w, 600, positions=starts, chunk=4, record=("positions",))
        except OSError as e:
            print("OSError:", e)
            sys.exit(0)
        sys.exit("no OSError")
    """)
    env = dict(os.environ, PYTHONPATH=os.path.dirname(__file__))
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"dataset {os.fspath(path)!r}: chunk 2 of 3" in done.stdout and "marked complete=False" in done.stdout
    with pytest.raises(ValueError, match="incomplete"):
        libmss.dataset.open(path)
    root = libmss.dataset.open(path, allow_incomplete=True)
    assert root.attrs["complete"] is False and root.attrs["chunks_written"] == 1
    w = libmss.default_scene()
    ref = libmss.rollout(w, 600, positions=full_disk_starts(w)[:4], record=("positions",))
    assert np.array_equal(root["positions"][:4], ref.positions)


def test_the_command_line_writes_a_dataset(tmp_path) -> None:
    """python -m libmss dataset from a scene file, 6 copies with K swept 1 to 3: expected exit 0,
    a complete store of 6 worlds, and their stiffnesses 1, 1.4, ..., 3 (numpy.linspace)."""
    scene = tmp_path / "chain.mss"
    libmss.default_scene().save(scene)
    out = tmp_path / "cli.zarr"
    done = subprocess.run(
        [sys.executable, "-m", "libmss", "dataset", os.fspath(out), "--scene", os.fspath(scene), "--count", "6",
         "--vary", "stiffness=1:3", "--frames", "30", "--every", "10"],
        capture_output=True, text=True, timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert "6 worlds, 4 records each" in done.stdout
    assert [w.stiffness for w in libmss.dataset.worlds(out)] == list(np.linspace(1, 3, 6))
    again = subprocess.run([sys.executable, "-m", "libmss", "dataset", os.fspath(out), "--scene", os.fspath(scene),
                            "--frames", "3"], capture_output=True, text=True, timeout=120)
    assert again.returncode != 0 and "exists" in again.stderr


def test_the_command_line_makes_random_systems_that_regenerate(tmp_path) -> None:
    """python -m libmss dataset --random 40 --particles 5:12 --seed 3: expected exit 0, the seed
    and the generator call in the attributes, each stored world's starting positions and springs
    those of libmss.random_systems(40, particles=(5, 12), seed=3) (the reference), and
    regenerate() giving the stored positions bit for bit (NaN padding included)."""
    out = tmp_path / "random.zarr"
    done = subprocess.run(
        [sys.executable, "-m", "libmss", "dataset", os.fspath(out), "--random", "40", "--particles", "5:12",
         "--seed", "3", "--frames", "200", "--dt", "0.001", "--every", "50", "--chunk", "16"],
        capture_output=True, text=True, timeout=120,
    )
    assert done.returncode == 0, done.stderr
    root = libmss.dataset.open(out)
    assert root.attrs["seed"] == 3 and root.attrs["generator"] == "libmss.random_systems(40, particles=(5, 12), seed=3)"
    reference = libmss.random_systems(40, particles=(5, 12), seed=3)
    stored = libmss.dataset.worlds(out)
    for ref, got in zip(reference, stored):
        assert np.array_equal(ref.positions, got.positions) and np.array_equal(ref.springs, got.springs)
    assert np.array_equal(libmss.dataset.regenerate(out).positions, root["positions"][:], equal_nan=True)

# SPDX-License-Identifier: MIT
"""libmss.dataset: rollouts streamed to disk as a zarr store, chunk by chunk.

A dataset is a zarr (version 3) group: chunked, compressed arrays that ``zarr``,
``dask.array.from_zarr`` and ``xarray.open_zarr`` read without libmss. Zarr rather than HDF5:
every chunk is a file of its own, so Dask workers and readers share a store with no file lock,
a chunk half-written by a crash is one chunk, not the file's index, and the store grows chunk
by chunk with memory bounded by one chunk.

Arrays (B worlds, R = frames // every + 1 records, n the largest particle count):
``positions``, ``velocities`` (B, R, n, 2) float64; ``energy`` (B, R, 4) and ``substeps``
(B, R) when recorded; ``status``, ``frames_done``, ``particle_counts`` (B,) int32; ``times``
(R,) s; ``scenes`` (B,) str, each world's starting scene text (its settings and state, every
double as a hex float), so ``regenerate`` runs the same rollout again bit for bit. Attributes:
``libmss_version``, ``frames``, ``dt``, ``every``, ``record``, ``seed`` and ``generator`` (as the
writer gave them), ``settings`` (each world's settings are in its scene), ``complete`` (False
until the last chunk is written: a store a crash, a kill or a full disk cut short says so) and
``chunks_written``.
"""

from __future__ import annotations

import builtins
import os
import shutil
from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _libmss
from ._libmss import World
from ._rollout import Batch, Rollout, record_names

#: The attribute that marks a zarr group as a libmss dataset.
FORMAT = "libmss-dataset/1"


def _zarr():
    try:
        import zarr
    except ImportError as e:  # pragma: no cover - the message is the point
        raise ImportError("libmss.dataset needs zarr: pip install 'libmss[dataset]' (or zarr)") from e
    return zarr


def _refuse_existing(path: str, overwrite: bool) -> None:
    """A path that exists is refused, or with overwrite=True replaced if it is a libmss dataset;
    nothing else is ever removed."""
    if not os.path.lexists(path):
        return
    if not overwrite:
        raise FileExistsError(f"dataset {path!r} exists: pass overwrite=True to replace it")
    meta = os.path.join(path, "zarr.json")
    try:
        is_dataset = os.path.isdir(path) and not os.path.islink(path) and FORMAT in builtins.open(meta).read()
    except OSError:
        is_dataset = False
    if not is_dataset:
        raise FileExistsError(f"dataset {path!r} exists and is not a libmss dataset: it is not replaced")
    shutil.rmtree(path)


def write(
    path: Union[str, os.PathLike],
    world: Union[World, Sequence[World]],
    frames: int,
    dt: Optional[float] = None,
    positions: Optional[np.ndarray] = None,
    velocities: Optional[np.ndarray] = None,
    every: int = 1,
    record: Sequence[str] = ("positions", "velocities"),
    threads: int = 0,
    params: Optional[Mapping[str, Any]] = None,
    client: Any = None,
    progress: bool = False,
    chunk: int = 256,
    seed: Optional[int] = None,
    generator: Optional[str] = None,
    overwrite: bool = False,
) -> str:
    """Run ``libmss.rollout(world, frames, dt, positions, velocities, every, record, threads,
    params, client)`` `chunk` worlds at a time and write each chunk to the zarr store at `path`
    before the next runs (memory: one chunk's records). Returns the path.

    seed, generator: how the worlds were made (e.g. the seed of libmss.random_systems and its
    call), kept in the attributes; the scenes themselves are stored, so the dataset regenerates
    bit for bit without them. A path that exists is refused (FileExistsError) unless overwrite
    is True, and then only a libmss dataset is replaced. A write that fails (a full disk, a
    kill) leaves the chunks written so far and ``complete`` False, and raises OSError naming the
    path and the chunk."""
    zarr = _zarr()
    from zarr.codecs import BloscCodec

    path = os.fspath(path)
    if not isinstance(chunk, int) or chunk < 1:
        raise ValueError(f"chunk {chunk!r}: must be an int >= 1")
    batch = Batch(world, positions, velocities, params)
    record = record_names(record)
    dt = _libmss.FRAME_DT_DEFAULT if dt is None else float(dt)
    count, n = len(batch), batch.width
    # the first chunk runs before anything is made on disk: bad arguments the C call refuses
    # (frames, every, dt, threads) leave no store behind
    first = range(0, min(chunk, count))
    scenes: list = []
    result = batch.run(first, frames, dt, every, record, threads, client, None, progress, scenes)
    records = len(result.times)
    _refuse_existing(path, overwrite)
    compressor = BloscCodec(cname="zstd", clevel=3, shuffle="shuffle")
    root = zarr.open_group(store=path, mode="w-")
    root.attrs.update(
        {
            "format": FORMAT,
            "libmss_version": _libmss.__version__,
            "frames": frames,
            "dt": dt,
            "every": every,
            "record": list(record),
            "seed": seed,
            "generator": generator,
            "worlds": count,
            "chunk": chunk,
            "complete": False,
            "chunks_written": 0,
        }
    )
    shapes: Dict[str, tuple] = {
        "positions": (count, records, n, 2),
        "velocities": (count, records, n, 2),
        "energy": (count, records, 4),
        "substeps": (count, records),
    }
    arrays = {}
    for name in record:
        shape = shapes[name]
        integer = name == "substeps"
        arrays[name] = root.create_array(
            name, shape=shape, chunks=(chunk,) + shape[1:], dtype="int32" if integer else "float64",
            fill_value=-1 if integer else np.nan, compressors=compressor,
        )
    for name in ("status", "frames_done", "particle_counts"):
        arrays[name] = root.create_array(name, shape=(count,), chunks=(chunk,), dtype="int32", fill_value=0)
    arrays["scenes"] = root.create_array("scenes", shape=(count,), chunks=(chunk,), dtype=str, compressors=compressor)
    root.create_array("times", shape=(records,), chunks=(max(records, 1),), dtype="float64")[:] = result.times
    pieces = range(0, count, chunk)
    for k, b0 in enumerate(pieces):
        index = range(b0, min(b0 + chunk, count))
        if k > 0:
            scenes = []
            result = batch.run(index, frames, dt, every, record, threads, client, None, progress, scenes)
        try:
            _write_chunk(arrays, record, index, result, scenes)
            root.attrs["chunks_written"] = k + 1
        except OSError as e:
            raise OSError(
                e.errno, f"dataset {path!r}: chunk {k + 1} of {len(pieces)} (worlds {index.start} to "
                f"{index.stop - 1}) could not be written ({e}); the {k} chunks before it are in the store, "
                "marked complete=False"
            ) from e
        if result.interrupted:
            raise KeyboardInterrupt(f"dataset {path!r}: interrupted in chunk {k + 1}; the store is marked complete=False")
    root.attrs["complete"] = True
    return path


def _write_chunk(arrays: dict, record, index: range, result: Rollout, scenes: list) -> None:
    rows = slice(index.start, index.stop)
    for name in record:
        arrays[name][rows] = getattr(result, name)
    arrays["status"][rows] = result.status
    arrays["frames_done"][rows] = result.frames_done
    arrays["particle_counts"][rows] = result.particle_counts
    arrays["scenes"][rows] = np.array(scenes, dtype=object)


def open(path: Union[str, os.PathLike], allow_incomplete: bool = False):  # noqa: A001 - zarr's word
    """The dataset's zarr group, read-only. Refuses (ValueError) a store that is no libmss
    dataset, and one whose writing did not finish unless allow_incomplete."""
    zarr = _zarr()
    path = os.fspath(path)
    root = zarr.open_group(store=path, mode="r")
    if root.attrs.get("format") != FORMAT:
        raise ValueError(f"{path!r} is not a libmss dataset (no format attribute {FORMAT!r})")
    if not root.attrs.get("complete") and not allow_incomplete:
        raise ValueError(
            f"dataset {path!r} is incomplete: {root.attrs.get('chunks_written')} of its chunks were written "
            "(pass allow_incomplete=True to read them)"
        )
    return root


def worlds(path: Union[str, os.PathLike], index: Optional[Sequence[int]] = None) -> list:
    """The starting worlds of the dataset (all, or those of `index`), from their stored scenes."""
    root = open(path, allow_incomplete=True)
    scenes = root["scenes"][:]
    index = range(len(scenes)) if index is None else index
    return [_libmss.load_text(str(scenes[b])) for b in index]


def regenerate(path: Union[str, os.PathLike], index: Optional[Sequence[int]] = None, threads: int = 0) -> Rollout:
    """The dataset's rollout run again from its stored scenes (all worlds, or those of `index`),
    with its frames, dt, every and record: the same bits as the stored arrays."""
    root = open(path, allow_incomplete=True)
    a = root.attrs
    return Batch(worlds(path, index), None, None, None).run(
        range(len(index) if index is not None else root["scenes"].shape[0]), a["frames"], a["dt"], a["every"],
        tuple(a["record"]), threads, None, None, False,
    )

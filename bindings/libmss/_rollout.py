# SPDX-License-Identifier: MIT
"""libmss.rollout: many worlds stepped at once, on every core (mss_rollout) or on a Dask cluster.

Each world is a copy (the source worlds never change), stepped whole on one native thread with
the GIL released, so every world's records are bit for bit those of stepping that copy alone
with ``World.step(dt)``, on any thread count and on any Dask worker.
"""

from __future__ import annotations

import dataclasses
import operator
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _libmss
from ._libmss import SETTINGS, Error, World

#: What rollout() can record, as World.run names it; positions and velocities by default.
RECORDABLE = ("positions", "velocities", "energy", "substeps")
_RECORD_BITS = {
    "positions": _libmss.RECORD_POSITIONS,
    "velocities": _libmss.RECORD_VELOCITIES,
    "energy": _libmss.RECORD_ENERGY,
    "substeps": _libmss.RECORD_SUBSTEPS,
}
#: A params key that is no setting: every particle's mass times it, per world.
MASS_SCALE = "mass_scale"
_ROWS = {row["name"]: row for row in SETTINGS if not row["fixed"]}


@dataclasses.dataclass
class Rollout:
    """What rollout() recorded, world by world (B worlds, R = frames // every + 1 records each).

    positions, velocities: (B, R, n, 2) float64, m and m/s, n the largest particle count (a
    world's rows past its own count are NaN); record 0 is the starting state, record r the state
    after r * every frames. energy: (B, R, 4) J, columns kinetic, gravity, spring, total.
    substeps: (B, R) int32, the sub-steps each recorded frame used (0 for record 0). Each is None
    when not recorded. Records a world did not reach (it stopped) are NaN (substeps -1).
    status: (B,) int32, 0 for a world that ran all its frames, else the C status code of what
    stopped it (libmss.result_message(code) words it); messages: the message of each
    (libmss's error text, "" for a world that ran); frames_done: (B,) frames each stepped;
    particle_counts: (B,); times: (R,) s, the time of each record ((B, R) when each world has
    its own dt); interrupted: Ctrl+C stopped
    the rollout (every unfinished world then has the INTERRUPTED status)."""

    positions: Optional[np.ndarray]
    velocities: Optional[np.ndarray]
    energy: Optional[np.ndarray]
    substeps: Optional[np.ndarray]
    status: np.ndarray
    messages: List[str]
    frames_done: np.ndarray
    particle_counts: np.ndarray
    times: np.ndarray
    frames: int
    every: int
    dt: float
    interrupted: bool = False

    ENERGY_COLUMNS = ("kinetic", "gravity", "spring", "total")

    @property
    def ok(self) -> np.ndarray:
        """(B,) bool: the worlds that ran all their frames."""
        return self.status == 0

    def __len__(self) -> int:
        return len(self.status)

    def __repr__(self) -> str:
        recorded = [name for name in RECORDABLE if getattr(self, name) is not None]
        failed = int(np.count_nonzero(self.status))
        return (
            f"Rollout(worlds={len(self)}, frames={self.frames}, every={self.every}, records={len(self.times)}, "
            f"recorded={'+'.join(recorded) or 'nothing'}, failed={failed}"
            + (", interrupted" if self.interrupted else "")
            + ")"
        )


def record_names(record: Union[str, Sequence[str]]) -> Tuple[str, ...]:
    """`record` as a tuple of names RECORDABLE holds, or ValueError naming the one it does not."""
    record = (record,) if isinstance(record, str) else tuple(record)
    for name in record:
        if name not in _RECORD_BITS:
            raise ValueError(f"rollout cannot record {name!r}: choose from {', '.join(RECORDABLE)}")
    return record


def _real_array(value: Any, name: str) -> np.ndarray:
    a = np.asarray(value)
    if a.dtype.kind not in "fiu":
        raise TypeError(f"{name} must be an array of real numbers, not dtype {a.dtype}")
    return a.astype(np.float64, copy=False)


def _batch(sources: List[World], single: bool, positions, velocities, params: Mapping[str, Any]) -> int:
    """B: the list's length, or for one world the length the arrays and params agree on (1 if none)."""
    sizes: Dict[str, int] = {}
    for name, value in (("positions", positions), ("velocities", velocities)):
        if value is not None:
            a = np.asarray(value)
            if a.ndim != 3:
                raise ValueError(f"{name} must have shape (B, n, 2); got shape {a.shape}")
            sizes[name] = a.shape[0]
    for name, value in params.items():
        kind = _ROWS[name]["kind"] if name in _ROWS else "double"
        width = {"vec2": 2, "box": 4}.get(kind)
        a = np.asarray(value, dtype=object if kind == "enum" else None)
        if (width is None and a.ndim == 1) or (width is not None and a.ndim == 2):
            sizes[f"params[{name!r}]"] = a.shape[0]
    if not single:
        for name, size in sizes.items():
            if size != len(sources):
                raise ValueError(f"{name} has {size} rows for {len(sources)} worlds")
        return len(sources)
    if len(set(sizes.values())) > 1:
        raise ValueError("the batch sizes disagree: " + ", ".join(f"{k} has {v}" for k, v in sizes.items()))
    return next(iter(sizes.values()), 1)


def _values(name: str, value: Any, count: int) -> list:
    """params[name] as one value per world."""
    if name != MASS_SCALE and name not in _ROWS:
        choices = ", ".join([MASS_SCALE, *_ROWS])
        raise ValueError(f"params has no setting {name!r}: the settings a world can vary are {choices}")
    kind = _ROWS[name]["kind"] if name in _ROWS else "double"
    width = {"vec2": 2, "box": 4}.get(kind)
    if width is not None:
        a = _real_array(value, f"params[{name!r}]")
        if a.shape == (width,):
            return [tuple(a.tolist())] * count
        if a.shape == (count, width):
            return [tuple(r) for r in a.tolist()]
        raise ValueError(f"params[{name!r}] has shape {a.shape}: give ({width},) or ({count}, {width})")
    if isinstance(value, str) or np.ndim(value) == 0:
        return [value.item() if isinstance(value, np.generic) else value] * count
    values = [v.item() if isinstance(v, np.generic) else v for v in value]
    if len(values) != count:
        raise ValueError(f"params[{name!r}] has {len(values)} values for {count} worlds")
    return values


def _prepare(world: World, b: int, label: int, positions, velocities, params: Dict[str, list]) -> World:
    """Row b of a batch (world `label` of the rollout): a copy of its source's scene
    (mss_world_copy_scene: capacities of its size, so B copies hold B scenes) with its params
    and starting state."""
    w = _libmss._copy_scene(world)
    for name, values in params.items():
        if name == MASS_SCALE:
            scale = float(values[b])
            if not np.isfinite(scale) or scale <= 0.0:
                raise _libmss.BadValueError(f"mass_scale {scale!r} of world {label}: must be finite and > 0")
            w.masses = w.masses * scale
        else:
            setattr(w, name, values[b])
    for name, states in (("positions", positions), ("velocities", velocities)):
        if states is not None:
            setattr(w, name, states[b])
    return w


def _run_part(part: "Batch", frames: int, dt, every: int, record, threads: int) -> "Rollout":
    """A chunk of a rollout on a Dask worker: its worlds made and stepped there."""
    return part.run(range(len(part)), frames, dt, every, record, threads, None, None, False)


def rollout(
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
    chunk: Optional[int] = None,
) -> Rollout:
    """Step many worlds `frames` frames of `dt` seconds each, at once, and return a :class:`Rollout`.

    world: one World, stepped as B copies (B from positions, velocities or params; 1 if none
    gives it), or a sequence of B Worlds, each its own scene (the arrays padded to the largest
    particle count). The source worlds are never changed. Each copy steps as ``World.step(dt)``
    does: the world's own ``substeps``, or the automatic step when ``auto_substeps`` is on.
    dt: the frame length, s (None: libmss.FRAME_DT_DEFAULT, 1/60 s), or one per world, (B,): a
    sweep over dt (then ``times`` is (B, R)).
    positions, velocities: (B, n, 2) starting states (None: the world's own); a non-finite value
    is that world's BAD_STATE, the others run.
    every: a record every `every` frames; record 0 is always the starting state, so each world
    has frames // every + 1 records.
    record: of "positions", "velocities", "energy", "substeps".
    threads: native threads the worlds are spread over (0: one per core); each world steps whole
    on one thread, so the bits are the same on any count.
    params: per-world settings, a setting's name (any row of libmss.SETTINGS that can change,
    e.g. "stiffness", "point_damping", "gravity" as (B, 2)) or "mass_scale" (every mass times
    it) to one value for all or one per world: a sweep is one call. A value a world refuses
    makes that world's status (its message names it); the others run.
    client: a dask.distributed.Client: the batch is cut into chunks of `chunk` worlds (None:
    four chunks a worker) that run on the cluster's workers, each a rollout of its own there,
    and come back to the bits of the local call.
    progress: a tqdm progress bar (the libmss[plot] extra) over the frames of all worlds.
    Ctrl+C stops every world at its next frame and returns what was recorded, with
    interrupted=True. A world that fails (UNSTABLE, BAD_STATE, ...) stops alone: its status
    and message say which and why.

    >>> from libmss import default_scene, rollout
    >>> r = rollout(default_scene(), 60, every=30, params={"stiffness": [1.0, 2.0, -1.0]})
    >>> r.positions.shape                # 3 worlds, records at frames 0, 30, 60, 5 particles
    (3, 3, 5, 2)
    >>> r.status.tolist()[:2], r.messages[2]
    ([0, 0], 'a parameter is out of its allowed range (stiffness -1 must be > 0)')
    """
    frames, every = operator.index(frames), operator.index(every)
    batch = Batch(world, positions, velocities, params)
    return batch.run(range(len(batch)), frames, dt, every, record, threads, client, chunk, progress)


class Batch:
    """The B worlds of a rollout (rollout()'s world, positions, velocities and params, checked),
    each made when asked for: libmss.dataset makes and runs them chunk by chunk, and a Dask
    rollout sends each worker its chunk's part of the batch (part()), which it makes there."""

    def __init__(self, world, positions, velocities, params) -> None:
        self.single = isinstance(world, World)
        self.sources = [world] if self.single else list(world)
        for i, w in enumerate(self.sources):
            if not isinstance(w, World):
                raise TypeError(f"rollout world {i} is a {type(w).__name__}, not a libmss.World")
        if not self.sources:
            raise ValueError("rollout needs at least one world (B = 0)")
        params = dict(params or {})
        self.states = {}
        for name, value in (("positions", positions), ("velocities", velocities)):
            self.states[name] = None if value is None else _real_array(value, name)
        self.count = _batch(self.sources, self.single, self.states["positions"], self.states["velocities"], params)
        if self.count == 0:
            raise ValueError("rollout needs at least one world (B = 0)")
        for name, states in self.states.items():
            for b, w in enumerate(self.sources):
                if states is not None and states.shape[1:] != (w.particle_count, 2):
                    raise ValueError(
                        f"{name} has shape {states.shape}: world {b} has {w.particle_count} particles, so "
                        f"({states.shape[0]}, {w.particle_count}, 2)"
                    )
        self.values = {name: _values(name, value, self.count) for name, value in params.items()}
        self.width = max(w.particle_count for w in self.sources)
        self.labels = range(self.count)  # each row's index in the whole rollout, for messages

    def __len__(self) -> int:
        return self.count

    def source(self, b: int) -> World:
        return self.sources[0 if self.single else b]

    def make(self, b: int) -> World:
        """World b: a copy of its source with its params and starting state (raises the Error of
        a value it refuses)."""
        return _prepare(self.source(b), b, self.labels[b], self.states["positions"], self.states["velocities"],
                        self.values)

    def part(self, rows: List[int]) -> "Batch":
        """The batch of `rows` alone (what a Dask task carries: one source world and the rows'
        states and params, or the rows' own worlds)."""
        p = Batch.__new__(Batch)
        p.single = self.single
        p.sources = self.sources if self.single else [self.sources[b] for b in rows]
        p.states = {name: None if a is None else a[rows] for name, a in self.states.items()}
        p.values = {name: [v[b] for b in rows] for name, v in self.values.items()}
        p.count = len(rows)
        p.width = max(w.particle_count for w in p.sources)
        p.labels = [self.labels[b] for b in rows]
        return p

    def run(self, index, frames: int, dt, every: int, record, threads: int, client, chunk, progress,
            scenes: Optional[List[str]] = None) -> Rollout:
        """The rollout of worlds `index` (a range of the batch), here or on the Dask `client`'s
        workers; their starting scene texts go to `scenes` when given ("" for a world refused
        before stepping)."""
        index = list(index)
        record = record_names(record)
        dt = _libmss.FRAME_DT_DEFAULT if dt is None else dt
        per_world = np.ndim(dt) > 0
        if per_world:
            dt = _real_array(dt, "dt")
            if dt.shape != (self.count,):
                raise ValueError(f"dt has shape {dt.shape}: give one frame length, or one per world ({self.count},)")
        count = len(index)
        records = frames // every + 1 if every >= 1 and frames >= 0 else 0  # else the C call refuses them
        out = _Results(count, records, self.width, record)
        out.counts[:] = [self.source(b).particle_count for b in index]
        bar = None
        if progress:
            try:
                from tqdm.auto import tqdm
            except ImportError as e:  # pragma: no cover - the message is the point
                raise ImportError("progress=True needs tqdm: pip install 'libmss[plot]' (or tqdm)") from e
            bar = tqdm(total=count * max(frames, 0), unit="frame")
        try:
            if client is not None:
                if scenes is not None:
                    scenes.extend(_scene_or_refused(self, b) for b in index)
                interrupted = self._on_cluster(client, index, frames, dt, every, record, threads, chunk, bar, out)
            else:
                interrupted = self._here(index, frames, dt, every, record, threads, bar, out, scenes)
        finally:
            if bar is not None:
                bar.close()
        return Rollout(
            positions=out.arrays["positions"],
            velocities=out.arrays["velocities"],
            energy=out.arrays["energy"],
            substeps=out.arrays["substeps"],
            status=out.status,
            messages=out.messages,
            frames_done=out.frames_done,
            particle_counts=out.counts,
            times=(np.arange(records) * every)[None, :] * dt[index][:, None] if per_world
            else np.arange(records) * (every * dt),
            frames=frames,
            every=every,
            dt=dt[index] if per_world else dt,
            interrupted=interrupted,
        )

    def _here(self, index, frames, dt, every, record, threads, bar, out: "_Results", scenes) -> bool:
        """The rows `index` on this machine's threads, into `out`; True when Ctrl+C stopped them."""
        worlds: List[Optional[World]] = []
        for i, b in enumerate(index):
            try:
                worlds.append(self.make(b))
            except Error as e:  # a value this world refuses: its status, not the batch's
                out.refused(i, e)
                worlds.append(None)
        if scenes is not None:
            scenes.extend(w.scene_text() if w is not None else "" for w in worlds)
        live = [i for i in range(len(index)) if worlds[i] is not None]
        if not live:
            return False

        def tell(done: int, total: int) -> None:
            if bar is not None:
                bar.update(done - bar.n)

        bits = 0
        for name in record:
            bits |= _RECORD_BITS[name]
        dts = dt[[index[i] for i in live]] if np.ndim(dt) > 0 else dt
        got = _libmss._rollout([worlds[i] for i in live], frames, dts, every, threads, bits, tell)
        out.fill(live, got)
        return bool(got["interrupted"])

    def _on_cluster(self, client, index, frames, dt, every, record, threads, chunk, bar, out: "_Results") -> bool:
        """The rows `index` in chunks on a Dask cluster's workers, each chunk's part of the batch
        made and stepped there; True when Ctrl+C stopped it (the chunks not done cancelled, their
        worlds INTERRUPTED)."""
        from distributed import as_completed

        if chunk is None:
            workers = max(1, len(client.scheduler_info().get("workers", {})))
            chunk = max(1, -(-len(index) // (4 * workers)))
        if not isinstance(chunk, int) or chunk < 1:
            raise ValueError(f"chunk {chunk!r}: must be an int >= 1")
        futures = {}
        for start in range(0, len(index), chunk):
            rows = list(range(start, min(start + chunk, len(index))))
            batch_rows = [index[i] for i in rows]
            part_dt = dt[batch_rows] if np.ndim(dt) > 0 else dt
            future = client.submit(_run_part, self.part(batch_rows), frames, part_dt, every, record, threads,
                                   pure=False)
            futures[future] = rows
        done = set()
        try:
            for future in as_completed(futures):
                got = future.result()
                rows = futures[future]
                out.fill(rows, {name: getattr(got, name) for name in
                                (*RECORDABLE, "status", "frames_done", "messages")})
                done.update(rows)
                if bar is not None:
                    bar.update(int(np.sum(got.frames_done)))
        except KeyboardInterrupt:
            client.cancel(list(futures))
            for i in range(len(index)):
                if i not in done and out.status[i] == 0:
                    out.status[i] = _libmss._STATUS_INTERRUPTED
                    out.messages[i] = "the rollout was interrupted before this world's chunk ran"
            return True
        return False


def _scene_or_refused(batch: Batch, b: int) -> str:
    """World b's starting scene text, or "" when it refuses its params."""
    try:
        return batch.make(b).scene_text()
    except Error:
        return ""


class _Results:
    """A rollout's result arrays, NaN (substeps -1) where nothing was recorded, filled part by part."""

    def __init__(self, count: int, records: int, width: int, record) -> None:
        self.arrays: Dict[str, Optional[np.ndarray]] = {}
        for name in RECORDABLE:
            if name not in record:
                self.arrays[name] = None
            elif name == "substeps":
                self.arrays[name] = np.full((count, records), -1, dtype=np.int32)
            elif name == "energy":
                self.arrays[name] = np.full((count, records, 4), np.nan)
            else:
                self.arrays[name] = np.full((count, records, width, 2), np.nan)
        self.status = np.zeros(count, dtype=np.int32)
        self.messages = [""] * count
        self.frames_done = np.zeros(count, dtype=np.int32)
        self.counts = np.zeros(count, dtype=np.int32)

    def refused(self, i: int, e: Error) -> None:
        self.status[i] = getattr(e, "code", _libmss._STATUS_BAD_VALUE)
        self.messages[i] = str(e)

    def fill(self, rows: List[int], got: Mapping[str, Any]) -> None:
        """Rows `rows` from a C rollout's output (or a part's Rollout, as a mapping)."""
        for name, array in self.arrays.items():
            if array is None:
                continue
            part = got[name]
            if name in ("positions", "velocities"):
                array[rows, :, : part.shape[2]] = part
            else:
                array[rows] = part
        for j, i in enumerate(rows):
            # a part's own refusals (its params) come back as its statuses too
            self.status[i] = got["status"][j]
            self.frames_done[i] = got["frames_done"][j]
            self.messages[i] = got["messages"][j]

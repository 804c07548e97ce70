# SPDX-License-Identifier: MIT
"""World.run: step a world for many frames and record what it did, as numpy arrays.

The recording is taken between frames from the world's own views (no copy of the scene is
made), so stepping with run() gives exactly the bits of calling step() in a loop.
"""

from __future__ import annotations

import dataclasses
from typing import Iterable, Optional, Union

import numpy as np

from ._libmss import UnstableError, World

#: What run() can record, one array each (the time is always recorded).
RECORDABLE = ("positions", "velocities", "energy", "substeps")


@dataclasses.dataclass
class Recording:
    """What World.run recorded: one row per recorded frame, the first row the state before the
    first frame (frame 0).

    times: (F,) s.  positions, velocities: (F, n, 2) m and m/s (None when not recorded).
    energy: (F, 4) J, columns kinetic, gravity, spring, total (None when not recorded).
    substeps: (F,) the sub-steps each frame used (0 for frame 0; None when not recorded).
    frames: the frames stepped; interrupted: True when Ctrl+C stopped the run early (the rows
    recorded so far are kept). A run stopped by UnstableError raises it with the Recording of
    the frames before as its `recording` attribute."""

    times: np.ndarray
    positions: Optional[np.ndarray]
    velocities: Optional[np.ndarray]
    energy: Optional[np.ndarray]
    substeps: Optional[np.ndarray]
    frames: int
    interrupted: bool = False

    ENERGY_COLUMNS = ("kinetic", "gravity", "spring", "total")

    def __repr__(self) -> str:
        recorded = [name for name in RECORDABLE if getattr(self, name) is not None]
        n = self.positions.shape[1] if self.positions is not None else None
        span = f"t = {self.times[0]:g} to {self.times[-1]:g} s" if len(self.times) else "no rows"
        return (
            f"Recording(frames={self.frames}, rows={len(self.times)}, {span}"
            + (f", particles={n}" if n is not None else "")
            + f", recorded={'+'.join(recorded) or 'times'}"
            + (", interrupted" if self.interrupted else "")
            + ")"
        )


def _energy_row(w: World) -> np.ndarray:
    e = w.energy()
    return np.array([e.kinetic, e.gravity, e.spring, e.total])


def run(
    self: World,
    frames: int,
    dt: float,
    substeps: Union[int, str],
    record: Optional[Iterable[str]],
    every: int,
    progress: bool,
    safety: Optional[float],
    max_substeps: Optional[int],
) -> Recording:
    """World.run (its defaults and documentation are the method's, in bindings/src/world_step.cpp)."""
    record = RECORDABLE if record is None else tuple(record)
    unknown = [r for r in record if r not in RECORDABLE]
    if unknown:
        raise ValueError(f"record: unknown {unknown}; choose from {RECORDABLE}")
    if frames < 0 or every < 1:
        raise ValueError(f"frames must be >= 0 and every >= 1 (got frames={frames}, every={every})")
    step_options = {}
    if safety is not None:
        step_options["safety"] = safety
    if max_substeps is not None:
        step_options["max_substeps"] = max_substeps
    rows = frames // every + 1
    n = self.particle_count
    times = np.zeros(rows)
    pos = np.zeros((rows, n, 2)) if "positions" in record else None
    vel = np.zeros((rows, n, 2)) if "velocities" in record else None
    energy = np.zeros((rows, 4)) if "energy" in record else None
    used = np.zeros(rows, dtype=np.int64) if "substeps" in record else None

    def keep(row: int, t: float, count: int) -> None:
        times[row] = t
        if pos is not None:
            pos[row] = self.positions
        if vel is not None:
            vel[row] = self.velocities
        if energy is not None:
            energy[row] = _energy_row(self)
        if used is not None:
            used[row] = count

    bar = None
    if progress:
        try:
            from tqdm.auto import tqdm
        except ImportError as e:  # pragma: no cover - the message is the point
            raise ImportError("progress=True needs tqdm: pip install 'libmss[plot]' (or tqdm)") from e
        bar = tqdm(total=frames, unit="frame")
    def recording(rows: int, stepped: int, interrupted: bool = False) -> Recording:
        cut = slice(0, rows)
        return Recording(
            times=times[cut],
            positions=None if pos is None else pos[cut],
            velocities=None if vel is None else vel[cut],
            energy=None if energy is None else energy[cut],
            substeps=None if used is None else used[cut],
            frames=stepped,
            interrupted=interrupted,
        )

    keep(0, 0.0, 0)
    row, done, interrupted = 1, 0, False
    try:
        for f in range(1, frames + 1):
            try:
                count = self.step(dt, substeps, **step_options)
            except UnstableError as e:
                stopped = UnstableError(f"frame {f} of {frames} (t = {(f - 1) * dt:g} to {f * dt:g} s): {e}")
                stopped.code, stopped.name = getattr(e, "code", None), getattr(e, "name", None)
                stopped.recording = recording(row, done)
                raise stopped from e
            done = f
            if f % every == 0:
                keep(row, f * dt, count)
                row += 1
            if bar is not None:
                bar.update(1)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if bar is not None:
            bar.close()
    return recording(row, done, interrupted)

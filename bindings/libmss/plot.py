# SPDX-License-Identifier: MIT
"""Plots of libmss worlds and recordings with matplotlib (the libmss[plot] extra).

    import libmss, libmss.plot
    w = libmss.default_scene()
    rec = w.run(300, record=("positions", "energy"))
    libmss.plot.draw(w)                       # the world on an Axes
    libmss.plot.energies(rec)                 # kinetic, gravity, spring and total over time
    libmss.plot.animate(rec, w, "chain.gif")  # GIF through Pillow, .mp4 through ffmpeg

Colours follow the viewer: free particles green, nailed ones yellow, springs grey.
"""

from __future__ import annotations

import os
import secrets
from typing import Optional

import numpy as np

from ._libmss import World
from ._run import Recording

FREE = "#28c83c"
NAILED = "#f0dc1e"
SPRING = "#9096aa"
WALLS = "#787c96"


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - the message is the point
        raise ImportError("libmss.plot needs matplotlib: pip install 'libmss[plot]'") from e
    return plt


def _segments(positions: np.ndarray, springs: np.ndarray) -> np.ndarray:
    return positions[springs] if len(springs) else np.zeros((0, 2, 2))


def draw(world: World, ax=None, *, positions: Optional[np.ndarray] = None, walls: bool = True):
    """Draw the world's particles (discs of their radius), springs and walls on `ax` (a new
    figure's when None), in world coordinates with equal axes; returns the Axes. `positions`
    (n, 2) draws another state of the same scene (a recorded frame)."""
    from matplotlib.collections import EllipseCollection, LineCollection
    from matplotlib.patches import Rectangle

    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    xy = np.asarray(world.positions if positions is None else positions)
    springs = np.asarray(world.springs)
    nailed = np.asarray(world.nailed)
    radii = np.asarray(world.radii)
    ax.add_collection(LineCollection(_segments(xy, springs), colors=SPRING, linewidths=1.0, zorder=1))
    diam = 2 * np.maximum(radii, 1e-3)
    ax.add_collection(EllipseCollection(diam, diam, np.zeros_like(diam), units="xy", offsets=xy,
                                        offset_transform=ax.transData,
                                        facecolors=[NAILED if k else FREE for k in nailed], zorder=2))
    box = world.walls
    if walls and box is not None:
        ax.add_patch(Rectangle((box[0], box[1]), box[2] - box[0], box[3] - box[1], fill=False, ec=WALLS, lw=1.5))
        ax.set_xlim(box[0], box[2])
        ax.set_ylim(box[1], box[3])
    elif len(xy):
        pad = 0.1 * max(float(np.ptp(xy[:, 0])), float(np.ptp(xy[:, 1])), 1e-3)
        ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
        ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return ax


def energies(recording: Recording, ax=None):
    """Plot the recorded kinetic, gravity, spring and total energy (J) against time (s) on
    `ax` (a new figure's when None); returns the Axes. Needs a recording with "energy"."""
    if recording.energy is None:
        raise ValueError("the recording has no energy: run(..., record=(..., 'energy'))")
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    for k, name in enumerate(Recording.ENERGY_COLUMNS):
        ax.plot(recording.times, recording.energy[:, k], label=name, lw=2.0 if name == "total" else 1.0)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("energy (J)")
    ax.legend()
    return ax


def animate(recording: Recording, world: World, path: str, *, fps: int = 30, dpi: int = 80) -> str:
    """Write the recorded positions of `world`'s scene as an animation: a .gif through Pillow,
    any other extension (.mp4) through ffmpeg. Returns the path."""
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter

    if recording.positions is None:
        raise ValueError("the recording has no positions: run(..., record=(..., 'positions'))")
    plt = _pyplot()
    fig, ax = plt.subplots()
    frames = recording.positions

    def show(k: int):
        ax.clear()
        draw(world, ax, positions=frames[k])
        ax.set_title(f"t = {recording.times[k]:.2f} s")
        return []

    anim = FuncAnimation(fig, show, frames=len(frames), blit=False)
    path = os.fspath(path)
    ext = os.path.splitext(path)[1]
    writer = PillowWriter(fps=fps) if ext.lower() == ".gif" else FFMpegWriter(fps=fps)
    # written beside the target and renamed over it: a crash never leaves a torn file
    # (a fresh name created exclusively, with the usual permissions: 0666 less the umask)
    root = os.path.splitext(path)[0]
    tmp = f"{root}.tmp.{os.getpid()}.{secrets.token_hex(4)}{ext}"
    os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
    if os.path.exists(path):
        os.chmod(tmp, os.stat(path).st_mode & 0o7777)
    try:
        anim.save(tmp, writer=writer, dpi=dpi)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    finally:
        plt.close(fig)
    return path

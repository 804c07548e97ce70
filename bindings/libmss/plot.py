# SPDX-License-Identifier: MIT
"""Plots of libmss worlds and recordings with matplotlib (the libmss[plot] extra).

    import libmss, libmss.plot
    w = libmss.default_scene()
    rec = w.run(300, record=("positions", "energy"))
    libmss.plot.draw(w)                       # the world on an Axes
    libmss.plot.energies(rec)                 # kinetic, gravity, spring and total over time
    libmss.plot.animate(rec, w, "chain.gif")  # GIF through Pillow, .mp4 through ffmpeg
    libmss.plot.stability_map(r, k, dt)       # a rollout's sweep over K x dt (energy_rise)

Colours follow the viewer: free particles green, nailed ones yellow, springs grey.
"""

from __future__ import annotations

import os
import secrets
from typing import Optional

import numpy as np

from ._libmss import OBSTACLE_BOX, OBSTACLE_CIRCLE, World
from ._rollout import Rollout
from ._run import Recording

FREE = "#28c83c"
NAILED = "#f0dc1e"
SPRING = "#9096aa"
WALLS = "#787c96"
OBSTACLE = "#9650cd"  # the viewer's obstacle colour


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - the message is the point
        raise ImportError("libmss.plot needs matplotlib: pip install 'libmss[plot]'") from e
    return plt


def _segments(positions: np.ndarray, springs: np.ndarray) -> np.ndarray:
    return positions[springs] if len(springs) else np.zeros((0, 2, 2))


def _draw(world: World, ax, xy: np.ndarray, walls: bool):
    """draw()'s work; returns the two collections a frame changes (springs, discs)."""
    from matplotlib.collections import EllipseCollection, LineCollection
    from matplotlib.patches import Rectangle

    springs = np.asarray(world.springs)
    nailed = np.asarray(world.nailed)
    radii = np.asarray(world.radii)
    lines = ax.add_collection(LineCollection(_segments(xy, springs), colors=SPRING, linewidths=1.0, zorder=1))
    diam = 2 * np.maximum(radii, 1e-3)
    discs = ax.add_collection(EllipseCollection(diam, diam, np.zeros_like(diam), units="xy", offsets=xy,
                                                offset_transform=ax.transData,
                                                facecolors=[NAILED if k else FREE for k in nailed], zorder=2))
    _draw_obstacles(world, ax)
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
    return lines, discs


def obstacle_patches(world: World) -> list:
    """One matplotlib patch per obstacle of the world, in world coordinates: a segment as its
    capsule (a line of width 1 pt when its radius is 0), a circle, a turned box."""
    from matplotlib.patches import Circle, PathPatch, Polygon
    from matplotlib.path import Path

    out = []
    for kind, g in zip(np.asarray(world.obstacle_kinds), np.asarray(world.obstacle_geometry)):
        if kind == OBSTACLE_CIRCLE:
            out.append(Circle((g[0], g[1]), g[2], fc=OBSTACLE, ec=OBSTACLE))
        elif kind == OBSTACLE_BOX:
            c, s = np.cos(g[4]), np.sin(g[4])
            corners = np.array([[-g[2], -g[3]], [g[2], -g[3]], [g[2], g[3]], [-g[2], g[3]]])
            out.append(Polygon(corners @ np.array([[c, s], [-s, c]]) + g[:2], closed=True, fc=OBSTACLE, ec=OBSTACLE))
        else:
            a, b, r = g[:2], g[2:4], g[4]
            length = float(np.hypot(*(b - a)))
            if r > 0:
                # the capsule: a half circle about each end, joined
                u = (b - a) / length if length > 0 else np.array([1.0, 0.0])
                v = np.array([-u[1], u[0]])
                t = np.linspace(0.5 * np.pi, -0.5 * np.pi, 17)[:, None]
                around_b = b + r * (np.cos(t) * u + np.sin(t) * v)
                around_a = a - r * (np.cos(t) * u + np.sin(t) * v)
                out.append(Polygon(np.vstack([around_b, around_a]), closed=True, fc=OBSTACLE, ec=OBSTACLE))
            else:
                out.append(PathPatch(Path([a, b]), ec=OBSTACLE, lw=1.5, fill=False))
    return out


def _draw_obstacles(world: World, ax) -> None:
    for p in obstacle_patches(world):
        p.set_zorder(0)
        ax.add_patch(p)


def draw(world: World, ax=None, *, positions: Optional[np.ndarray] = None, walls: bool = True):
    """Draw the world's particles (discs of their radius), springs and walls on `ax` (a new
    figure's when None), in world coordinates with equal axes; returns the Axes. `positions`
    (n, 2) draws another state of the same scene (a recorded frame)."""
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    _draw(world, ax, np.asarray(world.positions if positions is None else positions), walls)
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


#: The fastest frame rate a GIF plays at: its delays are whole hundredths of a second, and
#: browsers play a delay under 2 of them as 10. A faster recording plays every k-th row.
GIF_MAX_FPS = 50


def playback(recording: Recording, fps: Optional[float], gif: bool) -> "tuple[float, int]":
    """The frame rate and the row stride animate() uses: by default the recording's own rate
    (1 / the time between rows), so the animation plays in real time; for a GIF faster than
    GIF_MAX_FPS every k-th row at rate / k (60 Hz rows: every second one at 30 fps)."""
    times = recording.times
    if fps is None:
        rate = 1.0 / float(times[1] - times[0]) if len(times) > 1 and times[1] > times[0] else 30.0
        stride = int(np.ceil(rate / GIF_MAX_FPS - 1e-9)) if gif else 1
        return rate / stride, stride
    if not fps > 0:
        raise ValueError(f"fps {fps}: must be > 0 (or None, the recording's own rate)")
    return float(fps), 1


def _frames(fig, moving, show, rows):
    """Blitting: the figure drawn once without the moving artists, then for each row the
    background put back and only those artists drawn on it; yields each frame's RGB pixels."""
    for artist in moving:
        artist.set_animated(True)
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    for k in rows:
        canvas.restore_region(background)
        for artist in show(k):
            artist.axes.draw_artist(artist)
        yield np.asarray(canvas.buffer_rgba())[:, :, :3]


def _write_gif(path: str, frames, rate: float) -> None:
    from PIL import Image

    # each frame to the first frame's palette as it comes (a third of the memory of RGB, and
    # no palette search per frame: the scene's colours do not change); delays in ms
    images = []
    for rgb in frames:
        image = Image.fromarray(rgb)
        if not images:
            images.append(image.quantize(colors=128, dither=Image.Dither.NONE))
        else:
            images.append(image.quantize(palette=images[0], dither=Image.Dither.NONE))
    # GIF delays are whole hundredths: each frame's is rounded where its end falls (30, 40, 30 ms
    # ... at 30 fps), so the whole plays in real time
    ends = [round(100 * (k + 1) / rate) for k in range(len(images))]
    durations = [10 * (e - s) for s, e in zip([0] + ends[:-1], ends)]
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:], duration=durations, loop=0)


def _write_ffmpeg(path: str, frames, rate: float, size: "tuple[int, int]") -> None:
    import shutil
    import subprocess

    import matplotlib

    ffmpeg = shutil.which(matplotlib.rcParams["animation.ffmpeg_path"])
    if ffmpeg is None:
        raise RuntimeError(f"animate: {os.path.basename(path)} needs ffmpeg on PATH (a .gif needs only Pillow)")
    command = [ffmpeg, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{size[0]}x{size[1]}",
               "-r", f"{rate:.12g}", "-i", "-", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", path]
    with subprocess.Popen(command, stdin=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
        try:
            for rgb in frames:
                proc.stdin.write(np.ascontiguousarray(rgb).tobytes())
        finally:
            proc.stdin.close()
            err = proc.stderr.read().decode(errors="replace")
        if proc.wait() != 0:
            raise RuntimeError(f"animate: ffmpeg failed writing {os.path.basename(path)}: {err.strip()}")


def animate(recording: Recording, world: World, path: str, *, fps: Optional[float] = None, dpi: int = 80) -> str:
    """Write the recorded positions of `world`'s scene as an animation: a .gif through Pillow,
    any other extension (.mp4) through ffmpeg. Returns the path.

    fps None (the default) plays at the recording's own rate, in real time (see playback(): a
    GIF of a recording faster than GIF_MAX_FPS plays every k-th row). The scene is drawn once
    and each frame only redraws its springs, discs and clock over it (blitting: 300 frames of
    a 100-particle scene in about 3 s, docs/benchmarks.md, against some 35 s when every frame
    was drawn anew)."""
    if recording.positions is None:
        raise ValueError("the recording has no positions: run(..., record=(..., 'positions'))")
    path = os.fspath(path)
    ext = os.path.splitext(path)[1]
    gif = ext.lower() == ".gif"
    rate, stride = playback(recording, fps, gif)
    plt = _pyplot()
    fig, ax = plt.subplots(dpi=dpi)
    springs = np.asarray(world.springs)
    lines, discs = _draw(world, ax, recording.positions[0], True)
    clock = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", ha="left")

    def show(k: int):
        xy = recording.positions[k]
        lines.set_segments(_segments(xy, springs))
        discs.set_offsets(xy)
        clock.set_text(f"t = {recording.times[k]:.2f} s")
        return lines, discs, clock

    frames = _frames(fig, (lines, discs, clock), show, range(0, len(recording.positions), stride))
    # written beside the target and renamed over it: a crash never leaves a torn file
    # (a fresh name created exclusively, with the usual permissions: 0666 less the umask)
    root = os.path.splitext(path)[0]
    tmp = f"{root}.tmp.{os.getpid()}.{secrets.token_hex(4)}{ext}"
    os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
    if os.path.exists(path):
        os.chmod(tmp, os.stat(path).st_mode & 0o7777)
    try:
        if gif:
            _write_gif(tmp, frames, rate)
        else:
            width, height = fig.canvas.get_width_height()
            _write_ffmpeg(tmp, frames, rate, (width, height))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    finally:
        plt.close(fig)
    return path


def energy_rise(result: Rollout) -> np.ndarray:
    """(B,) each world's largest rise of its total energy over its start, as a ratio
    max_r E_r / E_0 (result.energy, so a rollout recording "energy"); inf for a world that
    stopped (UNSTABLE, ...), which no finite rise describes."""
    if result.energy is None:
        raise ValueError("energy_rise needs a rollout that recorded 'energy'")
    total = result.energy[:, :, 3]
    start = np.abs(total[:, 0])
    rise = np.nanmax(total, axis=1) / np.where(start > 0, start, np.nan)
    return np.where(result.status == 0, rise, np.inf)


def stability_map(result: Rollout, x: np.ndarray, y: np.ndarray, ax=None, *, predicted=None,
                  xlabel: str = "K (N)", ylabel: str = "sub-step h (s)"):
    """A sweep's stability map: world b at (x[b], y[b]) of a grid (e.g. K x the sub-step),
    coloured by energy_rise on a log scale, worlds that stopped dark red; `predicted`, an
    (x, h) pair of arrays (e.g. K and max_stable_dt at each K), is drawn over it as the
    predicted limit. Both axes logarithmic. Returns the Axes."""
    plt = _pyplot()
    from matplotlib.colors import LogNorm

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != (len(result),) or y.shape != (len(result),):
        raise ValueError(f"x and y need one value per world ({len(result)},); got {x.shape} and {y.shape}")
    xs, ys = np.unique(x), np.unique(y)
    grid = np.full((len(ys), len(xs)), np.nan)
    grid[np.searchsorted(ys, y), np.searchsorted(xs, x)] = energy_rise(result)
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.2))
    cmap = plt.get_cmap("viridis").with_extremes(over="#7a0010")
    finite = grid[np.isfinite(grid)]
    top = max(10.0, float(finite.max()) if finite.size else 10.0)
    mesh = ax.pcolormesh(_edges(xs), _edges(ys), np.where(np.isinf(grid), top * 10, grid), cmap=cmap,
                         norm=LogNorm(vmin=max(1e-3, float(finite.min()) if finite.size else 1.0), vmax=top),
                         shading="flat")
    ax.figure.colorbar(mesh, ax=ax, extend="max", label="largest energy / start (dark red: stopped)")
    if predicted is not None:
        px, ph = (np.asarray(v, dtype=float) for v in predicted)
        ax.plot(px, ph, color="white", lw=2, label="predicted limit (max_stable_dt)")
        ax.legend(loc="lower left", fontsize="small")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return ax


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted positive centres, midway on a log scale."""
    if len(centres) == 1:
        return np.array([centres[0] / 1.5, centres[0] * 1.5])
    logs = np.log(centres)
    mid = (logs[1:] + logs[:-1]) / 2
    return np.exp(np.concatenate([[2 * logs[0] - mid[0]], mid, [2 * logs[-1] - mid[-1]]]))

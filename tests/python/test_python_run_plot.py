# SPDX-License-Identifier: MIT
"""World.run records a run as numpy arrays with the bits of stepping by hand (expected: the
same positions as a loop of World.step, frame for frame), and libmss.plot draws worlds,
energies and animations (matplotlib's Agg backend; the files are checked for what they hold)."""

from __future__ import annotations

import os

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import libmss  # noqa: E402
import libmss.plot  # noqa: E402


def test_run_records_what_a_loop_of_steps_gives() -> None:
    a, b = libmss.default_scene(), libmss.default_scene()
    rec = a.run(90, 1 / 60, 2, every=3)
    assert rec.frames == 90 and not rec.interrupted
    assert rec.positions.shape == (31, 5, 2) and rec.velocities.shape == (31, 5, 2)
    assert rec.energy.shape == (31, 4) and rec.substeps.tolist() == [0] + [2] * 30
    assert np.allclose(rec.times, np.arange(31) * 3 / 60)
    assert np.array_equal(rec.positions[0], b.positions)
    for k in range(1, 31):
        for _ in range(3):
            b.step(1 / 60, 2)
        assert np.array_equal(rec.positions[k], b.positions)
        e = b.energy()
        assert rec.energy[k].tolist() == [e.kinetic, e.gravity, e.spring, e.total]


def test_run_records_only_what_is_asked_and_refuses_unknown_names() -> None:
    rec = libmss.default_scene().run(10, record=("energy",), progress=True)
    assert rec.positions is None and rec.velocities is None and rec.substeps is None
    assert rec.energy.shape == (11, 4)
    with pytest.raises(ValueError, match="unknown"):
        libmss.default_scene().run(1, record=("colour",))


def test_ctrl_c_stops_a_run_between_frames_and_keeps_the_rows(monkeypatch) -> None:
    """A KeyboardInterrupt in the 5th frame: four frames are kept, and interrupted is set."""
    w = libmss.default_scene()
    calls = {"n": 0}
    step = libmss.World.step

    def interrupting(self, *args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 5:
            raise KeyboardInterrupt
        return step(self, *args, **kwargs)

    monkeypatch.setattr(libmss.World, "step", interrupting)
    rec = w.run(100)
    assert rec.interrupted and rec.frames == 4 and rec.positions.shape == (5, 5, 2)


def test_plots_draw_the_world_and_the_energies(tmp_path) -> None:
    w = libmss.default_scene()
    rec = w.run(60)
    ax = libmss.plot.draw(w)
    assert len(ax.collections) == 2 and len(ax.patches) == 1  # springs, discs; the walls
    assert len(ax.collections[0].get_segments()) == w.spring_count
    ax = libmss.plot.energies(rec)
    assert [line.get_label() for line in ax.get_lines()] == ["kinetic", "gravity", "spring", "total"]
    assert np.array_equal(ax.get_lines()[3].get_ydata(), rec.energy[:, 3])


def test_plots_draw_the_obstacles() -> None:
    """draw() adds one patch per obstacle beside the walls': a capsule as a closed outline whose
    points lie at its radius from the segment (the capsule's definition), a circle of its radius,
    a box's four corners turned by its angle, and a thin segment as a line between its ends."""
    import math

    w = libmss.World(collisions=True)
    w.add_segment(-0.5, -0.5, 0.5, -0.3, radius=0.05)
    w.add_circle(0.2, 0.4, 0.15)
    w.add_box(-0.4, 0.3, 0.2, 0.1, angle=0.5)
    w.add_segment(0.6, 0.6, 0.9, 0.8)
    ax = libmss.plot.draw(w)
    assert len(ax.patches) == 1 + w.obstacle_count
    capsule, circle, box, line = ax.patches[:4]
    pts = capsule.get_xy()
    dist = [w.obstacle_distance(0, float(x), float(y))[0] for x, y in pts]
    assert np.allclose(dist, 0.0, atol=1e-12)
    assert circle.get_radius() == 0.15 and tuple(circle.center) == (0.2, 0.4)
    corner = box.get_xy()[2]  # (+hw, +hh) turned by 0.5 rad about the centre
    c, s = math.cos(0.5), math.sin(0.5)
    assert np.allclose(corner, [-0.4 + 0.2 * c - 0.1 * s, 0.3 + 0.2 * s + 0.1 * c])
    assert np.allclose(line.get_path().vertices, [[0.6, 0.6], [0.9, 0.8]])


def test_animate_writes_a_whole_gif(tmp_path) -> None:
    from PIL import Image

    w = libmss.default_scene()
    rec = w.run(30, every=3)
    path = libmss.plot.animate(rec, w, tmp_path / "chain.gif", fps=20)
    with Image.open(path) as im:
        assert im.format == "GIF" and im.n_frames == len(rec.times)
    assert sorted(os.listdir(tmp_path)) == ["chain.gif"]  # no temporary file left


def test_animate_plays_at_the_recordings_own_rate(tmp_path) -> None:
    """Issue 29: animate() defaulted to 30 fps, so 60 Hz rows played at half speed. Expected by
    default: real time. Rows 3 frames of 1/60 s apart (20 Hz) give a GIF of every row at 50 ms
    a frame; 60 Hz rows, faster than a GIF plays (its delays are whole hundredths, and browsers
    play under 2 as 10), give every second row at 1/30 s, so 1 s of simulation still lasts 1 s."""
    from PIL import Image

    w = libmss.default_scene()
    slow = w.run(30, every=3)  # 11 rows, 0.05 s apart
    path = libmss.plot.animate(slow, w, tmp_path / "slow.gif")
    with Image.open(path) as im:
        assert im.n_frames == len(slow.times) and im.info["duration"] == 50
    fast = w.run(60)  # 61 rows, 1/60 s apart
    path = libmss.plot.animate(fast, w, tmp_path / "fast.gif")
    with Image.open(path) as im:
        assert im.n_frames == 31
        total = 0
        for k in range(im.n_frames):
            im.seek(k)
            total += im.info["duration"]
        assert abs(total - 31 * 1000 / 30) <= 10  # whole hundredths, rounded where each frame ends
    assert libmss.plot.playback(fast, None, gif=False) == (pytest.approx(60.0), 1)
    assert libmss.plot.playback(fast, 12, gif=True) == (12.0, 1)


def test_animate_moves_the_scene_without_redrawing_it(tmp_path) -> None:
    """Expected: the frames differ as the positions do (the springs and discs move; the last frame
    is not the first), though the scene is drawn once."""
    from PIL import Image, ImageChops

    w = libmss.default_scene()
    rec = w.run(30, every=10)
    path = libmss.plot.animate(rec, w, tmp_path / "chain.gif")
    with Image.open(path) as im:
        im.seek(0)
        first = im.convert("RGB")
        im.seek(im.n_frames - 1)
        last = im.convert("RGB")
    assert ImageChops.difference(first, last).getbbox() is not None


def test_recording_repr_is_short() -> None:
    """Issue 29: printing a Recording dumped its arrays (the whole substeps array). Expected: one
    line naming the frames, rows, time span, particles and what was recorded."""
    w = libmss.default_scene()
    rec = w.run(300, 1 / 60, 4)
    text = repr(rec)
    assert text == ("Recording(frames=300, rows=301, t = 0 to 5 s, particles=5, "
                    "recorded=positions+velocities+energy+substeps)")
    assert "array" not in text and len(text) < 120


def test_restore_backup_without_a_backup_speaks_of_the_backup() -> None:
    """Issue 29: restore_backup() with no backup said "undo needs a backup first ... before undo",
    while undo() is the edit history. Expected: the message names backup and restore_backup."""
    w = libmss.default_scene()
    with pytest.raises(libmss.StateError) as caught:
        w.restore_backup()
    text = str(caught.value)
    assert "no backup to restore: call backup (B) before restore_backup (U)" in text
    assert "before undo" not in text

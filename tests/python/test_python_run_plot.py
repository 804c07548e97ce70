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


def test_animate_writes_a_whole_gif(tmp_path) -> None:
    from PIL import Image

    w = libmss.default_scene()
    rec = w.run(30, every=3)
    path = libmss.plot.animate(rec, w, tmp_path / "chain.gif", fps=20)
    with Image.open(path) as im:
        assert im.format == "GIF" and im.n_frames == len(rec.times)
    assert sorted(os.listdir(tmp_path)) == ["chain.gif"]  # no temporary file left

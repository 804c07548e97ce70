# SPDX-License-Identifier: MIT
"""No silent blow-up by default (issue 29): the energy guard is on in every new World, a run
it stops raises UnstableError naming the frame, the energy ratio, the sub-step, the largest
stable sub-step and the cure, and the Recording of the frames before comes with it.

The scene is the issue's: a 20 x 15 cloth 0.1 m apart from (-0.95, 0.9), its top corners
nailed, in walls of +-1.5 m, stepped w.run(240, 1/60, 1). Before the change it went from
5.7 J to 2510 J, particles reaching 494 m/s, with no exception, though max_stable_dt() said
0.0171 s (above 1/60) before the run: the springs compress under gravity and leave the
estimate's linear range."""

from __future__ import annotations

import re

import numpy as np
import pytest

import libmss


def issue_cloth() -> libmss.World:
    w = libmss.World(capacity=2000, walls=(-1.5, -1.5, 1.5, 1.5))
    libmss.add_cloth(w, 20, 15, origin=(-0.95, 0.9), spacing=0.1)
    return w


def guard_bound(w: libmss.World, factor: float = 10.0) -> float:
    """The total energy (J) at which the guard trips, from docs/physics.md section 5: the
    available energy A = total - floor may reach factor x (A at the reference + the scale), the
    floor every free particle at the box's lowest side (or where it is, if lower), the scale
    M_free |g| max(bounding-box diagonal, 1 m)."""
    g = np.asarray(w.gravity)
    free = ~np.asarray(w.nailed, dtype=bool)
    m, x = np.asarray(w.masses)[free], np.asarray(w.positions)
    xmin, ymin, xmax, ymax = w.walls
    corner = -(g[0] * (xmax if g[0] > 0 else xmin) + g[1] * (ymax if g[1] > 0 else ymin))
    floor = float(np.sum(m * np.minimum(corner, -(x[free] @ g))))
    diagonal = float(np.hypot(*(x.max(axis=0) - x.min(axis=0))))
    scale = m.sum() * float(np.hypot(*g)) * max(diagonal, 1.0)
    return factor * (w.energy().total - floor + scale) + floor


def test_issue_cloth_raises_instead_of_blowing_up() -> None:
    """Expected: UnstableError before frame 240 (the unguarded run reached 2510 J from 5.7 J);
    the frames before it recorded, none above the guard's bound (factor 10 over its reference,
    about 1190 J here), and the world left at the last good frame."""
    w = issue_cloth()
    assert w.max_stable_dt() > 1 / 60  # the issue's 0.0171 s: the estimate said it was fine
    bound = guard_bound(w)
    assert bound < 2510.0
    with pytest.raises(libmss.UnstableError) as caught:
        w.run(240, 1 / 60, 1)
    rec = caught.value.recording
    assert isinstance(rec, libmss.Recording)
    assert caught.value.name == "MSS_ERR_UNSTABLE" and caught.value.code == 11  # as step() raises it
    assert 0 < rec.frames < 240
    assert len(rec.times) == rec.frames + 1 and rec.positions.shape == (rec.frames + 1, 300, 2)
    assert rec.energy[:, 3].max() <= bound
    np.testing.assert_array_equal(w.positions, rec.positions[-1])
    np.testing.assert_array_equal(w.velocities, rec.velocities[-1])


def test_unstable_error_names_frame_ratio_step_limit_and_cure() -> None:
    """Expected, in the message: the frame (of 240) and its time span, the energy ratio over the
    guard's factor 10, the step dt = 1/60 in 1 sub-step, the largest stable sub-step (the value
    max_stable_dt() gives at the state put back), and the cure: substeps='auto' or at least N
    sub-steps, N >= 2 (twice the count at least)."""
    w = issue_cloth()
    with pytest.raises(libmss.UnstableError) as caught:
        w.run(240, 1 / 60, 1)
    text = str(caught.value)
    frame = caught.value.recording.frames + 1
    assert text.startswith(f"frame {frame} of 240 (t = {(frame - 1) / 60:g} to {frame / 60:g} s): ")
    ratio = re.search(r"rose to ([0-9.e+]+) times its reference, over the factor 10;", text)
    assert ratio and float(ratio.group(1)) > 10.0
    assert "dt 0.016666666666666666 in 1 sub-steps" in text
    assert "the sub-step is 0.016666666666666666 s" in text
    limit = re.search(r"the largest stable sub-step ([0-9.e+-]+) s", text)
    assert limit and float(limit.group(1)) == w.max_stable_dt()
    cure = re.search(r"use mss_world_step_auto \(Python: substeps='auto'\) or at least ([0-9]+) sub-steps", text)
    assert cure and int(cure.group(1)) >= 2


def test_the_cure_named_works() -> None:
    """Expected: substeps='auto', which the message names, runs the issue's 240 frames with the
    guard on and the energy bounded (it never rises above its start by more than the automatic
    step's check allows, so below 2 x the start here)."""
    w = issue_cloth()
    rec = w.run(240, 1 / 60, "auto")
    assert rec.frames == 240
    assert rec.energy[:, 3].max() < rec.energy[0, 3] + 2 * abs(rec.energy[0, 3]) + 1.0


def test_guard_off_is_the_old_silent_blow_up() -> None:
    """Expected: with the guard turned off (set_energy_guard(False)) the issue's run reaches
    the runaway it reported (over 1000 J; the issue saw 2510 J) without an exception: the guard
    is what stops it, and it is on unless turned off."""
    w = issue_cloth()
    w.set_energy_guard(False)
    rec = w.run(240, 1 / 60, 1)
    assert rec.frames == 240 and rec.energy[:, 3].max() > 1000.0


def test_guard_only_observes() -> None:
    """Expected: a run the guard lets through has the same bits as with it off (the default
    scene, 120 frames of 4 sub-steps)."""
    on, off = libmss.default_scene(), libmss.default_scene()
    off.set_energy_guard(False)
    a, b = on.run(120, 1 / 60, 4), off.run(120, 1 / 60, 4)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.velocities, b.velocities)

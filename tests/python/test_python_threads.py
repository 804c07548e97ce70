# SPDX-License-Identifier: MIT
"""Threads: the `threads` setting splits a step over several threads and must not change a
single bit (each particle's force is summed in spring order whatever the cut; docs/physics.md),
and World.step releases the GIL, so worlds stepped in several Python threads at once end where
they end stepped one after the other. Expected values: the one-thread run of the same scene."""

from __future__ import annotations

import copy
import threading
import time

import numpy as np
import pytest

import libmss


@pytest.mark.parametrize("integrator", list(libmss.INTEGRATORS))
@pytest.mark.parametrize("threads", [2, 0])
def test_every_thread_count_gives_the_bits_of_one(integrator: str, threads: int) -> None:
    """The 100 x 100 benchmark grid (19800 springs, above MSS_PARALLEL_MIN_SPRINGS), walls on,
    30 frames: positions and velocities equal bit for bit to the one-thread run."""
    one = libmss.benchmark_grid(100, walls=True, integrator=integrator)
    many = libmss.benchmark_grid(100, walls=True, integrator=integrator)
    many.threads = threads
    for _ in range(30):
        one.step(1 / 60, 4)
        many.step(1 / 60, 4)
    assert np.array_equal(one.positions, many.positions)
    assert np.array_equal(one.velocities, many.velocities)


def test_the_threads_setting_is_a_keyword_and_survives_a_file() -> None:
    """threads is a row of the settings table: a keyword, a property, a line of the file."""
    w = libmss.World(threads=3)
    assert w.threads == 3 and libmss.load_text(w.scene_text()).threads == 3
    with pytest.raises(libmss.BadValueError, match="threads -1"):
        w.threads = -1


def test_worlds_stepped_in_python_threads_end_as_stepped_in_turn() -> None:
    """Two Python threads step their own worlds at once (the GIL is released inside step): each
    ends exactly where the same world stepped alone ends."""
    alone = [libmss.benchmark_grid(50), libmss.benchmark_grid(60)]
    together = [libmss.benchmark_grid(50), libmss.benchmark_grid(60)]
    for w in alone:
        for _ in range(40):
            w.step(1 / 60, 4)

    def run(w: libmss.World) -> None:
        for _ in range(40):
            w.step(1 / 60, 4)

    workers = [threading.Thread(target=run, args=(w,)) for w in together]
    for t in workers:
        t.start()
    for t in workers:
        t.join()
    for a, b in zip(alone, together):
        assert a.state_hash() == b.state_hash()


def test_saves_of_one_world_run_at_once_and_take_turns_with_its_steps(tmp_path) -> None:
    """Two Python threads save one world over and over while a third steps it. A save only
    reads the world (a const C call), so the two may run at once; a step changes it, so it
    takes turns with them, and every file holds one whole state the world went through.
    Expected: each file's text is the scene text of the world before or after one of its
    steps, taken from a copy stepped alone (a step is deterministic), and the world ends as
    the copy does."""
    w = libmss.benchmark_grid(40)
    ref = copy.deepcopy(w)
    steps = 20
    states = {ref.scene_text()}
    for _ in range(steps):
        ref.step(1 / 60, 4)
        states.add(ref.scene_text())
    done = threading.Event()
    files: list = []

    def saver(i: int) -> None:
        n = 0
        while n == 0 or not done.is_set():
            path = tmp_path / f"saver{i}-{n}.mss"
            w.save(path)
            files.append(path)
            n += 1

    def stepper() -> None:
        for _ in range(steps):
            w.step(1 / 60, 4)
            time.sleep(0.002)  # lets the savers in between the steps
        done.set()

    workers = [threading.Thread(target=saver, args=(i,)) for i in range(2)] + [threading.Thread(target=stepper)]
    for t in workers:
        t.start()
    for t in workers:
        t.join()
    assert len(files) >= 2
    assert all(p.read_text() in states for p in files)
    assert w.scene_text() == ref.scene_text()

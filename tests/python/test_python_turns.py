# SPDX-License-Identifier: MIT
"""Every call on a World takes its turn (bindings/src/world.hpp, World::Turn; docs/python.md,
"Threads and signal handlers"): reads share the world, changes have it alone, and a call made on
a world by the thread that is inside another call on it (a signal handler run by the world's own
step) is refused with StateError (MSS_ERR_BUSY) naming both calls, never waited for nor let in.

The handler tests run a step long enough to take seconds (the 40 x 40 benchmark grid, 1600
particles, 200000 sub-steps) and arm SIGALRM 20 ms in; Python runs the handler at the step's
next signal check (every few milliseconds), inside the step. The handler's call raises, the
exception ends the step at its last whole sub-step (as Ctrl+C does) and reaches the caller.
Expected: StateError naming the handler's call and World.step, the world still holding its 1600
particles and 3120 springs (benchmark_grid: 2 n (n - 1) springs), the file the handler would
have written absent."""

from __future__ import annotations

import signal
import threading

import pytest

import libmss

HANDLER_CALLS = {
    "remove_particle": lambda w, path: w.remove_particle(0),
    "step": lambda w, path: w.step(1 / 60),
    "save": lambda w, path: w.save(path),
    "particle_count": lambda w, path: w.particle_count,
    "stiffness": lambda w, path: setattr(w, "stiffness", 50.0),
    "undo": lambda w, path: w.undo(),
}


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs signal.setitimer")
@pytest.mark.parametrize("call", list(HANDLER_CALLS))
def test_a_signal_handler_calling_into_the_world_its_step_is_changing_is_refused(call, tmp_path) -> None:
    w = libmss.benchmark_grid(40)
    path = tmp_path / "from_the_handler.mss"
    seen: list = []

    def handler(signum, frame) -> None:
        try:
            HANDLER_CALLS[call](w, path)
        except libmss.StateError as e:
            seen.append(e)
            raise

    previous = signal.signal(signal.SIGALRM, handler)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.02)
        with pytest.raises(libmss.StateError) as raised:
            w.step(1 / 60, 200000)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    assert seen and raised.value is seen[0]
    assert raised.value.name == "MSS_ERR_BUSY"
    assert f"World.{call} called while this thread is inside World.step on the same world" in str(raised.value)
    assert (w.particle_count, w.spring_count) == (1600, 3120)
    assert not path.exists()
    w.step(1 / 60)  # the world steps on as usual


def test_a_call_waits_for_a_step_in_another_thread_and_sees_its_end() -> None:
    """A reader in another thread, started while a long step runs, gets the world as the step
    left it, never half-way: its energy and state hash are those after the step, equal to a
    copy's stepped alone (a step is deterministic)."""
    w = libmss.benchmark_grid(30)
    ref = libmss.benchmark_grid(30)
    ref.step(1 / 60, 20000)
    started = threading.Event()
    seen: list = []

    def reader() -> None:
        started.wait()
        seen.append((w.energy().total, w.state_hash()))

    t = threading.Thread(target=reader)
    t.start()

    def tick(signum, frame) -> None:  # the step is under way when the handler runs
        started.set()

    previous = signal.signal(signal.SIGALRM, tick)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.01)
        w.step(1 / 60, 20000)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    started.set()
    t.join(timeout=60)
    assert not t.is_alive()
    assert seen == [(ref.energy().total, ref.state_hash())]

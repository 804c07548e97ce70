# SPDX-License-Identifier: MIT
"""Ctrl+C in a long step: a child interpreter starts a step long enough to take seconds (a chain of
2000 particles, 2^19 sub-steps); a thread of the child says so once the positions have moved (the
step is under way: nothing else moves them), and the test sends the child SIGINT. The step must stop within
its next signal check and raise KeyboardInterrupt, leaving the world in the state of its last
whole sub-step: the child steps a fresh copy of the scene by the k sub-steps World.last_error
names and compares the two bit for bit (dt = 2^-6 over 2^19 sub-steps gives h = 2^-25 exactly,
and k h / k is h again, so both step by the same h). Nothing here is timed."""

import signal
import subprocess
import sys
import textwrap

import libmss

CHILD = textwrap.dedent(
    """
    import re, sys, threading
    import numpy as np
    import libmss

    def chain():
        n = 2000
        w = libmss.World(particle_capacity=n, spring_capacity=n, has_walls=False)
        xy = np.column_stack([np.linspace(0.0, 1.0, n), np.zeros(n)])
        w.add_particles(xy)
        w.nail(0)
        w.add_springs(np.column_stack([np.arange(n - 1), np.arange(1, n)]))
        return w

    w = chain()
    substeps = 2**19
    start = w.positions.copy()

    view = w.positions  # taken before the step: reading its numbers takes no turn (docs/python.md)

    def report_when_stepping():
        while np.array_equal(view, start):
            pass
        print("stepping", flush=True)

    watcher = threading.Thread(target=report_when_stepping)
    watcher.start()
    try:
        w.step(2.0**-6, substeps)
    except KeyboardInterrupt:
        pass
    else:
        sys.exit("the step ran to its end: SIGINT was not honoured")
    watcher.join()
    done = re.search(r"after sub-step ([0-9]+) of ([0-9]+)", w.last_error)
    assert done is not None and int(done.group(2)) == substeps, w.last_error
    k = int(done.group(1))
    assert 0 < k < substeps
    same = chain()
    same.step(k * 2.0**-25, k)
    assert np.array_equal(w.positions, same.positions) and np.array_equal(w.velocities, same.velocities)
    assert w.state_hash() == same.state_hash()
    w.step(1 / 60)  # the world steps on as usual
    print("interrupted after", k)
    """
)


def test_ctrl_c_stops_a_long_step_at_a_whole_sub_step() -> None:
    child = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    try:
        assert child.stdout.readline().strip() == "stepping"
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=300)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 0, (out, err)
    assert out.startswith("interrupted after ")


def test_one_call_takes_at_most_max_substeps() -> None:
    """The bound (C's MSS_MAX_SUBSTEPS): more sub-steps in one call is a BadValueError naming both."""
    assert libmss.MAX_SUBSTEPS == 1_000_000
    w = libmss.default_scene()
    before = w.state_hash()
    try:
        w.step(1 / 60, libmss.MAX_SUBSTEPS + 1)
    except libmss.BadValueError as error:
        assert str(error).endswith("substeps 1000001; MSS_MAX_SUBSTEPS is 1000000)")
    else:
        raise AssertionError("stepped past the bound")
    assert w.state_hash() == before

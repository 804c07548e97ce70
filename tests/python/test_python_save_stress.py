"""Saves are atomic for any number of writers (docs/scene-format.md, "Saving safely"): two
processes save different scenes to one path 150 times each while this one loads it until both
are done; every load must succeed and give one of the two scenes, whole, and no temporary file
may be left. Expected: no failed load (each published file is complete; the last rename wins)."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time

import libmss

SAVER = textwrap.dedent(
    """
    import sys
    import libmss
    w = libmss.benchmark_grid(int(sys.argv[2]))
    for _ in range(int(sys.argv[3])):
        w.save(sys.argv[1])
    """
)


def test_two_savers_and_a_loader_never_see_a_torn_file(tmp_path):
    path = tmp_path / "shared.mss"
    libmss.benchmark_grid(20).save(path)
    expected = {libmss.benchmark_grid(n).scene_text() for n in (20, 24)}
    savers = [subprocess.Popen([sys.executable, "-c", SAVER, str(path), str(n), "150"]) for n in (20, 24)]
    loads = 0
    while any(p.poll() is None for p in savers) or loads == 0:
        w = libmss.load(path)  # raises on a torn or checksum-failing file
        assert w.scene_text() in expected
        loads += 1
    for p in savers:
        assert p.wait(timeout=60) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shared.mss"]


KILLED_SAVER = textwrap.dedent(
    """
    import sys
    import libmss
    w = libmss.benchmark_grid(60)
    print("ready", flush=True)
    while True:
        w.step(1 / 60, 1)
        w.save(sys.argv[1])
    """
)


def test_kill_9_at_any_moment_of_a_save_leaves_a_whole_file(tmp_path):
    """A saver killed with SIGKILL at 25 moments spread over its saves: after each kill the file
    loads (whole: the checksum matches). Only temporary files of the killed saves may be left."""
    import random
    import signal

    path = tmp_path / "killed.mss"
    libmss.benchmark_grid(60).save(path)
    rng = random.Random(16)
    for _ in range(25):
        p = subprocess.Popen([sys.executable, "-c", KILLED_SAVER, str(path)], stdout=subprocess.PIPE, text=True)
        assert p.stdout.readline().strip() == "ready"
        time.sleep(rng.uniform(0.0, 0.15))
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=30)
        assert libmss.load(path).particle_count == 3600
    assert all(q.name == "killed.mss" or q.name.startswith("killed.mss.tmp.") for q in tmp_path.iterdir())

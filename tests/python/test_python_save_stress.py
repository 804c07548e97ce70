# SPDX-License-Identifier: MIT
"""Saves are atomic for any number of writers (docs/scene-format.md, "Saving safely"): two
processes save different scenes to one path 150 times each while this one loads it until both
are done; every load must succeed and give one of the two scenes, whole, and no temporary file
may be left. Expected: no failed load (each published file is complete; the last rename wins)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time

import libmss

# MSS_STRESS_SCALE=N multiplies the saves and kills: the documented long run (docs/scene-format.md)
SCALE = int(os.environ.get("MSS_STRESS_SCALE", "1"))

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
    savers = [subprocess.Popen([sys.executable, "-c", SAVER, str(path), str(n), str(150 * SCALE)]) for n in (20, 24)]
    loads = 0
    while any(p.poll() is None for p in savers) or loads == 0:
        w = libmss.load(path)  # raises on a torn or checksum-failing file
        assert w.scene_text() in expected
        loads += 1
    for p in savers:
        assert p.wait(timeout=60 * SCALE) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shared.mss"]
    print(f"two savers x {150 * SCALE} saves, {loads} loads, 0 failed")  # the figures, with pytest -s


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
    """A saver killed with SIGKILL at KILLS moments spread over its saves (25; MSS_STRESS_SCALE
    multiplies it for the long run, docs/scene-format.md): after each kill the file loads (whole:
    the checksum matches). Only temporary files of the killed saves may be left, and once they
    are older than the sweep's 60 s the next save removes them all."""
    import random
    import signal

    path = tmp_path / "killed.mss"
    libmss.benchmark_grid(60).save(path)
    rng = random.Random(16)
    for _ in range(25 * SCALE):
        p = subprocess.Popen([sys.executable, "-c", KILLED_SAVER, str(path)], stdout=subprocess.PIPE, text=True)
        assert p.stdout.readline().strip() == "ready"
        time.sleep(rng.uniform(0.0, 0.15))
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=30)
        assert libmss.load(path).particle_count == 3600
    assert all(q.name == "killed.mss" or q.name.startswith("killed.mss.tmp.") for q in tmp_path.iterdir())
    stale = time.time() - 120  # an mtime past the sweep's 60 s: the files of long-dead saves
    for q in tmp_path.iterdir():
        os.utime(q, (stale, stale))
    left = sum(1 for q in tmp_path.iterdir()) - 1
    libmss.benchmark_grid(60).save(path)
    assert sorted(q.name for q in tmp_path.iterdir()) == ["killed.mss"]
    print(f"{25 * SCALE} kills, every file whole, {left} temporary files left by them, all swept")


HOLDER = textwrap.dedent(
    """
    import fcntl, sys
    f = open(sys.argv[1], "r+")
    fcntl.lockf(f, fcntl.LOCK_EX)
    print("locked", flush=True)
    sys.stdin.read()
    """
)


def test_a_save_sweeps_only_the_dead_saves_temporary_files(tmp_path):
    """Next to the target, PATH.tmp.XXXXXX files: an old one nobody holds (a killed save's) is
    removed by the next save; a fresh one (a save in progress), an old one another process holds
    locked (a live save), an old symlink (never followed: its target is untouched) and an old
    file of another target stay (libmss/src/scene_write.c, MSS__STALE_TMP_S = 60 s)."""
    path = tmp_path / "s.mss"
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    names = {n: tmp_path / f"s.mss.tmp.{n}" for n in ("dead01", "fresh1", "held01")}
    for f in names.values():
        f.write_text("partial")
    link = tmp_path / "s.mss.tmp.link01"
    link.symlink_to(victim)
    other = tmp_path / "t.mss.tmp.dead02"
    other.write_text("partial")
    stale = time.time() - 120  # an mtime past the sweep's 60 s
    for f in (names["dead01"], names["held01"], other):
        os.utime(f, (stale, stale))
    os.utime(link, (stale, stale), follow_symlinks=False)
    holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(names["held01"])],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        libmss.default_scene().save(path)
    finally:
        holder.stdin.close()
        holder.wait(timeout=30)
    left = sorted(q.name for q in tmp_path.iterdir())
    assert left == sorted(["s.mss", "victim.txt", "s.mss.tmp.fresh1", "s.mss.tmp.held01", "s.mss.tmp.link01",
                           "t.mss.tmp.dead02"])
    assert victim.read_text() == "keep me"

# SPDX-License-Identifier: MIT
"""The viewer's own files (screenshots, state dumps) are whole or absent (viewer/out_file.h;
docs/viewer.md): written to a temporary file beside the target, synced and renamed over it.
Issue 26 found `--screenshot` under `ulimit -f` leaving a truncated PNG at the target (exit 0
with SIGXFSZ ignored, exit 153 without), `dump` leaving a truncated JSON, and `screenshot
/dev/full` exiting 0. Expected: a write error is reported with errno's text and exit code 1,
the target keeps its old bytes and no temporary file is left; a target that is not a regular
file is refused by name and left as it is."""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import time

import pytest


def run(viewer_bin, cwd, *args, fsize=None):
    def limit():
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))

    env = dict(os.environ, SDL_VIDEODRIVER="dummy")
    return subprocess.run([viewer_bin, *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=60,
                          preexec_fn=limit)


@pytest.mark.parametrize(("option", "name", "what"), [("--screenshot", "shot.png", "screenshot"),
                                                      ("--dump-state", "state.json", "state dump")])
def test_a_write_over_the_file_size_limit_is_reported_and_leaves_the_old_file(viewer_bin, tmp_path, option, name,
                                                                               what):
    """2048 bytes: less than the 800 x 600 PNG of a frame and the default scene's dump."""
    (tmp_path / name).write_text("the old file\n")
    proc = run(viewer_bin, tmp_path, "--frames", "2", option, name, fsize=2048)
    assert proc.returncode == 1, proc.stderr
    assert f"cannot write {what} {name}: File too large; it was not touched" in proc.stderr
    assert (tmp_path / name).read_text() == "the old file\n"
    assert sorted(os.listdir(tmp_path)) == [name]


@pytest.mark.parametrize("command", ["screenshot", "dump"])
def test_a_target_that_is_not_a_regular_file_is_refused_by_name(viewer_bin, tmp_path, command) -> None:
    os.mkfifo(tmp_path / "target")
    (tmp_path / "script.txt").write_text(f"frame 1\n{command} target\n")
    proc = run(viewer_bin, tmp_path, "--script", "script.txt", "--out-dir", str(tmp_path))
    assert proc.returncode == 1, proc.stderr
    assert "target: it is a FIFO, not a regular file; it was not touched" in proc.stderr
    assert sorted(os.listdir(tmp_path)) == ["script.txt", "target"]


def test_a_screenshot_to_a_full_device_is_refused_not_silent(viewer_bin, tmp_path) -> None:
    proc = run(viewer_bin, tmp_path, "--frames", "2", "--screenshot", "/dev/full")
    assert proc.returncode == 1
    assert "/dev/full: it is a character device, not a regular file" in proc.stderr


STALLED_FFMPEG = """#!/bin/sh
# answers -encoders as ffmpeg does, then takes the video's pipe and never reads it
case "$*" in *-encoders*) echo " V..... libx264              H.264 (fake)"; exit 0;; esac
exec sleep 600
"""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_ends_a_recording_whose_encoder_stopped_reading(viewer_bin, tmp_path, sig) -> None:
    """An ffmpeg that sleeps instead of reading: the pipe fills within the first frame. The
    stop must still end the run (before, the viewer sat in write() for more than 10 minutes),
    with the reason reported, exit 130, the encoder killed and no video or temporary file left.
    The 60 s of communicate() are a watchdog, not a measurement."""
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "ffmpeg").write_text(STALLED_FFMPEG)
    os.chmod(fake / "ffmpeg", 0o755)
    out = tmp_path / "out"
    out.mkdir()
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", PATH=f"{fake}:{os.environ['PATH']}")
    proc = subprocess.Popen([os.path.abspath(viewer_bin), "--headless", "--frames", "30", "--record", "h.mp4"],
                            cwd=out, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        deadline = time.monotonic() + 60
        children: list = []
        while time.monotonic() < deadline and not children and proc.poll() is None:
            with open(f"/proc/{proc.pid}/task/{proc.pid}/children") as f:
                children = [int(p) for p in f.read().split()
                            if open(f"/proc/{p}/cmdline", "rb").read().startswith(b"sleep")]
            time.sleep(0.05)
        assert children, "the fake encoder did not start"
        time.sleep(0.5)  # the viewer is now waiting on the full pipe (not needed for the result)
        proc.send_signal(sig)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, stderr
    assert "stopped (SIGINT / SIGTERM) while ffmpeg was not reading" in stderr
    assert os.listdir(out) == []
    assert not os.path.exists(f"/proc/{children[0]}") or "zombie" in open(f"/proc/{children[0]}/status").read().lower()

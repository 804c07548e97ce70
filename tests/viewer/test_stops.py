# SPDX-License-Identifier: MIT
"""A viewer run ends when asked and refuses what it cannot finish: counts in scripts are bounded
(10^8 frames, 10000 key presses; docs/viewer.md), a script line with a NUL byte is refused as not
text, and SIGTERM or SIGINT stop a headless run between two frames with exit status 130."""

import os
import signal
import subprocess
import time

import pytest


@pytest.mark.parametrize(
    "line, message",
    [
        ("wait 9223372036854775807", "wait needs one whole number in [0, 100000000]"),
        ("frame 100000001", "frame needs one whole number in [0, 100000000]"),
        ("key Up 10001", "COUNT in 1 .. 10000"),
    ],
)
def test_counts_past_the_bounds_are_refused(run_viewer, line, message):
    run = run_viewer(line + "\n", expect_rc=1)
    assert message in run.proc.stderr


def test_a_nul_byte_is_not_text(run_viewer, tmp_path):
    run = run_viewer("wait 1\nkey C\x00 oops\n", expect_rc=1)
    assert "NUL byte" in run.proc.stderr and "line too long" not in run.proc.stderr


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_a_headless_run_between_frames(viewer_bin, tmp_path, sig):
    """--frames 10^8 would run for hours; the signal ends it within seconds, at a frame boundary,
    writing no state dump (that comes only after a finished run)."""
    env = dict(os.environ, SDL_VIDEODRIVER="dummy")
    dump = tmp_path / "end.json"
    proc = subprocess.Popen([viewer_bin, "--headless", "--frames", "100000000", "--dump-state", str(dump)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    time.sleep(1.0)
    proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail("the viewer did not stop within 10 s of the signal")
    assert proc.returncode == 130, err
    assert "interrupted at frame" in err
    assert not dump.exists()

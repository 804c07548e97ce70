# SPDX-License-Identifier: MIT
"""Fixtures for the viewer tests: run mss-viewer headless on a script.

The binary comes from the MSS_VIEWER environment variable (for example
MSS_VIEWER=build/viewer/mss-viewer). Without it every test fails with a
message saying so: a viewer that was not built is a failure, not a skip.
"""

import os
import subprocess

import pytest

from viewer_helpers import ViewerRun


@pytest.fixture(scope="session")
def viewer_bin():
    path = os.environ.get("MSS_VIEWER")
    if not path:
        pytest.fail(
            "MSS_VIEWER is not set: build the viewer (cmake -DMSS_BUILD_VIEWER=ON) and "
            "export MSS_VIEWER=/path/to/build/viewer/mss-viewer",
            pytrace=False,
        )
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        pytest.fail(f"MSS_VIEWER={path} is not an executable file", pytrace=False)
    return path


@pytest.fixture
def run_viewer(viewer_bin, tmp_path):
    """run_viewer(script_text, *extra_args, expect_rc=0, in_out_dir=False) -> ViewerRun.

    Writes the script into a fresh directory, runs the viewer headless with
    --out-dir set to that directory, and checks the exit code. in_out_dir:
    run it there too (a viewer that writes into its working directory then
    writes nothing into the caller's)."""
    counter = {"n": 0}

    def run(script_text, *args, expect_rc=0, in_out_dir=False):
        counter["n"] += 1
        out = tmp_path / f"run{counter['n']}"
        out.mkdir()
        script = out / "script.txt"
        script.write_text(script_text)
        cmd = [viewer_bin, "--script", str(script), "--out-dir", str(out), *args]
        # dummy video driver: no display needed, same pixels everywhere
        env = dict(os.environ, SDL_VIDEODRIVER="dummy")
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300,
                              cwd=out if in_out_dir else None)
        assert proc.returncode == expect_rc, (
            f"mss-viewer exited {proc.returncode} (expected {expect_rc})\n"
            f"cmd: {' '.join(cmd)}\nstderr:\n{proc.stderr}"
        )
        return ViewerRun(out, proc)

    return run

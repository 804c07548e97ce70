# SPDX-License-Identifier: MIT
"""--record PATH: a viewer run as a video through ffmpeg (docs/viewer.md, "Recording a video").

What the files hold is read back with ffprobe and ffmpeg, the tools the format is written with.
ffmpeg and ffprobe are required: without them these tests fail saying so (the test command
installs them), except the one that checks what the viewer does when ffmpeg is missing.
"""

import errno
import json
import os
import re
import shutil
import signal
import subprocess
import time

import numpy as np
import pytest
from PIL import Image

from viewer_helpers import FREE_RGB

FFPROBE_ARGS = ["-v", "error", "-count_frames", "-select_streams", "v:0",
                "-show_entries", "stream=nb_read_frames,width,height,r_frame_rate,codec_name", "-of", "json"]


@pytest.fixture
def ffmpeg():
    for tool in ("ffmpeg", "ffprobe"):
        if not shutil.which(tool):
            pytest.fail(f"{tool} is required for the --record tests (Debian: apt install ffmpeg)", pytrace=False)


def run(viewer_bin, cwd, *args, expect_rc=0, env=None):
    env = dict(os.environ if env is None else env, SDL_VIDEODRIVER="dummy")
    cmd = [os.path.abspath(viewer_bin), "--headless", *args]
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == expect_rc, (
        f"mss-viewer exited {proc.returncode} (expected {expect_rc})\ncmd: {cmd}\n"
        f"stdout:\n{proc.stdout}\nstderr:\n{proc.stderr}")
    return proc


def probe(path):
    out = subprocess.run(["ffprobe", *FFPROBE_ARGS, str(path)], capture_output=True, text=True, check=True).stdout
    s = json.loads(out)["streams"][0]
    return int(s["nb_read_frames"]), (s["width"], s["height"]), s["r_frame_rate"], s["codec_name"]


def temporaries(directory):
    """The recorder's temporary files: '.NAME.partial-XXXXXX' beside the target (viewer/record.c)."""
    return [n for n in os.listdir(directory) if ".partial-" in n]


@pytest.mark.parametrize("size_args, window, video", [
    ([], (1136, 668), (1136, 668)),                                 # the default window (docs/viewer.md)
    (["--width", "640", "--height", "360"], (640, 360), (640, 360)),
    # H.264 in yuv420p needs even sides: an odd window is padded by one pixel (docs/viewer.md)
    (["--width", "321", "--height", "241"], (321, 241), (322, 242)),
])
def test_mp4_holds_every_frame_at_the_window_size_and_60_fps(viewer_bin, tmp_path, ffmpeg, size_args, window, video):
    """--frames 30: 30 frames (one per simulated frame), the window's size (padded to even), 60/1 fps
    (one frame = 1/60 s simulated), H.264 (libx264 is in Debian's ffmpeg); the stdout line says so."""
    proc = run(viewer_bin, tmp_path, "--frames", "30", "--record", "x.mp4", *size_args)
    assert probe(tmp_path / "x.mp4") == (30, video, "60/1", "h264")
    w, h = window
    assert f"mss-viewer: recorded 30 frames ({w} x {h}" in proc.stdout and "60 fps) to x.mp4" in proc.stdout
    assert os.listdir(tmp_path) == ["x.mp4"]


@pytest.mark.parametrize("size_args, size", [([], (1136, 668)), (["--width", "321", "--height", "241"], (321, 241))])
def test_gif_holds_every_frame_at_the_exact_window_size(viewer_bin, tmp_path, ffmpeg, size_args, size):
    """A GIF has no chroma subsampling, so odd sizes stay as they are; its delays are whole
    centiseconds, so each frame is shown 2 cs: 50/1 fps (docs/viewer.md), all 30 frames kept."""
    proc = run(viewer_bin, tmp_path, "--frames", "30", "--record", "x.gif", *size_args)
    assert probe(tmp_path / "x.gif") == (30, size, "50/1", "gif")
    assert "recorded 30 frames" in proc.stdout and "50 fps) to x.gif" in proc.stdout
    assert os.listdir(tmp_path) == ["x.gif"]


@pytest.mark.parametrize("name, codec", [("x.mkv", "h264"), ("x.webm", "vp9")])
def test_mkv_and_webm(viewer_bin, tmp_path, ffmpeg, name, codec):
    """The other containers (docs/viewer.md): Matroska with H.264, WebM with VP9; 30 frames at 60/1."""
    run(viewer_bin, tmp_path, "--frames", "30", "--record", name)
    assert probe(tmp_path / name) == (30, (1136, 668), "60/1", codec)


def test_a_path_with_spaces_and_quotes_is_written_as_given(viewer_bin, tmp_path, ffmpeg):
    """ffmpeg is started without a shell, so the path reaches it unchanged."""
    name = "a b'c \"d\".mp4"
    run(viewer_bin, tmp_path, "--frames", "5", "--record", name)
    assert probe(tmp_path / name)[0] == 5
    assert os.listdir(tmp_path) == [name]


def test_without_ffmpeg_on_path_nothing_runs(viewer_bin, tmp_path):
    """PATH without ffmpeg (the viewer given by absolute path): exit status 2 (a command line that
    cannot be served, docs/viewer.md), a message naming ffmpeg, and no file of any kind written."""
    empty_bin = tmp_path / "bin"
    out = tmp_path / "out"
    empty_bin.mkdir()
    out.mkdir()
    env = dict(os.environ, PATH=str(empty_bin))
    proc = run(viewer_bin, out, "--frames", "30", "--record", "x.mp4", expect_rc=2, env=env)
    assert "--record needs ffmpeg, which is not on PATH" in proc.stderr
    assert os.listdir(out) == []


@pytest.mark.parametrize("name, shown", [("x.avi", "the extension '.avi'"), ("video", "no extension")])
def test_an_unknown_extension_is_refused(viewer_bin, tmp_path, name, shown):
    """Exit 2 with the extension and the accepted ones named (viewer/record.h RECORD_EXTENSIONS)."""
    proc = run(viewer_bin, tmp_path, "--frames", "3", "--record", name, expect_rc=2)
    assert shown in proc.stderr and ".mp4, .mkv, .webm, .gif" in proc.stderr
    assert os.listdir(tmp_path) == []


# (a read-only directory is not among them: the test command runs as root, who writes
# there anyway, so that case could never fail)
@pytest.mark.parametrize("case", ["missing", "not_a_directory"])
def test_an_unwritable_directory_is_refused_with_errnos_text(viewer_bin, tmp_path, ffmpeg, case):
    """The temporary file cannot be created: exit 1 (a run-time error, docs/viewer.md) with
    strerror of the errno that creating it gives, before a frame runs; nothing left behind."""
    if case == "missing":
        target, code = "nodir/x.mp4", errno.ENOENT
    else:
        (tmp_path / "afile").write_text("")
        target, code = "afile/x.mp4", errno.ENOTDIR
    proc = run(viewer_bin, tmp_path, "--frames", "3", "--record", target, expect_rc=1)
    assert f"cannot record to {target}" in proc.stderr and os.strerror(code) in proc.stderr
    assert temporaries(tmp_path) == [] and not os.path.exists(tmp_path / target)


def start_long_recording(viewer_bin, directory, name):
    """A run of --frames 100000 recording to directory/name, once ffmpeg has written 20 kB of it
    (so frames are in the file): the Popen. Waits on the file, never on the clock alone."""
    env = dict(os.environ, SDL_VIDEODRIVER="dummy")
    proc = subprocess.Popen([os.path.abspath(viewer_bin), "--headless", "--frames", "100000", "--record", name],
                            cwd=directory, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        tmp = temporaries(directory)
        if tmp and os.path.getsize(directory / tmp[0]) > 20000:
            return proc
        time.sleep(0.05)
    proc.kill()
    out, err = proc.communicate()
    pytest.fail(f"the recording did not start: rc {proc.returncode}\n{out}\n{err}")


def test_sigint_ends_a_recording_with_a_complete_file(viewer_bin, tmp_path, ffmpeg):
    """SIGINT stops the run between two frames (exit 130, docs/viewer.md) and the recorder is closed
    as at a normal end: the file ffprobe reads holds exactly the frames the stdout line reports,
    fewer than the 100000 asked for, and no temporary file is left."""
    proc = start_long_recording(viewer_bin, tmp_path, "long.mp4")
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    m = re.search(r"recorded (\d+) frames \(1136 x 668, 60 fps\) to long.mp4", out)
    assert m, out + err
    frames = int(m.group(1))
    assert 0 < frames < 100000 and f"interrupted at frame {frames}" in err
    assert probe(tmp_path / "long.mp4") == (frames, (1136, 668), "60/1", "h264")
    assert os.listdir(tmp_path) == ["long.mp4"]


def test_ffmpeg_dying_is_reported_and_leaves_nothing(viewer_bin, tmp_path, ffmpeg):
    """ffmpeg killed mid-run: the next write meets a broken pipe, which the viewer survives (no
    SIGPIPE death: a reported error and exit 1), and neither the target nor the temporary file stays."""
    proc = start_long_recording(viewer_bin, tmp_path, "k.mp4")
    with open(f"/proc/{proc.pid}/task/{proc.pid}/children") as f:
        children = [int(p) for p in f.read().split()]
    assert len(children) == 1, children
    os.kill(children[0], signal.SIGKILL)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 1, err
    assert "ffmpeg stopped reading (broken pipe)" in err
    assert os.listdir(tmp_path) == []


def first_frame(path):
    if str(path).endswith(".gif"):
        im = Image.open(path)
        im.seek(0)
        return np.asarray(im.convert("RGB"), dtype=int)
    png = str(path) + ".png"
    subprocess.run(["ffmpeg", "-v", "error", "-i", str(path), "-frames:v", "1", png], check=True)
    return np.asarray(Image.open(png).convert("RGB"), dtype=int)


def screenshot(viewer_bin, directory, frame):
    run(viewer_bin, directory, "--frames", str(frame), "--screenshot", f"s{frame}.png")
    return np.asarray(Image.open(directory / f"s{frame}.png").convert("RGB"), dtype=int)


def free_mask(im):
    return np.abs(im - np.array(FREE_RGB)).max(axis=2) <= 30


@pytest.mark.parametrize("name, off_by, limit", [("x.mp4", 60, 200), ("x.gif", 8, 100)])
def test_the_first_recorded_frame_is_the_screenshot_of_frame_1(viewer_bin, tmp_path, ffmpeg, name, off_by, limit):
    """The first frame fed is drawn after the first simulated frame, as --frames 1 --screenshot is.
    Measure: pixels where some channel is off by more than `off_by` from the screenshot. For frame 1
    they are fewer than `limit`: H.264 at crf 18 (measured: about 40 of 480000, on 1-px coloured
    lines whose chroma 4:2:0 halves), a GIF's palette per frame (measured: none). The screenshots
    of frames 0 and 2 must exceed the limit (measured: over 400 each, the HUD's time and the
    falling chain), so the check tells neighbouring frames apart and can fail. The free particles'
    green pixels overlap frame 1's by at least 70% (measured: 84% mp4, 100% GIF). The panel's
    room (the right 330 px) is left out: its anti-aliased text needs more colours than a GIF's
    palette holds."""
    run(viewer_bin, tmp_path, "--frames", "3", "--record", name)
    scene = slice(0, 1136 - 330)
    got = first_frame(tmp_path / name)[:, scene]
    shots = {f: screenshot(viewer_bin, tmp_path, f)[:, scene] for f in (0, 1, 2)}
    bad = {f: int((np.abs(got - s).max(axis=2) > off_by).sum()) for f, s in shots.items()}
    assert bad[1] < limit, bad
    assert bad[0] >= limit and bad[2] >= limit, bad
    a, b = free_mask(got), free_mask(shots[1])
    assert b.sum() > 100  # the chain's green discs are in the picture
    assert (a & b).sum() / (a | b).sum() >= 0.7

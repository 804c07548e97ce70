# SPDX-License-Identifier: MIT
"""Scene files and the edit history through the viewer (mss-viewer, headless):
a scene saved by the viewer (Ctrl+S) loads in Python bit for bit and, stepped
the same way, gives the viewer's state hash; the file given on the command
line opens at start; a bad file changes nothing; Ctrl+Z / Ctrl+Y undo and redo
edits. The viewer comes from $MSS_VIEWER (./run.sh test sets it)."""

import json
import os
import subprocess

import pytest

import libmss

def viewer_path():
    """The viewer under test: a viewer that was not built is a failure, not a skip."""
    path = os.environ.get("MSS_VIEWER")
    if not path:
        pytest.fail("MSS_VIEWER is not set: build the viewer (./run.sh test sets it)", pytrace=False)
    return path


def run_viewer(tmp_path, script, *args):
    (tmp_path / "script.txt").write_text(script)
    proc = subprocess.run([viewer_path(), "--script", str(tmp_path / "script.txt"), "--out-dir", str(tmp_path), *args],
                          capture_output=True, text=True, env=dict(os.environ, SDL_VIDEODRIVER="dummy"), timeout=120)
    return proc


def dump(tmp_path, name):
    return json.loads((tmp_path / name).read_text())


def test_a_scene_saved_by_the_viewer_steps_to_the_same_hash_in_python(tmp_path):
    scene = tmp_path / "built.mss"
    # build something in the viewer (a particle, a spring, K up, a nail), let it
    # move, save with Ctrl+S, then run 45 more frames
    script = ("key C\nclick 0.6 0.2\nkey A\nclick 0.6 0.2\nclick 0.3 0.6\nkey Up 3\nkey N\nclick 0.0 0.6\n"
              "wait 20\nkey Ctrl+S\ndump saved.json\nwait 45\ndump later.json\n")
    proc = run_viewer(tmp_path, script, str(scene))
    assert proc.returncode == 0, proc.stderr
    saved, later = dump(tmp_path, "saved.json"), dump(tmp_path, "later.json")
    assert saved["message"].startswith("saved ") and saved["scene_file"] == str(scene)
    w = libmss.load(scene)
    # every array as the viewer had it (its dump has 17 significant digits)
    assert w.positions.tolist() == saved["positions"]
    assert w.velocities.tolist() == saved["velocities"]
    assert [[int(a), int(b), r, k] for (a, b), r, k in zip(w.springs, w.rest_lengths, w.stiffnesses)] == \
        saved["springs"]
    assert w.stiffness == 1.3 and w.nailed.tolist() == [bool(x) for x in saved["nailed"]]
    # the viewer steps 1/60 s in one sub-step per frame
    for _ in range(45):
        w.step(1 / 60, 1)
    assert f"{w.state_hash():016x}" == later["hash"]


def test_the_file_on_the_command_line_opens_at_start(tmp_path):
    src = libmss.default_scene()
    src.add_particle(0.5, 0.5, mass=0.02, radius=0.03)
    src.stiffness = 2.0
    path = tmp_path / "start.mss"
    src.save(path)
    proc = run_viewer(tmp_path, "dump start.json\nkey Ctrl+Z\ndump undone.json\n", str(path))
    assert proc.returncode == 0, proc.stderr
    d = dump(tmp_path, "start.json")
    assert d["particle_count"] == 6 and d["K"] == 2 and d["message"].startswith("opened ")
    assert d["positions"][5] == [0.5, 0.5]
    # opening is an edit: Ctrl+Z goes back to the viewer's default scene
    assert dump(tmp_path, "undone.json")["particle_count"] == 5


def test_a_bad_file_on_the_command_line_stops_with_its_line(tmp_path):
    path = tmp_path / "bad.mss"
    path.write_text("mss-scene 1\nparticles 1\np 0 0 0 0 -1 0 0\nsprings 0\nend\n")
    proc = run_viewer(tmp_path, "wait 1\n", str(path))
    assert proc.returncode == 1
    assert "bad.mss:3: particle 0: mass -1 must be > 0" in proc.stderr


def test_opening_a_bad_file_changes_nothing_and_a_missing_file_is_new(tmp_path):
    (tmp_path / "bad.mss").write_text("mss-scene 1\nparticles 2\np 0 0 0 0 1 0 0\n")
    script = "wait 10\ndump before.json\nopen bad.mss\ndump after.json\n"
    proc = run_viewer(tmp_path, script, str(tmp_path / "new.mss"))
    assert proc.returncode == 0, proc.stderr
    before, after = dump(tmp_path, "before.json"), dump(tmp_path, "after.json")
    assert "new scene file" in before["message"] or before["scene_file"].endswith("new.mss")
    assert after["message"].startswith("open failed: ") and "bad.mss:4:" in after["message"]
    assert after["hash"] == before["hash"] and after["last_edit"] == "MSS_ERR_FILE_FORMAT"


def test_ctrl_z_and_ctrl_y_undo_and_redo_edits_bit_for_bit(tmp_path):
    script = ("key Space\ndump s0.json\nkey C\nclick 0.6 0.2\ndump s1.json\nkey N\nclick 0.6 0.2\ndump s2.json\n"
              "key Up 2\ndump s3.json\n"
              "key Ctrl+Z\ndump u3.json\nkey Ctrl+Z 2\ndump u2.json\nkey Ctrl+Z 2\ndump u0.json\n"
              "key Ctrl+Z\ndump none.json\n"
              "key Ctrl+Y 2\ndump r2.json\nkey Ctrl+Shift+Z 2\ndump r3.json\nkey Ctrl+Y\ndump r4.json\n")
    proc = run_viewer(tmp_path, script)
    assert proc.returncode == 0, proc.stderr
    d = {n: dump(tmp_path, f"{n}.json") for n in ("s0", "s1", "s2", "s3", "u3", "u2", "u0", "none", "r2", "r3")}
    assert d["s3"]["K"] == 1.2 and d["s3"]["undo_levels"] == 4
    assert d["u3"]["K"] == 1.1  # the HUD's K follows the world
    assert d["u2"]["hash"] == d["s1"]["hash"] and d["u2"]["nailed"][5] == 0
    assert d["u0"]["hash"] == d["s0"]["hash"] and d["u0"]["particle_count"] == 5
    assert d["none"]["last_edit"] == "MSS_ERR_NO_UNDO" and d["none"]["hash"] == d["s0"]["hash"]
    assert d["r2"]["hash"] == d["s2"]["hash"]
    assert d["r3"]["hash"] == d["s3"]["hash"] and d["r3"]["K"] == 1.2
    assert dump(tmp_path, "r4.json")["last_edit"] == "MSS_ERR_NO_REDO"
    help_text = subprocess.run([viewer_path(), "--help"], capture_output=True, text=True).stdout
    assert "FILE" in help_text


def test_a_scene_with_k_outside_the_keys_range_shows_its_k_until_a_key_changes_it(tmp_path):
    """The HUD and the dump show the world's K, also outside the keys' range
    [0.1, 10] (found in review: they showed the clamped 10 for a scene saved
    with K = 100); the first Up brings K into the range, saying so."""
    src = libmss.default_scene()
    src.stiffness = 100.0
    scene = tmp_path / "stiff.mss"
    src.save(scene)
    proc = run_viewer(tmp_path, "key Space\ndump opened.json\nkey Up\ndump up.json\n", str(scene))
    assert proc.returncode == 0, proc.stderr
    opened, up = dump(tmp_path, "opened.json"), dump(tmp_path, "up.json")
    assert opened["K"] == 100.0 and opened["world"]["stiffness"] == 100.0
    assert up["K"] == 10.0 and up["world"]["stiffness"] == 10.0
    assert "outside the keys' range" in up["message"]


def test_a_long_message_cut_mid_character_keeps_the_dump_valid_utf8(tmp_path):
    """Opening a missing file whose name is 160 two-byte characters makes a
    message longer than the viewer's buffer; the cut drops the incomplete
    character, so the dump still decodes as UTF-8 (found in review)."""
    name = tmp_path / ("\u00e9" * 120 + "x.mss")
    proc = run_viewer(tmp_path, f"open {name}\ndump u.json\n")
    assert proc.returncode == 0, proc.stderr
    text = (tmp_path / "u.json").read_bytes().decode("utf-8")  # raises if invalid
    assert json.loads(text)["message"]

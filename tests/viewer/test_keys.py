# SPDX-License-Identifier: MIT
"""The report's extra keys (I, R, B, U) and the viewer's controls:
pause, single step, integrators, gravity, help, quit."""

import math

from viewer_helpers import CHAIN, FREE


def test_backup_then_undo_restores_positions_and_velocities_bit_exactly(run_viewer):
    run = run_viewer("wait 30\nkey B\ndump b.json\nwait 60\ndump moved.json\nkey U\ndump u.json\n")
    b, moved, u = run.dump("b.json"), run.dump("moved.json"), run.dump("u.json")
    assert moved["positions"] != b["positions"]
    # 17 significant digits in the dump: equal text means equal doubles
    assert u["positions"] == b["positions"]
    assert u["velocities"] == b["velocities"]
    assert u["has_backup"]


def test_undo_keeps_nails_and_springs_as_they_are(run_viewer):
    # B/U cover positions and velocities only; a nail set after the backup
    # stays, and its particle is restored with zero velocity.
    # runs are deterministic: a first run tells where particle 2 is at frame 30
    x, y = run_viewer("wait 30\ndump at30.json\n").dump("at30.json")["positions"][2]
    script = "wait 30\nkey B\ndump b.json\nkey Space\nkey N\n"
    run = run_viewer(script + f"click {x} {y}\nkey Space\nwait 30\nkey U\ndump u.json\n")
    b, u = run.dump("b.json"), run.dump("u.json")
    assert u["nailed"][2] == 1
    assert u["positions"] == b["positions"]
    assert u["velocities"][2] == [0, 0]
    assert u["springs"] == b["springs"]


def test_undo_before_any_backup_changes_nothing(run_viewer):
    run = run_viewer("wait 10\ndump a.json\nkey U\ndump b.json\n")
    a, b = run.dump("a.json"), run.dump("b.json")
    assert b["last_edit"] == "MSS_ERR_NO_BACKUP"
    assert b["positions"] == a["positions"]


def test_initialize_brings_back_the_initial_scene_and_controls(run_viewer):
    script = "key Space\nkey C\nclick 1.0 0.0\nkey P\nkey S\nkey G\nkey Up 20\nkey 4\nkey E\nkey Space\n"
    script += "wait 30\nkey I\ndump s.json\n"
    d = run_viewer(script).dump("s.json")
    assert d["particle_count"] == FREE + 1  # the created particle is gone
    assert d["positions"] == [list(p) for p in CHAIN]
    assert d["velocities"] == [[0, 0]] * (FREE + 1)
    assert d["K"] == 1 and d["substeps"] == 1 and d["world"]["integrator"] == "semi_implicit"
    assert d["flags"]["gravity"] and not d["flags"]["point_damping"] and not d["flags"]["spring_damping"]
    assert d["world"]["gravity"] == [0, -9.8] and d["world"]["stiffness"] == 1


def test_pause_freezes_and_single_step_advances_exactly_one_frame(run_viewer):
    # Three single steps from a pause give the same state as three frames run
    # normally: one frame = 1/60 s of simulation, whatever the wall clock.
    stepped = run_viewer("key Space\nwait 10\ndump p.json\nkey .\nwait 1\nkey Right\nwait 1\nkey .\nwait 1\n"
                         "wait 5\ndump s.json\n")
    ran = run_viewer("wait 3\ndump s.json\n")
    p = stepped.dump("p.json")
    assert p["flags"]["paused"] and p["positions"] == [list(c) for c in CHAIN]
    s = stepped.dump("s.json")
    assert s["positions"] == ran.dump("s.json")["positions"]
    assert s["time"] == ran.dump("s.json")["time"] == 3 / 60


def test_gravity_key_switches_gravity_off_and_a_resting_chain_stays(run_viewer):
    d = run_viewer("key G\nwait 60\ndump s.json\n").dump("s.json")
    assert d["world"]["gravity"] == [0, 0] and not d["flags"]["gravity"]
    # the chain starts at its rest lengths with no velocity: nothing to move it
    assert d["positions"] == [list(c) for c in CHAIN]


def test_integrator_keys(run_viewer):
    script = "key E\ndump e.json\nkey M\ndump m.json\n"
    script += "".join(f"key Tab\ndump t{k}.json\n" for k in range(5))
    run = run_viewer(script)
    assert run.dump("e.json")["world"]["integrator"] == "euler"
    assert run.dump("m.json")["world"]["integrator"] == "semi_implicit"
    names = [run.dump(f"t{k}.json")["world"]["integrator"] for k in range(5)]
    assert names == ["verlet", "implicit", "rk4", "euler", "semi_implicit"]  # libmss.INTEGRATORS, from semi_implicit on


def test_every_integrator_runs_the_default_scene(run_viewer):
    # 9 sub-steps keep every integrator's step small; explicit Euler is never
    # stable undamped, but 2 s at h = 1/540 stays far from a blow-up.
    for k in range(5):
        d = run_viewer("key 9\n" + "key Tab\n" * k + "wait 120\ndump s.json\n").dump("s.json")
        assert d["last_status"] == "MSS_OK", d["world"]["integrator"]
        assert all(math.isfinite(c) for p in d["positions"] for c in p)


def test_substep_keys_1_to_9(run_viewer):
    run = run_viewer("".join(f"key {n}\ndump n{n}.json\n" for n in range(1, 10)))
    for n in range(1, 10):
        d = run.dump(f"n{n}.json")
        assert d["substeps"] == n
        assert d["substep_h"] == 1 / 60 / n


def test_help_key_toggles_the_overlay(run_viewer):
    run = run_viewer("key H\ndump on.json\nkey H\ndump off.json\n")
    assert run.dump("on.json")["flags"]["help"] and not run.dump("off.json")["flags"]["help"]


def test_escape_quits_before_the_rest_of_the_script(run_viewer):
    run = run_viewer("wait 5\nkey Escape\nwait 5\ndump never.json\n")
    assert not run.exists("never.json")


def test_mode_keys(run_viewer):
    run = run_viewer("".join(f"key {k}\ndump {k}.json\n" for k in "CAND"))
    assert [run.dump(f"{k}.json")["mode"] for k in "CAND"] == ["CREATE", "ATTACH", "NAIL", "DRAG"]


def test_the_documented_key_table_is_the_viewers(viewer_bin):
    """docs/viewer.md's key table is the one `mss-viewer --keys` prints from viewer/input.c's
    bindings: every row, in order, word for word."""
    import pathlib
    import subprocess

    table = subprocess.run([viewer_bin, "--keys"], capture_output=True, text=True, check=True).stdout
    docs = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "viewer.md").read_text()
    assert table.strip() in docs
    assert table.count("\n") > 20

# SPDX-License-Identifier: MIT
"""Items 7 and 8: K = 10 with one sub-step is unstable, 9 sub-steps are stable.

The chain (k = K / l, l = 0.15 m, m = 0.01 kg) has the Gershgorin bound
omega_max = 2 sqrt(k / m); modified Euler is stable while omega_max h < 2.
K = 10: omega_max = 163 rad/s, h = 1/60 gives 2.7 (unstable), h = 1/540 gives
0.30 (stable). K = 1 at one sub-step: 0.86 (stable)."""

import math

from viewer_helpers import max_strain


def test_up_key_raises_K_by_a_tenth_and_stops_at_ten(run_viewer):
    run = run_viewer("key Up\ndump one.json\nkey Up 89\ndump ten.json\nkey Up 5\ndump more.json\n"
                     "key Down 200\ndump low.json\n")
    assert run.dump("one.json")["K"] == 1.1
    ten = run.dump("ten.json")
    assert ten["K"] == 10 and ten["world"]["stiffness"] == 10
    assert run.dump("more.json")["K"] == 10
    low = run.dump("low.json")
    assert low["K"] == 0.1 and low["world"]["stiffness"] == 0.1
    # every derived spring follows K: k = K / l
    for _a, _b, rest, k in ten["springs"]:
        assert math.isclose(k, 10 / rest, rel_tol=1e-12)


def test_k1_one_substep_is_within_the_stable_bound(run_viewer):
    d = run_viewer("wait 60\ndump s.json\n").dump("s.json")
    assert d["omega_max"] * d["substep_h"] < 2
    assert not d["stability_warning"] and d["last_status"] == "MSS_OK"


def test_k10_at_one_substep_is_unstable_and_the_viewer_keeps_running(run_viewer):
    run = run_viewer("wait 30\nkey Up 90\nwait 60\ndump a.json\nwait 30\ndump b.json\n")
    a, b = run.dump("a.json"), run.dump("b.json")
    # the HUD's warning: h > mss_world_max_stable_dt
    assert a["stability_warning"]
    assert a["substep_h"] > a["max_stable_dt"]
    assert a["omega_max"] * a["substep_h"] > 2
    # libmss detected the blow-up (energy guard) and restored the state: the
    # viewer shows it and keeps going, the picture stays at the last good state
    assert a["unstable"] and a["last_status"] == "MSS_ERR_UNSTABLE"
    assert b["frame"] == a["frame"] + 30
    assert b["unstable"] and b["positions"] == a["positions"]
    assert all(math.isfinite(c) for p in b["positions"] for c in p)
    assert b["inside_walls"]


def test_k10_without_the_guard_blows_up(run_viewer):
    # The raw instability, as the report saw it: the energy grows by orders of
    # magnitude and the springs fly apart (the walls keep the particles in).
    run = run_viewer("wait 30\nkey Up 90\ndump a.json\nwait 60\ndump b.json\n", "--no-energy-guard")
    a, b = run.dump("a.json"), run.dump("b.json")
    assert b["energy"]["total"] > 100 * abs(a["energy"]["total"])
    assert max_strain(b) > 1.0


def test_nine_substeps_make_k10_stable_again(run_viewer):
    # From the frozen unstable state, 9 sub-steps: omega_max h = 0.30 < 2. The
    # steps succeed again and nothing grows any more: the energy the blow-up
    # had put in stays (walls only take some away), so with no damping it keeps
    # swinging hard. Modified Euler's energy error is bounded by about
    # omega_max h (30%) of the fast modes' share, hence the 1.3 margin.
    script = "wait 30\nkey Up 90\nwait 60\ndump frozen.json\nkey 9\n"
    script += "".join(f"wait 20\ndump s{k}.json\n" for k in range(30))
    run = run_viewer(script)
    frozen = run.dump("frozen.json")
    assert frozen["unstable"]
    dumps = [run.dump(f"s{k}.json") for k in range(30)]
    for d in dumps:
        assert d["substeps"] == 9 and d["K"] == 10
        assert d["last_status"] == "MSS_OK" and not d["unstable"]
        assert not d["stability_warning"]
        assert d["omega_max"] * d["substep_h"] < 2
        assert d["energy"]["total"] < 1.3 * frozen["energy"]["total"]
        assert max_strain(d) < 1.3 * max_strain(frozen)
        assert d["inside_walls"]
    assert min(d["energy"]["kinetic"] for d in dumps) > 0.2  # swinging hard (0.01 kg masses)


def test_k10_with_nine_substeps_from_the_start_never_goes_unstable(run_viewer):
    script = "key 9\nkey Up 90\n" + "".join(f"wait 60\ndump s{k}.json\n" for k in range(10))
    run = run_viewer(script)
    for k in range(10):
        d = run.dump(f"s{k}.json")
        # lengths hold: the stretch stays what the weight and the swing cause
        assert d["last_status"] == "MSS_OK"
        assert max_strain(d) < 0.3


def test_automatic_substeps_pick_a_stable_count_for_k10(run_viewer):
    # T: mss_world_step_auto chooses the fewest sub-steps with
    # h <= 0.9 max_stable_dt, so K = 10 runs without a warning.
    d = run_viewer("key Up 90\nkey T\nwait 120\ndump s.json\n").dump("s.json")
    assert d["auto_substeps"]
    assert d["substeps_used"] >= 2
    assert d["substep_h"] <= 0.9 * d["max_stable_dt"] * (1 + 1e-12)
    assert d["last_status"] == "MSS_OK" and not d["stability_warning"]

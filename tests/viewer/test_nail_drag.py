# SPDX-License-Identifier: MIT
"""Items 3 and 4 of the specification: nail (N) and drag (D)."""

import math

from viewer_helpers import CHAIN, END, FREE, dumps_every_frame


def test_nailed_particle_never_moves_while_the_rest_swing(run_viewer):
    # A nailed particle is left out of the integration: it neither moves nor
    # gathers velocity, so its position stays bit-identical on every frame.
    x, y = CHAIN[2]
    script = f"key N\nclick {x} {y}\n" + dumps_every_frame("f", 1, 120)
    run = run_viewer(script)
    dumps = [run.dump(f"f{k}.json") for k in range(120)]
    for d in dumps:
        assert d["nailed"][:3] == [1, 0, 1]
        assert d["positions"][0] == list(CHAIN[0])
        assert d["positions"][2] == list(CHAIN[2])
        assert d["velocities"][2] == [0, 0]
    # the free end did move (it falls and swings on its springs)
    assert math.dist(dumps[-1]["positions"][END], CHAIN[END]) > 0.05


def test_nail_click_toggles_the_nail_off_again(run_viewer):
    x, y = CHAIN[0]
    script = f"key N\nclick {x} {y}\ndump off.json\nwait 30\ndump later.json\n"
    run = run_viewer(script)
    assert run.dump("off.json")["nailed"][0] == 0
    # nothing holds the chain now: the former nail falls (y decreases)
    assert run.dump("later.json")["positions"][0][1] < CHAIN[0][1] - 0.01


def test_drag_pulls_the_picked_particle_toward_the_cursor(run_viewer):
    # Pressing near a particle adds a temporary nailed particle at the cursor,
    # joined to the picked one by a spring: the picked particle is pulled
    # toward the cursor. Compare with the same frames without the drag.
    target = (0.6, -0.3)
    ex, ey = CHAIN[END]
    dragged = run_viewer(
        f"key D\npress {ex} {ey}\nmove {target[0]} {target[1]}\ndump start.json\n"
        "wait 60\ndump during.json\n"
    )
    free = run_viewer("wait 60\ndump during.json\n")
    start = dragged.dump("start.json")
    during = dragged.dump("during.json")
    # during the drag: one more particle (the anchor, nailed, at the cursor)
    # and one more spring, and the picked particle is the drag target
    assert during["particle_count"] == FREE + 2
    assert during["spring_count"] == FREE + 1
    assert during["drag_target"] == END
    anchor = during["positions"][-1]
    assert during["nailed"][-1] == 1
    assert math.dist(anchor, target) < 2.0 / 600  # within one pixel of the cursor
    d_dragged = math.dist(during["positions"][END], target)
    d_free = math.dist(free.dump("during.json")["positions"][END], target)
    assert d_dragged < d_free
    assert d_dragged < math.dist(start["positions"][END], target)


def test_release_removes_the_temporary_particle_and_drag_mode_stays(run_viewer):
    ex, ey = CHAIN[END]
    script = (
        f"key D\npress {ex} {ey}\nmove 0.5 0.2\nwait 20\nrelease 0.5 0.2\ndump released.json\n"
        "wait 20\ndump later.json\n"
    )
    run = run_viewer(script)
    released = run.dump("released.json")
    assert released["particle_count"] == FREE + 1
    assert released["spring_count"] == FREE
    assert released["drag_target"] == -1
    assert released["mode"] == "DRAG"
    # a new press starts another drag without pressing D again
    later = run.dump("later.json")
    p = later["positions"][END]
    run2 = run_viewer(script + f"press {p[0]} {p[1]}\ndump second.json\nrelease {p[0]} {p[1]}\ndump end.json\n")
    second = run2.dump("second.json")
    assert second["drag_target"] == END
    assert second["particle_count"] == FREE + 2
    end = run2.dump("end.json")
    assert end["particle_count"] == FREE + 1 and end["spring_count"] == FREE


def test_drag_press_far_from_particles_starts_nothing(run_viewer):
    d = run_viewer("key D\npress 1.2 -0.8\ndump s.json\n").dump("s.json")
    assert d["drag_target"] == -1
    assert d["particle_count"] == FREE + 1

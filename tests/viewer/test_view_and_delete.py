# SPDX-License-Identifier: MIT
"""The delete mode (X), zoom and pan, the drag's anchor, and the small behaviours of the
editor, driven by scripts. Expected values: the default chain's geometry (viewer_helpers),
the library's index rule for removals (libmss/include/mss/mss.h: what stays keeps its order),
the view's map (viewer/view.h) and the key table (viewer/input.c)."""

import math

from viewer_helpers import CHAIN, FREE, is_colour, px_to_world, world_to_px

BASE_PARTICLES = FREE + 1


def test_delete_a_particle_takes_its_springs_and_ctrl_z_brings_them_back(run_viewer):
    mid = CHAIN[2]
    script = f"key Space\nkey X\nclick {mid[0]} {mid[1]}\ndump a.json\nscreenshot a.png\nkey Ctrl+Z\ndump b.json\n"
    run = run_viewer(script)
    a, b = run.dump("a.json"), run.dump("b.json")
    assert a["particle_count"] == BASE_PARTICLES - 1 and a["spring_count"] == FREE - 2
    # the particles above 2 moved down one: the old 3 and 4 are now 2 and 3, where they were
    assert a["positions"][2] == list(CHAIN[3]) and a["positions"][3] == list(CHAIN[4])
    assert [s[:2] for s in a["springs"]] == [[0, 1], [2, 3]]
    assert a["mode"] == "DELETE" and a["last_edit"] == "MSS_OK"
    assert b["particle_count"] == BASE_PARTICLES and b["spring_count"] == FREE
    assert b["positions"] == [list(p) for p in CHAIN]


def test_delete_a_spring_leaves_its_particles(run_viewer):
    # the midpoint of spring 0 (nail - particle 1) is 0.075 m from both ends: no disc there
    x = (CHAIN[0][0] + CHAIN[1][0]) / 2
    run = run_viewer(f"key Space\nkey X\nclick {x} {CHAIN[0][1]}\ndump a.json\n")
    a = run.dump("a.json")
    assert a["particle_count"] == BASE_PARTICLES and a["spring_count"] == FREE - 1
    assert [s[:2] for s in a["springs"]] == [[1, 2], [2, 3], [3, 4]]


def test_a_click_on_nothing_deletes_nothing_and_clears_the_last_edit(run_viewer):
    # the attach mode's refusal (the same particle twice) is not kept by a later miss
    p = CHAIN[1]
    script = f"key Space\nkey A\nclick {p[0]} {p[1]}\nclick {p[0]} {p[1]}\ndump a.json\n"
    script += "key X\nclick 1.2 -0.9\ndump b.json\n"
    run = run_viewer(script)
    assert run.dump("a.json")["last_edit"] == "MSS_ERR_SELF_SPRING"
    b = run.dump("b.json")
    assert b["last_edit"] == "MSS_OK" and b["particle_count"] == BASE_PARTICLES
    assert b["message"].startswith("delete: no particle")


def test_the_wheel_zooms_about_the_pointer_and_the_right_button_pans(run_viewer):
    script = "key Space\nwait 1\ndump a.json\nwheel 2 px 500 300\ndump b.json\n"
    script += "press right px 500 300\nmove px 560 340\nrelease right px 560 340\ndump c.json\nkey 0\ndump d.json\n"
    run = run_viewer(script)
    a, b, c, d = (run.dump(n + ".json") for n in "abcd")
    assert b["view"]["zoom"] == 1.25 ** 2  # INPUT_ZOOM_STEP per notch
    # the world point under the pointer stays under it
    before, after = px_to_world(500, 300, a["view"]), px_to_world(500, 300, b["view"])
    assert math.isclose(before[0], after[0], abs_tol=1e-12) and math.isclose(before[1], after[1], abs_tol=1e-12)
    # the pan moved the picture by (60, 40) px: the centre by (-60, +40) / scale metres
    s = b["view"]["scale"]
    assert math.isclose(c["view"]["centre"][0], b["view"]["centre"][0] - 60 / s, abs_tol=1e-12)
    assert math.isclose(c["view"]["centre"][1], b["view"]["centre"][1] + 40 / s, abs_tol=1e-12)
    # zoom and pan are the camera's: no edit, the scene and its walls unchanged
    assert c["undo_levels"] == a["undo_levels"] and c["positions"] == a["positions"]
    assert c["world"]["walls"] == a["world"]["walls"]
    assert d["view"]["zoom"] == 1.0 and d["view"]["centre"] == [0.0, 0.0]  # key 0


def test_a_click_after_zooming_lands_where_the_pointer_is(run_viewer):
    script = "key Space\nwheel 3 px 403 343\nkey C\nclick px 450 300\ndump a.json\n"
    a = run_viewer(script).dump("a.json")
    assert a["positions"][-1] == list(px_to_world(450, 300, a["view"]))


def test_the_drag_anchor_is_drawn_and_its_spring_coloured_by_its_stretch(run_viewer):
    end = CHAIN[4]
    script = f"key Space\nkey D\npress {end[0]} {end[1]}\nmove 0.6 -0.3\nscreenshot s.png\ndump s.json\n"
    run = run_viewer(script)
    d, im = run.dump("s.json"), run.image("s.png")
    ax, ay = world_to_px(0.6, -0.3, d["view"])
    # RENDER_ANCHOR_RGB, a ring of RENDER_ANCHOR_PX = 6 px and a cross
    assert is_colour(im.getpixel((ax + 6, ay)), (250, 250, 250))
    assert is_colour(im.getpixel((ax, ay)), (250, 250, 250))
    # the drag spring, rest length 0 and stretched about 1 m, is drawn in the stretched colour
    # (orange, towards (255, 130, 40)), not the grey of a spring at rest (170, 170, 190)
    ex, ey = world_to_px(end[0], end[1], d["view"])
    mx, my = (ax + ex) // 2, (ay + ey) // 2
    near = [im.getpixel((mx + dx, my + dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
    assert any(r > 230 and b < 80 for r, g, b in near), near


def test_i_resets_the_mode_and_the_view(run_viewer):
    a = run_viewer("key D\nwheel 2 px 403 343\nkey I\ndump a.json\n").dump("a.json")
    assert a["mode"] == "CREATE" and a["view"]["zoom"] == 1.0


def test_a_key_that_does_nothing_is_refused_by_the_script(run_viewer):
    run = run_viewer("key Z\n", expect_rc=1)
    assert "key 'Z' does nothing" in run.proc.stderr


def test_under_undamped_euler_the_hud_does_not_advise_more_sub_steps(run_viewer):
    d = run_viewer("key E\nwait 2\ndump a.json\n").dump("a.json")
    assert d["max_stable_dt"] == 0.0  # explicit Euler on undamped springs: no step is stable
    assert "raise N" not in d["hud_warning"] and "add damping" in d["hud_warning"]


def test_a_saved_scene_reopens_as_it_was_and_the_dump_names_it(run_viewer, tmp_path):
    """Sub-steps, automatic sub-steps and the integrator are rows of the settings table, so a
    scene file keeps them: K = 10 with N = 9 under Verlet reopens so (the version before reopened
    at N = 1 and blew up); then T saved reopens with automatic sub-steps."""
    one, two = tmp_path / "nine.mss", tmp_path / "auto.mss"
    script = f"key Up 90\nkey 9\nkey Tab\nsave {one}\nkey I\nopen {one}\nwait 60\ndump a.json\n"
    script += f"key T\nsave {two}\nkey I\nopen {two}\ndump b.json\n"
    run = run_viewer(script)
    a, b = run.dump("a.json"), run.dump("b.json")
    assert a["scene"] == "nine.mss"
    assert (a["K"], a["substeps"], a["auto_substeps"], a["world"]["integrator"]) == (10.0, 9, False, "verlet")
    assert a["last_status"] == "MSS_OK" and a["unstable"] is False
    assert b["auto_substeps"] is True and b["scene"] == "auto.mss"


def test_plus_and_minus_zoom_about_the_box_centre(run_viewer):
    run = run_viewer("key +\ndump a.json\nkey -\nkey -\ndump b.json\n")
    a, b = run.dump("a.json"), run.dump("b.json")
    assert a["view"]["zoom"] == 1.25 and a["view"]["centre"] == [0.0, 0.0]  # the box's centre stays
    assert b["view"]["zoom"] == 1 / 1.25

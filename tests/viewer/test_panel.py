# SPDX-License-Identifier: MIT
"""The parameter panel (viewer/panel.cpp), driven headless by scripted mouse input: the
dump's "panel_widgets" gives each control's pixel rectangle, a click on it is a press and a
release (the panel acts on them within two frames), and every change of a setting is one
edit that Ctrl+Z takes back. Expected values come from the slider's range in panel.cpp (a
click at a slider's right end sets its maximum, at its left end its minimum) and the
library's defaults (restitution 0.75, gravity (0, -9.8), semi_implicit)."""

import pytest

from viewer_helpers import FREE

BASE_PARTICLES = FREE + 1


def widgets(run_viewer):
    """The panel's widget rectangles in the default window, from a dump."""
    return run_viewer("key Space\nwait 1\ndump w.json\n").dump("w.json")["panel_widgets"]


def centre(rect):
    x, y, w, h = rect
    return x + w // 2, y + h // 2


def right_end(rect):
    x, y, w, h = rect
    return x + w - 2, y + h // 2


def left_end(rect):
    x, y, w, h = rect
    return x + 2, y + h // 2


def click(px):
    return f"click px {px[0]} {px[1]}\nwait 2\n"


@pytest.fixture
def rects(run_viewer):
    return widgets(run_viewer)


def test_the_panel_lists_a_control_for_every_setting_the_issue_names(rects):
    for name in ["stiffness", "point_damping", "spring_damping", "restitution", "friction", "gravity",
                 "has_walls", "new_mass", "new_radius", "rk4", "substeps", "auto_substeps",
                 "plot_energy", "plot_substep", "CREATE", "DELETE"]:
        assert name in rects, name


def test_a_click_on_a_slider_sets_the_value_and_ctrl_z_takes_it_back(run_viewer, rects):
    script = "key Space\nwait 1\ndump a.json\n" + click(right_end(rects["restitution"])) + "dump b.json\n"
    script += "key Ctrl+Z\ndump c.json\n"
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert b["world"]["restitution"] == 1.0  # the slider's maximum
    assert b["undo_levels"] == a["undo_levels"] + 1  # one edit
    assert c["world"]["restitution"] == 0.75  # the course's value again
    assert b["particle_count"] == BASE_PARTICLES  # the click on the panel made no particle


def test_dragging_a_slider_is_one_edit_whatever_it_passes_through(run_viewer, rects):
    x, y, w, h = rects["friction"]
    script = "key Space\nwait 1\ndump a.json\n"
    script += f"press px {x + 2} {y + h // 2}\nwait 2\n"
    for k in range(1, 6):
        script += f"move px {x + k * w // 6} {y + h // 2}\nwait 2\n"
    script += f"release px {x + w - 2} {y + h // 2}\nwait 2\ndump b.json\nkey Ctrl+Z\ndump c.json\n"
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert b["world"]["friction"] == 2.0  # released at the right end: the slider's maximum
    assert b["undo_levels"] == a["undo_levels"] + 1
    assert c["world"]["friction"] == 0.0


def test_the_gravity_switch_and_the_integrator_buttons(run_viewer, rects):
    script = "key Space\nwait 1\n" + click(centre(rects["gravity_on"])) + "dump a.json\n"
    script += click(centre(rects["rk4"])) + "dump b.json\nkey Ctrl+Z\ndump c.json\n"
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert a["world"]["gravity"] == [0.0, 0.0] and a["flags"]["gravity"] is False
    assert b["world"]["integrator"] == "rk4"
    assert c["world"]["integrator"] == "semi_implicit" and c["world"]["gravity"] == [0.0, 0.0]


def test_sub_steps_beyond_the_number_keys_and_automatic_sub_steps(run_viewer, rects):
    script = "key Space\nwait 1\n" + click(right_end(rects["substeps"])) + "dump a.json\n"
    script += click(centre(rects["auto_substeps"])) + "key Space\nwait 1\nwait 2\ndump b.json\n"
    run = run_viewer(script)
    a, b = run.dump("a.json"), run.dump("b.json")
    assert (a["substeps"], a["auto_substeps"]) == (64, False)  # APP_AUTO_MAX_SUBSTEPS
    assert b["auto_substeps"] is True and b["world"]["auto_substeps"] is True


def test_new_particles_take_the_panels_mass_and_radius(run_viewer):
    # a taller window, so the whole panel is on screen without scrolling it
    tall = run_viewer("key Space\nwait 1\ndump w.json\n", "--height", "900").dump("w.json")["panel_widgets"]
    script = "key Space\nwait 1\n" + click(right_end(tall["new_mass"])) + click(left_end(tall["new_radius"]))
    script += "key C\nclick 0.5 0.5\ndump a.json\n"
    d = run_viewer(script, "--height", "900").dump("a.json")
    assert (d["new_particle"]["mass"], d["new_particle"]["radius"]) == (1.0, 0.0)
    assert d["radii"][-1] == 0.0
    assert d["particle_count"] == BASE_PARTICLES + 1


def test_f1_hides_the_panel_and_the_box_takes_its_room(run_viewer):
    run = run_viewer("key Space\nwait 1\ndump a.json\nkey F1\ndump b.json\n")
    a, b = run.dump("a.json"), run.dump("b.json")
    assert a["view"]["box"][2] == 800 and b["view"]["box"][2] == 800 + 330  # VIEW_PANEL_PX
    assert b["panel_widgets"] == {}
    assert b["world"]["walls"][2] == 1130 / 600  # the walls follow the box, as after a resize
    assert b["undo_levels"] == a["undo_levels"]  # the window's doing, not an edit


def test_the_panel_is_drawn_into_the_screenshot(run_viewer):
    # --no-panel starts with it hidden, F1 shows it: the panel's room changes its pixels
    run = run_viewer("screenshot hidden.png\nkey F1\nwait 1\nscreenshot shown.png\n", "--no-panel")
    hidden, shown = run.image("hidden.png"), run.image("shown.png")
    room = (1136 - 330, 0, 1136, 668)
    assert len(shown.crop(room).getcolors(1 << 16)) > 10  # text, frames and plots: many colours
    assert hidden.crop(room).tobytes() != shown.crop(room).tobytes()


# every slider of a setting: (its widget, the setting in the dump's "world", its maximum in
# panel.cpp, the default it comes back to after Ctrl+Z: the library's, mss_default_world_def)
SLIDERS = [
    ("stiffness", "stiffness", 1000.0, 1.0),
    ("point_damping", "point_damping", 10.0, 0.0),
    ("spring_damping", "spring_damping", 10.0, 0.0),
    ("restitution", "restitution", 1.0, 0.75),
    ("friction", "friction", 2.0, 0.0),
    ("contact_epsilon", "contact_epsilon", 0.01, 1e-6),
]


@pytest.mark.parametrize("widget, setting, top, default", SLIDERS)
def test_every_setting_slider_reaches_its_maximum_in_one_edit(run_viewer, widget, setting, top, default):
    """A click at the slider's right end sets the slider's maximum (panel.cpp), as one edit;
    Ctrl+Z gives the default back. The window is tall enough for the whole panel."""
    tall = run_viewer("key Space\nwait 1\ndump w.json\n", "--height", "1000").dump("w.json")["panel_widgets"]
    script = "key Space\nwait 1\ndump a.json\n" + click(right_end(tall[widget])) + "dump b.json\n"
    script += "key Ctrl+Z\ndump c.json\n"
    run = run_viewer(script, "--height", "1000")
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert b["world"][setting] == top
    assert b["undo_levels"] == a["undo_levels"] + 1
    assert c["world"][setting] == default


def test_the_gravity_sliders_and_the_walls_switch(run_viewer):
    tall = run_viewer("key Space\nwait 1\ndump w.json\n", "--height", "1000").dump("w.json")["panel_widgets"]
    script = "key Space\nwait 1\n" + click(left_end(tall["gravity"])) + click(right_end(tall["gravity_x"]))
    script += click(centre(tall["has_walls"])) + "dump a.json\n"
    a = run_viewer(script, "--height", "1000").dump("a.json")
    assert a["world"]["gravity"] == [30.0, -30.0]  # the sliders' ends: g_x at +30, g_y at -30 m/s^2
    assert a["world"]["has_walls"] is False
    assert a["undo_levels"] == 3


def test_the_pause_step_and_reset_buttons(run_viewer, rects):
    """Pause pauses (and reads Run), Step advances exactly one frame (1/60 s) while paused,
    Reset is I: create mode, the clock back to 0, running."""
    script = "key D\nwait 1\n" + click(centre(rects["Pause"])) + "dump a.json\n"
    script += click(centre(rects["Step"])) + "wait 1\ndump b.json\n"  # the step runs in the next frame
    script += click(centre(rects["Reset"])) + "dump c.json\n"
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert a["flags"]["paused"] is True
    assert b["flags"]["paused"] is True and abs(b["time"] - a["time"] - 1 / 60) < 1e-12
    assert c["mode"] == "CREATE" and c["flags"]["paused"] is False and c["time"] < b["time"]


def test_undo_and_redo_buttons_walk_the_edit_history(run_viewer, rects):
    script = "key Space\nwait 1\nkey Up\ndump a.json\n" + click(centre(rects["Undo"])) + "dump b.json\n"
    script += click(centre(rects["Redo"])) + "dump c.json\n"
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert (a["K"], b["K"], c["K"]) == (1.1, 1.0, 1.1)


@pytest.mark.parametrize("mode", ["CREATE", "ATTACH", "NAIL", "DRAG", "DELETE"])
def test_the_mode_buttons(run_viewer, rects, mode):
    d = run_viewer("key Space\nwait 1\nkey N\n" + click(centre(rects[mode])) + "dump a.json\n").dump("a.json")
    assert d["mode"] == mode


def test_the_wall_contact_buttons_and_the_scripts_set(run_viewer):
    """The wall contact is an enumerated row (clamp, the specification's rule and the default,
    or exact): the panel's buttons and the script's `set` take its names from the library's
    table, and the dump shows the name."""
    tall = run_viewer("key Space\nwait 1\ndump w.json\n", "--height", "1000").dump("w.json")["panel_widgets"]
    run = run_viewer("key Space\nwait 1\ndump a.json\n" + click(centre(tall["exact"])) + "dump b.json\n"
                     "set wall_contact clamp\ndump c.json\n", "--height", "1000")
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert a["world"]["wall_contact"] == "clamp"
    assert b["world"]["wall_contact"] == "exact" and b["undo_levels"] == a["undo_levels"] + 1
    assert c["world"]["wall_contact"] == "clamp"

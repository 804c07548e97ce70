# SPDX-License-Identifier: MIT
"""Contacts and obstacles in the viewer, driven headless by scripts: the obstacle mode (O, O
again for the next shape) drawing each kind with press / move / release, the drag mode moving
an obstacle as one edit, the delete mode removing a picked one, undo, the collisions switch
(L, the panel), the HUD's contact count, the drawing at any zoom and the script commands.

Expected values: the default window's map (viewer_helpers: 300 px a metre, so the world
numbers used here, multiples of 0.1 m, are whole pixels and come back exactly); the geometry's
order of libmss (libmss/include/mss/types.h: a segment's x0 y0 x1 y1 radius, a circle's x y
radius, a box's cx cy half_width half_height angle); the colours of viewer/render.h; the
default chain (viewer_helpers.CHAIN: every particle at y = 0.6, far from the obstacles here)."""

import math

import pytest

from test_panel import centre, right_end
from viewer_helpers import CHAIN, is_colour, world_to_px

OBSTACLE_RGB = (150, 80, 205)            # viewer/render.h RENDER_OBSTACLE_RGB
OBSTACLE_HIGHLIGHT_RGB = (215, 150, 255)  # RENDER_OBSTACLE_HIGHLIGHT_RGB


def close(a, b, tol=1e-9):
    return len(a) == len(b) and all(math.isclose(x, y, abs_tol=tol) for x, y in zip(a, b))


def draw(x0, y0, x1, y1):
    """A press at (x0, y0), a move half way, a release at (x1, y1): one drawing of the mode."""
    return (f"press {x0} {y0}\nwait 1\nmove {(x0 + x1) / 2} {(y0 + y1) / 2}\nwait 1\n"
            f"release {x1} {y1}\nwait 1\n")


def test_each_shape_drawn_in_the_obstacle_mode_is_created_and_undo_removes_it(run_viewer):
    """Expected: O enters the obstacle mode drawing segments, O again circles, again boxes; a
    segment from end to end (radius 0: a line), a circle from its centre to its rim, an
    axis-aligned box from corner to corner; each drawing one edit (undo_levels + 1), the new
    obstacle selected; three Ctrl+Z remove them, the last drawn first."""
    script = "key Space\nwait 1\ndump start.json\nkey O\ndump mode.json\n" + draw(-1.0, -0.5, -0.5, -0.7)
    script += "dump a.json\nkey O\n" + draw(0.5, -0.3, 0.7, -0.3) + "dump b.json\nkey O\n"
    script += draw(-0.2, -0.9, 0.2, -0.6) + "dump c.json\n"
    script += "key Ctrl+Z\ndump u1.json\nkey Ctrl+Z\ndump u2.json\nkey Ctrl+Z\ndump u3.json\n"
    run = run_viewer(script)
    start, mode = run.dump("start.json"), run.dump("mode.json")
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert start["obstacle_count"] == 0
    assert mode["mode"] == "OBSTACLE" and mode["obstacle_shape"] == "segment"
    assert a["obstacle_count"] == 1 and a["obstacles"][0]["kind"] == "segment"
    assert close(a["obstacles"][0]["geometry"], [-1.0, -0.5, -0.5, -0.7, 0.0])
    assert b["obstacle_shape"] == "circle" and b["obstacles"][1]["kind"] == "circle"
    assert close(b["obstacles"][1]["geometry"], [0.5, -0.3, 0.2, 0.0, 0.0])
    assert c["obstacle_shape"] == "box" and c["obstacles"][2]["kind"] == "box"
    assert close(c["obstacles"][2]["geometry"], [0.0, -0.75, 0.2, 0.15, 0.0])
    assert (a["undo_levels"], b["undo_levels"], c["undo_levels"]) == (
        start["undo_levels"] + 1, start["undo_levels"] + 2, start["undo_levels"] + 3)
    assert c["selected_obstacle"] == 2 and c["last_edit"] == "MSS_OK"
    u1, u2, u3 = run.dump("u1.json"), run.dump("u2.json"), run.dump("u3.json")
    assert [o["kind"] for o in u1["obstacles"]] == ["segment", "circle"]
    assert [o["kind"] for o in u2["obstacles"]] == ["segment"]
    assert u3["obstacle_count"] == 0 and u3["undo_levels"] == start["undo_levels"]


def test_the_drawing_shows_before_the_release_and_a_short_drag_draws_nothing(run_viewer):
    """Expected: while the button is held the shape being drawn is drawn (the highlight
    colour at the circle's centre) but not yet made (obstacle_count 0, drawing true); a press
    and release 1 px apart (under APP_OBSTACLE_MIN_PX, 3 px) makes nothing and no edit."""
    script = "key Space\nwait 1\nkey O\nkey O\npress 0.5 -0.5\nmove 0.7 -0.5\nwait 1\n"
    script += "dump held.json\nscreenshot held.png\nrelease 0.7 -0.5\ndump done.json\n"
    script += f"press px 100 500\nrelease px 101 500\ndump short.json\n"
    run = run_viewer(script)
    held, done, short = run.dump("held.json"), run.dump("done.json"), run.dump("short.json")
    assert held["obstacle_count"] == 0 and held["drawing"] is True
    assert is_colour(run.image("held.png").getpixel(world_to_px(0.5, -0.5)), OBSTACLE_HIGHLIGHT_RGB)
    assert done["obstacle_count"] == 1 and done["drawing"] is False
    assert short["obstacle_count"] == 1 and short["undo_levels"] == done["undo_levels"]
    assert short["message"].startswith("obstacle: too small")


def test_the_delete_mode_removes_a_picked_obstacle_and_ctrl_z_brings_it_back(run_viewer):
    """Expected: X and a click inside the circle (obstacle 0; no particle within the pick
    radius there) removes it, the segment moving down to index 0; a click 3 px off the thin
    segment (within APP_OBSTACLE_PICK_PX, 6 px) removes that too; each is one edit, and two
    Ctrl+Z give both back in their places."""
    script = "key Space\nsegment -1 -0.8 1 -0.8\ncircle 0.5 -0.4 0.2\nwait 1\nkey X\ndump a.json\n"
    script += "click 0.5 -0.4\ndump b.json\n"
    script += f"click px {world_to_px(0.0, -0.8)[0]} {world_to_px(0.0, -0.8)[1] + 3}\ndump c.json\n"
    script += "key Ctrl+Z\nkey Ctrl+Z\ndump d.json\n"
    run = run_viewer(script)
    a, b, c, d = (run.dump(n + ".json") for n in "abcd")
    assert [o["kind"] for o in a["obstacles"]] == ["segment", "circle"]
    assert [o["kind"] for o in b["obstacles"]] == ["segment"] and b["message"].startswith("delete: obstacle 1")
    assert b["particle_count"] == a["particle_count"] and b["undo_levels"] == a["undo_levels"] + 1
    assert c["obstacle_count"] == 0 and c["undo_levels"] == a["undo_levels"] + 2
    assert d["obstacles"] == a["obstacles"]


def test_the_drag_mode_moves_an_obstacle_as_one_edit(run_viewer):
    """Expected: D and a press inside a box (away from every particle) takes the box, not a
    particle (drag_target -1); it follows the pointer while held, unrecorded (undo_levels as
    before); the release records the whole move as one edit; Ctrl+Z puts it back where it
    was, a second Ctrl+Z removes it."""
    script = "key Space\nbox 0.5 -0.5 0.2 0.1\nwait 1\nkey D\ndump a.json\npress 0.5 -0.5\nwait 2\n"
    script += "move 0.6 -0.4\nwait 2\nmove 0.7 -0.3\nwait 2\ndump held.json\nrelease 0.8 -0.2\nwait 1\n"
    script += "dump b.json\nkey Ctrl+Z\ndump c.json\nkey Ctrl+Z\ndump d.json\n"
    run = run_viewer(script)
    a, held, b, c, d = (run.dump(n + ".json") for n in ("a", "held", "b", "c", "d"))
    assert held["drag_target"] == -1 and held["hovered_obstacle"] == 0
    assert close(held["obstacles"][0]["geometry"], [0.7, -0.3, 0.2, 0.1, 0.0])
    assert held["undo_levels"] == a["undo_levels"]
    assert close(b["obstacles"][0]["geometry"], [0.8, -0.2, 0.2, 0.1, 0.0])
    assert b["undo_levels"] == a["undo_levels"] + 1
    assert close(c["obstacles"][0]["geometry"], [0.5, -0.5, 0.2, 0.1, 0.0])
    assert d["obstacle_count"] == 0


def test_the_drag_mode_still_drags_a_particle_lying_on_an_obstacle(run_viewer):
    """Expected: a press on a particle's disc drags the particle even with an obstacle under
    it (the particle comes first, as in the delete mode)."""
    p = CHAIN[2]
    script = f"key Space\ncircle {p[0]} {p[1]} 0.1\nkey D\npress {p[0]} {p[1]}\nwait 1\ndump a.json\n"
    a = run_viewer(script).dump("a.json")
    assert a["drag_target"] == 2 and close(a["obstacles"][0]["geometry"], [p[0], p[1], 0.1, 0.0, 0.0])


def test_the_collisions_key_and_checkbox_toggle_the_setting(run_viewer):
    """Expected: collisions off by default (the library's table); L switches it on and off,
    each press one edit; Ctrl+Z takes the last back; the panel's checkbox switches it too."""
    rects = run_viewer("key Space\nwait 1\ndump w.json\n").dump("w.json")["panel_widgets"]
    script = "key Space\nwait 1\ndump a.json\nkey L\ndump b.json\nkey L\ndump c.json\nkey Ctrl+Z\ndump d.json\n"
    script += "key Ctrl+Z\n" + f"click px {centre(rects['collisions'])[0]} {centre(rects['collisions'])[1]}\n"
    script += "wait 2\ndump e.json\n"
    run = run_viewer(script)
    a, b, c, d, e = (run.dump(n + ".json") for n in "abcde")
    assert a["world"]["collisions"] is False
    assert b["world"]["collisions"] is True and b["undo_levels"] == a["undo_levels"] + 1
    assert c["world"]["collisions"] is False and c["undo_levels"] == a["undo_levels"] + 2
    assert d["world"]["collisions"] is True
    assert e["world"]["collisions"] is True and e["undo_levels"] == a["undo_levels"] + 1


def test_the_contact_passes_slider_is_one_edit(run_viewer):
    """Expected: the panel's contact passes slider (the row's own range, 1 to 1000, log scale)
    set at its right end gives a whole number far above the default, as one edit; Ctrl+Z gives
    the library's default back; the script's set takes the row too."""
    rects = run_viewer("key Space\nwait 1\ndump w.json\n").dump("w.json")["panel_widgets"]
    x, y = right_end(rects["contact_passes"])
    script = f"key Space\nwait 1\ndump a.json\nclick px {x} {y}\nwait 2\ndump b.json\nkey Ctrl+Z\ndump c.json\n"
    script += "set contact_passes 12\ndump d.json\n"
    run = run_viewer(script)
    a, b, c, d = (run.dump(n + ".json") for n in "abcd")
    assert b["world"]["contact_passes"] > 500 and b["undo_levels"] == a["undo_levels"] + 1
    assert c["world"]["contact_passes"] == a["world"]["contact_passes"]
    assert d["world"]["contact_passes"] == 12


def test_the_hud_shows_the_contact_count(run_viewer):
    """Expected: no contact field in the HUD with collisions off and no obstacle; with the
    chain's nails removed over a box (restitution 0, friction 1: it lands and stays), all
    five particles rest on it: five obstacle hits in the last sub-step, in the dump and the HUD; two particles created 0.03 m apart (radii
    0.02 m) with collisions on make a touching pair."""
    script = "dump plain.json\nbox 0 -0.3 0.8 0.05\nset restitution 0\nset friction 1\nkey C\nkey R\nwait 120\n"
    script += "dump landed.json\n"
    script += "key Space\nkey L\nkey C\nclick 0.5 0.3\nclick 0.53 0.3\nkey .\nwait 1\ndump pair.json\n"
    run = run_viewer(script)
    plain, landed, pair = run.dump("plain.json"), run.dump("landed.json"), run.dump("pair.json")
    assert "contacts" not in plain["hud"]
    c = landed["contacts"]
    assert c["obstacle_hits"] == len(CHAIN) and c["particle_pairs"] == 0
    assert f"contacts 0 pairs {len(CHAIN)} obstacle" in landed["hud"]
    assert pair["contacts"]["particle_pairs"] >= 1
    assert f"contacts {pair['contacts']['particle_pairs']} pairs" in pair["hud"]


def test_obstacles_are_drawn_in_their_colour_and_the_selected_one_lighter(run_viewer):
    """Expected: a circle just added (selected) shows the highlight colour at its centre; after
    a mode change (nothing selected) the obstacle colour; a box turned by 0.5 rad covers the
    point of its long axis 0.15 m out along the turn (cos, sin) and leaves the point as far
    out along the unturned axis."""
    script = "key Space\ncircle 0.5 -0.5 0.2\nscreenshot sel.png\nkey C\nbox -0.6 -0.4 0.2 0.03 0.5\nkey C\n"
    script += "screenshot plain.png\n"
    run = run_viewer(script)
    sel, plain = run.image("sel.png"), run.image("plain.png")
    assert is_colour(sel.getpixel(world_to_px(0.5, -0.5)), OBSTACLE_HIGHLIGHT_RGB)
    assert is_colour(plain.getpixel(world_to_px(0.5, -0.5)), OBSTACLE_RGB)
    along = (-0.6 + 0.15 * math.cos(0.5), -0.4 + 0.15 * math.sin(0.5))
    assert is_colour(plain.getpixel(world_to_px(*along)), OBSTACLE_RGB)
    assert not is_colour(plain.getpixel(world_to_px(-0.6 + 0.15, -0.4 - 0.06)), OBSTACLE_RGB)


def test_obstacles_show_at_every_zoom(run_viewer):
    """Expected: zoomed in 15 wheel notches (1.25^15, about 28 x) about a circle's centre, the
    circle covers the whole box (its radius is then about 1700 px): the obstacle colour at the
    centre and in a corner of the box; zoomed out to the smallest zoom (0.05), a thin segment
    (radius 0) 2 m long is still a line of the obstacle colour through the box's centre."""
    cx, cy = world_to_px(0.5, -0.5)
    script = f"key Space\ncircle 0.5 -0.5 0.2\nkey C\nwheel 15 px {cx} {cy}\nscreenshot in.png\ndump in.json\n"
    script += "key 0\nkey Ctrl+Z\nsegment -1 0 1 0\nkey C\nkey - 20\ndump out.json\nscreenshot out.png\n"
    run = run_viewer(script)
    zin, zout = run.image("in.png"), run.image("out.png")
    assert run.dump("in.json")["view"]["zoom"] == pytest.approx(1.25 ** 15)
    assert is_colour(zin.getpixel((cx, cy)), OBSTACLE_RGB)
    assert is_colour(zin.getpixel((10, 50)), OBSTACLE_RGB)
    view = run.dump("out.json")["view"]
    assert view["zoom"] == pytest.approx(0.05)
    assert is_colour(zout.getpixel(world_to_px(0.0, 0.0, view)), OBSTACLE_RGB)
    assert is_colour(zout.getpixel(world_to_px(0.9, 0.0, view)), OBSTACLE_RGB)


def test_the_panel_sets_the_selected_obstacles_radius_and_angle_and_deletes_it(run_viewer):
    """Expected: with an obstacle selected the panel's tools show its slider: a circle's
    radius, a box's angle; a value typed (Ctrl+click, digits, Return) sets it as one edit that
    Ctrl+Z takes back; the Delete button removes the selected obstacle."""
    w = run_viewer("key Space\ncircle 0.5 -0.5 0.2\nwait 1\ndump w.json\n").dump("w.json")["panel_widgets"]
    r = centre(w["obstacle_radius"])
    script = f"key Space\ncircle 0.5 -0.5 0.2\nwait 1\ndump a.json\nclick ctrl+left px {r[0]} {r[1]}\nwait 2\n"
    script += "type 0.1\nkey Return\nwait 3\ndump b.json\nkey Ctrl+Z\ndump c.json\n"
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert close(b["obstacles"][0]["geometry"], [0.5, -0.5, 0.1, 0.0, 0.0])
    assert b["undo_levels"] == a["undo_levels"] + 1
    assert close(c["obstacles"][0]["geometry"], [0.5, -0.5, 0.2, 0.0, 0.0])

    w = run_viewer("key Space\nbox 0.5 -0.5 0.2 0.1\nwait 1\ndump w.json\n").dump("w.json")["panel_widgets"]
    g, d = centre(w["obstacle_angle"]), centre(w["Delete"])
    script = f"key Space\nbox 0.5 -0.5 0.2 0.1\nwait 1\nclick ctrl+left px {g[0]} {g[1]}\nwait 2\n"
    script += f"type 0.5\nkey Return\nwait 3\ndump b.json\nclick px {d[0]} {d[1]}\nwait 2\ndump d.json\n"
    run = run_viewer(script)
    assert close(run.dump("b.json")["obstacles"][0]["geometry"], [0.5, -0.5, 0.2, 0.1, 0.5])
    assert run.dump("d.json")["obstacle_count"] == 0


def test_the_obstacle_mode_button_and_the_shape_buttons(run_viewer):
    """Expected: the panel's OBSTACLE button enters the mode; its box button chooses boxes
    (as `shape box` in a script)."""
    rects = run_viewer("key Space\nwait 1\ndump w.json\n").dump("w.json")["panel_widgets"]
    m = centre(rects["OBSTACLE"])
    first = run_viewer(f"key Space\nwait 1\nclick px {m[0]} {m[1]}\nwait 2\ndump a.json\n")
    a = first.dump("a.json")
    assert a["mode"] == "OBSTACLE"
    b = centre(a["panel_widgets"]["box"])
    run = run_viewer(f"key Space\nwait 1\nclick px {m[0]} {m[1]}\nwait 2\nclick px {b[0]} {b[1]}\nwait 2\n"
                     "dump b.json\nkey C\nshape circle\ndump c.json\n")
    assert run.dump("b.json")["obstacle_shape"] == "box"
    c = run.dump("c.json")
    assert c["mode"] == "OBSTACLE" and c["obstacle_shape"] == "circle"


def test_the_obstacle_commands_of_scripts(run_viewer):
    """Expected: segment (its radius optional, 0 by default), circle, box (its angle optional)
    and delete_obstacle act as one edit each, collisions on|off sets the row; wrong counts and
    words are refused with their line before anything runs; a shape the library refuses (a
    negative radius) is its message and last_edit, not a script error."""
    script = ("key Space\nsegment -1 -0.9 1 -0.9\nsegment -1 -0.5 0 -0.6 0.05\ncircle 0.5 0 0.1\n"
              "box 0 0 0.1 0.2\nbox 0 0.3 0.1 0.2 1.5\ndump a.json\ndelete_obstacle 1\ncollisions on\ndump b.json\n"
              "collisions off\ncircle 0 0 -1\ndump c.json\n")
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert [o["kind"] for o in a["obstacles"]] == ["segment", "segment", "circle", "box", "box"]
    assert close(a["obstacles"][0]["geometry"], [-1, -0.9, 1, -0.9, 0])
    assert close(a["obstacles"][1]["geometry"], [-1, -0.5, 0, -0.6, 0.05])
    assert close(a["obstacles"][2]["geometry"], [0.5, 0, 0.1, 0, 0])
    assert close(a["obstacles"][4]["geometry"], [0, 0.3, 0.1, 0.2, 1.5])
    assert b["obstacle_count"] == 4 and b["obstacles"][1]["kind"] == "circle"
    assert b["world"]["collisions"] is True
    assert c["world"]["collisions"] is False and c["obstacle_count"] == 4
    assert c["last_edit"] == "MSS_ERR_BAD_RADIUS"
    for bad, says in (("segment 1 2 3", "usage: segment"), ("circle 0 0", "usage: circle"),
                      ("box 0 0 1 1 0 7", "usage: box"), ("collisions maybe", "usage: collisions on|off"),
                      ("delete_obstacle -1", "usage: delete_obstacle"), ("shape triangle", "usage: shape"),
                      ("circle 0 0 nan", "usage: circle")):
        bad_run = run_viewer("wait 1\n" + bad + "\n", expect_rc=1)
        assert f"script.txt:2: {says}" in bad_run.proc.stderr, (bad, bad_run.proc.stderr)

# SPDX-License-Identifier: MIT
"""Issue 29, the viewer's tools: the screenshot key (F12), Ctrl+S asking for a name when
there is no scene file, the panel's scene browser, auto-attach (a new particle linked to
every particle within a radius, one edit with its springs), and the 760 x 480 window (the
energy legend inside the panel, the HUD clear of it with contact counts shown). Driven
headless by scripts: the dump's "panel_widgets" gives each control's rectangle."""

import math

from PIL import Image

from test_panel import centre
from viewer_helpers import CHAIN

SMALL = ("--width", "760", "--height", "480")


def test_f12_writes_numbered_screenshots_that_never_replace_a_file(run_viewer):
    """Expected: with mss-0001.png already in --out-dir (the script's screenshot), two F12
    presses write mss-0002.png and mss-0003.png, each the window's size (the default 1136 x
    668, main.c); the message names the last one written. (Also the same picture as mss-0001.png in the scene's box:
    paused, nothing changed.)"""
    run = run_viewer("key Space\nwait 1\nscreenshot mss-0001.png\nkey F12\nwait 1\nkey F12\nwait 1\n"
                     "dump d.json\n")
    d = run.dump("d.json")
    bx, by, bw, bh = d["view"]["box"]
    first = run.image("mss-0001.png")
    for name in ("mss-0002.png", "mss-0003.png"):
        im = run.image(name)
        assert im.size == (1136, 668) == first.size
        # the scene's box (the message strip below says what was written, so it differs)
        assert im.crop((bx, by, bx + bw, by + bh)).tobytes() == first.crop((bx, by, bx + bw, by + bh)).tobytes()
    assert not run.exists("mss-0004.png")
    assert d["message"].startswith("screenshot: wrote ") and d["message"].endswith("mss-0003.png")


def test_ctrl_s_without_a_file_asks_for_a_name_and_the_typed_keys_fire_nothing(run_viewer):
    """Expected: Ctrl+S with no FILE writes nothing (no scene.mss, the old behaviour) and opens
    the panel's name field; 'cloth.mss' typed and Return save there (in --out-dir) with none
    of its letters acting as keys: the mode stays create (c: create, l: collisions, o: the
    obstacle mode, t: automatic sub-steps, h: help, '.': one frame), the time stays 0. A
    second Ctrl+S saves to that file at once (no field)."""
    run = run_viewer("key Space\nwait 1\nkey Ctrl+S\nwait 3\ndump a.json\ntype cloth.mss\nkey Return\nwait 2\n"
                     "dump b.json\nkey Ctrl+S\nwait 1\ndump c.json\n", in_out_dir=True)
    assert not run.exists("scene.mss")  # 0038018 wrote it at Ctrl+S
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert a["save_prompt"] is True and "save_name" in a["panel_widgets"]
    assert run.exists("cloth.mss") and not run.exists("scene.mss")
    assert b["save_prompt"] is False and b["scene_file"].endswith("cloth.mss")
    assert b["mode"] == "CREATE" and b["world"]["collisions"] is False and b["auto_substeps"] is False
    assert b["message"].startswith("saved ")
    assert b["flags"]["help"] is False and b["time"] == 0.0 and b["substeps"] == 1
    assert c["save_prompt"] is False and c["message"].startswith("saved ")


def test_the_name_field_asks_before_replacing_a_file_and_esc_cancels(run_viewer, tmp_path):
    """Expected: a typed name of an existing file is not written at the first Return (the
    message says it exists; the file keeps its bytes), but at the second; Esc in the field
    closes it with nothing written, and does not quit (the dump after it is written), also
    once a click in the scene has taken the keyboard from the field."""
    existing = tmp_path / "existing.mss"
    existing.write_text("keep me\n")
    run = run_viewer(f"key Space\nwait 1\nkey Ctrl+S\nwait 3\ntype {existing}\nkey Return\nwait 2\n"
                     "dump a.json\n", in_out_dir=True)
    a = run.dump("a.json")
    assert a["save_prompt"] is True and "exists" in a["message"]
    assert existing.read_text() == "keep me\n"
    run = run_viewer(f"key Space\nwait 1\nkey Ctrl+S\nwait 3\ntype {existing}\nkey Return\nwait 3\n"
                     "key Return\nwait 2\ndump b.json\n", in_out_dir=True)
    assert run.dump("b.json")["save_prompt"] is False
    assert "\nmss-scene " in existing.read_text()
    run = run_viewer("key Space\nwait 1\nkey Ctrl+S\nwait 3\nkey Escape\nwait 2\ndump c.json\n", in_out_dir=True)
    c = run.dump("c.json")
    assert c["save_prompt"] is False and "cancelled" in c["message"]
    assert not run.exists("scene.mss")
    # the field open without the keyboard (a click in the scene took it): Esc still only closes it
    run = run_viewer("key Space\nwait 1\nkey Ctrl+S\nwait 3\nclick 0.5 -0.5\nwait 3\nkey Escape\nwait 2\n"
                     "dump e.json\n", in_out_dir=True)
    e = run.dump("e.json")
    assert e["save_prompt"] is False and "cancelled" in e["message"]


def test_the_scene_browser_lists_sorts_and_opens_scenes_as_one_edit(run_viewer, tmp_path):
    """Expected: --scenes DIR lists the three built-in scenes, then DIR's .mss files sorted by
    name (not notes.txt); a click on alpha.mss opens it (K = 3, saved so) as one edit that
    Ctrl+Z takes back (K = 1 again); a click on the built-in empty scene empties the world; a
    particle created then and Ctrl+O bring back the selection (empty, 0 particles), not the
    FILE argument (none: scene.mss, which does not exist)."""
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    run_viewer(f"save {scenes}/zeta.mss\nset stiffness 3\nsave {scenes}/alpha.mss\n")
    (scenes / "notes.txt").write_text("not a scene\n")
    open_header = "key Space\nwait 1\ndump w.json\n"
    w = run_viewer(open_header, "--scenes", str(scenes)).dump("w.json")
    assert w["scene_browser"]["entries"] == ["chain", "cloth100", "empty", "alpha.mss", "zeta.mss"]
    h = centre(w["panel_widgets"]["scenes"])
    w = run_viewer(open_header + f"click px {h[0]} {h[1]}\nwait 2\ndump w.json\n", "--scenes", str(scenes)).dump("w.json")
    alpha = centre(w["panel_widgets"]["scene:alpha.mss"])
    empty = centre(w["panel_widgets"]["scene:empty"])
    run = run_viewer(open_header + f"click px {h[0]} {h[1]}\nwait 2\ndump a.json\nclick px {alpha[0]} {alpha[1]}\n"
                     "wait 2\ndump b.json\nkey Ctrl+Z\nwait 1\ndump c.json\n"
                     f"click px {empty[0]} {empty[1]}\nwait 2\ndump d.json\nclick 0 0\nwait 1\ndump e.json\n"
                     "key Ctrl+O\nwait 1\ndump f.json\n", "--scenes", str(scenes))
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    d, e, f = run.dump("d.json"), run.dump("e.json"), run.dump("f.json")
    assert b["K"] == 3.0 and b["scene"] == "alpha.mss" and b["undo_levels"] == a["undo_levels"] + 1
    assert c["K"] == 1.0 and c["particle_count"] == len(CHAIN)
    assert d["particle_count"] == 0, d["message"]
    assert d["scene"] == "empty" and d["scene_browser"]["selected"] == 2
    assert e["particle_count"] == 1
    assert f["particle_count"] == 0 and f["last_edit"] == "MSS_OK"


def test_auto_attach_links_a_new_particle_as_one_edit(run_viewer):
    """Expected: with auto-attach on at 0.2 m, a click at (0, 0.5) in the default chain (its
    particles 1, 2, 3 at (-0.15, 0.6), (0, 0.6), (0.15, 0.6), 0.18, 0.1 and 0.18 m away; the
    nail and particle 4 0.32 m away) adds particle 5 with three springs, to 1, 2 and 3, each
    of rest length its distance (the click's pixel makes the point, so the distances are read
    from the dump); one Ctrl+Z removes the particle and all three. The panel's checkbox
    switches it too."""
    n = len(CHAIN)
    run = run_viewer("key Space\nwait 1\nautoattach on 0.2\nclick 0 0.5\nwait 1\ndump a.json\nkey Ctrl+Z\nwait 1\n"
                     "dump b.json\n")
    a, b = run.dump("a.json"), run.dump("b.json")
    assert a["particle_count"] == n + 1 and a["spring_count"] == n - 1 + 3
    assert a["new_particle"]["auto_attach"] is True and a["new_particle"]["link_radius"] == 0.2
    p = a["positions"]
    for s, end in zip(a["springs"][n - 1:], (1, 2, 3)):
        assert s[0] == end and s[1] == n
        assert abs(s[2] - math.dist(p[end], p[n])) < 1e-12
    assert b["particle_count"] == n and b["spring_count"] == n - 1 and b["hash"] != a["hash"]
    assert b["undo_levels"] == a["undo_levels"] - 1
    w = run_viewer("key Space\nwait 1\ndump w.json\n").dump("w.json")["panel_widgets"]
    box = centre(w["auto_attach"])
    assert "link_radius" in w
    c = run_viewer(f"key Space\nwait 1\nclick px {box[0]} {box[1]}\nwait 2\ndump c.json\n").dump("c.json")
    assert c["new_particle"]["auto_attach"] is True


def test_a_760_by_480_window_keeps_the_legend_in_the_panel_and_the_hud_off_it(run_viewer):
    """Issue 29 and 27: at 760 x 480 the energy legend ran past the panel's right edge and the
    HUD's second row, with contact counts, was cut at the panel. The chain, unnailed (R), lies
    on the floor after 400 frames: its legend's values are long (kin 7.82e-31 spr 9.71e-31
    grav -0.48 tot -0.48: "tot -0" was all of the last one shown, at the edge). Expected: every
    legend entry inside the panel's content (its right edge at most the panel's, minus the
    scroll bar's room, 14 px), the last one on a second row; the HUD strip's last 4 pixel
    columns before the panel, rows 0-39, one colour (no text cut there); the dump's HUD still
    has the contacts, and the panel shows them."""
    run = run_viewer("collisions on\nsegment -1 -0.2 1 -0.2\nkey R\nwait 400\nkey Space\nwait 1\n"
                     "screenshot s.png\ndump s.json\n", *SMALL)
    d, im = run.dump("s.json"), run.image("s.png")
    px, py, pw, ph = d["view"]["panel"]
    strip = im.crop((px - 4, 0, px, 40))
    assert len(strip.getcolors()) == 1  # 0038018: 10 colours, "... 0 o" cut at the edge
    legend = {k: v for k, v in d["panel_widgets"].items() if k.startswith("legend_")}
    assert set(legend) == {"legend_kin", "legend_spr", "legend_grav", "legend_tot", "legend_h", "legend_h max"}
    for x, y, w, h in legend.values():
        assert px <= x and x + w <= px + pw - 14
    assert legend["legend_tot"][1] > legend["legend_kin"][1]
    assert "contacts" in d["hud"] and "contacts" in d["panel_widgets"]

# SPDX-License-Identifier: MIT
"""Issue 29, the viewer's first minutes: a slider's value typed (Ctrl+click, as docs/viewer.md
promises, or a double click, then digits and Return) without the digits firing the viewer's keys; the keys
Shift+Up / Shift+Down doubling and halving K over the slider's range; the panel in a
screenshot taken before the first frame. Driven headless by scripts (the script's
`click ctrl+left` holds Ctrl over the click, `type` sends each character as the keyboard
does: a key down, its text, a key up)."""

from test_panel import centre, widgets


def test_ctrl_click_types_a_slider_value_and_the_digits_fire_no_keys(run_viewer):
    """Expected: K = 2.5 exactly (the typed text, not the click's place on the slider); the
    sub-steps still 1 (the digits 2 and 5 would set 2 and 5 sub-steps), the simulated time and the
    positions unchanged (the '.' key steps one frame), one edit that Ctrl+Z takes back to K = 1
    (once the field is closed: the panel holds the keyboard until two frames after Return)."""
    k = centre(widgets(run_viewer)["stiffness"])
    script = ("key Space\nwait 1\ndump a.json\n"
              f"click ctrl+left px {k[0]} {k[1]}\nwait 2\ntype 2.5\nkey Return\nwait 3\ndump b.json\n"
              "key Ctrl+Z\ndump c.json\n")
    run = run_viewer(script)
    a, b, c = run.dump("a.json"), run.dump("b.json"), run.dump("c.json")
    assert b["world"]["stiffness"] == 2.5
    assert b["world"]["substeps"] == a["world"]["substeps"] == 1
    assert b["time"] == a["time"] and b["positions"] == a["positions"]
    assert b["undo_levels"] == a["undo_levels"] + 1
    assert c["world"]["stiffness"] == 1.0


def test_a_double_click_types_a_slider_value_too(run_viewer):
    """Expected: a double click on the K slider opens its value as Ctrl+click does; typed 4 and
    Return give K = 4 with the sub-steps still 1 (4 would set 4 sub-steps)."""
    k = centre(widgets(run_viewer)["stiffness"])
    script = (f"key Space\nwait 1\nclick double+left px {k[0]} {k[1]}\nwait 2\ntype 4\nkey Return\nwait 3\n"
              "dump b.json\n")
    b = run_viewer(script).dump("b.json")
    assert b["world"]["stiffness"] == 4.0 and b["world"]["substeps"] == 1


def test_a_plain_click_still_sets_the_slider_by_its_place(run_viewer):
    """Expected: without Ctrl a click at the K slider's centre moves K (the slider is
    logarithmic from 0.01 to 1000: its centre is sqrt(10), 3.16), and a '2' typed once the slider
    is let go (the panel holds the keyboard until the frame after the release is seen, two frames)
    is the viewer's key again: 2 sub-steps."""
    k = centre(widgets(run_viewer)["stiffness"])
    script = f"key Space\nwait 1\nclick px {k[0]} {k[1]}\nwait 3\ntype 2\nwait 1\ndump b.json\n"
    b = run_viewer(script).dump("b.json")
    assert abs(b["world"]["stiffness"] - 10**0.5) < 0.05
    assert b["world"]["substeps"] == 2


def test_shift_up_down_double_and_halve_k_within_the_sliders_range(run_viewer):
    """Expected: from K = 1, Shift+Up 3 times gives 8; 14 times from there stops at the
    slider's top, 1000; Shift+Down 20 times from 1000 stops at its bottom, 0.01. (Up / Down
    still move K by 0.1, the specification's keys.)"""
    script = ("key Space\nkey Shift+Up 3\ndump a.json\nkey Shift+Up 14\ndump b.json\n"
              "key Shift+Down 20\ndump c.json\nkey Up\ndump d.json\n")
    run = run_viewer(script)
    assert run.dump("a.json")["world"]["stiffness"] == 8.0
    assert run.dump("b.json")["world"]["stiffness"] == 1000.0
    assert run.dump("c.json")["world"]["stiffness"] == 0.01
    assert run.dump("d.json")["world"]["stiffness"] == 0.1  # Up: to the keys' 0.1-step range


def test_the_first_screenshot_has_the_panel(run_viewer):
    """Issue 29: the demo's first screenshots had an empty panel area (taken before the panel
    was built). Expected: a screenshot before the first frame shows the same panel as one taken
    a frame later, paused (nothing in the panel changed between them)."""
    run = run_viewer("key Space\nscreenshot a.png\nwait 1\nscreenshot b.png\n")
    a, b = run.image("a.png"), run.image("b.png")
    d = run_viewer("key Space\nwait 1\ndump w.json\n").dump("w.json")
    px, py, pw, ph = d["view"]["panel"]
    box = (px, py, px + pw, py + ph)
    assert pw > 0 and len(set(a.crop(box).tobytes()[i:i + 3] for i in range(0, pw * ph * 3, 3 * 97))) > 2  # something drawn there, not one colour
    assert a.crop(box).tobytes() == b.crop(box).tobytes()


def test_a_narrow_window_wraps_the_hud_instead_of_cutting_it(run_viewer):
    """Issue 29: at 760 x 480 the HUD's line ran under the panel (its energy and time cut off).
    Expected: with no warning, its second row holds the rest of the line (text there: more than
    two colours), while in the default window, where the line fits, that row is empty (one)."""
    def second_row_colours(*args):
        run = run_viewer("key Space\nwait 1\nscreenshot s.png\ndump s.json\n", *args)
        d, im = run.dump("s.json"), run.image("s.png").convert("RGB")
        assert d["hud_warning"] == ""
        panel_x = d["view"]["panel"][0]
        row = im.crop((0, 22, panel_x, 38))
        return len({row.getpixel((x, y)) for x in range(row.width) for y in range(row.height)})

    assert second_row_colours("--width", "760", "--height", "480") > 2
    assert second_row_colours() == 1

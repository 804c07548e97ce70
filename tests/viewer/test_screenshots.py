# SPDX-License-Identifier: MIT
"""Screenshots (PNG through SDL2_image), read back with Pillow: colours of the
specification (free green, selected red, nailed yellow), springs drawn as
lines, walls that follow the window, and the same pixels on every run.
Colours: viewer/render.h. Pixel of a world point: viewer_helpers.world_to_px."""

import json

import numpy as np

from viewer_helpers import (
    BACKGROUND_RGB,
    CHAIN,
    FREE_RGB,
    NAILED_RGB,
    SELECTED_RGB,
    WALL_RGB,
    is_colour,
    world_to_px,
)


def test_default_scene_nailed_is_yellow_free_is_green(run_viewer):
    im = run_viewer("screenshot s.png\n").image("s.png")
    assert im.size == (1136, 668)  # a box of 800 x 600 with the panel and the strips (viewer/view.h)
    assert is_colour(im.getpixel(world_to_px(*CHAIN[0])), NAILED_RGB)
    for p in CHAIN[1:]:
        assert is_colour(im.getpixel(world_to_px(*p)), FREE_RGB)


def test_selected_particle_is_red(run_viewer):
    run = run_viewer(f"key Space\nkey A\nclick {CHAIN[3][0]} {CHAIN[3][1]}\nscreenshot s.png\n")
    im = run.image("s.png")
    assert is_colour(im.getpixel(world_to_px(*CHAIN[3])), SELECTED_RGB)
    assert is_colour(im.getpixel(world_to_px(*CHAIN[2])), FREE_RGB)


def test_a_springs_midpoint_is_drawn(run_viewer):
    # Between particles 0 and 1 (45 px apart, discs of 6 px) only the spring
    # line can colour the midpoint; a 1-px line may round to a neighbour pixel.
    im = run_viewer("screenshot s.png\n").image("s.png")
    mx, my = world_to_px((CHAIN[0][0] + CHAIN[1][0]) / 2, CHAIN[0][1])
    around = [im.getpixel((mx + dx, my + dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
    drawn = [c for c in around if not is_colour(c, BACKGROUND_RGB, tol=4)]
    assert drawn, "no spring pixel near the midpoint"
    for c in drawn:
        assert not is_colour(c, FREE_RGB) and not is_colour(c, NAILED_RGB)


def test_walls_move_with_the_window_after_a_resize(run_viewer):
    # The box is x in [-aspect, aspect] and the walls are drawn just outside it (3 px): the box
    # of the default window spans pixels 3-802, so the right wall is 803-805; resizing the
    # window 1136 -> 1200 px widens the box by 64 px and the wall moves to 867-869. The nail
    # is drawn where the new map (the dump's "view") puts it.
    run = run_viewer("key Space\nscreenshot a.png\nresize 1200 668\nscreenshot b.png\ndump b.json\n")
    a, b = run.image("a.png"), run.image("b.png")
    assert a.size == (1136, 668) and b.size == (1200, 668)
    assert is_colour(a.getpixel((804, 300)), WALL_RGB)
    assert is_colour(a.getpixel((802, 300)), BACKGROUND_RGB)
    assert is_colour(b.getpixel((868, 300)), WALL_RGB)
    assert is_colour(b.getpixel((804, 300)), BACKGROUND_RGB)
    assert b.getpixel((1, 300)) == a.getpixel((1, 300))  # the left wall
    d = run.dump("b.json")
    assert is_colour(b.getpixel(world_to_px(*CHAIN[0], d["view"])), NAILED_RGB)
    assert d["world"]["walls"][2] == 864 / 600 and d["world"]["walls"][0] == -864 / 600


def test_a_particle_resting_on_the_floor_shows_whole(run_viewer):
    # The walls lie outside the box and are drawn first: a disc resting on the floor (centre
    # 0.02 m above it, 6 px at 300 px/m) shows whole, its lowest row green and the wall's
    # rows below it; the version before drew the wall over the disc's lower half-radius.
    run = run_viewer("key C\nclick 0.5 -0.5\nwait 300\nscreenshot s.png\ndump s.json\n")
    d = run.dump("s.json")
    x, y = d["positions"][-1]
    assert abs(y - (-1 + 0.02 + 1e-6)) < 1e-9, "the new particle did not come to rest on the floor"
    im = run.image("s.png")
    cx, cy = world_to_px(x, y, d["view"])
    floor_row = d["view"]["box"][1] + d["view"]["box"][3]  # the wall's first row, below the box
    assert floor_row - 1 <= cy + 6 <= floor_row  # the disc reaches the floor, within its rounding
    assert is_colour(im.getpixel((cx, cy + 6)), FREE_RGB)
    assert is_colour(im.getpixel((cx, cy + 7)), WALL_RGB)


def test_particle_disc_radius_follows_the_world_scale(run_viewer):
    # radius 0.02 m at box height / 2 = 300 px per metre: 6 px. A 1236 x 968 window has a
    # box of 900 x 900 (450 px/m): 9 px.
    for (w, h), r_px in [((1136, 668), 6), ((1236, 968), 9)]:
        run = run_viewer("screenshot s.png\ndump s.json\n", "--width", str(w), "--height", str(h))
        im, d = run.image("s.png"), run.dump("s.json")
        assert d["view"]["scale"] == r_px / 0.02
        cx, cy = world_to_px(*CHAIN[2], d["view"])
        # vertically: the chain's springs run horizontally through the disc
        assert is_colour(im.getpixel((cx, cy + r_px)), FREE_RGB)
        assert is_colour(im.getpixel((cx, cy + r_px + 2)), BACKGROUND_RGB, tol=4)
        assert is_colour(im.getpixel((cx, cy - r_px - 2)), BACKGROUND_RGB, tol=4)


def test_the_same_script_gives_the_same_pixels_and_state_every_run(run_viewer):
    # Fixed step (one frame = 1/60 s) and no wall-clock text in headless runs.
    script = "wait 50\nkey D\npress 0.3 0.6\nmove 0.6 0.0\nwait 40\nkey H\nscreenshot s.png\ndump s.json\n"
    one, two = run_viewer(script), run_viewer(script)
    assert one.image("s.png").tobytes() == two.image("s.png").tobytes()
    assert (one.out / "s.json").read_text() == (two.out / "s.json").read_text()


def test_help_overlay_is_drawn(run_viewer):
    run = run_viewer("screenshot off.png\nkey H\nscreenshot on.png\n")
    off, on = run.image("off.png"), run.image("on.png")
    changed = int((np.asarray(off) != np.asarray(on)).any(axis=2).sum())
    assert changed > 10000  # a box of about 19 lines of text


def test_end_of_run_options_write_screenshot_and_dump(run_viewer, tmp_path):
    png, js = tmp_path / "end.png", tmp_path / "end.json"
    run_viewer("wait 1\n", "--frames", "30", "--screenshot", str(png), "--dump-state", str(js))
    assert png.exists() and js.exists()
    d = json.loads(js.read_text())
    assert d["frame"] == 30

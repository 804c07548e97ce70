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
    assert im.size == (800, 600)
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
    # The box is x in [-aspect, aspect]: the right wall sits at the window's
    # right edge, so after resizing 800 -> 1000 px it moves from x = 797 to
    # 997 (3 px thick), and the nail is drawn where the new map puts it.
    run = run_viewer("key Space\nscreenshot a.png\nresize 1000 600\nscreenshot b.png\ndump b.json\n")
    a, b = run.image("a.png"), run.image("b.png")
    assert a.size == (800, 600) and b.size == (1000, 600)
    assert is_colour(a.getpixel((798, 300)), WALL_RGB)
    assert is_colour(b.getpixel((998, 300)), WALL_RGB)
    assert is_colour(b.getpixel((798, 300)), BACKGROUND_RGB)
    assert b.getpixel((1, 300)) == a.getpixel((1, 300))  # the left wall
    assert is_colour(b.getpixel(world_to_px(*CHAIN[0], width=1000, height=600)), NAILED_RGB)
    d = run.dump("b.json")
    assert d["world"]["walls"][2] == 1000 / 600 and d["world"]["walls"][0] == -1000 / 600


def test_particle_disc_radius_follows_the_world_scale(run_viewer):
    # radius 0.02 m at H / 2 = 300 px per metre: 6 px. At 1200 x 900 (450 px/m): 9 px.
    for (w, h), r_px in [((800, 600), 6), ((1200, 900), 9)]:
        im = run_viewer("screenshot s.png\n", "--width", str(w), "--height", str(h)).image("s.png")
        cx, cy = world_to_px(*CHAIN[2], width=w, height=h)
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

# SPDX-License-Identifier: MIT
"""Items 1 and 2 of the specification: create (C) and attach (A).

Every action goes through the viewer's input path: the script's clicks become
SDL mouse events at integer pixels, which the viewer maps back to metres with
x = 2 (sx/W - 0.5) aspect, y = -2 (sy/H - 0.5)."""

import math

from viewer_helpers import CHAIN, FREE, MASS, RADIUS, px_to_world, world_to_px

BASE_PARTICLES = FREE + 1  # the default chain: a nail and four free particles
BASE_SPRINGS = FREE


def test_create_adds_one_free_particle_per_click_at_the_cursor(run_viewer):
    # Paused (Space) so the new particles stay where they were put.
    clicks = [(0.5, 0.5), (0.9, 0.1), (-1.0, -0.5)]
    script = "key Space\nkey C\n" + "".join(f"click {x} {y}\n" for x, y in clicks) + "dump s.json\n"
    d = run_viewer(script).dump("s.json")
    assert d["particle_count"] == BASE_PARTICLES + len(clicks)
    assert d["spring_count"] == BASE_SPRINGS
    for k, (x, y) in enumerate(clicks):
        i = BASE_PARTICLES + k
        # the click lands on the nearest pixel, then maps back exactly
        want = px_to_world(*world_to_px(x, y))
        assert d["positions"][i] == [want[0], want[1]]
        assert d["velocities"][i] == [0, 0]
        assert d["nailed"][i] == 0
        assert d["radii"][i] == RADIUS


def test_screen_to_world_map_is_the_specifications_for_each_window_size(run_viewer):
    # The specification's map inside the scene's box (viewer/view.h): the box is the window less
    # the panel (330 px), the HUD (40) and message (22) strips and a 3 px wall margin, at
    # (3, 43); x = (sx - box centre) / (bh / 2), y = -(sy - box centre) / (bh / 2). Default
    # window 1136 x 668: box 800 x 600, centre (403, 343), aspect 4/3. After resize 1000 x 500:
    # box 664 x 432, centre (335, 259), aspect 664 / 432.
    script = "key Space\nkey C\nclick px 403 343\nclick px 3 43\n"
    script += "resize 1000 500\nclick px 667 475\nclick px 169 151\ndump s.json\n"
    d = run_viewer(script).dump("s.json")
    p = d["positions"][BASE_PARTICLES:]
    assert p[0] == [0, 0]
    assert p[1] == [-800 / 600, 1]
    assert d["view"]["box"] == [3, 43, 664, 432]
    assert p[2] == [(667 - 335) / 216, -(475 - 259) / 216]  # the box's bottom-right corner
    assert p[3] == [(169 - 335) / 216, -(151 - 259) / 216]
    assert d["world"]["walls"] == [-664 / 432, -1.0, 664 / 432, 1.0]


def test_attach_six_clicks_make_three_springs_with_rest_length_the_distance(run_viewer):
    # The report's picture: six clicks, three springs. Rest length is the
    # current distance and k = K / l with K = 1.
    pts = [(0.5, 0.5), (0.8, 0.5), (0.8, 0.1), (0.4, -0.2)]
    script = "key Space\nkey C\n" + "".join(f"click {x} {y}\n" for x, y in pts)
    script += "key A\n"
    for a, b in [(0, 1), (1, 2), (2, 3)]:
        script += f"click {pts[a][0]} {pts[a][1]}\nclick {pts[b][0]} {pts[b][1]}\n"
    script += "dump s.json\n"
    d = run_viewer(script).dump("s.json")
    assert d["particle_count"] == BASE_PARTICLES + 4
    assert d["spring_count"] == BASE_SPRINGS + 3
    for s, (a, b) in enumerate([(0, 1), (1, 2), (2, 3)]):
        ia, ib, rest, k = d["springs"][BASE_SPRINGS + s]
        assert (ia, ib) == (BASE_PARTICLES + a, BASE_PARTICLES + b)
        dist = math.dist(d["positions"][ia], d["positions"][ib])
        assert math.isclose(rest, dist, rel_tol=1e-12)
        assert math.isclose(k, 1.0 / rest, rel_tol=1e-12)


def test_attaching_a_particle_to_itself_creates_nothing(run_viewer):
    # The specification: the second pick must differ from the first.
    x, y = CHAIN[2]
    script = f"key Space\nkey A\nclick {x} {y}\nclick {x} {y}\ndump same.json\n"
    # a different second pick then completes the pair (the first stays selected)
    x4, y4 = CHAIN[4]
    script += f"click {x4} {y4}\ndump other.json\n"
    run = run_viewer(script)
    same = run.dump("same.json")
    assert same["particle_count"] == BASE_PARTICLES
    assert same["spring_count"] == BASE_SPRINGS
    assert same["last_edit"] == "MSS_ERR_SELF_SPRING"
    assert same["selection"] == [2]
    other = run.dump("other.json")
    assert other["spring_count"] == BASE_SPRINGS + 1
    assert other["springs"][-1][:2] == [2, 4]


def test_attach_click_far_from_every_particle_selects_nothing(run_viewer):
    # Pick radius 0.25 m: (1.2, -0.8) is more than 1 m from the chain.
    script = "key Space\nkey A\nclick 1.2 -0.8\nclick 1.2 -0.7\ndump s.json\n"
    d = run_viewer(script).dump("s.json")
    assert d["selection"] == []
    assert d["spring_count"] == BASE_SPRINGS


def test_attach_twice_the_same_pair_is_refused_as_duplicate(run_viewer):
    (x0, y0), (x1, y1) = CHAIN[0], CHAIN[1]
    script = f"key Space\nkey A\nclick {x0} {y0}\nclick {x1} {y1}\ndump s.json\n"
    d = run_viewer(script).dump("s.json")
    assert d["spring_count"] == BASE_SPRINGS
    assert d["last_edit"] == "MSS_ERR_DUPLICATE"

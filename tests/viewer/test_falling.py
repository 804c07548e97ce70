# SPDX-License-Identifier: MIT
"""Item 9: remove all nails (R) at K = 1: the chain falls under gravity,
bounces off the floor and walls (restitution 0.75), and settles on the floor
with the springs still acting. Walls: x in [-4/3, 4/3], y in [-1, 1] for the
800 x 600 window; radius 0.02 m."""

from viewer_helpers import RADIUS, spring_lengths


def test_after_remove_nails_everything_falls_bounces_and_settles_on_the_floor(run_viewer):
    # R while the chain swings (frame 40), then 30 s sampled every half second.
    script = "wait 40\nkey R\ndump r.json\n" + "".join(f"wait 30\ndump f{k}.json\n" for k in range(60))
    run = run_viewer(script)
    assert run.dump("r.json")["nailed"] == [0] * 5
    dumps = [run.dump(f"f{k}.json") for k in range(60)]
    xmin, ymin, xmax, ymax = dumps[0]["world"]["walls"]
    for d in dumps:
        # never outside the box: the push-out runs every sub-step
        assert d["inside_walls"]
        for x, y in d["positions"]:
            assert xmin + RADIUS - 1e-9 <= x <= xmax - RADIUS + 1e-9
            assert ymin + RADIUS - 1e-9 <= y <= ymax - RADIUS + 1e-9
    # it bounced: some particle went back up after the first floor contact
    assert any(v[1] > 1.0 for d in dumps[:10] for v in d["velocities"])
    # and reached a side wall (the swing carries it sideways)
    assert any(abs(p[0]) > xmax - 0.1 for d in dumps for p in d["positions"])
    # settled: from 10 s on every particle rests on the floor (y = ymin + r)
    for d in dumps[20:]:
        for _x, y in d["positions"]:
            assert abs(y - (ymin + RADIUS)) < 1e-3
        # the springs still act: with no friction and no damping the chain slides
        # and breathes on the floor, each spring's stretch paid for by the chain's
        # kinetic + spring energy at the same instant (1/2 k (L - l)^2 <= E_kin +
        # E_spring): no spring has run away from the rest
        mech = d["energy"]["kinetic"] + d["energy"]["spring"]
        for length, (_a, _b, rest, k) in zip(spring_lengths(d), d["springs"]):
            assert 0.5 * k * (length - rest) ** 2 <= mech * (1 + 1e-9)


def test_remove_nails_at_rest_drops_the_chain_as_a_bar(run_viewer):
    # At frame 0 nothing moves yet: every particle falls alike (no spring
    # stretches), so they all reach the floor at the same time.
    run = run_viewer("key R\nwait 300\ndump s.json\n")
    d = run.dump("s.json")
    ys = [p[1] for p in d["positions"]]
    assert max(ys) - min(ys) < 1e-9
    assert abs(ys[0] - (-1 + RADIUS)) < 1e-3

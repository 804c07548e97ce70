# SPDX-License-Identifier: MIT
"""Items 5 and 6: point damping (P) and damped springs (S), course values
K = 1, c_p = c_s = 0.01 N s/m, m = 0.01 kg, one sub-step of modified Euler.

Measures over 3 s of per-frame dumps (viewer_helpers.swing_and_jitter):
swing = range of the free end's x; jitter = mean |second difference| of the
spring lengths, i.e. the fast bouncing along the springs."""

import math

from viewer_helpers import FREE, MASS, NAIL, SPACING, dumps_every_frame, swing_and_jitter

WINDOW = 180  # frames: 3 s, more than one swing period (about 1.5 s)


def measure(run_viewer, keys, start_s):
    run = run_viewer(keys + dumps_every_frame("w", start_s * 60, WINDOW))
    dumps = [run.dump(f"w{k}.json") for k in range(WINDOW)]
    return dumps, swing_and_jitter(dumps)


def test_without_damping_the_chain_keeps_swinging_and_bouncing(run_viewer):
    # Modified Euler conserves energy (no drift), so after 20 s the motion is
    # as large as at the start: the baseline for the two damping tests.
    _, (swing, jitter) = measure(run_viewer, "", 20)
    assert swing > 0.5
    assert jitter > 5e-3


def test_point_damping_stops_swing_and_bounce_and_the_chain_hangs_straight(run_viewer):
    # -c_p v on every particle: every mode decays at least as exp(-c_p t / 2m)
    # = exp(-t / 2 s), so after 20 s the motion is e^-10 (5e-5) of what it was:
    # a swing of about 1 m shrinks below a millimetre.
    dumps, (swing, jitter) = measure(run_viewer, "key P\n", 20)
    assert dumps[0]["flags"]["point_damping"] and dumps[0]["world"]["point_damping"] == 0.01
    assert swing < 1e-3
    assert jitter < 1e-5
    last = dumps[-1]
    assert max(math.hypot(*v) for v in last["velocities"]) < 1e-2
    # hangs straight below the nail, each spring stretched by the weight it
    # carries: spring i holds (FREE - i) particles, stretch n m g / k, k = K / l
    for i, (x, y) in enumerate(last["positions"]):
        assert abs(x - NAIL[0]) < 1e-3
    k = 1.0 / SPACING
    for s, (a, b, rest, _k) in enumerate(last["springs"]):
        length = math.dist(last["positions"][a], last["positions"][b])
        assert math.isclose(length, rest + (FREE - s) * MASS * 9.8 / k, abs_tol=1e-3)


def test_spring_damping_stops_the_bouncing_but_not_the_swinging(run_viewer):
    # c_s ((v_j - v_i) . u) u acts along each spring only: it damps stretching
    # (relative motion along the springs) and leaves the pendulum swing, which
    # barely changes the lengths, nearly alone.
    _, (swing0, jitter0) = measure(run_viewer, "", 20)
    dumps, (swing, jitter) = measure(run_viewer, "key S\n", 20)
    assert dumps[0]["flags"]["spring_damping"] and dumps[0]["world"]["spring_damping"] == 0.01
    assert jitter < 0.1 * jitter0  # bouncing gone (measured: 0.03 of undamped)
    assert swing > 0.2  # still swinging (measured: about 0.37 m)
    assert swing > 100 * measure(run_viewer, "key P\n", 20)[1][0]  # far more than with P


def test_damping_keys_toggle_back_off(run_viewer):
    d = run_viewer("key P\nkey S\nkey P\nkey S\ndump s.json\n").dump("s.json")
    assert not d["flags"]["point_damping"] and not d["flags"]["spring_damping"]
    assert d["world"]["point_damping"] == 0 and d["world"]["spring_damping"] == 0

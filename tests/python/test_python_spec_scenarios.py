# SPDX-License-Identifier: MIT
"""The specification's nine scoring items (create, attach, nail, drag, point damping, damped spring,
unstable, stable, falling) as scenarios on the default scene, driven through Python.

Default scene (seed.md and libmss.default_scene, built by the C library's
mss_world_add_default_chain): walls (-4/3, -1, 4/3, 1), restitution 0.75, gravity (0, -9.8), K = 1,
particles of 0.01 kg and radius 0.02 m, particle 0 nailed at (-0.3, 0.6), particles 1..4 at
(-0.3 + 0.15 i, 0.6), springs i-(i+1) with k = K / l = 6.67 N/m; 60 Hz frames.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from libmss_helpers import FRAME, spring_lengths

import libmss

M, R, G, E = 0.01, 0.02, 9.8, 0.75
PICK = 0.25  # the course's pick radius, m
N = 5  # particles in the default chain (0 nailed, 1..4 free)
L = 0.15  # its spacing = every spring's rest length, m
NAIL = (-0.3, 0.6)  # particle 0
END = N - 1  # the chain's free end


def run(w: libmss.World, seconds: float, substeps: int = 1) -> None:
    for _ in range(int(round(seconds / FRAME))):
        w.step(FRAME, substeps)


def test_default_scene_holds_the_specified_values(scene: libmss.World) -> None:
    """The numbers every front end shares (seed.md, 'The values the course used')."""
    aspect = 4.0 / 3.0
    assert scene.walls == (-aspect, -1.0, aspect, 1.0)
    assert (scene.restitution, scene.gravity, scene.stiffness) == (0.75, (0.0, -9.8), 1.0)
    assert (scene.point_damping, scene.spring_damping, scene.integrator) == (0.0, 0.0, "semi_implicit")
    # the C builder computes x = -0.3 + 0.15 i in double, the same expression as here: bit-equal
    expected = np.array([[NAIL[0] + L * i, NAIL[1]] for i in range(N)])
    assert np.array_equal(scene.positions, expected)
    assert np.all(scene.velocities == 0.0)
    assert np.all(scene.masses == M) and np.all(scene.radii == R)
    assert list(scene.nailed) == [True] + [False] * (N - 1)
    assert scene.springs.tolist() == [[i, i + 1] for i in range(N - 1)]
    np.testing.assert_allclose(scene.rest_lengths, L, rtol=1e-14)
    np.testing.assert_allclose(scene.stiffnesses, 1.0 / L, rtol=1e-13)


def test_1_create_adds_a_particle_at_the_cursor(scene: libmss.World) -> None:
    """Item 1: a click adds a free particle at the cursor's world position, with the next index."""
    i = scene.add_particle(-0.5, 0.25, mass=M, radius=R)
    assert i == N and scene.particle_count == N + 1
    assert scene.positions[N].tolist() == [-0.5, 0.25]
    assert not scene.nailed[N]


def test_2_attach_joins_two_picks_with_rest_length_the_distance_and_k_over_l(scene: libmss.World) -> None:
    """Item 2: two picks within eps join by a spring of rest length the current distance (0.3 m for
    particles 1 and 3) and stiffness K / l = 3.33 N/m; chained clicks (six) make three springs."""
    a = scene.pick(-0.14, 0.61, PICK)
    b = scene.pick(0.16, 0.59, PICK)
    assert (a, b) == (1, 3)
    s = scene.add_spring(a, b)
    assert scene.springs[s].tolist() == [1, 3]
    assert abs(scene.rest_lengths[s] - 0.3) <= 1e-15
    assert abs(scene.stiffnesses[s] - 1.0 / 0.3) <= 1e-12
    # chained clicks on new particles: pairs of picks, six clicks -> three springs
    for x in (-0.9, -0.6, -0.3, -0.0, 0.3, 0.6):
        scene.add_particle(x, -0.5, mass=M, radius=R)
    clicks = [scene.pick(x, -0.5, 0.05) for x in (-0.9, -0.6, -0.3, -0.0, 0.3, 0.6)]
    before = scene.spring_count
    for first, second in zip(clicks[0::2], clicks[1::2]):
        scene.add_spring(first, second)
    assert scene.spring_count == before + 3


def test_2_attach_refuses_the_same_particle_twice(scene: libmss.World) -> None:
    """Item 2: selecting the same particle twice must not create a spring (the second pick must differ)."""
    a = scene.pick(0.15, 0.6, PICK)
    b = scene.pick(0.16, 0.6, PICK)
    assert a == b == 3
    before = scene.state_hash()
    with pytest.raises(libmss.BadValueError, match="two different particles") as info:
        scene.add_spring(a, b)
    assert info.value.name == "MSS_ERR_SELF_SPRING"
    assert scene.spring_count == N - 1 and scene.state_hash() == before


def test_3_nail_toggle_keeps_the_particle_put_while_the_rest_swing(scene: libmss.World) -> None:
    """Item 3: toggling the nail of the chain's end fixes it: it keeps its bits for 5 s while the
    middle of the chain swings and bounces (moves by more than 1 cm)."""
    end = scene.pick(0.29, 0.6, PICK)
    assert end == END
    scene.toggle_nail(end)
    assert scene.nailed[END]
    before = scene.positions.copy()
    run(scene, 5.0)
    assert scene.positions[END].tobytes() == before[END].tobytes()
    assert scene.positions[0].tobytes() == before[0].tobytes()
    assert np.max(np.abs(scene.positions[1:END] - before[1:END])) > 0.01
    scene.toggle_nail(end)
    assert not scene.nailed[END]


def test_4_drag_pulls_the_picked_particle_and_release_undoes_it(scene: libmss.World) -> None:
    """Item 4: a press near a particle adds a nailed anchor at the cursor joined to it (rest length 0,
    k = drag stiffness); the spring pulls the particle toward the cursor; release removes the anchor
    and its spring; the mode stays active, so a second drag works the same way."""
    target = scene.pick(0.3, 0.6, PICK)
    assert target == END
    cursor = (0.6, 0.7)
    free = libmss.default_scene()
    scene.begin_drag(target, *cursor)
    assert scene.drag_target == target
    assert (scene.particle_count, scene.spring_count) == (N + 1, N)
    anchor = scene.particle_count - 1
    assert scene.nailed[anchor] and scene.positions[anchor].tolist() == list(cursor)
    assert scene.springs[-1].tolist() == [target, anchor]
    assert scene.rest_lengths[-1] == 0.0 and scene.stiffnesses[-1] == scene.drag_stiffness
    assert scene.pick(*cursor, radius=0.01) is None  # the anchor is never picked
    with pytest.raises(libmss.StateError):
        scene.add_particle(0.0, 0.0)  # the scene is not edited while dragging
    cursor = (0.8, 0.7)
    scene.drag_to(*cursor)
    assert scene.positions[anchor].tolist() == list(cursor)
    run(scene, 1.0)
    run(free, 1.0)
    gap = np.linalg.norm(scene.positions[target] - cursor)
    gap_free = np.linalg.norm(free.positions[target] - cursor)
    assert gap < gap_free - 0.05  # pulled at least 5 cm closer than the undragged chain
    scene.end_drag()
    assert scene.drag_target is None
    assert (scene.particle_count, scene.spring_count) == (N, N - 1)
    assert scene.springs.tolist() == [[i, i + 1] for i in range(N - 1)]
    scene.begin_drag(3, 0.0, 0.0)  # ready again
    scene.end_drag()
    assert (scene.particle_count, scene.spring_count) == (N, N - 1)


def hanging_chain_equilibrium() -> np.ndarray:
    """The straight hanging chain: spring j (joining j and j+1) carries the weight of particles
    j+1..4, so its length is l + (4 - j) m g / k with k = K / l = 6.67 N/m; x = -0.3 (the nail's)
    for all, and the lowest particle hangs at 0.6 - 4 l - 10 m g / k = -0.147 m."""
    k = 1.0 / L
    lengths = L + (N - 1 - np.arange(N - 1)) * M * G / k
    y = NAIL[1] - np.concatenate([[0.0], np.cumsum(lengths)])
    return np.stack([np.full(N, NAIL[0]), y], axis=1)


def test_5_point_damping_stops_swing_and_bounce(scene: libmss.World) -> None:
    """Item 5: c_p = 0.01 N s/m (K = 1) damps every mode at c_p / (2 m) = 0.5 1/s; after 60 s
    (exp(-30) ~ 1e-13) the chain hangs straight at its static equilibrium (to 1e-6 m) and is still."""
    scene.point_damping = 0.01
    run(scene, 60.0)
    np.testing.assert_allclose(scene.positions, hanging_chain_equilibrium(), atol=1e-6, rtol=0)
    assert np.max(np.abs(scene.velocities)) < 1e-6
    assert scene.energy().kinetic < 1e-12


def stretch_rates(w: libmss.World) -> np.ndarray:
    """(v_j - v_i) . u per spring: the stretching speed, m/s."""
    ends = w.springs
    d = w.positions[ends[:, 1]] - w.positions[ends[:, 0]]
    u = d / np.linalg.norm(d, axis=1)[:, None]
    return np.sum((w.velocities[ends[:, 1]] - w.velocities[ends[:, 0]]) * u, axis=1)


def test_6_damped_spring_stops_stretching_while_the_swing_goes_on(scene: libmss.World) -> None:
    """Item 6: c_s = 0.01 N s/m acts along the springs only. Its rate on a spring's own stretch
    oscillation is c_s / (2 m_eff) = 1 1/s, so over 30 s the RMS stretching speed falls to below a
    quarter of its first-5 s value (measured: a tenth; what is left is driven by the swing), while
    the swing goes on: the end of the chain still sweeps more than 0.2 m in x in the last 5 s and
    the kinetic energy stays above 1 mJ. The same run with c_p = 0.01 instead stops the swing."""
    scene.spring_damping = 0.01
    rates, x_end, kinetic = [], [], []
    for _ in range(int(30 / FRAME)):
        scene.step(FRAME)
        rates.append(stretch_rates(scene))
        x_end.append(scene.positions[END, 0])
        kinetic.append(scene.energy().kinetic)
    rates = np.array(rates)
    first, last = slice(0, 300), slice(-300, None)
    assert np.sqrt(np.mean(rates[last] ** 2)) < 0.25 * np.sqrt(np.mean(rates[first] ** 2))
    assert np.ptp(x_end[-300:]) > 0.2
    assert np.mean(kinetic[-300:]) > 1e-3

    point = libmss.default_scene(point_damping=0.01)
    x_point = []
    for _ in range(int(30 / FRAME)):
        point.step(FRAME)
        x_point.append(point.positions[END, 0])
    assert np.ptp(x_point[-300:]) < 1e-4


def test_7_unstable_at_k_10_with_one_substep(scene: libmss.World) -> None:
    """Item 7: K = 10 makes the springs k = K / l = 66.7 N/m; the Gershgorin bound gives omega_max =
    sqrt(2 * 2 * 66.7 / 0.01) = 163.3 rad/s, so omega_max h = 2.72 > 2 at one sub-step of 1/60 s and
    semi-implicit Euler blows up: within 10 s the energy passes 10x its start (springs fly apart).
    The energy guard, on by default, reports that blow-up as UnstableError naming the cure (the
    next test); here it is off, to see the blow-up itself."""
    scene.set_energy_guard(False)
    scene.stiffness = 10.0
    assert abs(scene.omega_max() - math.sqrt(2 * 2 * (10.0 / L) / M)) <= 1e-9
    assert scene.omega_max() * FRAME > 2.0
    assert scene.max_stable_dt() < FRAME
    e0 = scene.energy().total
    blew_up = False
    for _ in range(600):
        try:
            scene.step(FRAME)
        except libmss.UnstableError:
            blew_up = True
            break
        if not scene.energy().total <= 10 * e0:
            blew_up = True
            break
    assert blew_up
    assert np.max(spring_lengths(scene)) > 2 * L


def test_7_unstable_step_with_energy_guard_raises_and_keeps_the_state(scene: libmss.World) -> None:
    """Item 7 with the energy guard on: the failing step raises UnstableError and the world is the one
    from before that step (its hash is unchanged), so the caller can retry with more sub-steps, as
    the message says. The guard is the default's (on, factor 10: issue 29)."""
    scene.stiffness = 10.0
    for _ in range(600):
        before = scene.state_hash()
        positions = scene.positions.copy()
        try:
            scene.step(FRAME)
        except libmss.UnstableError as error:
            assert error.name == "MSS_ERR_UNSTABLE"
            assert "use mss_world_step_auto (Python: substeps='auto') or at least " in str(error)
            assert scene.state_hash() == before
            assert np.array_equal(scene.positions, positions)
            break
    else:
        pytest.fail("K = 10 at one sub-step never tripped the energy guard")
    assert scene.step(FRAME, 9) == 9  # more sub-steps go on from the kept state


def test_8_stable_again_with_nine_substeps(scene: libmss.World) -> None:
    """Item 8: at K = 10 nine sub-steps give omega_max h = 163.3 / 540 = 0.30 < 2: over 10 s with all
    damping off the energy stays within 5% of its start (walls only take energy away), no spring
    reaches twice its rest length (the 1-sub-step run passes 20x), and the chain keeps swinging hard
    (the end sweeps more than 0.3 m in x during the last 2 s)."""
    scene.stiffness = 10.0
    assert scene.omega_max() * FRAME / 9 < 2.0
    e0 = scene.energy().total
    peak, stretch, x_end = e0, 0.0, []
    for _ in range(600):
        scene.step(FRAME, 9)
        peak = max(peak, scene.energy().total)
        stretch = max(stretch, float(np.max(np.abs(spring_lengths(scene) - L) / L)))
        x_end.append(scene.positions[END, 0])
    assert peak <= 1.05 * e0
    assert stretch < 1.0
    assert np.ptp(x_end[-120:]) > 0.3
    assert scene.inside_walls()


def test_8_auto_substeps_choose_a_stable_count(scene: libmss.World) -> None:
    """substeps='auto' picks the fewest n with dt / n <= 0.9 max_stable_dt(): at K = 10 that is
    ceil((1/60) / (0.9 * 0.0122)) = 2 (max_stable_dt = 2 / omega_max = 12.2 ms), and the run stays
    bounded like item 8."""
    scene.stiffness = 10.0
    expected = math.ceil(FRAME / (0.9 * scene.max_stable_dt()))
    assert expected == 2
    e0 = scene.energy().total
    for _ in range(300):
        assert scene.step(FRAME, "auto") == expected
    assert scene.energy().total <= 1.2 * e0


def test_9_falling_without_nails_settles_on_the_floor(scene: libmss.World) -> None:
    """Item 9: back at K = 1 after swinging for 2 s, all nails are removed: the chain falls, bounces
    and settles on the floor with the springs still holding it together. The floor has no friction,
    so the tangential sliding dies only with damping: c_p = 0.01 (item 5's toggle) is on. After 60 s
    every particle rests at y = ymin + r + eps, stays inside the box all along, every spring is back
    at its rest length, and the vertical velocity is 0: an impact no faster than the g h gravity
    gave in the sub-step is a rest on the wall (docs/physics.md, the wall rule), not a bounce."""
    scene.point_damping = 0.01
    run(scene, 2.0)
    scene.remove_all_nails()
    assert not scene.nailed.any()
    for _ in range(int(60 / FRAME)):
        scene.step(FRAME)
        assert scene.inside_walls()
    floor = -1.0 + R + scene.contact_epsilon
    np.testing.assert_allclose(scene.positions[:, 1], floor, atol=1e-12, rtol=0)
    np.testing.assert_allclose(spring_lengths(scene), L, atol=1e-9, rtol=0)
    assert np.max(np.abs(scene.velocities[:, 0])) < 1e-9
    assert np.array_equal(scene.velocities[:, 1], np.zeros(len(scene.velocities)))

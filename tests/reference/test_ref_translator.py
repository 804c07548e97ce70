# SPDX-License-Identifier: MIT
"""The translator itself: each libmss concept lands in Box2D as docs/physics.md's
mapping says, and the Box2D side reproduces the analytic single-spring
results it is later trusted for (static stretch, period, soft-step model)."""

import math

import libmss
import numpy as np
import pyb2d3 as b2d
import pytest

import ref_runs as R
from libmss.box2d import CAT_PARTICLE, CAT_WALL, MIN_RADIUS, Box2DScene, Scene, box2d_spring_mode

F32 = float(np.finfo(np.float32).eps)  # 1.19e-7: float32's relative resolution


def test_reads_a_libmss_world():
    """Scene.from_libmss copies a libmss world exactly (the translator's
    input): libmss.default_scene() is the specification's chain, 5 particles
    of 0.01 kg and 0.02 m, particle 0 nailed, 4 derived springs k = K / l = 6.67."""
    w = libmss.default_scene()
    sc = Scene.from_libmss(w)
    assert sc.n == w.particle_count == 5
    np.testing.assert_array_equal(sc.positions, w.positions)
    np.testing.assert_array_equal(sc.masses, w.masses)
    np.testing.assert_array_equal(sc.radii, w.radii)
    np.testing.assert_array_equal(sc.nailed, w.nailed)
    np.testing.assert_array_equal(sc.springs, w.springs)
    np.testing.assert_array_equal(sc.stiffnesses, w.stiffnesses)
    np.testing.assert_array_equal(sc.rest_lengths, w.rest_lengths)
    assert sc.derived.all()
    assert sc.walls == w.walls and sc.gravity == tuple(w.gravity) and sc.restitution == w.restitution
    # the energies the Box2D side is judged by use libmss's definition
    w.step(1 / 60, 1)
    e, mine = w.energy(), Scene.from_libmss(w).energy(w.positions, w.velocities)
    for part in ("kinetic", "gravity", "spring", "total"):
        assert mine[part] == pytest.approx(getattr(e, part), rel=1e-12, abs=1e-15)
    # a libmss world can be handed to the translator directly
    assert Box2DScene(w).particle_count == 5
    # ref_runs.default_scene is the same scene, built independently
    ref = R.default_scene()
    np.testing.assert_allclose(ref.positions, sc.positions, rtol=0, atol=1e-15)
    np.testing.assert_allclose(ref.stiffnesses, sc.stiffnesses, rtol=1e-14)


def test_edge_cases_translate():
    """A spring between two nails (no force in either engine: Box2D hertz 0),
    an explicit k = 0 spring (hertz 0) and the drag spring of rest length 0
    (Box2D clamps it to its 5 mm linear slop) all translate; the drag anchor
    is a nailed particle, so a static body."""
    w = libmss.World(10, walls=(-1.0, -1.0, 1.0, 1.0), restitution=0.5)
    a = w.add_particle(0.0, 0.0, mass=0.01, nailed=True)
    b = w.add_particle(0.1, 0.0, mass=0.01, nailed=True)
    c = w.add_particle(0.2, 0.0, mass=0.02, radius=0.0)
    w.add_spring(a, b)
    w.add_spring(b, c, stiffness=0.0)
    w.begin_drag(c, 0.3, 0.1)
    box = Box2DScene(w)
    assert [p.hertz for p in box.joint_params[:2]] == [0.0, 0.0]
    drag = box.joint_params[2]
    assert drag.length == 0.0 and drag.m_eff == 0.02
    assert drag.hertz == pytest.approx(math.sqrt(w.drag_stiffness / 0.02) / (2 * math.pi))
    assert box.joints[2].length == pytest.approx(MIN_RADIUS, rel=F32)  # Box2D's clamp
    assert box.bodies[3].type == b2d.BodyType.STATIC and box.body_radii[2] == MIN_RADIUS


def test_to_libmss_round_trip():
    """Scene.to_libmss builds the same world Scene.from_libmss reads back,
    derived springs staying derived (k follows K / l)."""
    sc = R.default_scene(K=2.5, point_damping=0.01, spring_damping=0.02)
    back = Scene.from_libmss(sc.to_libmss())
    for name in ("positions", "velocities", "masses", "radii", "nailed", "springs", "rest_lengths", "derived"):
        np.testing.assert_array_equal(getattr(back, name), getattr(sc, name), err_msg=name)
    np.testing.assert_allclose(back.stiffnesses, 2.5 / 0.15, rtol=1e-12)
    assert (back.point_damping, back.spring_damping, back.stiffness) == (0.01, 0.02, 2.5)


def test_bodies_follow_the_mapping():
    """docs/physics.md's mapping, body by body: a free particle is a dynamic,
    fixed-rotation circle of its radius whose mass is the particle's (to
    float32), with linear damping c_p / m; a nail is a static body; sleeping
    is off; circles collide with the walls only."""
    sc = Scene.build([(0.0, 0.5), (0.1, 0.5), (0.3, 0.5)], [(0, 1), (1, 2)], masses=[0.01, 0.02, 0.05],
                     radii=[0.02, 0.0, 0.04], nailed=[0], walls=R.WALLS, point_damping=0.01)
    b = Box2DScene(sc)
    assert b.bodies[0].type == b2d.BodyType.STATIC
    for i in (1, 2):
        body = b.bodies[i]
        assert body.type == b2d.BodyType.DYNAMIC and body.fixed_rotation
        assert body.mass == pytest.approx(sc.masses[i], rel=F32)
        assert body.linear_damping == pytest.approx(0.01 / sc.masses[i], rel=F32)
        (shape,) = body.shapes
        assert shape.filter.category_bits == CAT_PARTICLE and shape.filter.mask_bits == CAT_WALL
        assert shape.restitution == pytest.approx(sc.restitution, rel=F32) and shape.friction == 0.0
    # zero radius -> Box2D's smallest circle (its linear slop), same mass
    assert b.body_radii[1] == MIN_RADIUS and b.body_radii[2] == pytest.approx(0.04)
    assert not b.world.sleeping_enabled and not b.world.continuous_enabled
    assert b.world.restitution_threshold == 0.0


def test_joints_follow_the_mapping():
    """A spring becomes a distance joint with the spring's rest length,
    hertz = sqrt(k / m_eff) / (2 pi) and damping ratio c_s / (2 sqrt(k m_eff)),
    m_eff = m1 m2 / (m1 + m2), or the free mass when the other end is nailed."""
    sc = Scene.build([(0.0, 0.5), (0.1, 0.5), (0.3, 0.5)], [(0, 1), (1, 2)], masses=[0.01, 0.02, 0.05],
                     nailed=[0], stiffnesses=[3.0, None], spring_damping=0.02, stiffness=1.0)
    b = Box2DScene(sc)
    m_eff = [0.02, 0.02 * 0.05 / 0.07]
    k = [3.0, 1.0 / 0.2]
    for s, joint in enumerate(b.joints):
        assert joint.spring_enabled and not joint.limit_enabled and not joint.motor_enabled
        assert joint.length == pytest.approx(sc.rest_lengths[s], rel=F32)
        assert joint.spring_hertz == pytest.approx(math.sqrt(k[s] / m_eff[s]) / (2 * math.pi), rel=F32)
        assert joint.spring_damping_ratio == pytest.approx(0.02 / (2 * math.sqrt(k[s] * m_eff[s])), rel=F32)


def test_particles_pass_through_each_other():
    """libmss particles never collide with each other: two circles flying
    head-on (no gravity, no springs) cross and keep their velocities
    (+-1 m/s) exactly; only the walls stop them."""
    sc = Scene.build([(-0.3, 0.0), (0.3, 0.0)], [], velocities=[(1.0, 0.0), (-1.0, 0.0)], radii=0.05,
                     gravity=(0.0, 0.0), walls=R.WALLS)
    b = Box2DScene(sc)
    for _ in range(36):  # 0.6 s: they meet at 0.3 s and end 0.6 m apart, swapped
        b.step(1 / 60)
    np.testing.assert_allclose(b.velocities, [[1.0, 0.0], [-1.0, 0.0]], atol=1e-6)
    assert b.positions[0, 0] == pytest.approx(0.3, abs=1e-5) and b.positions[1, 0] == pytest.approx(-0.3, abs=1e-5)


def test_box2d_static_stretch():
    """One mass on a spring from a nail, damped to rest, hangs at
    l + m g / k: l = 0.5 m, m g / k = 0.01 * 9.8 / 2 = 0.049 m (Hooke's law).
    Tolerance: float32 positions, a few ulps at 0.55 m (6e-8 each)."""
    b = Box2DScene(R.spring_scene(R.c_s_for_zeta(1.0)))
    for _ in range(600):
        b.step(1 / 60)
    assert b.positions[1, 1] == pytest.approx(-0.549, abs=4 * F32 * 0.55)


@pytest.mark.parametrize("zeta,substeps", [(0.0, 1), (0.0, 4), (0.0, 16), (0.1, 4), (0.1, 16), (0.2, 4), (0.2, 16)])
def test_box2d_soft_step_model(zeta, substeps):
    """box2d_spring_mode (the soft-step model the other tests use to explain
    Box2D) predicts Box2D's measured period and decay rate of one hanging
    spring (omega = 14.1 rad/s), for damping ratios 0-0.2 and 1-16 sub-steps
    (omega h from 0.236 down to 0.015).
    Tolerances: the period from linearly interpolated zero crossings of 60 Hz
    frames (2e-4 relative, see test_ref_spring.py) and the decay rate from a
    log-linear fit of parabola-refined peaks down to 1e-3 of the first, where
    float32 positions (6e-8 m) are 1.2e-3 of a peak, spread over ln(1000) = 7
    e-folds of the fit (5e-4 relative)."""
    c = R.spring_constants()
    sim = R.Sim(R.spring_scene(R.c_s_for_zeta(zeta)), R.BOX2D, substeps=substeps)
    t, pos = sim.record(3.0)
    x = pos[:, 1, 1] - (-R.SPRING_L - c["stretch"])
    model = box2d_spring_mode(c["omega"], zeta, sim.h)
    assert R.period_from_crossings(t, x, cycles=R.PERIOD_CYCLES) == pytest.approx(model["period"], rel=2e-4)
    assert R.decay_rate(t, x, floor=R.DECAY_FLOOR * c["stretch"]) == pytest.approx(model["sigma"], rel=5e-4)

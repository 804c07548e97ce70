# SPDX-License-Identifier: MIT
"""Contacts (particle collisions, groups, static obstacles) against Box2D v3.

Two halves. Box2D through libmss.box2d's translation against analytic
answers (the scenes built as ``Scene`` plus ``ContactSpec``); and libmss
(``collisions=``, ``groups``, ``add_segment`` / ``add_circle``,
``friction``) against the same answers and against Box2D.

Every scene uses the course's particle (libmss.DEFAULT_PARTICLE_MASS and
DEFAULT_PARTICLE_RADIUS) and libmss's default settings (libmss.SETTINGS)
unless a test says otherwise. Box2D's contact model and where it cannot
match libmss's are in libmss/box2d.py's docstring, items 4 and 9.
"""

from __future__ import annotations

import functools
import math
import types

import libmss
import numpy as np
import pytest

from libmss.box2d import (
    CAT_OBSTACLE,
    CAT_PARTICLE,
    CAT_WALL,
    Box2DScene,
    ContactSpec,
    Scene,
    _contact_spec,
    box2d_groups,
    pile_positions,
    restitution_threshold,
)

b2d = pytest.importorskip("pyb2d3")

DEFAULTS = {row["name"]: row["default"] for row in libmss.SETTINGS}
MASS = libmss.DEFAULT_PARTICLE_MASS  # 0.01 kg
RADIUS = libmss.DEFAULT_PARTICLE_RADIUS  # 0.02 m
WALLS = tuple(DEFAULTS["walls"])  # the course's 2 x 2 m box
GRAVITY = tuple(DEFAULTS["gravity"])
G = math.hypot(*GRAVITY)
RESTITUTION = DEFAULTS["restitution"]  # 0.75
FRAME_DT = libmss.FRAME_DT_DEFAULT  # 1/60 s
SUBSTEPS = 4  # libmss's sub-steps per frame here (h = 1/240 s), and Box2D's default
F32 = float(np.finfo(np.float32).eps)



def libmss_world(n, **settings) -> "libmss.World":
    return libmss.World(max(n, 1), spring_capacity=max(4 * n, 1), **settings)


def frames(seconds: float, dt: float = FRAME_DT) -> int:
    return int(round(seconds / dt))


# ---- the translation ------------------------------------------------------------


def test_contact_spec_reads_a_world_with_defaults():
    """_contact_spec reads the contacts of a libmss world through getattr
    with defaults: the default scene (no collisions, groups or obstacles) gives no
    contacts and the world's restitution and friction; a world with them
    (a stand-in object with the API's attribute names) gives them back,
    trimmed to the particle and obstacle counts."""
    w = libmss.default_scene()
    spec = _contact_spec(w)
    assert not spec.collisions and spec.groups is None and spec.obstacle_count == 0 and not spec.active
    assert spec.restitution == w.restitution and spec.friction == w.friction
    fake = types.SimpleNamespace(
        particle_count=3, restitution=0.5, friction=0.3, collisions=True,
        groups=np.array([0, 7, 7, 0], np.int32), obstacle_count=2,
        obstacle_kinds=np.array([2, 1, 0]), obstacle_geometry=np.arange(15.0).reshape(3, 5),
    )
    spec = _contact_spec(fake)
    assert spec.collisions and spec.active and (spec.restitution, spec.friction) == (0.5, 0.3)
    np.testing.assert_array_equal(spec.groups, [0, 7, 7])
    np.testing.assert_array_equal(spec.kinds, [2, 1])
    np.testing.assert_array_equal(spec.geometry, np.arange(10.0).reshape(2, 5))


def test_groups_map_to_distinct_negative_box2d_groups():
    """Box2D never lets two shapes of the same negative group index collide
    (b2ShouldShapesCollide) and always lets a positive one; so each distinct
    nonzero libmss group becomes its own negative index and 0 stays 0,
    negative libmss groups included."""
    out = box2d_groups([0, 5, -3, 5, 0, 2**31 - 1, -(2**31)])
    assert out[0] == out[4] == 0 and out[1] == out[3]
    nonzero = out[[1, 2, 5, 6]]
    assert np.all(nonzero < 0) and len(set(nonzero.tolist())) == 4


def test_shapes_follow_the_mapping():
    """box2d.py's mapping table, shape by shape: with collisions on a
    particle's circle collides with walls, obstacles and particles, in its
    group's Box2D index; obstacles are one static body of a segment shape
    (radius 0), a capsule (radius > 0), a circle and an offset box polygon
    rotated by the angle; every shape has the world's restitution and friction;
    the restitution threshold is |g| h for the step's sub-step h."""
    sc = Scene.build([(0.0, 0.5), (0.1, 0.5), (0.2, 0.5)], [(0, 1)], masses=MASS, radii=RADIUS,
                     walls=WALLS, restitution=0.6, gravity=GRAVITY)
    spec = ContactSpec(collisions=True, groups=np.array([0, 4, 4]), friction=0.3)
    spec.add_segment(-0.5, 0.0, 0.5, 0.0).add_segment(-0.5, -0.2, 0.5, -0.2, radius=0.01)
    spec.add_circle(0.0, -0.5, 0.1).add_box(0.5, -0.5, 0.1, 0.05, angle=math.pi / 6)
    b = Box2DScene(sc, contacts=spec)
    for i, body in enumerate(b.bodies):
        (shape,) = body.shapes
        f = shape.filter
        assert f.category_bits == CAT_PARTICLE and f.mask_bits == CAT_WALL | CAT_OBSTACLE | CAT_PARTICLE
        assert f.group_index == b.group_index[i]
        assert shape.friction == pytest.approx(0.3, rel=F32) and shape.restitution == pytest.approx(0.6, rel=F32)
    assert b.group_index[0] == 0 and b.group_index[1] == b.group_index[2] < 0
    types_ = [s.type for s in b.obstacle_shapes]
    T = b2d.ShapeType
    assert types_ == [T.segment, T.capsule, T.circle, T.polygon]
    assert b.obstacle_body.type == b2d.BodyType.STATIC
    for s in b.obstacle_shapes + list(b.wall_body.shapes):
        assert s.friction == pytest.approx(0.3, rel=F32) and s.restitution == pytest.approx(0.6, rel=F32)
    for s in b.obstacle_shapes:
        assert s.filter.category_bits == CAT_OBSTACLE and s.filter.mask_bits == CAT_PARTICLE
    # the box: half widths 0.1 x 0.05 about (0.5, -0.5), turned 30 degrees counter-clockwise
    (poly,) = [sh for sh in b.obstacle_body.shapes if sh.type == T.polygon]  # typed shapes (create_shape's are not)
    v = np.asarray(poly.polygon.vertices, float)
    c, s_ = math.cos(math.pi / 6), math.sin(math.pi / 6)
    corner = (0.5 + 0.1 * c - 0.05 * s_, -0.5 + 0.1 * s_ + 0.05 * c)
    assert np.min(np.hypot(v[:, 0] - corner[0], v[:, 1] - corner[1])) < 1e-6
    assert b.world.restitution_threshold == 0.0  # set at the first step
    b.step(FRAME_DT, SUBSTEPS)
    assert b.world.restitution_threshold == pytest.approx(G * FRAME_DT / SUBSTEPS, rel=F32)
    # without contacts nothing changes: walls only, threshold 0
    plain = Box2DScene(sc)
    plain.step(FRAME_DT)
    assert plain.bodies[0].shapes[0].filter.mask_bits == CAT_WALL and plain.world.restitution_threshold == 0.0


def _head_on(spec: ContactSpec, rest_length=None):
    """Two particles 0.3 m apart flying at each other at 1 m/s each (no
    gravity, e = 1), optionally joined by a spring; 0.4 s of 60 Hz frames."""
    springs = [] if rest_length is None else [(0, 1)]
    sc = Scene.build([(-0.15, 0.0), (0.15, 0.0)], springs, velocities=[(1.0, 0.0), (-1.0, 0.0)], masses=MASS,
                     radii=RADIUS, gravity=(0.0, 0.0), walls=WALLS, restitution=1.0, stiffnesses=None,
                     rest_lengths=None if rest_length is None else [rest_length], stiffness=1e-6)
    b = Box2DScene(sc, contacts=spec)
    for _ in range(frames(0.4)):
        b.step(FRAME_DT)
    return b.velocities


def test_collisions_groups_and_springs_filter_pairs():
    """With collisions on, two particles meeting head-on at +-1 m/s with
    e = 1 swap velocities (equal masses, an elastic impact: the first leaves
    at -1 m/s); in the same nonzero group, or joined by a (here nearly slack,
    K = 1e-6 N) spring, they pass through each other and keep +-1 m/s, as
    with collisions off; in different groups they collide. Tolerance: float32
    (1e-6 m/s); for the spring pair 1e-4 m/s, the slack spring's own pull
    (k = K / l = 3.3e-6 N/m, compressed by at most 0.3 m for 0.4 s:
    k 0.3 m 0.4 s / m = 4e-5 m/s)."""
    bounce, through = [[-1.0, 0.0], [1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]]
    cases = {
        "collisions": (ContactSpec(collisions=True), None, bounce),
        "off": (ContactSpec(collisions=False), None, through),
        "same group": (ContactSpec(collisions=True, groups=np.array([3, 3])), None, through),
        "other groups": (ContactSpec(collisions=True, groups=np.array([3, -3])), None, bounce),
        "spring": (ContactSpec(collisions=True), 0.3, through),
    }
    for name, (spec, rest, want) in cases.items():
        np.testing.assert_allclose(_head_on(spec, rest), want, atol=1e-6 if rest is None else 1e-4, err_msg=name)


# ---- Newton's cradle ---------------------------------------------------------------

CRADLE_V = 0.5  # m/s, the striker's speed
CRADLE_N = 5


def cradle_positions(gap: float):
    """The striker at x = -0.2 m, then four discs in a row on y = 0 from
    x = 2 r + gap on, each 2 r + gap after the last (gap 0: touching)."""
    row = [((2 * RADIUS + gap) * i, 0.0) for i in range(1, CRADLE_N)]
    return [(-0.2, 0.0)] + row


def cradle_scene(gap: float) -> Scene:
    vel = [(CRADLE_V, 0.0)] + [(0.0, 0.0)] * (CRADLE_N - 1)
    return Scene.build(cradle_positions(gap), [], velocities=vel, masses=MASS, radii=RADIUS, gravity=(0.0, 0.0),
                       walls=WALLS, restitution=1.0)


# Box2D resolves each impact exactly only when it is alone in its step: during
# the step of the first impact the struck disc moves at about v / 2 (the soft
# contact makes the pair move together until the restitution at the step's
# end), so the next gap must exceed v dt / 2 (measured: 4 mm fails and 5 mm
# works at v = 0.5 m/s, dt = 1/60 s; 8 mm fails and 10 mm works at 1 m/s). The
# gapped cradle uses gap = v dt (8.3 mm), twice that.
CRADLE_GAP = CRADLE_V * FRAME_DT


@functools.lru_cache(maxsize=None)
def box2d_cradle(gap: float):
    b = Box2DScene(cradle_scene(gap), substeps=SUBSTEPS, contacts=ContactSpec(collisions=True, restitution=1.0))
    for _ in range(frames(1.0)):  # the last impact is over by 0.45 s; the last disc is then 0.3 m from the wall
        b.step(FRAME_DT)
    return b.velocities


def test_box2d_cradle_with_gaps():
    """Newton's cradle in Box2D, five equal discs, e = 1, no gravity, the
    striker at v = 0.5 m/s, the others in a row with gaps of v dt = 8.3 mm:
    each impact is an equal-mass elastic collision, which swaps the two
    velocities (momentum and energy conservation), so the last disc leaves at
    v and the other four stand still. Box2D does this exactly, to float32:
    measured |v_last / v - 1| = 6e-8 and |v_i| / v <= 1.2e-7; tolerance 1e-6
    (float32 ulps at v over the four impacts)."""
    v = box2d_cradle(CRADLE_GAP)
    print("Box2D cradle, gaps v dt: v / v0 =", v[:, 0] / CRADLE_V)
    assert v[-1, 0] == pytest.approx(CRADLE_V, rel=1e-6)
    assert np.all(np.abs(v[:-1]) <= 1e-6 * CRADLE_V)
    assert np.all(np.abs(v[:, 1]) <= 1e-6 * CRADLE_V)


def test_box2d_cradle_touching_shares_the_momentum():
    """The same cradle with the four discs touching (gap 0). Physics: the
    last leaves at v, the others at rest. Box2D cannot: its restitution acts
    only on a contact that was approaching at the step's start, and the
    touching pairs were at rest then, so the impulse spreads along the row as
    an inelastic push: measured (pyb2d3 0.11.1, 60 Hz, 4 sub-steps,
    v = 0.5 m/s) v / v0 = -0.125, -0.103, 0.389, 0.389, 0.451, and from 0.45 v
    to 0.54 v for the last disc at other speeds (1 m/s), striker positions
    and steps (1/240 s, 1/600 s). Checked: momentum is kept (float32,
    1e-6 v), energy is lost (not gained), and the last disc leaves at
    between 0.4 v and 0.7 v: why the gapped cradle above is the Box2D
    reference, and why libmss is compared with Box2D on the gapped row."""
    v = box2d_cradle(0.0)
    print("Box2D cradle, touching: v / v0 =", v[:, 0] / CRADLE_V)
    assert v[:, 0].sum() == pytest.approx(CRADLE_V, rel=1e-6)
    assert np.sum(v**2) <= CRADLE_V**2 * (1 + 1e-6)
    assert 0.4 * CRADLE_V <= v[-1, 0] <= 0.7 * CRADLE_V


def libmss_cradle_world(gap: float):
    """The cradle as a libmss world with collisions on."""
    w = libmss_world(CRADLE_N, gravity=(0.0, 0.0), walls=WALLS, restitution=1.0, collisions=True)
    for i, (px, py) in enumerate(cradle_positions(gap)):
        w.add_particle(float(px), float(py), mass=MASS, radius=RADIUS, vx=CRADLE_V if i == 0 else 0.0)
    return w


def libmss_cradle(gap: float) -> np.ndarray:
    w = libmss_cradle_world(gap)
    for _ in range(frames(1.0)):
        w.step(FRAME_DT, SUBSTEPS)
    return np.array(w.velocities, float)


def test_libmss_cradle_against_box2d():
    """libmss's cradle, the gapped row of test_box2d_cradle_with_gaps: each
    impact is one pair's elastic impulse, so the last disc leaves at v and the
    others stand still, to Box2D's tolerance (1e-6 v; libmss is float64).
    The libmss world, translated by Box2DScene (its _contact_spec path), gives
    Box2D's gapped result to the same tolerance."""
    v = libmss_cradle(CRADLE_GAP)
    assert v[-1, 0] == pytest.approx(CRADLE_V, rel=1e-6)
    assert np.all(np.abs(v[:-1]) <= 1e-6 * CRADLE_V)
    b = Box2DScene(libmss_cradle_world(CRADLE_GAP), substeps=SUBSTEPS)
    assert b.contacts.collisions
    for _ in range(frames(1.0)):
        b.step(FRAME_DT)
    np.testing.assert_allclose(b.velocities, v, atol=1e-6 * CRADLE_V)


def test_libmss_cradle_touching():
    """libmss's cradle with the row touching: libmss resolves each
    overlapping, approaching pair with its own elastic impulse after each
    sub-step, so the exchange passes down the row pair by pair and the last
    disc leaves at v, the others nearly still (where Box2D gives 0.54 v,
    test_box2d_cradle_touching_shares_the_momentum). Tolerance 1% of v (the
    pairwise rule's ordering within a sub-step can leave a small share
    behind); momentum to 1e-12 (float64, equal and opposite impulses)."""
    v = libmss_cradle(0.0)
    assert v[:, 0].sum() == pytest.approx(CRADLE_V, rel=1e-12)
    assert v[-1, 0] == pytest.approx(CRADLE_V, rel=0.01)
    assert np.all(np.abs(v[:-1]) <= 0.01 * CRADLE_V)


# ---- sliding down a tilted segment --------------------------------------------------

SLOPE_THETA = math.radians(30.0)
SLOPE_MU = 0.4  # < tan 30 = 0.577: it slides
SLOPE_T = 1.0  # s
SLOPE_START = (-0.8, 0.6)
SLOPE_LENGTH = 1.6


def slope_geometry():
    """(segment end points, the along-slope unit d, the unit normal n, the
    particle's start: 0.1 m down the segment, r above it)."""
    d = np.array([math.cos(SLOPE_THETA), -math.sin(SLOPE_THETA)])
    n = np.array([math.sin(SLOPE_THETA), math.cos(SLOPE_THETA)])
    a = np.array(SLOPE_START)
    b = a + SLOPE_LENGTH * d
    return a, b, d, n, a + 0.1 * d + RADIUS * n


def slope_analytic() -> dict:
    """s = g (sin theta - mu cos theta) t^2 / 2 (Coulomb friction on an
    incline); semi-implicit Euler from rest flies s_n = a h^2 n (n + 1) / 2,
    the formula times (1 + h / t)."""
    acc = G * (math.sin(SLOPE_THETA) - SLOPE_MU * math.cos(SLOPE_THETA))
    return {"a": acc, "s": 0.5 * acc * SLOPE_T**2, "h_over_t": FRAME_DT / SUBSTEPS / SLOPE_T}


@functools.lru_cache(maxsize=None)
def box2d_slope():
    a, b, d, n, p0 = slope_geometry()
    sc = Scene.build([tuple(p0)], [], masses=MASS, radii=RADIUS, gravity=GRAVITY, walls=WALLS,
                     restitution=RESTITUTION)
    spec = ContactSpec(friction=SLOPE_MU).add_segment(a[0], a[1], b[0], b[1])
    box = Box2DScene(sc, substeps=SUBSTEPS, contacts=spec)
    for _ in range(frames(SLOPE_T)):
        box.step(FRAME_DT)
    p = box.positions[0]
    return {"s": float((p - p0) @ d), "normal": float((p - a) @ n)}


def test_box2d_slide_down_a_segment():
    """A particle released at rest on a segment tilted 30 degrees (mu = 0.4
    < tan 30) slides s = g (sin - mu cos) t^2 / 2 = 0.7526 m in 1 s. Box2D
    (60 Hz, 4 sub-steps) is semi-implicit Euler along the slope, so it slides
    the formula times (1 + h / t), +0.417% at h = 1/240 s: measured +0.420%;
    tolerance 1e-4 relative beside that (its soft contact settles 60 um into
    the segment in the first steps, g cos theta / (2 pi 60 Hz)^2 = 60 um for a
    static contact at twice the 30 Hz contact stiffness, which is then the
    gap it rides at: checked to 10 um)."""
    r, ref = box2d_slope(), slope_analytic()
    err = r["s"] / ref["s"] - 1.0
    print(f"Box2D slide: s = {r['s']:.6f} m, formula {ref['s']:.6f} m, error {err:+.4%} "
          f"(h / t = {ref['h_over_t']:+.4%}); riding {1e6 * (r['normal'] - RADIUS):+.1f} um from r")
    assert err == pytest.approx(ref["h_over_t"], abs=1e-4)
    sink = G * math.cos(SLOPE_THETA) / (2 * math.pi * 60.0) ** 2
    assert r["normal"] - RADIUS == pytest.approx(-sink, abs=1e-5)


@functools.lru_cache(maxsize=None)
def libmss_slope() -> dict:
    """The slide of box2d_slope in libmss (60 Hz, 4 sub-steps, the world's friction on the segment)."""
    a, b, d, n, p0 = slope_geometry()
    w = libmss_world(1, gravity=GRAVITY, walls=WALLS, restitution=RESTITUTION, friction=SLOPE_MU)
    w.add_segment(float(a[0]), float(a[1]), float(b[0]), float(b[1]))
    w.add_particle(float(p0[0]), float(p0[1]), mass=MASS, radius=RADIUS)
    for _ in range(frames(SLOPE_T)):
        w.step(FRAME_DT, SUBSTEPS)
    p = np.array(w.positions[0], float)
    return {"s": float((p - p0) @ d), "normal": float((p - a) @ n)}


def test_libmss_slide_down_a_segment():
    """The same slide in libmss (60 Hz, 4 sub-steps, the world's friction
    mu = 0.4 on the segment obstacle): within 1% of the formula (its own
    semi-implicit Euler error is h / t = 0.42%), and within 0.1% of Box2D
    (both fly the same discrete motion; Box2D's differs by its 3e-5)."""
    r, ref = libmss_slope(), slope_analytic()
    assert r["s"] == pytest.approx(ref["s"], rel=0.01)
    assert r["s"] == pytest.approx(box2d_slope()["s"], rel=1e-3)
    assert r["normal"] >= RADIUS - 1e-9  # never inside


# ---- a pile of discs -------------------------------------------------------------

PILE_N = 300
PILE_SECONDS = 4.0
PILE_REST_SPEED = 0.01  # m/s: at rest once the RMS speed stays below 1 cm/s


def hex_pile_mean_height(n: int, width: float, radius: float) -> float:
    """Mean centre height above the floor of n discs in a hexagonal packing
    filling rows of width w: rows of floor((w - 2r) / 2r) + 1 and one less,
    alternating, 2 r sin 60 apart."""
    full = int((width - 2 * radius) / (2 * radius) + 1e-9) + 1  # 2 m / 4 cm: 50 exactly, not 49 by rounding
    rows, left, k = [], n, 0
    while left > 0:
        c = min(left, full if k % 2 == 0 else full - 1)
        rows.append(c)
        left -= c
        k += 1
    idx = np.repeat(np.arange(len(rows)), rows)
    return radius + math.sqrt(3.0) * radius * float(idx.mean())


def pile_summary(positions, rms, dt_frame, floor) -> dict:
    """Mean and max centre height above the floor, and the rest time: the
    end of the last frame whose RMS speed was >= PILE_REST_SPEED."""
    y = np.asarray(positions, float)[:, 1] - floor
    above = np.nonzero(np.asarray(rms) >= PILE_REST_SPEED)[0]
    rest = (above[-1] + 1) * dt_frame if len(above) else 0.0
    return {"mean": float(y.mean()), "max": float(y.max()), "rest": float(rest)}


@functools.lru_cache(maxsize=None)
def box2d_pile(n: int = PILE_N) -> dict:
    """Box2D steps of h = 1/240 s with one sub-step each (four a 60 Hz
    frame): the same h as libmss's 4 sub-steps, and a new collision pass and
    restitution every h, so every impact (under 2.8 m/s, 1.2 cm per step)
    starts within Box2D's 2 cm speculative distance. (A 60 Hz Box2D step
    moves a falling disc 5 cm: contacts would start deep.)"""
    sc = Scene.build(pile_positions(n, WALLS, RADIUS), [], masses=MASS, radii=RADIUS, gravity=GRAVITY, walls=WALLS,
                     restitution=RESTITUTION)
    b = Box2DScene(sc, substeps=1, contacts=ContactSpec(collisions=True))
    h = FRAME_DT / SUBSTEPS
    rms = []
    for _ in range(frames(PILE_SECONDS)):
        for _ in range(SUBSTEPS):
            b.step(h)
        rms.append(math.sqrt(float(np.mean(np.sum(b.velocities**2, axis=1)))))
    p = b.positions
    out = pile_summary(p, rms, FRAME_DT, WALLS[1])
    d = np.hypot(p[:, None, 0] - p[None, :, 0], p[:, None, 1] - p[None, :, 1]) + np.eye(n)
    out.update(positions=p, rms=np.array(rms), deepest=float(2 * RADIUS - d.min()),
               inside=bool(np.all((p[:, 0] > WALLS[0]) & (p[:, 0] < WALLS[2]) & (p[:, 1] > WALLS[1]))))
    return out


def test_box2d_pile_settles():
    """300 discs (the course's particle, e = 0.75, frictionless) dropped from
    a loose grid (libmss.box2d.pile_positions: 7.7 rows of 39, centres up to
    0.40 m above the floor) into the 2 x 2 m box settle into a layered pile. Expected:
    a hexagonal packing of 50 and 49 discs a row has a mean centre height of
    0.1076 m (hex_pile_mean_height); Box2D, measured 0.104 m: its soft
    contacts overlap (the deepest measured 4.4 mm, at the bottom) and the pile
    has packing defects; tolerance 1 cm (a third of a layer). The max centre
    height is that of the 7th layer, 0.228 m, within one layer (34.6 mm). At
    rest (RMS speed < 1 cm/s) well within the 4 s run: measured 0.8 s.
    Printed: Box2D's numbers for the libmss comparison."""
    r = box2d_pile()
    hex_mean = hex_pile_mean_height(PILE_N, WALLS[2] - WALLS[0], RADIUS)
    layer = math.sqrt(3.0) * RADIUS
    print(f"Box2D pile of {PILE_N}: mean centre height {r['mean']:.4f} m (hex {hex_mean:.4f}), "
          f"max {r['max']:.4f} m, rest at {r['rest']:.3f} s, deepest overlap {1e3 * r['deepest']:.2f} mm, "
          f"final RMS speed {r['rms'][-1]:.2e} m/s")
    assert r["inside"]
    assert r["mean"] == pytest.approx(hex_mean, abs=0.01)
    assert r["max"] == pytest.approx(RADIUS + 6 * layer, abs=layer)
    assert r["rest"] < 0.5 * PILE_SECONDS
    assert r["deepest"] < 0.25 * RADIUS


@functools.lru_cache(maxsize=None)
def libmss_pile() -> dict:
    """The pile of box2d_pile in libmss: 60 Hz frames of 4 sub-steps (the same h), collisions on."""
    w = libmss_world(PILE_N, gravity=GRAVITY, walls=WALLS, restitution=RESTITUTION, collisions=True)
    w.add_particles(pile_positions(PILE_N, WALLS, RADIUS), mass=MASS, radius=RADIUS)
    rms = []
    for _ in range(frames(PILE_SECONDS)):
        w.step(FRAME_DT, SUBSTEPS)
        v = np.array(w.velocities, float)
        rms.append(math.sqrt(float(np.mean(np.sum(v**2, axis=1)))))
    p = np.array(w.positions, float)
    r = pile_summary(p, rms, FRAME_DT, WALLS[1])
    d = np.hypot(p[:, None, 0] - p[None, :, 0], p[:, None, 1] - p[None, :, 1]) + np.eye(PILE_N)
    r.update(deepest=float(2 * RADIUS - d.min()), rms=np.array(rms))
    return r


def test_libmss_pile_against_box2d():
    """The same pile in libmss (60 Hz, 4 sub-steps, collisions on): mean
    centre height within 1 cm (a third of a layer) of the hexagonal packing's
    0.1076 m (hex_pile_mean_height), as Box2D's is; not of Box2D's own,
    which its soft contacts' overlaps (4.4 mm at the bottom) lower by about
    4 mm while libmss's projection keeps discs touching (measured: libmss
    +7.8 mm from the packing, Box2D -3.7 mm: packing defects). Max within one layer
    (34.6 mm: which discs top the pile is chaotic), and no pair closer than
    98% of its radii's sum (the bound the contacts promise for a pile at
    rest, docs/physics.md 3.2: a pile's pairs are projected one after
    another, so a small residue remains; measured 0.56 mm, 1.4%; Box2D's
    soft contacts leave 4.4 mm)."""
    ref, r = box2d_pile(), libmss_pile()
    print(f"libmss pile: mean {r['mean']:.4f} m, max {r['max']:.4f} m, rest {r['rest']:.3f} s, deepest overlap "
          f"{1e3 * r['deepest']:.3f} mm; Box2D {ref['mean']:.4f}, {ref['max']:.4f}, {ref['rest']:.3f}")
    assert r["mean"] == pytest.approx(hex_pile_mean_height(PILE_N, WALLS[2] - WALLS[0], RADIUS), abs=0.01)
    assert r["max"] == pytest.approx(ref["max"], abs=math.sqrt(3.0) * RADIUS)
    assert r["deepest"] <= 0.02 * 2 * RADIUS


@pytest.mark.xfail(strict=True, reason=(
    "a known gap: libmss's pile keeps an RMS speed of about 1.3 cm/s at the default 4 contact passes (0.7 cm/s "
    "at 8): its velocity passes, with no contact kept from one sub-step to the next (no warm start, Box2D's "
    "remedy), leave part of each sub-step's gravity kick in the pile's slanted contacts"))
def test_libmss_pile_rests_as_soon_as_box2d():
    """The pile's rest time (RMS speed below 1 cm/s for good) within a
    factor 2 of Box2D's (Box2D's own varies from 0.8 s to 1.8 s with its
    step: 1/240 s x 1, 1/60 s x 4, 1/240 s x 4)."""
    ref, r = box2d_pile(), libmss_pile()
    print(f"libmss pile: rest {r['rest']:.3f} s, final RMS speed {r['rms'][-1]:.4f} m/s; Box2D rest {ref['rest']:.3f} s")
    assert 0.5 * ref["rest"] <= r["rest"] <= 2.0 * ref["rest"]


# ---- a chain draped over a circle -----------------------------------------------

CHAIN_N = 15
CHAIN_SPACING = 0.05
CIRCLE = (0.0, -0.3, 0.2)  # centre x, y, radius
CHAIN_MU = 0.5
CHAIN_DAMPING = 0.05  # c_p, N s/m: gamma = c_p / m = 5 /s
CHAIN_SECONDS = 5.0


def chain_positions() -> np.ndarray:
    """CHAIN_N particles 5 cm apart on a horizontal line centred over the
    circle, 0.1 m above its top (the chain's lowest point clears it by 0.1 m)."""
    cx, cy, R = CIRCLE
    x = cx + (np.arange(CHAIN_N) - (CHAIN_N - 1) / 2) * CHAIN_SPACING
    return np.column_stack([x, np.full(CHAIN_N, cy + R + RADIUS + 0.1)])


def chain_springs():
    return [(i, i + 1) for i in range(CHAIN_N - 1)]


def chain_measure(positions, speeds_last_second) -> dict:
    cx, cy, R = CIRCLE
    p = np.asarray(positions, float)
    d = np.hypot(p[:, 0] - cx, p[:, 1] - cy)
    return {"gap": float(d.min() - R - RADIUS), "top": p[CHAIN_N // 2].copy(),
            "vmax": float(np.max(speeds_last_second)), "com_x": float(p[:, 0].mean())}


@functools.lru_cache(maxsize=None)
def box2d_chain() -> dict:
    sc = Scene.build(chain_positions(), chain_springs(), masses=MASS, radii=RADIUS, gravity=GRAVITY, walls=WALLS,
                     restitution=RESTITUTION, point_damping=CHAIN_DAMPING)
    b = Box2DScene(sc, substeps=SUBSTEPS, contacts=ContactSpec(friction=CHAIN_MU).add_circle(*CIRCLE))
    cx, cy, R = CIRCLE
    worst, speeds = math.inf, []
    for f in range(frames(CHAIN_SECONDS)):
        b.step(FRAME_DT)
        p = b.positions
        worst = min(worst, float(np.min(np.hypot(p[:, 0] - cx, p[:, 1] - cy))) - R - RADIUS)
        speeds.append(float(np.max(np.hypot(*b.velocities.T))))
    out = chain_measure(b.positions, speeds[-frames(1.0):])
    out["worst_gap"] = worst
    return out


def test_box2d_chain_rests_on_a_circle():
    """A chain of 15 particles (5 cm springs, K = 1: k = 20 N/m; c_p = 0.05,
    friction 0.5) falls 0.1 m onto a circle obstacle of radius 0.2 m and
    comes to rest draped over it: after 5 s its fastest particle moves under
    1 mm/s over the last second (measured 5e-5 m/s; the fall reaches
    1.4 m/s), its middle particle sits on top of the circle at distance
    R + r from the centre, and no particle is inside the circle: distance
    >= R + r - 0.5 mm at every frame (Box2D's static contact is a 60 Hz soft
    spring: it sinks g / (2 pi 60)^2 = 0.07 mm per g of load; measured the
    deepest 0.19 mm, at the impact)."""
    r = box2d_chain()
    cx, cy, R = CIRCLE
    print(f"Box2D chain: deepest {1e3 * -r['worst_gap']:.3f} mm during the run, {1e3 * -r['gap']:.3f} mm at rest; "
          f"max speed in the last second {r['vmax']:.2e} m/s; top particle {r['top']}")
    assert r["worst_gap"] >= -5e-4
    assert r["vmax"] < 1e-3
    assert r["top"][1] == pytest.approx(cy + R + RADIUS, abs=5e-4) and abs(r["top"][0] - cx) < 1e-3
    assert abs(r["com_x"] - cx) < 1e-3  # it stays centred (symmetric, and friction holds it)


@functools.lru_cache(maxsize=None)
def libmss_chain() -> dict:
    """The chain of box2d_chain in libmss (60 Hz, 4 sub-steps, friction on the circle obstacle)."""
    w = libmss_world(CHAIN_N, gravity=GRAVITY, walls=WALLS, restitution=RESTITUTION, friction=CHAIN_MU,
                     point_damping=CHAIN_DAMPING)
    w.add_particles(chain_positions(), mass=MASS, radius=RADIUS)
    w.add_springs(np.array(chain_springs(), dtype=np.int64))
    w.add_circle(*CIRCLE)
    cx, cy, R = CIRCLE
    worst, speeds = math.inf, []
    for _ in range(frames(CHAIN_SECONDS)):
        w.step(FRAME_DT, SUBSTEPS)
        p = np.array(w.positions, float)
        worst = min(worst, float(np.min(np.hypot(p[:, 0] - cx, p[:, 1] - cy))) - R - RADIUS)
        speeds.append(float(np.max(np.hypot(*np.array(w.velocities, float).T))))
    out = chain_measure(w.positions, speeds[-frames(1.0):])
    out["worst_gap"] = worst
    return out


def test_libmss_chain_rests_on_a_circle():
    """The same chain in libmss (60 Hz, 4 sub-steps, friction 0.5 on the
    circle obstacle): at rest (under 1 mm/s over the last second), draped
    centred with its middle particle on top, and never inside the circle:
    libmss projects a particle out to R + r after every sub-step, so its
    distance is >= R + r to rounding (1e-9 m); the top particle within
    0.5 mm of Box2D's (Box2D's sink)."""
    r = libmss_chain()
    cx = CIRCLE[0]
    assert r["worst_gap"] >= -1e-9
    assert r["vmax"] < 1e-3
    assert abs(r["com_x"] - cx) < 1e-3
    np.testing.assert_allclose(r["top"], box2d_chain()["top"], atol=5e-4)

# SPDX-License-Identifier: MIT
"""Translate a libmss scene into Box2D v3 (pyb2d3), the behavioural reference.

An optional module: it needs pyb2d3 (``pip install pyb2d3``), which libmss
itself does not depend on. pyb2d3 is imported when a Box2D world is first
built, so ``Scene`` and ``box2d_spring_mode`` work without it. The Box2D
reference suite (tests/reference) and the benchmarks (bench/) both use it.

    >>> import libmss
    >>> from libmss import box2d
    >>> b = box2d.Box2DScene(libmss.default_scene())   # the same scene in Box2D
    >>> b.step(1 / 60)                                 # one frame of 4 sub-steps
    >>> b.positions.shape
    (5, 2)

A libmss scene (particles, Hooke springs, nails, walls, damping, gravity) is
rebuilt as a rigid-body scene that should behave the same. The mapping
(docs/physics.md, the Box2D mapping), one rule per libmss concept:

====================  =========================================================
libmss                 Box2D v3.1 (pyb2d3)
====================  =========================================================
free particle          dynamic body, ``fixed_rotation``, one circle shape of the
                       particle's radius; shape density ``m / (pi r^2)`` so the
                       body mass equals the particle mass (checked after
                       creation, to float32).
nailed particle        static body at the particle's position, no shape (a nail
                       never touches anything; it only anchors joints).
spring (i, j, k, l)    distance joint between the two bodies' centres,
                       ``enable_spring``, ``length = l``,
                       ``hertz = sqrt(k / m_eff) / (2 pi)``,
                       ``damping_ratio = c_s / (2 sqrt(k m_eff))``,
                       ``m_eff = m_i m_j / (m_i + m_j)`` (a nailed end: the other
                       particle's mass); limit and motor off.
point damping c_p      ``linear_damping = c_p / m`` on each body (Box2D's linear
                       damping is a rate in 1/s: dv/dt = -c v, while libmss
                       applies the force -c_p v).
walls                  one static body with four boxes just outside the wall
                       lines, thickness ``WALL_THICKNESS``.
restitution e          ``material.restitution = e`` on particles, walls and
                       obstacles (Box2D mixes with max, so every pair gets e)
                       and the world's ``restitution_threshold = 0`` (else
                       impacts slower than 1 m/s do not bounce); with particle
                       collisions or obstacles ``|g| h`` instead, h the step's
                       sub-step (``restitution_threshold``; see 9 below).
friction mu            ``material.friction = mu`` (the world's ``friction``, 0
                       by default: frictionless walls) on particles, walls and
                       obstacles; Box2D mixes by sqrt(mu_a mu_b), so every pair
                       gets mu. Fixed rotation, so a particle slides, never
                       rolls, as a libmss point does.
collisions off         collision filter: particles are category
                       ``CAT_PARTICLE`` and collide only with ``CAT_WALL`` (and
                       ``CAT_OBSTACLE`` when there are obstacles); walls and
                       obstacles collide with particles only.
collisions on          the particles' mask gains ``CAT_PARTICLE``: circles of
                       the particles' radii collide (``particle_mask``).
spring-joined pairs    the distance joint's ``collide_connected = False``
never collide          (pyb2d3's name for b2JointDef's collideConnected): Box2D
                       filters out contacts between jointed bodies.
groups (same nonzero   filter ``group_index``: each distinct nonzero libmss
group never collides)  group a distinct negative Box2D index (Box2D never lets a
                       negative group collide with itself), 0 stays 0
                       (``box2d_groups``).
obstacles              shapes of one static body at the origin, category
                       ``CAT_OBSTACLE``, colliding with particles only
                       (``obstacle_shape``):
  segment, radius 0    a segment shape (a two-sided thin line);
  segment, radius r    a capsule of radius r between the two end points;
  circle               a circle shape at its centre;
  box                  an offset box polygon (b2MakeOffsetBox: half widths,
                       centre, rotation by the angle, counter-clockwise).
gravity                the same vector.
====================  =========================================================

The contacts (particle collisions, groups, obstacles, friction) are read
from a libmss.World by ``_contact_spec``, with defaults when the world has
none of them (no collisions, no groups, no obstacles); ``ContactSpec``
holds them, and ``Box2DScene(scene, contacts=ContactSpec(...))`` gives a
Scene contacts without a libmss world.

World settings: sleeping off (a resting libmss particle never freezes);
``maximum_linear_speed`` raised from 400 m/s to ``MAX_LINEAR_SPEED`` (libmss
has no speed cap); continuous collision off (see 4 below); contact hertz,
contact damping ratio, push speed and the sub-step count are Box2D's defaults
(4 sub-steps) unless a caller passes others.

Where the mapping cannot be exact (each one is what a test tolerance is built
from, see tests/reference/test_ref_*.py and tests/reference/README.md):

1. float32. Box2D stores positions, velocities and masses in float32
   (relative 6e-8), so positions agree to ~1e-7 m at best and the body mass
   is float32(m), not m. A body creeping to rest stops moving once its
   sub-step displacement h |v| is below half an ulp of its position, so under
   damping gamma its final position can be short by ulp(x) / (2 h gamma)
   (1.4e-5 m at |x| < 1 m, h = 1/240 s, gamma = 1/s).
2. Implicit soft springs. Box2D does not integrate the Hooke force; each
   sub-step it solves the spring as a soft constraint (b2MakeSoft), an
   implicit, backward-Euler-like spring-damper, solved twice per sub-step
   (the solve and relax passes). It is stable at any stiffness and keeps the
   undamped period to O((omega h)^2), but it dissipates energy even with
   damping_ratio 0: the amplitude decays at ln(1 + (omega h)^2) / h, about
   omega^2 h (twice backward Euler's omega^2 h / 2, once per pass), and with
   damping its period error is first order, about +1.7 zeta omega h.
   ``box2d_spring_mode`` models this step for one mass on a spring to a
   static anchor; it reproduces Box2D's measured period and decay rate to
   ~1e-4 (test_ref_translator.py). Periods, equilibria and bounce ratios can
   be compared closely; amplitudes and energies only in a band.
3. Speed cap. Box2D clamps every body's speed to ``maximum_linear_speed``;
   libmss has no cap. Raised to ``MAX_LINEAR_SPEED`` here, so it only binds on
   runs that are blowing up anyway.
4. Contacts. Box2D's walls are soft speculative contacts (contact hertz 30,
   push-out speed cap 3 m/s), with restitution applied once per step from the
   normal velocity at the start of the step; libmss projects the particle out
   of the wall and reflects the normal velocity every sub-step. Both give
   rebound height e^2 H to first order in the step (see ref_runs.bounce for
   the two first-order error bands). A resting Box2D contact sits a fraction
   of a millimetre deep (a 30 Hz contact sinks by at most
   g / (2 pi 30)^2 = 0.28 mm); libmss keeps it at r + contact_epsilon, and
   its resting particle keeps a reflected velocity e g h / (1 + e) every
   sub-step while its position never changes. Box2D's speculative contact
   points start 4 linear slops (2 cm) from a wall, so a body moving more than
   that per step penetrates before its contact exists (the soft contact then
   pushes it out): scenes with fast impacts need a Box2D step with
   |v| dt < 2 cm.
   Continuous collision is turned off here: Box2D's moves a fast body back to
   its time of impact, dropping the rest of that step's motion along the wall
   too (measured: it moved a falling chain's final centre of mass 0.5 mm
   sideways), while libmss moves a particle only along the wall normal.
   Without it, a body could tunnel only by moving more than
   ``WALL_THICKNESS`` (1 m) in one step.
5. Zero radius. A libmss particle of radius 0 still touches the walls (at
   distance contact_epsilon). Box2D needs a circle to have a contact, so it
   gets radius ``MIN_RADIUS`` (Box2D's linear slop, 5 mm) and rests that far
   from a wall; its density still gives the particle's mass. With particle
   collisions on it also touches other particles 5 mm early (9).
6. Rest length 0. Box2D clamps a distance joint's length to at least its
   linear slop (5 mm), so a libmss spring of rest length 0 (the drag spring)
   becomes a 5 mm spring.
7. Spring damping. libmss has one c_s for every spring; Box2D takes a damping
   ratio per joint, so each joint gets c_s / (2 sqrt(k m_eff)) for its own k
   and m_eff: exact in force, implicit in time like the spring itself.
8. Point damping. Box2D applies it as v / (1 + h c) before the constraint
   solve (a Pade step), libmss as the explicit force -c_p v: equal to first
   order in h.
9. Particle and obstacle contacts. Everything said of the walls in 4 holds
   for them: a Box2D contact is a soft constraint (30 Hz, damping ratio 10,
   push-out capped at 3 m/s; a contact with a static shape at twice the
   hertz) solved with one iteration and one relax pass per sub-step, so
   overlaps are resolved over a few sub-steps, where libmss projects every
   overlapping pair apart to touching after each sub-step. The contact
   hertz is clamped to 1 / (8 h) (30 Hz at h = 1/240 s: in pyb2d3 0.11.1
   ``set_contact_tuning(60, ...)`` at h = 1/240 s changes no bit), so at
   libmss's sub-step Box2D cannot be made stiffer, and a resting pile sinks
   into itself, each contact by its load over m_eff (2 pi 30 Hz)^2: measured,
   a pile of 300 discs (7 layers) rests 3.7 mm lower on average than a
   hexagonal packing, its deepest overlap 4.4 mm; 1000 discs (20 layers)
   6 cm lower, overlaps up to 13 mm (pymunk's pile of 1000, in
   bench/contact_peers.py, rests 4 mm below the packing). A contact exists
   only once two shapes are within Box2D's speculative distance (4 linear
   slops, 2 cm) at the start of the step, so a scene of fast impacts needs
   Box2D steps of |v| dt < 2 cm (the reference pile takes steps of one
   sub-step each).
   Restitution is applied once per step, after the sub-steps, from the
   normal speed at the step's start, and only when that approach is faster
   than the world's ``restitution_threshold``. libmss makes an impact
   inelastic when it is no faster than what gravity gave in one sub-step
   (g_n h, walls.c); the nearest Box2D setting is a threshold of |g| h for
   the step's sub-step h: the smallest speed at which both engines still
   tell a bounce from a rest, set per step in ``Box2DScene.step``. Measured
   on the 300-disc pile: threshold |g| h = 0.041 m/s, at rest (RMS speed
   under 1 cm/s) after 0.78 s; threshold 0, 1.92 s (resting contacts keep
   bouncing their small approach speeds); Box2D's default 1 m/s, 1.12 s
   with slow impacts inelastic in Box2D only. Because restitution needs an
   approach at the step's start, a contact that was at rest then (a row of
   touching discs) takes its impulse inelastically: Newton's cradle with
   touching discs sends the last one off at about half the striker's speed
   in Box2D, and exactly when the gaps exceed v dt / 2, each impact then
   alone in its step (tests/reference/test_ref_box2d_contacts.py).
   Friction: Box2D's is Coulomb on each contact
   point's tangent impulse, limited by mu times the normal impulse of that
   sub-step, as libmss's mu |dv_n|. float32 as in 1. A particle of radius 0
   is a 5 mm circle (5) and so also touches other particles 5 mm early.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Optional, Sequence, Tuple

import numpy as np

from ._libmss import World

# Collision categories: particles touch walls and obstacles, and each other
# only when the world's collisions are on.
CAT_WALL = 0x0001
CAT_PARTICLE = 0x0002
CAT_OBSTACLE = 0x0004
# libmss's obstacle kinds (libmss.OBSTACLE_SEGMENT, ...; the same numbers,
# kept here so the translation works before the module has them).
OBSTACLE_SEGMENT = 0
OBSTACLE_CIRCLE = 1
OBSTACLE_BOX = 2
# Box2D's B2_LINEAR_SLOP (m): the smallest circle and joint length it handles.
MIN_RADIUS = 0.005
# Thickness of the static wall boxes (m); thick so nothing tunnels through.
WALL_THICKNESS = 1.0
# Box2D's default speed cap is 400 m/s; libmss has none.
MAX_LINEAR_SPEED = 1.0e5
# Box2D's default sub-step count (b2World_Step's subStepCount in its samples).
BOX2D_SUBSTEPS = 4

Walls = Tuple[float, float, float, float]


def _b2d():
    """pyb2d3, imported on first use, with a message that says how to get it."""
    try:
        import pyb2d3
    except ImportError as e:
        raise ImportError(
            "libmss.box2d needs pyb2d3 (Box2D v3 for Python), an optional dependency of libmss: "
            "pip install pyb2d3"
        ) from e
    return pyb2d3


# ---- the mapping, one function per rule (Box2DScene and bench/peers.py use them) ----


def make_world(gravity: Sequence[float], **world_settings):
    """A pyb2d3 world set up as the mapping says: the same gravity, restitution
    threshold 0, the speed cap raised to ``MAX_LINEAR_SPEED``, sleeping and
    continuous collision off. ``world_settings`` override the b2d.World arguments."""
    b2d = _b2d()
    settings = dict(
        gravity=tuple(gravity),
        restitution_threshold=0.0,
        maximum_linear_speed=MAX_LINEAR_SPEED,
    )
    settings.update(world_settings)
    world = b2d.World(**settings)
    world.sleeping_enabled = False
    world.continuous_enabled = False
    return world


def surface_material(restitution: float, friction: float = 0.0):
    """The material of particles, walls and obstacles: restitution e and
    friction mu (0 by default: frictionless walls). Every shape gets the
    world's values, and Box2D mixes a pair's restitution by max and its
    friction by sqrt(mu_a mu_b), so every pair gets e and mu."""
    return _b2d().surface_material(restitution=float(restitution), friction=float(friction))


def body_radius(radius: float) -> float:
    """The circle's radius for a particle's: the same, but at least ``MIN_RADIUS``."""
    return max(float(radius), MIN_RADIUS)


def particle_mask(collisions: bool = False, obstacles: bool = False) -> int:
    """The categories a particle's circle collides with: the walls, the
    obstacles when there are any, and other particles when the world's
    collisions are on (a scene without contacts keeps ``CAT_WALL`` alone)."""
    return CAT_WALL | (CAT_OBSTACLE if obstacles else 0) | (CAT_PARTICLE if collisions else 0)


def particle_shape(mass: float, radius: float, material, mask_bits: int = CAT_WALL, group_index: int = 0):
    """(shape definition, circle) of a free particle: a circle of
    ``body_radius(radius)`` whose density gives the body the particle's mass,
    touching walls and obstacles (``mask_bits``, see ``particle_mask``), in
    Box2D collision group ``group_index`` (``box2d_groups``)."""
    b2d = _b2d()
    r = body_radius(radius)
    sd = b2d.shape_def(density=float(mass) / (math.pi * r * r))
    sd.material = material
    sd.filter = b2d.make_filter(category_bits=CAT_PARTICLE, mask_bits=int(mask_bits), group_index=int(group_index))
    return sd, b2d.circle(radius=r)


def box2d_groups(groups) -> np.ndarray:
    """Box2D group indices for libmss groups: 0 stays 0 (collides with
    everything), and each distinct nonzero libmss group gets its own negative
    index (-1, -2, ... in increasing order of the libmss value), since Box2D
    never lets two shapes of the same negative group collide and always lets
    two of the same positive group collide. (Negating the libmss value would
    turn a negative libmss group into an always-collide Box2D one.)"""
    g = np.asarray(groups, dtype=np.int64).reshape(-1)
    out = np.zeros(len(g), dtype=np.int64)
    nonzero = g != 0
    values = np.unique(g[nonzero])
    out[nonzero] = -(np.searchsorted(values, g[nonzero]) + 1)
    if len(values) > 2**31 - 1:  # Box2D's groupIndex is an int
        raise ValueError("more distinct libmss groups than Box2D group indices")
    return out


def obstacle_shape(kind: int, geometry: Sequence[float]):
    """The Box2D geometry of one libmss obstacle (in the static body's frame,
    which is the world's): a segment of radius 0 is a segment shape (a
    two-sided thin line), of radius r > 0 a capsule; a circle is a circle; a
    box (cx, cy, half_width, half_height, angle) is an offset box polygon
    rotated by the angle (b2MakeOffsetBox), counter-clockwise in radians."""
    b2d = _b2d()
    a, b, c, d, e = (float(v) for v in geometry)
    kind = int(kind)
    if kind == OBSTACLE_SEGMENT:
        if e > 0.0:
            return b2d.capsule((a, b), (c, d), e)
        return b2d.segment((a, b), (c, d))
    if kind == OBSTACLE_CIRCLE:
        return b2d.circle(center=(a, b), radius=c)
    if kind == OBSTACLE_BOX:
        return b2d.box(c, d, center=(a, b), rotation=e)
    raise ValueError(f"unknown libmss obstacle kind {kind}")


def check_body_mass(body, mass: float) -> None:
    """Raises AssertionError unless the Box2D body's mass is the particle's, to float32."""
    if not math.isclose(body.mass, mass, rel_tol=1e-6):
        raise AssertionError(f"Box2D mass {body.mass} != particle mass {mass}")


def effective_mass(m_a: float, m_b: float, nailed_a: bool, nailed_b: bool) -> float:
    """m_eff of a spring: m_a m_b / (m_a + m_b), or the free end's mass when
    the other end is nailed, inf when both are (docs/physics.md)."""
    if nailed_a and nailed_b:
        return math.inf
    if nailed_a:
        return m_b
    if nailed_b:
        return m_a
    return m_a * m_b / (m_a + m_b)


def spring_joint(k: float, m_eff: float, spring_damping: float) -> Tuple[float, float]:
    """(hertz, damping_ratio) of the distance joint for a spring of k N/m with
    effective mass m_eff under the world's spring damping c_s:
    sqrt(k / m_eff) / (2 pi) and c_s / (2 sqrt(k m_eff)); (0, 0) when both ends
    are nailed or k = 0 (no spring force)."""
    if not math.isfinite(m_eff) or k <= 0.0:
        return 0.0, 0.0
    return math.sqrt(k / m_eff) / (2.0 * math.pi), spring_damping / (2.0 * math.sqrt(k * m_eff))


def distance_joint_def(length: float, hertz: float, damping_ratio: float, body_a=None, body_b=None):
    """The distance joint of one spring between two bodies' centres: spring
    on, limit and motor off, the two bodies do not collide. Without bodies the
    definition can be reused: set ``body_a`` and ``body_b`` before each create."""
    bodies = {} if body_a is None else dict(body_a=body_a, body_b=body_b)
    return _b2d().distance_joint_def(
        **bodies,
        local_anchor_a=(0.0, 0.0),
        local_anchor_b=(0.0, 0.0),
        length=length,
        enable_spring=True,
        hertz=hertz,
        damping_ratio=damping_ratio,
        enable_limit=False,
        enable_motor=False,
        collide_connected=False,
    )


@dataclass
class Scene:
    """An engine-neutral libmss scene: flat arrays, as libmss stores them.

    ``stiffnesses`` holds each spring's k (N/m). ``derived`` marks springs
    whose k is K / l in libmss (so libmss is built with stiffness=None and a
    change of K would change them); for Box2D only the resolved k matters.
    """

    positions: np.ndarray  # (n, 2) m
    velocities: np.ndarray  # (n, 2) m/s
    masses: np.ndarray  # (n,) kg
    radii: np.ndarray  # (n,) m
    nailed: np.ndarray  # (n,) bool
    springs: np.ndarray  # (m, 2) int
    rest_lengths: np.ndarray  # (m,) m
    stiffnesses: np.ndarray  # (m,) N/m
    derived: np.ndarray  # (m,) bool
    gravity: Tuple[float, float] = (0.0, -9.8)
    walls: Optional[Walls] = None
    restitution: float = 0.75
    point_damping: float = 0.0  # c_p, N s/m
    spring_damping: float = 0.0  # c_s, N s/m
    stiffness: float = 1.0  # global K, N

    @property
    def n(self) -> int:
        return len(self.masses)

    def copy(self, **changes) -> "Scene":
        arrays = {
            name: np.array(getattr(self, name), copy=True)
            for name in (
                "positions",
                "velocities",
                "masses",
                "radii",
                "nailed",
                "springs",
                "rest_lengths",
                "stiffnesses",
                "derived",
            )
        }
        arrays.update(changes)
        return replace(self, **arrays)

    # ---- builders ----------------------------------------------------------

    @classmethod
    def build(
        cls,
        positions: Sequence[Sequence[float]],
        springs: Sequence[Sequence[int]] = (),
        *,
        masses=0.01,
        radii=0.02,
        nailed: Sequence[int] = (),
        velocities=None,
        stiffnesses=None,
        rest_lengths=None,
        stiffness: float = 1.0,
        gravity=(0.0, -9.8),
        walls: Optional[Walls] = None,
        restitution: float = 0.75,
        point_damping: float = 0.0,
        spring_damping: float = 0.0,
    ) -> "Scene":
        """A scene as libmss would hold it after add_particle / add_spring.

        ``stiffnesses`` / ``rest_lengths``: None (all derived / all current
        distance) or one value per spring, None entries meaning derived /
        current distance, exactly like ``World.add_spring``.
        """
        pos = np.asarray(positions, dtype=float).reshape(-1, 2)
        n = len(pos)
        vel = np.zeros((n, 2)) if velocities is None else np.asarray(velocities, float).reshape(n, 2)
        m = np.broadcast_to(np.asarray(masses, float), (n,)).copy()
        r = np.broadcast_to(np.asarray(radii, float), (n,)).copy()
        nail = np.zeros(n, bool)
        nail[list(nailed)] = True
        sp = np.asarray(springs, dtype=np.int64).reshape(-1, 2)
        ns = len(sp)
        rest_in = [None] * ns if rest_lengths is None else list(rest_lengths)
        k_in = [None] * ns if stiffnesses is None else list(stiffnesses)
        rest = np.empty(ns)
        k = np.empty(ns)
        der = np.zeros(ns, bool)
        for s, (i, j) in enumerate(sp):
            rest[s] = np.hypot(*(pos[j] - pos[i])) if rest_in[s] is None else float(rest_in[s])
            if k_in[s] is None:
                der[s] = True
                k[s] = stiffness / rest[s]
            else:
                k[s] = float(k_in[s])
        return cls(
            pos, vel, m, r, nail, sp, rest, k, der,
            gravity=tuple(map(float, gravity)),
            walls=None if walls is None else tuple(map(float, walls)),
            restitution=float(restitution),
            point_damping=float(point_damping),
            spring_damping=float(spring_damping),
            stiffness=float(stiffness),
        )

    @classmethod
    def from_libmss(cls, world, gravity=None, radii=None) -> "Scene":
        """Reads any libmss.World into a Scene (the translator's input).

        The Python surface may not expose gravity or radii; then pass them.
        """
        n = world.particle_count
        m = world.spring_count
        if radii is None:
            radii = getattr(world, "radii", None)
            if radii is None:
                raise ValueError("libmss.World exposes no radii: pass radii=")
        if gravity is None:
            gravity = getattr(world, "gravity", None)
            if gravity is None:
                raise ValueError("libmss.World exposes no gravity: pass gravity=")
        derived = getattr(world, "derived", None)
        springs = np.array(world.springs, dtype=np.int64).reshape(-1, 2)[:m]
        rest = np.array(world.rest_lengths, float)[:m]
        k = np.array(world.stiffnesses, float)[:m]
        if derived is None:
            # Not exposed: a spring is derived when its k equals K / l.
            K = float(world.stiffness)
            with np.errstate(divide="ignore", invalid="ignore"):
                derived = np.isclose(k, K / rest, rtol=1e-12, atol=0.0)
        walls = world.walls
        return cls(
            np.array(world.positions, float)[:n].copy(),
            np.array(world.velocities, float)[:n].copy(),
            np.array(world.masses, float)[:n].copy(),
            np.broadcast_to(np.asarray(radii, float), (n,)).copy(),
            np.array(world.nailed, bool)[:n].copy(),
            springs,
            rest,
            k,
            np.array(derived, bool)[:m].copy(),
            gravity=tuple(map(float, gravity)),
            walls=None if walls is None else tuple(map(float, walls)),
            restitution=float(world.restitution),
            point_damping=float(world.point_damping),
            spring_damping=float(world.spring_damping),
            stiffness=float(world.stiffness),
        )

    def to_libmss(self, integrator: str = "semi_implicit") -> World:
        """The same scene as a libmss.World."""
        w = World(
            capacity=max(self.n, 1),
            spring_capacity=max(len(self.springs), 1),
            gravity=tuple(self.gravity),
            walls=self.walls,
            restitution=self.restitution,
            integrator=integrator,
            point_damping=self.point_damping,
            spring_damping=self.spring_damping,
            stiffness=self.stiffness,
        )
        for i in range(self.n):
            w.add_particle(
                float(self.positions[i, 0]),
                float(self.positions[i, 1]),
                mass=float(self.masses[i]),
                radius=float(self.radii[i]),
                nailed=bool(self.nailed[i]),
                vx=float(self.velocities[i, 0]),
                vy=float(self.velocities[i, 1]),
            )
        for s, (i, j) in enumerate(self.springs):
            w.add_spring(
                int(i),
                int(j),
                stiffness=None if self.derived[s] else float(self.stiffnesses[s]),
                rest_length=float(self.rest_lengths[s]),
            )
        return w

    # ---- physics shared by both engines -------------------------------------

    def effective_masses(self) -> np.ndarray:
        """m_eff of each spring (``effective_mass``)."""
        out = np.empty(len(self.springs))
        for s, (i, j) in enumerate(self.springs):
            out[s] = effective_mass(self.masses[i], self.masses[j], self.nailed[i], self.nailed[j])
        return out

    def omega_max(self) -> float:
        """Gershgorin bound on the highest angular frequency (docs/physics.md):
        omega_max^2 <= max_i (2 / m_i) sum_{springs at i} k."""
        ksum = np.zeros(self.n)
        for s, (i, j) in enumerate(self.springs):
            ksum[i] += self.stiffnesses[s]
            ksum[j] += self.stiffnesses[s]
        free = ~self.nailed
        if not free.any():
            return 0.0
        return float(np.sqrt(np.max(2.0 * ksum[free] / self.masses[free])))

    def energy(self, positions, velocities) -> dict:
        """libmss's energy definition (libmss/include/mss/types.h): kinetic and gravity over free
        particles, gravity potential -m g.x, spring 1/2 k (L - l)^2."""
        p = np.asarray(positions, float)
        v = np.asarray(velocities, float)
        free = ~self.nailed
        g = np.asarray(self.gravity, float)
        kin = 0.5 * float(np.sum(self.masses[free] * np.sum(v[free] ** 2, axis=1)))
        grav = -float(np.sum(self.masses[free] * (p[free] @ g)))
        if len(self.springs):
            d = p[self.springs[:, 1]] - p[self.springs[:, 0]]
            L = np.hypot(d[:, 0], d[:, 1])
            spr = 0.5 * float(np.sum(self.stiffnesses * (L - self.rest_lengths) ** 2))
        else:
            spr = 0.0
        return {"kinetic": kin, "gravity": grav, "spring": spr, "total": kin + grav + spr}


@dataclass
class JointParams:
    """What one spring became in Box2D (kept for checks and the report)."""

    spring: int
    length: float
    hertz: float
    damping_ratio: float
    m_eff: float


def _empty_kinds() -> np.ndarray:
    return np.zeros(0, dtype=np.int64)


def _empty_geometry() -> np.ndarray:
    return np.zeros((0, 5), dtype=np.float64)


@dataclass
class ContactSpec:
    """A libmss world's contacts, engine-neutral: what ``_contact_spec`` reads
    from a world, or what a caller builds by hand (with the ``add_*``
    methods, which take the arguments of libmss's ``World.add_segment``,
    ``add_circle`` and ``add_box``) to give a Scene contacts.

    collisions: particles collide with each other. groups: one int per
    particle (None: all 0); two particles of the same nonzero group never
    collide. kinds / geometry: the obstacles, as libmss's
    ``obstacle_kinds`` and ``obstacle_geometry`` (count, 5). friction mu and
    restitution e: the world's, for every pair and obstacle and for the walls
    (restitution None: the Scene's)."""

    collisions: bool = False
    groups: Optional[np.ndarray] = None
    kinds: np.ndarray = field(default_factory=_empty_kinds)
    geometry: np.ndarray = field(default_factory=_empty_geometry)
    friction: float = 0.0
    restitution: Optional[float] = None

    @property
    def obstacle_count(self) -> int:
        return len(self.kinds)

    @property
    def active(self) -> bool:
        """Whether any contact beyond the walls can happen."""
        return bool(self.collisions) or self.obstacle_count > 0

    def _add(self, kind: int, row) -> "ContactSpec":
        self.kinds = np.append(np.asarray(self.kinds, dtype=np.int64), int(kind))
        self.geometry = np.vstack([np.asarray(self.geometry, dtype=np.float64).reshape(-1, 5),
                                   np.asarray(row, dtype=np.float64).reshape(1, 5)])
        return self

    def add_segment(self, x0: float, y0: float, x1: float, y1: float, radius: float = 0.0) -> "ContactSpec":
        return self._add(OBSTACLE_SEGMENT, (x0, y0, x1, y1, radius))

    def add_circle(self, x: float, y: float, radius: float) -> "ContactSpec":
        return self._add(OBSTACLE_CIRCLE, (x, y, radius, 0.0, 0.0))

    def add_box(self, cx: float, cy: float, half_width: float, half_height: float,
                angle: float = 0.0) -> "ContactSpec":
        return self._add(OBSTACLE_BOX, (cx, cy, half_width, half_height, angle))


def _contact_spec(world) -> ContactSpec:
    """The contacts of a libmss.World, read with defaults so that a libmss
    without contacts (no ``collisions``, ``groups`` or obstacles) gives
    ContactSpec's: no particle collisions, no groups, no obstacles; the
    world's wall friction and restitution either way."""
    n = int(world.particle_count)
    groups = getattr(world, "groups", None)
    if groups is not None:
        groups = np.array(groups, dtype=np.int64).reshape(-1)[:n].copy()
        if not groups.any():
            groups = None
    count = int(getattr(world, "obstacle_count", 0) or 0)
    kinds, geometry = _empty_kinds(), _empty_geometry()
    if count:
        kinds = np.array(world.obstacle_kinds, dtype=np.int64).reshape(-1)[:count].copy()
        geometry = np.array(world.obstacle_geometry, dtype=np.float64).reshape(-1, 5)[:count].copy()
    return ContactSpec(
        collisions=bool(getattr(world, "collisions", False)),
        groups=groups,
        kinds=kinds,
        geometry=geometry,
        friction=float(getattr(world, "friction", 0.0)),
        restitution=float(world.restitution),
    )


def pile_positions(n: int, walls: Walls, radius: float, seed: int = 0) -> np.ndarray:
    """The contact pile's starting positions (tests/reference/test_ref_box2d_contacts.py
    and bench/contact_peers.py drop the same pile): n discs on a square grid of
    pitch 2.5 r from the floor of ``walls`` up, row by row from the left, each
    x jittered by up to 0.2 r (seeded) so the pile does not stack in columns.
    In the course's 2 x 2 m box with r = 0.02 m: 39 a row, so 300 discs fill
    7.7 rows (centres up to 0.40 m above the floor), 1000 fill 25.6 (1.3 m)."""
    xmin, ymin, xmax, _ = (float(v) for v in walls)
    pitch = 2.5 * float(radius)
    cols = int((xmax - xmin - 2.0 * radius) // pitch)
    if cols < 1:
        raise ValueError("the walls are narrower than one disc")
    i = np.arange(n)
    jitter = np.random.default_rng(seed).uniform(-0.2 * radius, 0.2 * radius, n)
    x = xmin + radius + 0.5 * pitch + (i % cols) * pitch + jitter
    y = ymin + radius + 0.5 * pitch + (i // cols) * pitch
    return np.column_stack([x, y])


def restitution_threshold(gravity: Sequence[float], h: float) -> float:
    """Box2D's restitution threshold for sub-step h: |g| h, the speed gravity
    gives in one sub-step, below which libmss makes an impact inelastic (a
    rest, walls.c). Box2D compares it with the normal approach speed at the
    start of its step (the speed restitution reverses), so a contact slower
    than one sub-step of free fall rests in both."""
    return math.hypot(float(gravity[0]), float(gravity[1])) * float(h)


class Box2DScene:
    """A Scene rebuilt in a pyb2d3 world, stepped like a libmss world.

    ``step(dt, substeps)`` is one Box2D step of dt with its own sub-step
    count (``substeps`` defaults to Box2D's 4); positions and velocities come
    back as float64 (n, 2) arrays in particle order.

    ``contacts``: the scene's particle collisions, groups and obstacles
    (ContactSpec). By default a libmss.World's own (``_contact_spec``), and
    none for a Scene. With any contact beyond the walls (``contacts.active``)
    the world's restitution threshold follows each step's sub-step,
    ``restitution_threshold(gravity, dt / substeps)``, unless the caller
    passes ``restitution_threshold`` itself; without, it stays 0 (the wall
    scenes, as before).
    """

    def __init__(self, scene: Scene, substeps: int = BOX2D_SUBSTEPS, contacts: Optional[ContactSpec] = None,
                 **world_settings):
        if isinstance(scene, Scene):
            self.scene = scene.copy()
            if contacts is None:
                contacts = ContactSpec()
        else:  # a libmss.World
            self.scene = Scene.from_libmss(scene)
            if contacts is None:
                contacts = _contact_spec(scene)
        sc = self.scene
        self.contacts = contacts
        self.substeps = int(substeps)
        self.world = make_world(sc.gravity, **world_settings)
        self._auto_threshold = contacts.active and "restitution_threshold" not in world_settings
        self._threshold_h = None
        self.bodies = []
        self.body_radii = np.empty(sc.n)
        self.body_masses = np.empty(sc.n)
        e = sc.restitution if contacts.restitution is None else float(contacts.restitution)
        material = surface_material(e, contacts.friction)
        mask = particle_mask(contacts.collisions, contacts.obstacle_count > 0)
        if contacts.groups is None:
            group_index = np.zeros(sc.n, dtype=np.int64)
        else:
            if len(contacts.groups) != sc.n:
                raise ValueError(f"{len(contacts.groups)} groups for {sc.n} particles")
            group_index = box2d_groups(contacts.groups)
        self.group_index = group_index
        for i in range(sc.n):
            x, y = (float(c) for c in sc.positions[i])
            if sc.nailed[i]:
                body = self.world.create_static_body(position=(x, y))
                self.body_radii[i] = 0.0
                self.body_masses[i] = math.inf
            else:
                body = self.world.create_dynamic_body(
                    position=(x, y),
                    linear_velocity=(float(sc.velocities[i, 0]), float(sc.velocities[i, 1])),
                    fixed_rotation=True,
                    enable_sleep=False,
                    linear_damping=sc.point_damping / float(sc.masses[i]),
                )
                sd, circle = particle_shape(sc.masses[i], sc.radii[i], material, mask, int(group_index[i]))
                body.create_shape(sd, circle)
                self.body_radii[i] = body_radius(sc.radii[i])
                self.body_masses[i] = body.mass
                check_body_mass(body, sc.masses[i])
            self.bodies.append(body)

        self.joints = []
        self.joint_params = []
        m_eff = sc.effective_masses()
        for s, (i, j) in enumerate(sc.springs):
            me = float(m_eff[s])
            hertz, zeta = spring_joint(float(sc.stiffnesses[s]), me, sc.spring_damping)
            length = float(sc.rest_lengths[s])
            jd = distance_joint_def(length, hertz, zeta, self.bodies[int(i)], self.bodies[int(j)])
            self.joints.append(self.world.create_distance_joint(jd))
            self.joint_params.append(JointParams(s, length, hertz, zeta, me))

        if sc.walls is not None:
            self._make_walls(sc.walls, material)
        self.obstacle_body = None
        self.obstacle_shapes = []
        if contacts.obstacle_count:
            self._make_obstacles(contacts.kinds, contacts.geometry, material)
        self.time = 0.0

    def _make_obstacles(self, kinds, geometry, material) -> None:
        """Every obstacle a shape of one static body at the origin, touching
        particles only (category ``CAT_OBSTACLE``)."""
        b2d = _b2d()
        body = self.world.create_static_body(position=(0.0, 0.0))
        sd = b2d.shape_def(density=0.0)
        sd.material = material
        sd.filter = b2d.make_filter(category_bits=CAT_OBSTACLE, mask_bits=CAT_PARTICLE)
        geometry = np.asarray(geometry, dtype=np.float64).reshape(-1, 5)
        for kind, row in zip(np.asarray(kinds).tolist(), geometry.tolist()):
            self.obstacle_shapes.append(body.create_shape(sd, obstacle_shape(kind, row)))
        self.obstacle_body = body

    def _make_walls(self, walls: Walls, material) -> None:
        xmin, ymin, xmax, ymax = walls
        t = WALL_THICKNESS
        cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
        hx, hy = 0.5 * (xmax - xmin), 0.5 * (ymax - ymin)
        b2d = _b2d()
        body = self.world.create_static_body(position=(0.0, 0.0))
        sd = b2d.shape_def(density=0.0)
        sd.material = material
        sd.filter = b2d.make_filter(category_bits=CAT_WALL, mask_bits=CAT_PARTICLE)
        boxes = [
            (hx + t, 0.5 * t, (cx, ymin - 0.5 * t)),  # floor
            (hx + t, 0.5 * t, (cx, ymax + 0.5 * t)),  # ceiling
            (0.5 * t, hy + t, (xmin - 0.5 * t, cy)),  # left
            (0.5 * t, hy + t, (xmax + 0.5 * t, cy)),  # right
        ]
        for bx, by, c in boxes:
            body.create_shape(sd, b2d.box(bx, by, center=c))
        self.wall_body = body

    # ---- the libmss-like surface --------------------------------------------

    def step(self, dt: float, substeps: Optional[int] = None) -> None:
        k = int(self.substeps if substeps is None else substeps)
        if self._auto_threshold:
            h = float(dt) / k
            if h != self._threshold_h:
                self.world.restitution_threshold = restitution_threshold(self.scene.gravity, h)
                self._threshold_h = h
        self.world.step(float(dt), k)
        self.time += dt

    @property
    def positions(self) -> np.ndarray:
        return np.array([tuple(b.position) for b in self.bodies], dtype=float).reshape(-1, 2)

    @property
    def velocities(self) -> np.ndarray:
        out = np.zeros((self.scene.n, 2))
        for i, b in enumerate(self.bodies):
            if not self.scene.nailed[i]:
                out[i] = tuple(b.linear_velocity)
        return out

    def energy(self) -> dict:
        return self.scene.energy(self.positions, self.velocities)

    @property
    def particle_count(self) -> int:
        return self.scene.n


def box2d_spring_mode(omega: float, zeta: float, h: float) -> dict:
    """Period and envelope decay rate of Box2D v3's soft distance-joint
    spring for one body on a static anchor (1-D along the joint axis), from
    the eigenvalues of one sub-step of its solver as read in its source:
    warm start (apply the accumulated impulse), solve (soft impulse), integrate
    position, relax (the soft impulse again), with b2MakeSoft's coefficients
        a1 = 2 zeta + h omega, a2 = h omega a1, bias = omega / a1,
        mass scale = a2 / (1 + a2), impulse scale = 1 / (1 + a2),
    and the impulse per step  -mass_scale m (Cdot + bias C) - impulse_scale J.
    State (C, v, J/m); gravity only shifts the equilibrium. At zeta = 0 the
    decay rate is ln(1 + (omega h)^2) / h ~ omega^2 h: twice backward Euler's,
    one for each of the two soft solves per sub-step."""
    a1 = 2.0 * zeta + h * omega
    a2 = h * omega * a1
    bias = omega / a1
    mass_scale = a2 / (1.0 + a2)
    impulse_scale = 1.0 / (1.0 + a2)

    def substep(state):
        C, v, j = state
        v = v + j  # warm start
        d = -mass_scale * (v + bias * C) - impulse_scale * j  # solve
        j, v = j + d, v + d
        C = C + h * v  # integrate positions
        d = -mass_scale * (v + bias * C) - impulse_scale * j  # relax
        j, v = j + d, v + d
        return np.array([C, v, j])

    M = np.column_stack([substep(e) for e in np.eye(3)])
    lam = np.linalg.eigvals(M)
    lam = lam[np.argmax(np.abs(lam.imag))]
    phase = abs(math.atan2(lam.imag, lam.real))
    return {"period": 2.0 * math.pi * h / phase, "omega": phase / h, "sigma": -math.log(abs(lam)) / h}

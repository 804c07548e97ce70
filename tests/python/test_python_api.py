# SPDX-License-Identifier: MIT
"""The public Python surface: names, defaults, settable parameters, builders, repr, docs and stubs."""

from __future__ import annotations

import ast
import inspect
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from libmss_helpers import FRAME, spring_lengths

import libmss


def test_world_defaults_are_the_courses_values() -> None:
    """World() with no arguments has the course's values, the C defaults (mss_default_world_def):
    1024 particles, 4096 springs, gravity (0, -9.8), walls (-1, -1, 1, 1), restitution 0.75,
    semi-implicit, no damping, K = 1."""
    w = libmss.World()
    assert (w.capacity, w.particle_capacity, w.spring_capacity) == (1024, 1024, 4096)
    assert w.gravity == (0.0, -9.8) and w.walls == (-1.0, -1.0, 1.0, 1.0) and w.has_walls is True
    assert (w.restitution, w.integrator, w.point_damping, w.spring_damping, w.stiffness) == (
        0.75, "semi_implicit", 0.0, 0.0, 1.0)
    assert (w.particle_count, w.spring_count) == (0, 0)
    assert libmss.World(10).spring_capacity == 40  # 4 x the particle capacity when only that is given
    assert libmss.World(10, spring_capacity=3).spring_capacity == 3
    assert libmss.World(walls=None).walls is None and libmss.World(walls=None).has_walls is False


def test_add_particle_defaults_and_index() -> None:
    """add_particle(x, y) gives the course's particle, 0.01 kg and radius 0.02 m
    (mss_default_particle_def, also libmss.DEFAULT_PARTICLE_MASS / _RADIUS); indices 0, 1, 2, ..."""
    w = libmss.World(5, walls=None)
    assert w.add_particle(0.5, -0.5) == 0
    assert w.add_particle(1.0, 2.0, mass=0.3, radius=0.1, nailed=True, vx=4.0, vy=5.0) == 1
    assert w.masses.tolist() == [0.01, 0.3] and w.radii.tolist() == [0.02, 0.1]
    assert (libmss.DEFAULT_PARTICLE_MASS, libmss.DEFAULT_PARTICLE_RADIUS) == (0.01, 0.02)
    assert w.nailed.tolist() == [False, True]
    # a nailed particle has zero velocity whatever it was given (the header: 'keeps ... zero velocity')
    assert w.velocities.tolist() == [[0.0, 0.0], [0.0, 0.0]]
    assert w.add_particle(0.0, 0.0, vx=4.0, vy=5.0) == 2
    assert w.velocities[2].tolist() == [4.0, 5.0]
    first = w.add_particles([[0.1, 0.1]]).start
    assert (w.masses[first], w.radii[first]) == (0.01, 0.02)


@pytest.mark.parametrize("name", ["semi_implicit", "euler", "verlet", "implicit", "rk4"])
def test_integrator_names_round_trip(name: str) -> None:
    """Every integrator is selectable by name and read back by the same name."""
    w = libmss.World(integrator=name)
    assert w.integrator == name
    w.integrator = "euler"
    w.integrator = name
    assert w.integrator == name


def test_modified_euler_is_an_alias_of_semi_implicit() -> None:
    """The report's 'modified Euler' is semi-implicit Euler: the alias selects it and the trajectories
    are bit-identical."""
    a = libmss.default_scene(integrator="modified_euler")
    b = libmss.default_scene(integrator="semi_implicit")
    assert a.integrator == "semi_implicit"
    for _ in range(120):
        a.step(FRAME)
        b.step(FRAME)
    assert a.positions.tobytes() == b.positions.tobytes()


def test_parameters_are_settable_and_read_back(scene: libmss.World) -> None:
    """Each parameter setter reaches C (mss_world_get_def reads it back)."""
    scene.stiffness = 2.5
    scene.point_damping = 0.01
    scene.spring_damping = 0.02
    scene.restitution = 0.3
    scene.walls = (-2.0, -1.5, 2.0, 1.5)
    scene.gravity = (0.5, -1.0)
    scene.contact_epsilon = 1e-4
    scene.drag_stiffness = 3.0
    scene.integrator = "rk4"
    assert (scene.stiffness, scene.point_damping, scene.spring_damping, scene.restitution) == (2.5, 0.01, 0.02, 0.3)
    assert scene.walls == (-2.0, -1.5, 2.0, 1.5) and scene.gravity == (0.5, -1.0)
    assert (scene.contact_epsilon, scene.drag_stiffness, scene.integrator) == (1e-4, 3.0, "rk4")
    scene.walls = None
    assert scene.walls is None and scene.inside_walls()


def test_add_particles_and_springs_vectorised(scene: libmss.World) -> None:
    """One call adds n particles (scalars broadcast, per-particle arrays taken as given) and one call
    m springs (None: rest length = current distance, k = K / l); both return index ranges. The
    default scene holds 5 particles and 4 springs, so the new ones start at indices 5 and 4."""
    assert (scene.particle_count, scene.spring_count) == (5, 4)
    xy = np.array([[0.0, 0.0], [0.3, 0.0], [0.3, 0.4]])
    ids = scene.add_particles(xy, velocities=np.ones((3, 2)), mass=[0.1, 0.2, 0.3], radius=0.01,
                              nailed=[True, False, False])
    assert ids == range(5, 8)
    assert np.array_equal(scene.positions[5:], xy)
    assert scene.masses[5:].tolist() == [0.1, 0.2, 0.3] and np.all(scene.radii[5:] == 0.01)
    assert scene.nailed[5:].tolist() == [True, False, False]
    springs = scene.add_springs([[5, 6], [6, 7], [5, 7]])
    assert springs == range(4, 7)
    np.testing.assert_allclose(scene.rest_lengths[4:], [0.3, 0.4, 0.5], rtol=1e-15)
    np.testing.assert_allclose(scene.stiffnesses[4:], 1.0 / np.array([0.3, 0.4, 0.5]), rtol=1e-15)
    more = scene.add_springs(np.array([[0, 5], [1, 6]], dtype=np.int32), stiffness=[5.0, 6.0], rest_length=0.2)
    assert more == range(7, 9)
    assert scene.stiffnesses[7:].tolist() == [5.0, 6.0] and scene.rest_lengths[7:].tolist() == [0.2, 0.2]
    assert scene.add_particles(np.zeros((0, 2))) == range(8, 8)
    assert scene.add_springs([]) == range(9, 9)


def test_add_spring_explicit_values(scene: libmss.World) -> None:
    """add_spring with an explicit stiffness and rest length stores them as given (not derived)."""
    s = scene.add_spring(0, 2, stiffness=3.0, rest_length=0.25)
    assert scene.stiffnesses[s] == 3.0 and scene.rest_lengths[s] == 0.25 and not scene.derived[s]
    scene.set_spring(s, rest_length=0.5)
    assert scene.rest_lengths[s] == 0.5 and scene.stiffnesses[s] == 1.0 / 0.5 and scene.derived[s]


def test_pick_returns_the_nearest_within_radius_or_none(scene: libmss.World) -> None:
    """pick: the nearest particle with distance <= radius, None when there is none. The default
    chain's particles sit at x = -0.3, -0.15, 0, 0.15, 0.3 on y = 0.6 (0.15 m apart, so a pick
    radius of 0.25 reaches two of them)."""
    assert scene.pick(0.07, 0.6, 0.25) == 2
    assert scene.pick(0.08, 0.6, 0.25) == 3
    assert scene.pick(0.0, -0.5, 0.25) is None
    # halfway between particles 0 and 1, each 0.075 m (the radius) away to rounding: one of them
    assert scene.pick(-0.225, 0.6, 0.075) in (0, 1)


def test_nail_unnail_toggle_remove_all(scene: libmss.World) -> None:
    """Nail edits set the flag (and zero the velocity of a newly nailed particle)."""
    scene.velocities[3] = (1.0, 2.0)
    scene.nail(3)
    assert scene.nailed[3] and np.all(scene.velocities[3] == 0.0)
    scene.unnail(3)
    assert not scene.nailed[3]
    scene.toggle_nail(4)
    assert scene.nailed[4]
    scene.remove_all_nails()
    assert not scene.nailed.any()


def test_backup_and_undo_restore_positions_and_velocities_only(scene: libmss.World) -> None:
    """Backup copies positions and velocities (not nails, not edges); undo restores them and keeps
    the backup for another undo (seed.md, keys B and U)."""
    assert not scene.has_backup
    for _ in range(30):
        scene.step(FRAME)
    scene.backup()
    saved_x, saved_v = scene.positions.copy(), scene.velocities.copy()
    for _ in range(30):
        scene.step(FRAME)
    scene.nail(4)
    scene.restore_backup()
    assert np.array_equal(scene.positions, saved_x)
    assert np.array_equal(scene.velocities[[i for i in range(5) if i != 4]],
                          saved_v[[i for i in range(5) if i != 4]])
    assert scene.nailed[4] and np.all(scene.velocities[4] == 0.0)  # nails stay, nailed keep v = 0
    scene.step(FRAME)
    scene.restore_backup()
    assert np.array_equal(scene.positions, saved_x) and scene.has_backup


def test_initialize_brings_back_the_default_scene(scene: libmss.World) -> None:
    """initialize (key I) restores the recorded initial scene: particles, springs, nails, parameters."""
    initial = scene.state_hash()
    for _ in range(60):
        scene.step(FRAME)
    scene.stiffness = 5.0
    scene.add_particle(0.0, 0.0)
    scene.toggle_nail(3)
    scene.restore_initial()
    assert scene.state_hash() == initial
    assert np.array_equal(scene.positions, libmss.default_scene().positions)
    assert scene.stiffness == 1.0 and scene.particle_count == 5


def test_energy_object(scene: libmss.World) -> None:
    """energy(): kinetic 0 at rest, gravity -m g . x over free particles (4 particles at y = 0.6:
    4 * 0.01 * 9.8 * 0.6), spring 0 at rest length, total their sum."""
    e = scene.energy()
    assert e.kinetic == 0.0
    assert abs(e.gravity - 4 * 0.01 * 9.8 * 0.6) <= 1e-12
    assert abs(e.spring) <= 1e-25
    assert e.total == e.kinetic + e.gravity + e.spring
    assert "kinetic=" in repr(e)


def test_repr_says_what_the_world_holds(scene: libmss.World) -> None:
    """repr names the counts, capacities, integrator, K, gravity and walls."""
    text = repr(scene)
    for part in ("5/1000 particles", "(1 nailed)", "4/4000 springs", "semi_implicit", "K=1", "walls=(-1.33333"):
        assert part in text
    scene.begin_drag(3, 0.0, 0.0)
    assert "dragging 3" in repr(scene)


def test_state_hash_is_deterministic() -> None:
    """Equal worlds hash equal and two runs of the same scene are bit-identical (determinism)."""
    a, b = libmss.default_scene(), libmss.default_scene()
    assert a.state_hash() == b.state_hash()
    for _ in range(100):
        a.step(FRAME, 4)
        b.step(FRAME, 4)
    assert a.state_hash() == b.state_hash()
    b.positions[3, 0] += 1e-15
    assert a.state_hash() != b.state_hash()


def test_max_stable_dt_of_the_default_scene() -> None:
    """Gershgorin on the chain: omega_max^2 = (2 / m) * 2 k = 4 (1 / 0.15) / 0.01 for the interior
    particles (k = K / l = 6.67 N/m), so omega_max = 51.6 rad/s and the semi-implicit limit
    2 / omega_max = 38.7 ms (omega_max h = 0.86 at one 60 Hz sub-step)."""
    w = libmss.default_scene()
    assert abs(w.omega_max() - math.sqrt(4.0 / 0.15 / 0.01)) <= 1e-9
    assert abs(w.max_stable_dt() - 2.0 / math.sqrt(4.0 / 0.15 / 0.01)) <= 1e-12
    w.integrator = "implicit"
    assert w.max_stable_dt() == math.inf


def test_chain_builder() -> None:
    """add_chain: n particles at start + i * spacing, n - 1 springs i-(i+1), the first nailed."""
    w = libmss.World(walls=None)
    ids = libmss.add_chain(w, 5, start=(0.0, 0.0), spacing=(0.0, -0.2), nail=(0, -1))
    assert ids.tolist() == [0, 1, 2, 3, 4]
    np.testing.assert_allclose(w.positions[:, 1], [0.0, -0.2, -0.4, -0.6, -0.8], atol=1e-15)
    assert w.springs.tolist() == [[0, 1], [1, 2], [2, 3], [3, 4]]
    assert w.nailed.tolist() == [True, False, False, False, True]
    assert np.all(w.masses == libmss.DEFAULT_PARTICLE_MASS) and np.all(w.radii == libmss.DEFAULT_PARTICLE_RADIUS)


def test_rope_builder_adds_bend_springs() -> None:
    """add_rope: segments + 1 particles evenly from start to end; structural i-(i+1) and, with bend,
    i-(i+2) springs: 2 segments - 1 in all."""
    w = libmss.World(walls=None)
    ids = libmss.add_rope(w, (-0.5, 0.5), (0.5, 0.5), 10)
    assert len(ids) == 11 and w.spring_count == 10 + 9
    np.testing.assert_allclose(spring_lengths(w)[:10], 0.1, rtol=1e-12)
    np.testing.assert_allclose(spring_lengths(w)[10:], 0.2, rtol=1e-12)
    assert w.nailed.tolist() == [True] + [False] * 10
    plain = libmss.World(walls=None)
    libmss.add_rope(plain, (0, 0), (1, 0), 4, bend=False, nail=())
    assert plain.spring_count == 4 and not plain.nailed.any()


@pytest.mark.parametrize("shear, bend, springs", [(False, False, 2 * 4 * 3 - 4 - 3), (True, False, 17 + 2 * 3 * 2),
                                                   (True, True, 17 + 12 + 4 * 1 + 2 * 3)])
def test_cloth_builder_spring_counts(shear: bool, bend: bool, springs: int) -> None:
    """add_cloth on 4 columns x 3 rows: structural 2 r c - r - c = 17, shear 2 (r - 1)(c - 1) = 12,
    bend r (c - 2) + c (r - 2) = 10; top corners nailed; rows go down from the origin."""
    w = libmss.World(walls=None)
    grid = libmss.add_cloth(w, 4, 3, origin=(-0.15, 0.5), spacing=0.1, shear=shear, bend=bend)
    assert grid.shape == (3, 4) and w.particle_count == 12
    assert w.spring_count == springs
    assert w.nailed[grid].tolist() == [[True, False, False, True], [False] * 4, [False] * 4]
    np.testing.assert_allclose(w.positions[grid[2, 3]], [0.15, 0.3], atol=1e-15)
    assert len(set(map(tuple, np.sort(w.springs, axis=1).tolist()))) == springs  # no duplicates


def test_cloth_hangs_without_blowing_up() -> None:
    """A 10 x 10 cloth (K = 1, c_p = 0.01) run 5 s at 60 Hz with auto sub-steps stays finite and
    inside the walls, and its top corners stay put."""
    w = libmss.World(200, walls=(-2.0, -2.0, 2.0, 2.0), point_damping=0.01)
    grid = libmss.add_cloth(w, 10, 10, origin=(-0.45, 0.9), spacing=0.1, bend=True)
    corners = w.positions[[grid[0, 0], grid[0, -1]]].copy()
    for _ in range(300):
        w.step(FRAME, "auto")
    assert np.all(np.isfinite(w.positions)) and w.inside_walls()
    assert np.array_equal(w.positions[[grid[0, 0], grid[0, -1]]], corners)


def test_builders_check_their_arguments() -> None:
    """Builders refuse empty shapes and nail indices outside the new particles."""
    w = libmss.World()
    with pytest.raises(ValueError):
        libmss.add_chain(w, 0)
    with pytest.raises(IndexError):
        libmss.add_chain(w, 3, nail=(3,))
    with pytest.raises(ValueError):
        libmss.add_cloth(w, 2, 2, nail="bottom")
    assert w.particle_count == 0


def test_python_m_libmss_reports_a_stable_run() -> None:
    """python -m libmss runs the default scene 10 s at 60 Hz, 1 sub-step, and says it stayed stable
    (exit code 0); at K = 10 it says it blew up (exit code 1), as item 7 of the specification."""
    ok = subprocess.run([sys.executable, "-m", "libmss"], capture_output=True, text=True, check=False)
    assert ok.returncode == 0, ok.stderr
    assert "stable: yes" in ok.stdout and "600 frames" in ok.stdout and "energy" in ok.stdout
    bad = subprocess.run([sys.executable, "-m", "libmss", "--stiffness", "10"], capture_output=True, text=True,
                         check=False)
    assert bad.returncode == 1 and "stable: no" in bad.stdout


PACKAGE = pathlib.Path(libmss.__file__).parent


def stub_names(path: pathlib.Path) -> dict:
    """Top-level names of a .pyi and the members of each class in it."""
    tree = ast.parse(path.read_text())
    names: dict = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) else n.target.id
                                for n in node.body if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            names[node.name] = set()
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = set()
    return names


def test_stubs_match_the_compiled_module() -> None:
    """_libmss.pyi lists exactly the public names of the compiled module and of World, and py.typed
    ships, so editors and mypy see the API."""
    from libmss import _libmss

    assert (PACKAGE / "py.typed").exists()
    stubs = stub_names(PACKAGE / "_libmss.pyi")
    module_names = {n for n in dir(_libmss) if not n.startswith("__") or n == "__version__"}
    stub_public = {n for n in stubs if n not in ("IntegratorName", "Walls", "ArrayLike")}
    assert stub_public == module_names
    world_members = {n for n in dir(_libmss.World) if not n.startswith("_")} | {"__init__"}
    # the stubs' other dunders (__copy__, __deepcopy__) are checked by test_python_signatures.py
    assert {n for n in stubs["World"] if not n.startswith("__") or n == "__init__"} == world_members


def test_every_public_name_has_a_docstring() -> None:
    """Docstrings on everything: the package, each public function and class, each World member."""
    assert libmss.__doc__
    for name in libmss.__all__:
        obj = getattr(libmss, name)
        if inspect.isclass(obj) or callable(obj):
            assert obj.__doc__, name
    for name, member in vars(libmss.World).items():
        if not name.startswith("_"):
            assert member.__doc__, name
    for name in ("kinetic", "gravity", "spring", "total"):
        assert getattr(libmss.Energy, name).__doc__

# SPDX-License-Identifier: MIT
"""Removing particles and springs, and picking a spring, from Python:
w.remove_particle(i), w.remove_spring(j) and w.pick_spring(x, y). The index
rule is mss.h's ("Removing"): what stays keeps its order. Expected values
come from the default chain's layout (particles 0..4 along y = 0.6, springs
j = (j, j + 1)), from the arrays read before a call, or from a world built
directly without the removed items."""

import numpy as np
import pytest

import libmss

DT = 1 / 60


def test_remove_a_middle_particle_moves_the_rest_down_in_order(scene):
    """Particle 2 goes with springs 1 (1-2) and 2 (2-3): particles 3, 4 become 2, 3 with their own
    state, spring 3 (3-4) becomes spring 1 (2-3) with its rest length and stiffness."""
    scene.set_spring(3, rest_length=0.2, stiffness=7.0)
    scene.step(DT, 2)
    x, v = scene.positions.copy(), scene.velocities.copy()
    rest, k = scene.rest_lengths.copy(), scene.stiffnesses.copy()
    before = scene.state_hash()
    removal = scene.remove_particle(2)
    particle_map, spring_map = removal  # a named tuple: unpacks too
    assert isinstance(removal, libmss.ParticleRemoval)
    assert isinstance(particle_map, np.ndarray) and particle_map.dtype == np.int32
    assert isinstance(spring_map, np.ndarray) and spring_map.dtype == np.int32
    assert removal.particle_map.tolist() == [0, 1, -1, 2, 3]
    assert removal.spring_map.tolist() == [0, -1, -1, 1]
    assert scene.particle_count == 4 and scene.spring_count == 2
    assert scene.springs.tolist() == [[0, 1], [2, 3]]
    kept = [0, 1, 3, 4]
    assert np.array_equal(scene.positions, x[kept]) and np.array_equal(scene.velocities, v[kept])
    assert scene.rest_lengths.tolist() == [rest[0], rest[3]]
    assert scene.stiffnesses.tolist() == [k[0], k[3]]
    after = scene.state_hash()
    scene.undo()
    assert scene.state_hash() == before
    scene.redo()
    assert scene.state_hash() == after


def test_remove_a_spring(scene):
    """Spring 1 goes, springs 2 and 3 move down by one, the particles stay bit for bit."""
    x = scene.positions.copy()
    before = scene.state_hash()
    spring_map = scene.remove_spring(1)
    assert isinstance(spring_map, np.ndarray) and spring_map.dtype == np.int32
    assert spring_map.tolist() == [0, -1, 1, 2]
    assert scene.springs.tolist() == [[0, 1], [2, 3], [3, 4]]
    assert np.array_equal(scene.positions, x)
    scene.add_spring(1, 2)  # the pair is free again
    scene.undo()
    scene.undo()
    assert scene.state_hash() == before


@pytest.mark.parametrize(
    "call,message",
    [
        (lambda w: w.remove_particle(5), "particle 5: the world has 5, numbered from 0"),
        (lambda w: w.remove_particle(-1), "particle -1: the world has 5, numbered from 0"),
        (lambda w: w.remove_spring(4), "spring 4: the world has 4, numbered from 0"),
        (lambda w: w.remove_spring(-1), "spring -1: the world has 4, numbered from 0"),
    ],
    ids=["particle=count", "particle=-1", "spring=count", "spring=-1"],
)
def test_a_bad_index_names_it_and_the_count_and_changes_nothing(scene, call, message):
    """The C message (mss_result_string) and the binding's note naming the index and the count;
    nothing recorded, the hash unchanged."""
    before, levels = scene.state_hash(), scene.history.undo_levels
    with pytest.raises(libmss.BadIndexError) as info:
        call(scene)
    assert str(info.value) == libmss.result_message(info.value.code) + " (" + message + ")"
    assert info.value.name == "MSS_ERR_BAD_INDEX"
    assert scene.state_hash() == before and scene.history.undo_levels == levels


def test_removals_are_refused_during_a_drag(scene):
    """StateError (MSS_ERR_DRAG_ACTIVE) for every removal, the anchor (the last particle) and the
    drag spring included; after end_drag the same call works."""
    scene.begin_drag(2, 0.0, 0.0)
    before = scene.state_hash()
    for call in (lambda: scene.remove_particle(2), lambda: scene.remove_particle(5), lambda: scene.remove_spring(4)):
        with pytest.raises(libmss.StateError) as info:
            call()
        assert info.value.name == "MSS_ERR_DRAG_ACTIVE"
    assert scene.state_hash() == before
    scene.end_drag()
    scene.remove_particle(2)
    assert scene.particle_count == 4


def test_removing_every_particle_leaves_a_valid_empty_world(scene):
    """Each removal of particle 0 of the chain takes its one spring; the empty world steps, and
    undoing every removal brings the chain back bit for bit."""
    scene.mark_initial()  # so that stepping the empty world changes no hash
    chain = scene.state_hash()
    for n in range(5, 0, -1):
        removal = scene.remove_particle(0)
        assert removal.particle_map.tolist() == [-1] + list(range(n - 1))
        assert scene.particle_count == n - 1 and scene.spring_count == max(n - 2, 0)
    assert scene.positions.shape == (0, 2) and scene.springs.shape == (0, 2)
    scene.step(DT)
    for _ in range(5):
        scene.undo()
    assert scene.state_hash() == chain


def test_stepping_after_a_removal_matches_a_world_built_without_it(scene):
    """The expected value is a world built directly from the kept particles' state and the kept
    springs' rest lengths (derived k): the same hash, and the same bits after 100 frames."""
    scene.step(DT, 2)
    kept = [0, 1, 3, 4]
    direct = libmss.World(**{row["name"]: getattr(scene, row["name"]) for row in libmss.SETTINGS})
    direct.add_particles(scene.positions[kept], velocities=scene.velocities[kept], nailed=[True, False, False, False])
    direct.add_springs([[0, 1], [2, 3]], rest_length=scene.rest_lengths[[0, 3]])
    direct.mark_initial()  # the scene recorded its initial scene at its first step
    scene.remove_particle(2)
    assert scene.state_hash() == direct.state_hash()
    for _ in range(100):
        scene.step(DT, 2)
        direct.step(DT, 2)
    assert np.array_equal(scene.positions, direct.positions)
    assert np.array_equal(scene.velocities, direct.velocities)


def test_pick_spring_nearest_tie_and_none():
    """Springs 0 (0,0)-(2,0) and 1 (0,1)-(2,1): distances exact in binary. None (as pick) when no
    segment is within the radius, whose default is pick's."""
    w = libmss.World(8, gravity=(0.0, 0.0), walls=None)
    w.add_particles([[0, 0], [2, 0], [0, 1], [2, 1]])
    w.add_springs([[0, 1], [2, 3]])
    assert w.pick_spring(1.0, 0.75, radius=0.5) == 1
    assert w.pick_spring(1.0, 0.5, radius=0.5) == 0  # a tie: the lower index
    assert w.pick_spring(1.0, 1.5, radius=0.5) == 1  # at the radius counts
    assert w.pick_spring(3.0, 0.0, radius=0.5) is None  # a segment, not a line
    assert w.pick_spring(1.0, 1.2) == 1 and w.pick_spring(1.0, 1.3) is None  # the default 0.25 m
    assert w.pick(9.0, 9.0) is None
    with pytest.raises(libmss.BadValueError):
        w.pick_spring(0.0, 0.0, radius=-1.0)
    with pytest.raises(libmss.BadValueError):
        w.pick_spring(float("nan"), 0.0)

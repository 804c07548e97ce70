# SPDX-License-Identifier: MIT
"""The edit history from Python: w.undo() / w.redo() undo and redo
every kind of edit bit for bit, many levels deep and between steps, while
w.backup() / w.restore_backup() keep the specification's meaning."""

import pytest

import libmss

DT = 1 / 60

EDITS = [
    ("add_particle", lambda w: w.add_particle(0.4, 0.2, mass=0.01, radius=0.02)),
    ("add_particles", lambda w: w.add_particles([[0.1, 0.1], [0.2, 0.1]])),
    ("add_spring", lambda w: w.add_spring(0, 2)),
    ("add_springs", lambda w: w.add_springs([[0, 3], [1, 4]])),
    ("set_spring", lambda w: w.set_spring(0, rest_length=0.3, stiffness=2.5)),
    ("remove_particle", lambda w: w.remove_particle(2)),
    ("remove_spring", lambda w: w.remove_spring(1)),
    ("nail", lambda w: w.nail(2)),
    ("unnail", lambda w: w.unnail(0)),
    ("toggle_nail", lambda w: w.toggle_nail(3)),
    ("remove_all_nails", lambda w: w.remove_all_nails()),
    ("stiffness", lambda w: setattr(w, "stiffness", 3.5)),
    ("point_damping", lambda w: setattr(w, "point_damping", 0.01)),
    ("spring_damping", lambda w: setattr(w, "spring_damping", 0.01)),
    ("gravity", lambda w: setattr(w, "gravity", (0.0, 0.0))),
    ("integrator", lambda w: setattr(w, "integrator", "euler")),
    ("walls", lambda w: setattr(w, "walls", None)),
    ("restitution", lambda w: setattr(w, "restitution", 0.5)),
    ("drag", lambda w: (w.begin_drag(4, 0.5, 0.5), w.step(DT), w.drag_to(0.6, 0.1), w.step(DT), w.end_drag())),
    ("initialize", lambda w: w.restore_initial()),
]


@pytest.mark.parametrize("name,edit", EDITS, ids=[e[0] for e in EDITS])
def test_every_edit_kind_is_undone_and_redone_exactly(name, edit):
    w = libmss.default_scene()
    w.step(DT, 2)
    if name == "initialize":
        w.add_particle(0.9, 0.9)  # something for initialize to take away
        w.step(DT)
    before = w.state_hash()
    levels = w.history.undo_levels
    edit(w)
    after = w.state_hash()
    assert after != before
    assert w.history.undo_levels == levels + 1
    w.undo()
    assert w.state_hash() == before
    w.redo()
    assert w.state_hash() == after


def test_many_levels_interleaved_with_steps():
    w = libmss.default_scene()
    w.step(DT)
    w.clear_history()
    hashes = []
    for k in range(120):
        w.step(DT, 1 + k % 3)
        hashes.append(w.state_hash())
        if k % 3 == 0:
            w.toggle_nail(1 + k % 4)
        elif k % 3 == 1:
            w.stiffness = 1.0 + 0.01 * k
        else:
            w.add_particle(-0.5 + 0.004 * k, 0.0, mass=0.01)
    assert w.history.undo_levels == 120
    for k in reversed(range(120)):
        w.undo()
        assert w.state_hash() == hashes[k]
    with pytest.raises(libmss.StateError, match="no recorded edit to undo"):
        w.undo()
    assert w.particle_count == 5


def test_redo_is_cleared_by_a_new_edit_and_backup_undo_keep_their_meaning():
    w = libmss.default_scene()
    w.step(DT)
    w.backup()
    w.nail(2)
    w.undo()
    assert w.history.redo_levels == 1
    w.nail(3)
    with pytest.raises(libmss.StateError, match="no undone edit to redo"):
        w.redo()
    # the specification's B / U: positions and velocities only, unchanged
    saved = w.positions.copy()
    w.step(DT, 5)
    w.restore_backup()
    assert w.positions.tobytes() == saved.tobytes()
    assert w.nailed[3]


def test_memory_stays_within_the_bound():
    w = libmss.default_scene()
    w.set_history_limits(10, 1 << 14)
    for k in range(100):
        w.add_particle(0.001 * k, 0.0)
        h = w.history
        assert h.bytes <= h.max_bytes == 1 << 14
        assert h.undo_levels + h.redo_levels <= 10
    w.set_history_limits(0, 0)
    w.nail(1)
    with pytest.raises(libmss.StateError):
        w.undo()
    with pytest.raises(libmss.BadValueError):
        w.set_history_limits(-1, 0)


def test_undo_is_refused_during_a_drag():
    w = libmss.default_scene()
    w.nail(3)
    w.begin_drag(4, 0.0, 0.0)
    with pytest.raises(libmss.StateError, match="drag"):
        w.undo()
    w.end_drag()
    w.undo()  # the drag
    w.undo()  # the nail
    assert not w.nailed[3]


def test_recording_off():
    w = libmss.default_scene()
    w.clear_history()
    w.history_recording = False
    w.nail(2)
    assert w.history.undo_levels == 0 and not w.history_recording
    w.history_recording = True
    w.nail(3)
    assert w.history.undo_levels == 1


def test_add_linked_particle_is_one_edit():
    """Issue 29 (the viewer's auto-attach, from Python): add_linked_particle(0, 0.5, 0.2) on the
    default chain (particles 1, 2, 3 at (-0.15, 0.6), (0, 0.6), (0.15, 0.6): 0.18, 0.1 and
    0.18 m away; the nail and particle 4 0.32 m away) returns (5, 3): the new index and three
    springs, to 1, 2 and 3, of rest length the distance; one undo() brings back the chain's
    hash. A negative radius or a particle on top of one raises BadValueError and changes
    nothing (the messages name the value)."""
    w = libmss.default_scene()
    before = w.state_hash()
    levels = w.history.undo_levels
    m = w.spring_count
    with pytest.raises(libmss.BadValueError, match="-1"):
        w.add_linked_particle(0.0, 0.5, -1.0)
    with pytest.raises(libmss.BadValueError, match="rest length 0"):
        w.add_linked_particle(0.0, 0.6, 0.2)
    assert w.state_hash() == before and w.history.undo_levels == levels
    assert w.add_linked_particle(0.0, 0.5, 0.2) == (5, 3)
    d13 = (0.15**2 + 0.1**2) ** 0.5
    assert w.springs[m:].tolist() == [[1, 5], [2, 5], [3, 5]]
    assert w.rest_lengths[m:] == pytest.approx([d13, 0.1, d13], rel=1e-12)
    assert w.history.undo_levels == levels + 1
    w.undo()
    assert w.state_hash() == before and w.particle_count == 5

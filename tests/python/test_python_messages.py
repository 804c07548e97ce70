# SPDX-License-Identifier: MIT
"""Errors that name the value: every exception the C library causes carries the C message of the
failed call, the same words as C's mss_world_last_error (World.last_error, for calls that change
the world) and mss_last_error (libmss.last_error(), this thread's last failure of any call). The
message is the code's sentence (libmss.result_message) and, in parentheses, what was refused; the
expected details come from the call's arguments and the default scene (5 particles, 4 springs,
particle 4 at (0.3, 0.6)), and match tests/c/test_messages.c."""

import math

import pytest

import libmss

WORLD_CASES = [
    (lambda w: w.nail(7), libmss.BadIndexError, "particle 7: the world has 5, numbered from 0"),
    (lambda w: w.set_spring(9, stiffness=1.0), libmss.BadIndexError, "spring 9: the world has 4, numbered from 0"),
    (lambda w: w.add_spring(-1, 2), libmss.BadIndexError,
     "spring 4: end particle -1: the world has 5, numbered from 0"),
    (lambda w: w.remove_particle(5), libmss.BadIndexError, "particle 5: the world has 5, numbered from 0"),
    (lambda w: w.add_particle(0.0, 0.0, mass=-1.0), libmss.BadValueError, "particle 5: mass -1"),
    (lambda w: w.add_spring(1, 0), libmss.BadValueError, "spring 4: particles 1 and 0 are joined already"),
    (lambda w: w.begin_drag(1, math.nan, 0.0), libmss.BadValueError, "the drag point (nan, 0)"),
    (lambda w: w.step(0.0, 1), libmss.BadValueError, "dt 0, substeps 1; MSS_MAX_SUBSTEPS is 1000000"),
    (lambda w: w.step(1 / 60, 2**31 - 1), libmss.BadValueError,
     f"dt {1 / 60!r}, substeps 2147483647; MSS_MAX_SUBSTEPS is 1000000"),
]


@pytest.mark.parametrize("call,kind,detail", WORLD_CASES,
                         ids=["nail", "set_spring", "add_spring", "remove", "mass", "duplicate", "drag", "dt",
                              "substeps"])
def test_a_refusal_raises_the_c_message_of_the_world(scene: libmss.World, call, kind, detail) -> None:
    """The exception text is World.last_error and libmss.last_error(), which name the value."""
    before = scene.state_hash()
    with pytest.raises(kind) as info:
        call(scene)
    text = str(info.value)
    assert text == libmss.result_message(info.value.code) + " (" + detail + ")"
    assert text == scene.last_error == libmss.last_error()
    assert scene.state_hash() == before


def test_a_success_keeps_the_last_message(scene: libmss.World) -> None:
    """As errno: the message stays until the next failure; a new world has none."""
    assert libmss.World().last_error == ""
    with pytest.raises(libmss.BadIndexError):
        scene.nail(7)
    scene.nail(1)
    assert scene.last_error.endswith("(particle 7: the world has 5, numbered from 0)")


@pytest.mark.parametrize(
    "call,detail",
    [
        (lambda: libmss.World(restitution=2.0), "restitution 2 is outside [0, 1]"),
        (lambda: libmss.World(stiffness=-1.0), "stiffness -1 must be > 0"),
        (lambda: libmss.load_text("hello\n"), None),
    ],
    ids=["create restitution", "create stiffness", "load_text"],
)
def test_calls_without_a_world_raise_the_thread_message(call, detail) -> None:
    """Creation and loading have no world: their text is libmss.last_error()."""
    with pytest.raises(libmss.Error) as info:
        call()
    assert str(info.value) == libmss.last_error()
    assert str(info.value).startswith(libmss.result_message(info.value.code))
    if detail is not None:
        assert str(info.value) == libmss.result_message(info.value.code) + " (" + detail + ")"


def test_a_setter_names_the_setting_and_the_value(scene: libmss.World) -> None:
    """A property is checked against the settings table before the world changes: the thread's
    message, the table's sentence."""
    with pytest.raises(libmss.BadValueError) as info:
        scene.restitution = 2
    assert str(info.value) == libmss.last_error()
    assert str(info.value).endswith("(restitution 2 is outside [0, 1])")


def test_a_reading_call_sets_only_the_thread_message(scene: libmss.World) -> None:
    """pick only reads the world (several threads may run it at once): libmss.last_error() has its
    message, World.last_error keeps the last failure that changed the world."""
    with pytest.raises(libmss.BadIndexError):
        scene.nail(7)
    with pytest.raises(libmss.BadValueError) as info:
        scene.pick(0.0, 0.0, radius=-1.0)
    assert str(info.value) == libmss.last_error()
    assert str(info.value).endswith("(pick at (0, 0) within radius -1: finite numbers, radius >= 0)")
    assert scene.last_error.endswith("(particle 7: the world has 5, numbered from 0)")

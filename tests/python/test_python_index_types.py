# SPDX-License-Identifier: MIT
"""Indices and counts are ints, numbers are real (issue 26, item 8): pybind11's own caster took
True as index 1 (`nail(True)` nailed particle 1), a float was refused with its generic
"incompatible function arguments", 2**63 with a TypeError while 2**31 gave BadIndexError, and
max_substeps=2**40 was reported as "max_substeps 2147483647"; numpy dropped the imaginary part
of complex input with only a ComplexWarning. Expected: TypeError naming the type and value for
a bool or a float; BadIndexError / BadValueError naming the number given when it does not fit;
TypeError naming the argument for complex input; numpy's integers still work."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import libmss


@pytest.mark.parametrize(("value", "named"), [(True, r"bool \(True\)"), (False, r"bool \(False\)"),
                                              (1.0, r"float \(1\.0\)"), (1 + 0j, r"complex \(\(1\+0j\)\)")])
def test_a_bool_float_or_complex_is_no_index(value, named) -> None:
    w = libmss.default_scene()
    before = w.state_hash()
    for call in (w.nail, w.remove_particle, w.toggle_nail, w.remove_spring):
        with pytest.raises(TypeError, match=f"an index or a count must be an int, not {named}"):
            call(value)
    assert w.state_hash() == before


@pytest.mark.parametrize("big", [2**31, 2**63, -(2**63) - 1])
def test_an_index_too_big_names_the_number_given(big) -> None:
    with pytest.raises(libmss.BadIndexError, match=f"index {big} does not fit in int32"):
        libmss.default_scene().remove_particle(big)


def test_max_substeps_too_big_names_the_number_given() -> None:
    with pytest.raises(libmss.BadValueError, match=f"max_substeps {2**40} does not fit in int32"):
        libmss.default_scene().step(1 / 60, "auto", max_substeps=2**40)


def test_numpy_integers_are_indices() -> None:
    w = libmss.default_scene()
    w.nail(np.int64(2))
    assert bool(w.nailed[2])


@pytest.mark.parametrize("call", ["positions", "velocities", "add_particles", "mass"])
def test_complex_input_is_refused_naming_the_argument(call) -> None:
    w = libmss.default_scene()
    before = w.state_hash()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning slips through either
        with pytest.raises(TypeError, match="must be real numbers, not complex"):
            if call == "add_particles":
                w.add_particles([[0.1 + 1j, 0.0]])
            elif call == "mass":
                w.add_particles([[0.1, 0.0]], mass=[0.01 + 0.5j])
            else:
                setattr(w, call, getattr(w, call) + 0j)
    assert w.state_hash() == before

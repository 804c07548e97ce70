# SPDX-License-Identifier: MIT
"""The reports of a world (solver_info(), auto_info(), history) are classes with typed, read-only
fields; the dict-style access of 0.2 still works for this release and warns."""

import re
import warnings

import pytest

import libmss


def test_fields_are_typed_and_read_only() -> None:
    """Expected: a step of the default scene on the automatic step reports its sub-steps (>= 1,
    the frame was stable) and an energy ratio (a float); an edit makes one undo level; a fresh
    implicit Euler step of it reports a converged solve of at least one iteration, within its cap.
    Assigning a field raises AttributeError."""
    w = libmss.default_scene()
    w.step(1 / 60, "auto")
    info = w.auto_info()
    assert isinstance(info, libmss.AutoInfo)
    assert isinstance(info.substeps, int) and info.substeps >= 1
    assert isinstance(info.energy_ratio, float)
    levels = w.history.undo_levels
    w.stiffness = 2.0
    h = w.history
    assert isinstance(h, libmss.HistoryInfo)
    assert h.undo_levels == levels + 1 and isinstance(h.recording, bool) and h.bytes <= h.max_bytes
    w.integrator = "implicit"
    w.step(1 / 60)
    s = w.solver_info()
    assert isinstance(s, libmss.SolverInfo) and s.converged is True
    assert 1 <= s.iterations <= s.max_iterations and isinstance(s.residual, float)
    with pytest.raises(AttributeError):
        h.undo_levels = 3  # type: ignore[misc]


def test_repr_names_every_field() -> None:
    """Expected: 'HistoryInfo(undo_levels=..., ..., recording=True)', each field once."""
    text = repr(libmss.default_scene().history)
    assert text.startswith("HistoryInfo(") and text.endswith(")")
    for field in ("undo_levels", "redo_levels", "max_levels", "bytes", "max_bytes", "recording"):
        assert len(re.findall(rf"(?<![a-z_]){field}=", text)) == 1


def test_dict_style_access_warns_and_gives_the_field() -> None:
    """Expected: info['substeps'] is info.substeps, with a DeprecationWarning naming the attribute;
    an unknown key raises KeyError."""
    w = libmss.default_scene()
    w.step(1 / 60, "auto")
    info = w.auto_info()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert info["substeps"] == info.substeps
    assert any(issubclass(c.category, DeprecationWarning) and ".substeps" in str(c.message) for c in caught)
    with pytest.raises(KeyError):
        info["no_such_field"]

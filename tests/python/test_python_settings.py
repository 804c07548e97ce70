# SPDX-License-Identifier: MIT
"""The settings table of the C library (MSS_SETTINGS_TABLE, exposed as libmss.SETTINGS) is the
one source of every world setting: each row must be a World() keyword and a property with the C
default, a keyword of the type stubs, a line of the scene file and a row of its documentation.
A row added to the table and missed by any of them fails here."""

from __future__ import annotations

import ast
import math
import pathlib

import pytest

import libmss

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = pathlib.Path(libmss.__file__).resolve().parent
NAMES = [row["name"] for row in libmss.SETTINGS]


def test_the_table_has_the_courses_values() -> None:
    """Spot checks of the table against the specification's course values (restitution 0.75,
    gravity (0, -9.8), K = 1, semi-implicit) and the documented capacities (1024, 4096)."""
    defaults = {row["name"]: row["default"] for row in libmss.SETTINGS}
    assert defaults["restitution"] == 0.75 and defaults["gravity"] == (0.0, -9.8)
    assert defaults["stiffness"] == 1.0 and defaults["integrator"] == "semi_implicit"
    assert (defaults["particle_capacity"], defaults["spring_capacity"]) == (1024, 4096)


@pytest.mark.parametrize("name", NAMES)
def test_every_setting_is_a_property_with_the_c_default(name: str) -> None:
    """World() reads back each row's default through the property of the same name."""
    row = next(r for r in libmss.SETTINGS if r["name"] == name)
    assert getattr(libmss.World(), name) == row["default"]
    assert getattr(libmss.World, name).__doc__


def value_other_than_default(row: dict) -> object:
    """A value inside the row's range that differs from its default."""
    d = row["default"]
    if row["kind"] == "bool":
        return not d
    if row["names"]:  # an enumeration: another of its names (the integrator: rk4)
        return "rk4" if row["name"] == "integrator" else next(n for n in row["names"] if n != d)
    if row["kind"] == "int":
        return d + 3
    if row["kind"] == "vec2":
        return (d[0] + 0.5, d[1] - 0.25)
    if row["kind"] == "box":
        return (d[0] - 0.5, d[1] - 0.5, d[2] + 0.5, d[3] + 0.5)
    if math.isinf(row["max"]):
        return d * 1.5 + 0.125
    return 0.5 * (row["min"] + row["max"]) + 0.0625


@pytest.mark.parametrize("name", NAMES)
def test_every_setting_is_a_keyword_a_property_and_survives_a_file(name: str) -> None:
    """World(name=v) sets it, the property reads v back, the scene file has the row's line, and
    loading the file gives v back (hex floats: the same bits)."""
    row = next(r for r in libmss.SETTINGS if r["name"] == name)
    v = value_other_than_default(row)
    w = libmss.World(**{name: v})
    assert getattr(w, name) == v
    text = w.scene_text()
    assert f"\n{name} " in text
    assert getattr(libmss.load_text(text), name) == v
    if not row["fixed"]:
        w2 = libmss.World()
        setattr(w2, name, v)
        assert getattr(w2, name) == v
        w2.undo()  # a setting change is one edit of the history
        assert getattr(w2, name) == row["default"]


def test_a_bad_value_names_the_setting_and_the_value() -> None:
    """The refusal comes from the table's check, with its sentence, and changes nothing."""
    w = libmss.World()
    before = w.state_hash()
    with pytest.raises(libmss.BadValueError, match=r"restitution 2 is outside \[0, 1\]"):
        w.restitution = 2
    with pytest.raises(libmss.BadValueError, match="stiffness -1 must be > 0"):
        libmss.World(stiffness=-1)
    with pytest.raises(TypeError, match="unexpected keyword argument 'restitutoin'"):
        libmss.World(restitutoin=0.5)
    assert w.state_hash() == before


def stub_init_keywords() -> list:
    tree = ast.parse((PACKAGE / "_libmss.pyi").read_text())
    world = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "World")
    init = next(n for n in world.body if isinstance(n, ast.FunctionDef) and n.name == "__init__")
    return [a.arg for a in init.args.kwonlyargs]


def test_the_stubs_list_every_setting_as_a_keyword_in_table_order() -> None:
    """_libmss.pyi's World.__init__ keywords are the table's rows, in order."""
    assert stub_init_keywords() == NAMES


def test_the_scene_format_documents_every_setting() -> None:
    """docs/scene-format.md has a row `name ...` in its settings table for each setting."""
    doc = (ROOT / "docs" / "scene-format.md").read_text()
    for name in NAMES:
        assert f"| `{name} " in doc, name


def test_step_without_a_count_steps_as_the_settings_say(tmp_path: pathlib.Path) -> None:
    """step(dt) with no count uses the world's `substeps` (3 here) and, with `auto_substeps` on,
    picks the count as step(dt, "auto") does. Expected: bit-identical positions to the explicit
    calls step(dt, 3) and step(dt, "auto") on a twin world, and a saved file reopens with both
    settings, so it steps the same way again."""
    w = libmss.default_scene()
    w.substeps = 3
    twin = libmss.default_scene()
    for _ in range(30):
        assert w.step(1 / 60) == 3
        twin.step(1 / 60, 3)
    assert w.positions.tobytes() == twin.positions.tobytes()
    w.auto_substeps = True
    w.stiffness = 400.0
    twin.stiffness = 400.0
    for _ in range(30):
        assert w.step(1 / 60) == twin.step(1 / 60, "auto")
    assert w.positions.tobytes() == twin.positions.tobytes()
    path = tmp_path / "steps.mss"
    w.save(str(path))
    again = libmss.load(str(path))
    assert (again.substeps, again.auto_substeps) == (3, True)

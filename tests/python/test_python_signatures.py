# SPDX-License-Identifier: MIT
"""Typed signatures: help(libmss.World) shows float, int, array-like and path types (no
pybind11 typing.SupportsFloat / SupportsInt / SupportsIndex spellings, no bare `object` for an
argument), and the stubs in _libmss.pyi name the same parameters, in the same order and with the
same keyword-only marker, as the compiled functions' signatures (the first line of each
docstring, which pybind11 writes from the C++ types)."""

import ast
import pathlib
import re

import pytest

import libmss
from libmss import _libmss

STUBS = pathlib.Path(libmss.__file__).parent / "_libmss.pyi"


def compiled_functions():
    """(qualified name, callable) of the module's functions and World's methods made in C++."""
    found = []
    for name, value in vars(_libmss).items():
        if callable(value) and type(value).__name__ == "builtin_function_or_method" and not name.startswith("_"):
            found.append((name, value))
    for name, value in vars(_libmss.World).items():
        if type(value).__name__ == "instancemethod" and (not name.startswith("_") or name in ("__init__", "__copy__", "__deepcopy__")):
            found.append((f"World.{name}", value))
    return found


def signature_of(name: str, function) -> str:
    first = function.__doc__.splitlines()[0]
    assert first.startswith(name.split(".")[-1] + "("), first
    return first


def parameters(signature: str):
    """The parameter names of a pybind11 signature line, '*' for the keyword-only marker."""
    inside = signature[signature.index("(") + 1 : signature.rindex(") ->")]
    names, depth, current = [], 0, ""
    for char in inside + ",":
        if char in "[(":
            depth += 1
        elif char in "])":
            depth -= 1
        if char == "," and depth == 0:
            names.append(current.strip().split(":")[0].split("=")[0].strip())
            current = ""
        else:
            current += char
    return [n for n in names if n and n != "self" and not n.startswith("**")]


def stub_parameters():
    tree = ast.parse(STUBS.read_text())
    stubs = {}

    def args_of(node):
        a = node.args
        names = [x.arg for x in a.posonlyargs + a.args if x.arg != "self"]
        if a.kwonlyargs:
            names += ["*"] + [x.arg for x in a.kwonlyargs]
        return names

    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            stubs[node.name] = args_of(node)
        elif isinstance(node, ast.ClassDef) and node.name == "World":
            for member in node.body:
                if isinstance(member, ast.FunctionDef) and not any(
                    isinstance(d, ast.Attribute) and d.attr == "setter" for d in member.decorator_list
                ):
                    stubs.setdefault(f"World.{member.name}", args_of(member))
    return stubs


FUNCTIONS = compiled_functions()


@pytest.mark.parametrize("name,function", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_signatures_read_as_python_types(name: str, function) -> None:
    signature = signature_of(name, function)
    assert "Supports" not in signature, signature
    # every argument has a type other than object (self of __deepcopy__ included)
    assert not re.search(r": object\b", signature), signature


@pytest.mark.parametrize("name,function", [f for f in FUNCTIONS if f[0] != "World.__init__"],
                         ids=[n for n, _ in FUNCTIONS if n != "World.__init__"])
def test_the_stubs_name_the_same_parameters(name: str, function) -> None:
    stubs = stub_parameters()
    assert name in stubs, f"{name} is missing from _libmss.pyi"
    assert stubs[name] == parameters(signature_of(name, function))

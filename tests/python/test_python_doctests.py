# SPDX-License-Identifier: MIT
"""The docstrings' examples run as doctests: every module of the libmss package (but __main__,
which runs the command line) through doctest's finder, and the compiled core's docstrings (the
module's functions, its classes, and every method and property of each class), which the finder
does not see, parsed one by one. Each docstring with examples is one test; the examples' output
is what the docstring promises."""

import doctest
import importlib
import inspect
import pkgutil

import numpy as np
import pytest

import libmss
from libmss import _libmss

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _package_tests():
    finder = doctest.DocTestFinder()
    names = ["libmss"] + [m.name for m in pkgutil.iter_modules(libmss.__path__, "libmss.") if m.name != "libmss.__main__"]
    for name in names:
        for test in finder.find(importlib.import_module(name)):
            if test.examples:
                yield test


def _compiled_tests():
    parser = doctest.DocTestParser()
    objects = []
    for name, value in vars(_libmss).items():
        if name.startswith("__"):
            continue
        objects.append((name, value))
        if inspect.isclass(value):
            for member, attribute in vars(value).items():
                objects.append((f"{name}.{member}", attribute))
    for name, value in objects:
        doc = getattr(value, "__doc__", None)
        if isinstance(doc, str) and ">>>" in doc:
            yield parser.get_doctest(doc, {"libmss": libmss, "np": np}, f"libmss._libmss.{name}", None, 0)


TESTS = {test.name: test for test in [*_package_tests(), *_compiled_tests()]}


def test_the_examples_are_found() -> None:
    """The finder reaches the pure-Python modules and the compiled core alike."""
    assert {"libmss", "libmss.box2d", "libmss._libmss.World.step", "libmss._libmss.World.last_error"} <= set(TESTS)


@pytest.mark.parametrize("name", sorted(TESTS))
def test_docstring_examples(name: str) -> None:
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    report = []
    runner.run(TESTS[name], out=report.append)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, "".join(report)

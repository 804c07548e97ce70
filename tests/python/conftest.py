# SPDX-License-Identifier: MIT
"""pytest configuration for the Python tests of libmss.

Run from the repository root after installing the package:
    .venv/bin/pip install .
    .venv/bin/python -m pytest tests/python
"""

from __future__ import annotations

import pytest

import libmss


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "install: builds the package from the source tree with pip (slow: about half a minute)",
    )


@pytest.fixture
def scene() -> libmss.World:
    """The specification's default scene (a horizontal chain of 5, particle 0 nailed, held out from the nail)."""
    return libmss.default_scene()

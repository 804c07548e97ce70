# SPDX-License-Identifier: MIT
"""One version: libmss/include/mss/base.h writes it (MSS_VERSION_MAJOR, _MINOR, _PATCH); the
Python package's metadata, libmss.__version__ (the C library's mss_version_string()), CMake's
project() and the CHANGELOG's top entry must all say the same. (The Debian package's version is
checked by tests/install/check_deb.sh.)"""

import importlib.metadata
import pathlib
import re

import libmss

ROOT = pathlib.Path(__file__).resolve().parents[2]


def header_version() -> str:
    text = (ROOT / "libmss/include/mss/base.h").read_text()
    parts = [re.search(rf"^#define MSS_VERSION_{p} ([0-9]+)$", text, re.M) for p in ("MAJOR", "MINOR", "PATCH")]
    assert all(parts), "base.h lost a version line"
    return ".".join(m.group(1) for m in parts if m)


def test_python_package_and_c_library_carry_the_header_version() -> None:
    """Expected: the header's three numbers, joined by dots, in the installed metadata and in
    __version__ (which the extension takes from mss_version_string())."""
    want = header_version()
    assert libmss.__version__ == want
    assert importlib.metadata.version("libmss") == want


def test_changelog_top_entry_is_the_header_version() -> None:
    """Expected: the first '## ' heading of CHANGELOG.md starts with the header's version."""
    heading = next(line for line in (ROOT / "CHANGELOG.md").read_text().splitlines() if line.startswith("## "))
    assert heading.split()[1] == header_version(), heading


def test_cmake_reads_the_version_from_the_header() -> None:
    """Expected: CMakeLists.txt's project() takes its VERSION from base.h (no number of its own)."""
    text = (ROOT / "CMakeLists.txt").read_text()
    assert "project(mss VERSION ${MSS_VERSION}" in text
    assert "libmss/include/mss/base.h" in text
    assert not re.search(r"project\(mss VERSION [0-9]", text)

# SPDX-License-Identifier: MIT
"""One licence, MIT, stated everywhere a user or a packager looks: LICENSE at the root, the
`license` field of pyproject.toml and so the installed package's metadata (PEP 639:
License-Expression and the licence file in the wheel), a line in the README, and an SPDX line
(`SPDX-License-Identifier: MIT`, https://spdx.org/licenses/MIT.html) in the header of every
source file. (The Debian package's copyright file is checked by tests/install/check_deb.sh.)"""

from __future__ import annotations

import importlib.metadata
import os
import pathlib
import re
import subprocess
import tomllib


ROOT = pathlib.Path(__file__).resolve().parents[2]
SPDX = "SPDX-License-Identifier: MIT"

# what counts as a source file: C, C++, Python (stubs too), CMake, shell, pkg-config templates
SOURCE = re.compile(r"(\.(c|h|cpp|hpp|py|pyi|sh|cmake|cmake\.in|pc\.in)|(^|/)CMakeLists\.txt)$")
SHELL_SCRIPTS = {"run.sh", ".ci/run"}  # executable scripts without a suffix


def source_files() -> list[str]:
    """The repository's own files: git ls-files (nothing a build or a venv left behind), or where
    git is not at hand (the wheel check's PATH) the tree without hidden, build and output
    folders (.ci kept)."""
    try:
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
        names = out.splitlines()
    except (OSError, subprocess.CalledProcessError):
        names = []
        for folder, dirs, files in os.walk(ROOT):
            dirs[:] = [d for d in dirs if (not d.startswith(".") or d == ".ci") and not d.startswith("build")
                       and d not in ("dist", "out", "__pycache__") and not d.endswith(".egg-info")]
            names += [os.path.relpath(os.path.join(folder, f), ROOT).replace(os.sep, "/") for f in files]
    return [f for f in names if SOURCE.search(f) or f in SHELL_SCRIPTS]


def test_licence_file_is_mit_with_the_authors_copyright() -> None:
    """Expected: the MIT licence's title, the copyright line of the libmss authors (2026) and its
    permission notice, as in https://opensource.org/license/mit."""
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License\n")
    assert "Copyright (c) 2026 the libmss authors\n" in text
    assert "Permission is hereby granted, free of charge, to any person obtaining a copy" in text
    assert 'THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND' in text


def test_pyproject_declares_mit_and_the_licence_file() -> None:
    """Expected: license = "MIT" (an SPDX expression, PEP 639) and license-files = ["LICENSE"]."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT"
    assert project["license-files"] == ["LICENSE"]


def test_installed_package_metadata_says_mit() -> None:
    """Expected: the installed distribution's METADATA (from the wheel) carries
    License-Expression: MIT and License-File: LICENSE, and the file itself is in the wheel with
    the root's text."""
    meta = importlib.metadata.metadata("libmss")
    assert meta["License-Expression"] == "MIT"
    assert meta.get_all("License-File") == ["LICENSE"]
    files = importlib.metadata.files("libmss") or []
    licence = [f for f in files if f.name == "LICENSE"]
    assert len(licence) == 1, f"the installed package holds {len(licence)} LICENSE files"
    assert licence[0].read_text() == (ROOT / "LICENSE").read_text()


def test_readme_names_the_licence() -> None:
    """Expected: a line of README.md saying the project is under the MIT licence, in LICENSE."""
    readme = (ROOT / "README.md").read_text()
    assert re.search(r"^.*MIT licence.*`LICENSE`.*$", readme, re.M), "README.md names no licence"


def test_every_source_file_has_the_spdx_line_in_its_header() -> None:
    """Expected: `SPDX-License-Identifier: MIT` in the first two lines of each C, C++, Python,
    CMake and shell file (the second after a #! line)."""
    files = source_files()
    assert len(files) > 150, f"only {len(files)} source files listed"
    missing = [f for f in files if not any(SPDX in line for line in (ROOT / f).read_text().splitlines()[:2])]
    assert missing == [], f"no SPDX line in {missing}"

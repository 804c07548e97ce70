# SPDX-License-Identifier: MIT
"""The package as pip installs it: the Python package (never the C folder libmss/), numpy its only
runtime dependency, the compiled module, the stubs and py.typed inside it.

The first test reads the installed distribution's metadata (fast). The second (marker `install`,
about 20-60 s) makes a fresh virtual environment, runs a plain `pip install <repository>` in it
(an isolated build: scikit-build-core, pybind11 and numpy come from the package index) and uses the
result. Deselect it with `-m "not install"` when iterating.
"""

from __future__ import annotations

import ast
import importlib.metadata
import pathlib
import subprocess
import venv

import pytest

import libmss

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_installed_distribution_is_the_python_package_with_numpy_only() -> None:
    """Metadata of the installed libmss: version = the C library's (mss_version_string), the only
    unconditional requirement is numpy, and its files are the Python package with the extension,
    stubs and py.typed, and no C sources (wheel.packages is set explicitly in pyproject.toml)."""
    dist = importlib.metadata.distribution("libmss")
    assert dist.version == libmss.__version__
    runtime = [r for r in (dist.requires or []) if "extra ==" not in r]
    assert len(runtime) == 1 and runtime[0].startswith("numpy")
    files = {str(f) for f in dist.files or []}
    assert {"libmss/__init__.py", "libmss/py.typed", "libmss/_libmss.pyi", "libmss/__main__.py"} <= files
    assert any(f.startswith("libmss/_libmss") and f.endswith((".so", ".pyd")) for f in files)
    assert not [f for f in files if f.endswith((".c", ".h", ".cpp", "CMakeLists.txt"))]
    package = pathlib.Path(libmss.__file__).resolve().parent
    assert package != ROOT / "libmss"  # not the C folder of the source tree
    assert package == pathlib.Path(str(dist.locate_file("libmss/__init__.py"))).resolve().parent


@pytest.mark.install
def test_fresh_virtual_environment_pip_install_works(tmp_path: pathlib.Path) -> None:
    """`pip install .` from a brand-new venv compiles the C sources into the extension and the
    package runs the default scene (one frame of semi-implicit Euler moves particle 1 down by
    g h^2 = 9.8 / 3600 m, from rest; see the free-fall closed form) with numpy as its only dependency."""
    env = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True).create(env)
    python = env / "bin" / "python"
    install = subprocess.run([str(python), "-m", "pip", "install", "--quiet", str(ROOT)],
                             capture_output=True, text=True, check=False)
    assert install.returncode == 0, install.stdout + install.stderr
    script = (
        "import importlib.metadata as m, libmss\n"
        "w = libmss.default_scene()\n"
        "y0 = w.positions[1, 1]\n"
        "w.step(1 / 60)\n"
        "print(y0 - w.positions[1, 1])\n"
        "print(sorted(d.metadata['Name'].lower() for d in m.distributions()))\n"
    )
    run = subprocess.run([str(python), "-c", script], capture_output=True, text=True, check=False, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    drop, names = run.stdout.splitlines()
    assert abs(float(drop) - 9.8 / 3600) <= 1e-12
    installed = set(ast.literal_eval(names)) - {"pip", "setuptools", "wheel"}
    assert installed == {"libmss", "numpy"}

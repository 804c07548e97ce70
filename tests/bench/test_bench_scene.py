# SPDX-License-Identifier: MIT
"""One benchmark grid: the scene bench/grid.c builds in C is the scene
libmss.benchmark_grid builds in Python, bit for bit.

libmss.benchmark_grid (bindings/libmss/_scenes.py) is the definition; the C
program keeps its own builder so that `build/bench/mss-bench-grid 10 100` runs
on its own. `mss-bench-grid N --write-scene FILE` saves the world it would
time; the file must equal the Python world's scene_text() character for
character, and scene files hold every double exactly (C99 hex floats,
docs/scene-format.md), so equal text is the same world to the last bit.

The C programs come from $MSS_BENCH_BIN or build/bench, as in
test_bench_smoke.py."""

from __future__ import annotations

import itertools
import json
import os
import subprocess
from pathlib import Path

import pytest

import libmss
from libmss._scenes import BENCHMARK_GRID_FRAME_DT, BENCHMARK_GRID_SUBSTEPS, benchmark_grid

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("MSS_BENCH_BIN", ROOT / "build" / "bench"))
GRID = BIN / "mss-bench-grid"

# every integrator, by the core's names
CANONICAL = list(libmss.INTEGRATORS)


def c_scene(tmp_path: Path, n: int, *options: str) -> str:
    assert GRID.exists(), f"{GRID} is missing: build the C benchmarks (cmake --build build)"
    path = tmp_path / f"grid-{n}.mss"
    subprocess.run([str(GRID), str(n), *options, "--write-scene", str(path)], check=True, timeout=60)
    return path.read_text()


@pytest.mark.parametrize("n", [2, 3, 10, 57])
def test_default_grid_is_the_same_in_c_and_python(tmp_path, n):
    assert c_scene(tmp_path, n) == benchmark_grid(n).scene_text()


@pytest.mark.parametrize("damping, walls", list(itertools.product([True, False], repeat=2)))
def test_damping_and_walls_variants_are_the_same(tmp_path, damping, walls):
    options = ([] if damping else ["--no-damping"]) + (["--walls"] if walls else [])
    assert c_scene(tmp_path, 7, *options) == benchmark_grid(7, damping=damping, walls=walls).scene_text()


@pytest.mark.parametrize("integrator", CANONICAL)
def test_every_integrator_is_the_same(tmp_path, integrator):
    text = c_scene(tmp_path, 4, "--integrator", integrator)
    assert text == benchmark_grid(4, integrator=integrator).scene_text()
    assert f"\nintegrator {integrator}\n" in text


def test_c_and_python_step_to_the_same_position():
    """What bench/run.py checks before it times anything, at the smallest size:
    the bottom-left particle after 60 frames, from the C program and from
    Python, equal bit for bit (the C program steps 1 untimed + 59 frames)."""
    n, frames = 10, 60
    out = subprocess.run([str(GRID), str(n), "--runs", "1", "--frames", str(frames - 1), "--json"],
                         check=True, capture_output=True, text=True, timeout=60).stdout
    c_position = json.loads(out.strip().splitlines()[-1])["position"]
    w = benchmark_grid(n)
    for _ in range(frames):
        w.step(BENCHMARK_GRID_FRAME_DT, BENCHMARK_GRID_SUBSTEPS)
    assert [float(v) for v in w.positions[(n - 1) * n]] == c_position

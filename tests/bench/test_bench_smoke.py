"""Smoke test of the benchmark suite: bench/run.py --quick at the smallest size,
into a temporary directory. It checks the shape of what the suite writes
(every section, table and plot), never a time.

The C programs come from $MSS_BENCH_BIN or build/bench (./run.sh test builds
them first)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("MSS_BENCH_BIN", ROOT / "build" / "bench"))
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    for exe in ("mss-bench-grid", "mss-bench-triad"):
        assert (BIN / exe).exists(), f"{BIN / exe} is missing: build the C benchmarks (cmake --build build)"
    out = tmp_path_factory.mktemp("bench")
    proc = subprocess.run(
        [sys.executable, str(ROOT / "bench" / "run.py"), "--quick", "--bin", str(BIN), "--out", str(out),
         "--raw", str(out / "raw.json")],
        capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return out, proc


def table_rows(md: str, header_start: str) -> list:
    """The data rows of the first table whose header starts with header_start."""
    lines = md.splitlines()
    for i, line in enumerate(lines):
        if line.startswith(header_start):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip("|").split("|")])
            return rows
    raise AssertionError(f"no table starting {header_start!r}")


def test_writes_report_and_plots(quick_run):
    out, _ = quick_run
    md = (out / "benchmarks.md").read_text()
    for section in ("## Goals", "## 1. Throughput", "## 2. Cost breakdown", "## 3. Work-precision",
                    "### spring", "### chain", "### bounce", "## 4. Stability map"):
        assert section in md
    for name in ("throughput", "wp-spring", "wp-chain", "wp-bounce", "stability"):
        png = out / "img" / f"bench-{name}.png"
        assert png.read_bytes()[:8] == PNG, png
        assert f"img/bench-{name}.png" in md


def test_throughput_table_has_every_peer(quick_run):
    out, _ = quick_run
    md = (out / "benchmarks.md").read_text()
    rows = table_rows(md, "| grid | springs | peer |")
    peers = [r[2] for r in rows]
    for peer in ("libmss (C)", "libmss (Python)", "numpy (bincount)", "Box2D (pyb2d3)", "triad bound"):
        assert peers.count(peer) == 1, peers
    for r in rows:
        assert r[0] == "10 x 10" and r[1] == "180"
        assert float(r[4]) > 0 and float(r[5]) >= 1.0 and float(r[6]) > 0  # min, spread, us/frame
        assert re.fullmatch(r"1|[0-9.]+x", r[7])
    assert re.fullmatch(r"[0-9.]+x", rows[0][8])  # libmss against the triad bound


def test_physics_check_passes(quick_run):
    out, _ = quick_run
    rows = table_rows((out / "benchmarks.md").read_text(), "| grid | C == Python")
    assert rows and rows[0][1] == "yes"
    numpy_rel = float(re.search(r"\(([-+0-9.e]+)\)", rows[0][2]).group(1))
    box2d_rel = float(re.search(r"\(([-+0-9.e]+)\)", rows[0][3]).group(1))
    assert numpy_rel < 1e-6  # same float64 arithmetic, another summation order
    assert box2d_rel < 0.1  # another engine (float32, soft springs), same scene


def test_breakdown_work_precision_and_stability_tables(quick_run):
    out, _ = quick_run
    md = (out / "benchmarks.md").read_text()
    variants = [r[1] for r in table_rows(md, "| grid | variant |")]
    assert variants == ["no damping, no walls", "damping", "walls", "damping + walls"]
    wp = table_rows(md, "| engine | integrator | sub-steps |")
    integrators = {r[1] for r in wp}
    assert integrators == {"euler", "semi_implicit", "verlet", "implicit", "rk4", "box2d"}
    stab = table_rows(md, "| integrator | sub-steps | largest stable K")
    assert {r[0] for r in stab} == {"euler", "semi_implicit", "verlet", "implicit", "rk4"}
    goals = table_rows(md, "| goal | target |")
    assert len(goals) >= 4 and all(r[3].startswith(("yes", "no")) for r in goals)


def test_progress_goes_to_stderr(quick_run):
    _, proc = quick_run
    assert "throughput 10x10" in proc.stderr and "wrote" in proc.stderr

# SPDX-License-Identifier: MIT
"""Smoke test of the benchmark suite: bench/run.py --quick at the smallest size,
into a temporary directory, with the same build as its own --baseline-bin. It
checks the shape of what the suite writes (every section, table and plot),
never a time. The peers of optional packages (warp-lang, numba, pymunk) either
run or say in their row that they are not available; a test below removes
them to check the second case.

The C programs come from $MSS_BENCH_BIN or build/bench (./run.sh test builds
them first)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from libmss._scenes import BENCHMARK_GRID_SUBSTEPS

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("MSS_BENCH_BIN", ROOT / "build" / "bench"))
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    for exe in ("mss-bench-grid", "mss-bench-triad", "mss-bench-divider", "mss-bench-history"):
        assert (BIN / exe).exists(), f"{BIN / exe} is missing: build the C benchmarks (cmake --build build)"
    out = tmp_path_factory.mktemp("bench")
    proc = subprocess.run(
        [sys.executable, str(ROOT / "bench" / "run.py"), "--quick", "--bin", str(BIN), "--out", str(out),
         "--raw", str(out / "raw.json"), "--baseline-bin", str(BIN)],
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


OPTIONAL = ("warp (CPU graph)", "warp (Launch replay)", "numba (serial)", "numba (parallel", "pymunk (Chipmunk2D)")


def test_throughput_table_has_every_peer(quick_run):
    out, _ = quick_run
    md = (out / "benchmarks.md").read_text()
    rows = table_rows(md, "| grid | springs | peer |")
    peers = [r[2] for r in rows]
    for peer in ("libmss (C)", "libmss (C), baseline", "libmss (Python)", "numpy (bincount)", "Box2D (pyb2d3)",
                 "triad bound"):
        assert peers.count(peer) == 1, peers
    for peer in OPTIONAL:  # numba (parallel) names its thread count
        assert sum(p.startswith(peer) for p in peers) == 1, peers
    for r in rows:
        assert r[0] == "10 x 10" and r[1] == "180"
        if r[7].startswith("not available"):  # an optional package missing: its row says so
            assert r[2].startswith(OPTIONAL) and r[4] == "-", r
            continue
        assert float(r[4]) > 0 and float(r[5]) >= 1.0 and float(r[6]) > 0  # min, spread, us/frame
        assert re.fullmatch(r"1|[0-9.]+x", r[7])
    assert re.fullmatch(r"[0-9.]+x", rows[0][8])  # libmss against the triad bound


def test_optional_peers_physics_check(quick_run):
    out, _ = quick_run
    rows = table_rows((out / "benchmarks.md").read_text(), "| grid | peer | frames | max difference")
    assert len(rows) == len(OPTIONAL) and all(r[1].startswith(OPTIONAL) for r in rows)
    for r in rows:
        assert r[4].startswith(("bit for bit", "passes", "not available")), r


def test_before_and_after_table(quick_run):
    out, _ = quick_run
    rows = table_rows((out / "benchmarks.md").read_text(), "| grid | libmss (C) us / frame: min | baseline")
    assert len(rows) == 1 and rows[0][0] == "10 x 10"
    assert float(rows[0][3]) > 0 and rows[0][5] == "yes"  # the same build: the same bits


def test_divider_floor_is_reported_and_below_libmss(quick_run):
    """The spring loop's floor (mss-bench-divider: one float64 square root
    and division per spring) is in the report, and it is a floor: libmss (C)
    does that pair and more for every spring, so its time per spring-substep
    at the quick size is at least the floor (a floor above it would time
    something else than the pair's throughput)."""
    out, _ = quick_run
    raw = json.loads((out / "raw.json").read_text())
    floor = min(raw["divider"]["seconds_per_pair"])
    tp = raw["throughput"]["10"]
    c = min(tp["samples"]["c"]) / (tp["springs"] * BENCHMARK_GRID_SUBSTEPS)  # seconds per frame -> per spring-substep
    assert 0 < floor <= c, (floor, c)
    assert f"{1e9 * floor:.2f} ns per spring" in (out / "benchmarks.md").read_text()


def test_threads_and_gil_sections(quick_run):
    out, _ = quick_run
    md = (out / "benchmarks.md").read_text()
    assert "## 5. Threads" in md and "## 6. Two Python threads (the GIL)" in md
    threads = md.split("## 5. Threads", 1)[1].split("## 6.", 1)[0]
    if "not available in this build" not in threads:
        rows = table_rows(threads, "| grid | peer | frames per run | us / frame, 1 thread")
        assert rows and all(re.fullmatch(r"[0-9.]+x", r[6]) for r in rows)
        assert all(r[7].startswith(("yes", "positions and velocities bit for bit")) for r in rows), rows
    gil = table_rows(md, "| pair | frames | one after the other")
    assert [r[0].split(" ")[0] for r in gil] == ["step,", "step,", "save", "load"]
    assert all(re.fullmatch(r"[0-9.]+x", r[5]) for r in gil)
    goals = [r[0] for r in table_rows(md, "| goal | target |")]
    assert any("two Python threads" in g for g in goals)


def test_missing_packages_degrade(monkeypatch):
    """With warp, numba and pymunk unimportable, each optional peer gives a
    reason instead of an engine (what run.py prints in its row)."""
    monkeypatch.syspath_prepend(str(ROOT / "bench"))
    for mod in ("warp", "numba", "pymunk"):
        monkeypatch.setitem(sys.modules, mod, None)  # import raises ImportError
    import peers
    import run

    monkeypatch.setattr(peers, "_NUMBA_FUNCS", None)
    engines, missing, _ = run.build_optional(peers.Grid(3))
    assert engines == {}
    assert set(missing) == set(run.OPTIONAL)
    for name, dist in (("warp", "warp-lang"), ("warp_launch", "warp-lang"), ("numba", "numba"),
                       ("numba_par", "numba"), ("pymunk", "pymunk")):
        assert missing[name].startswith(f"not available: {dist} not installed"), missing[name]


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
    assert variants == ["no damping, no walls", "damping", "walls", "damping + walls", "damping, flush_subnormals off",
                        "damping, energy guard off"]  # the guard's cost (issue 29)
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


ROLLOUT_PEERS = ("libmss.rollout, threads=1", "libmss.rollout, threads=0 (all cores)",
                 "libmss.rollout, threads=0, the whole batch", "C++ loop of mss_world_step", "numpy, one world at a time",
                 "Python loop of World.step", "numba (serial)", "numba (parallel", "warp (CPU, one launch per frame)")


def check_rollouts_section(md: str) -> None:
    """Section 8 (bench/rollouts.py): for both batches a row per peer (the whole batch's row where
    the others time part of it), with numbers or the reason it did not run; every peer that ran
    passes the same-physics check; the goals say yes, no or not measured."""
    assert "## 8. Rollouts: many worlds at once" in md
    a, b = md.split("## 8. Rollouts: many worlds at once", 1)[1].split("**(b)", 1)
    for name, part in (("random", a), ("default", b)):
        rows = table_rows(part, "| batch | peer | timed |")
        assert len(rows) in (8, 9) and all(r[0] == name for r in rows), rows
        for r in rows:
            assert sum(r[1].startswith(p) for p in ROLLOUT_PEERS) == 1, r
            if r[2] == "-":
                assert r[8].startswith("not available"), r
                continue
            assert int(r[2]) > 0 and float(r[3]) > 0 and float(r[5]) >= 1.0 and float(r[6]) > 0, r
            assert float(r[7]) > 0 and re.fullmatch(r"-|\(?[0-9.e+]+x.*", r[8]), r
        checks = table_rows(part, "| batch | peer | trajectories | max difference")
        assert checks and all(c[5] in ("bit for bit", "passes") for c in checks), checks
    goals = table_rows(b, "| rollout goal | target |")
    assert len(goals) == 9 and all(g[3].startswith(("yes", "no", "not measured")) for g in goals), goals  # 8 and Dask


def test_rollouts_section(quick_run):
    out, _ = quick_run
    check_rollouts_section((out / "benchmarks.md").read_text())
    assert "rollouts" in json.loads((out / "raw.json").read_text())


def test_rollouts_alone_replaces_only_its_section(tmp_path):
    """bench/run.py --only rollouts --quick into a benchmarks.md holding a section before it and an
    old section 8: the section before is kept as it was, the old section 8 is replaced, once."""
    before = "# Benchmarks\n\n## 7. Guarantees\n\nkept as it was\n\n## 8. Rollouts: many worlds at once\n\nold\n"
    (tmp_path / "benchmarks.md").write_text(before)
    proc = subprocess.run([sys.executable, str(ROOT / "bench" / "run.py"), "--only", "rollouts", "--quick", "--out",
                           str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-4000:]
    md = (tmp_path / "benchmarks.md").read_text()
    assert md.startswith("# Benchmarks\n\n## 7. Guarantees\n\nkept as it was\n\n## 8. Rollouts")
    assert md.count("## 8. Rollouts") == 1 and "\nold\n" not in md
    assert "*Measured in a run of its own*" in md
    check_rollouts_section(md)


def check_contacts_section(md: str) -> None:
    """Section 9 (bench/contacts.py): the cloth's two rows with a time and a ratio (1.00x for no
    contact), a broad-phase row per size, the pile table with a row per N, and the goals saying
    yes or no."""
    assert "## 9. Contacts" in md
    part = md.split("## 9. Contacts", 1)[1]
    cloth = table_rows(part, "| cloth | ms per frame | ratio |")
    assert [r[0] for r in cloth] == ["no contact", "self-contact and the circle"], cloth
    assert cloth[0][2] == "1.00x" and all(float(r[1].split()[0]) > 0 for r in cloth), cloth
    scaling = table_rows(part, "| N | ns per particle-sub-step |")
    assert scaling and all(int(r[0]) > 0 and float(r[1].split()[0]) > 0 for r in scaling), scaling
    ratios = table_rows(part, "| N | Box2D / libmss | pymunk / libmss |")
    assert ratios and all(re.fullmatch(r"n/a|[0-9.]+x", c) for r in ratios for c in r[1:]), ratios
    obstacles = table_rows(part, "| obstacles | ms per frame | over one obstacle | contacts |")
    assert [int(r[0]) for r in obstacles] == [1, 10] and obstacles[0][2] == "1.00x", obstacles
    goals = table_rows(part, "| goal | target | measured | met |")
    assert len(goals) >= 2 and all(g[3] == "yes" or g[3].startswith("no") for g in goals), goals


def test_contacts_section(quick_run):
    out, _ = quick_run
    check_contacts_section((out / "benchmarks.md").read_text())
    assert "contacts" in json.loads((out / "raw.json").read_text())


def test_edits_section(quick_run):
    """Section 10 (bench/edits.py): a row per cloth size with the two times (seconds > 0), their
    ratio and the history's bytes; the baseline's table (the run's --baseline-bin is this same
    build, which holds mss-bench-history); the goal saying yes or no."""
    out, _ = quick_run
    md = (out / "benchmarks.md").read_text()
    assert "## 10. Edits: what the history costs" in md
    part = md.split("## 10. Edits", 1)[1]
    rows = table_rows(part, "| cloth | calls | history off, s |")
    assert [r[0] for r in rows] == ["100 x 100"], rows
    assert int(rows[0][1]) == 100 * 100 + 2 * 100 * 99, rows
    assert all(float(r[2].split()[0]) > 0 and float(r[3].split()[0]) > 0 for r in rows), rows
    assert re.fullmatch(r"[0-9.]+x", rows[0][4]), rows
    base = table_rows(part, "| cloth | history off, s | history on, s | on / off | bytes after the build |")
    assert [r[0] for r in base] == ["100 x 100"], base
    goals = table_rows(part, "| goal | target | measured | met |")
    assert len(goals) == 1 and (goals[0][3] == "yes" or goals[0][3].startswith("no")), goals
    assert "edits" in json.loads((out / "raw.json").read_text())

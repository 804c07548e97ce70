# SPDX-License-Identifier: MIT
"""Section 10 of the benchmarks: what the edit history costs a program that
builds a scene by single calls (mss-bench-history, bench/history.c): an
n x n cloth, one mss_world_add_particle or mss_world_add_spring call each,
with the history off and on (its defaults), interleaved run by run; then one
step, where the history takes one snapshot for the deltas of the build.
With a baseline directory holding an older build's mss-bench-history, the
same program linked to that library is timed too (at the small sizes only:
an older history may be quadratic)."""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import time
from pathlib import Path
from typing import Callable, List, Optional

import goals_table

HEADING = "## 10. Edits: what the history costs"
SIZES = [100, 316, 1000]
QUICK_SIZES = [100]
BASELINE_SIZES = [100]
GOAL_RATIO = 2.0  # history on over off, at the largest size


def run_program(program: Path, side: int, runs: int) -> dict:
    out = subprocess.run([str(program), str(side), "--runs", str(runs), "--json"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def measure(bindir: Path, quick: bool, progress: Callable[[str], None], runs: Optional[int] = None,
            baseline: Optional[Path] = None) -> dict:
    t0 = time.perf_counter()
    runs = runs or (2 if quick else 5)
    res: dict = {"quick": quick, "runs": runs, "load_start": os.getloadavg()[0], "sizes": {}, "baseline": None}
    for side in QUICK_SIZES if quick else SIZES:
        progress(f"edits: a {side} x {side} cloth by single calls, history off and on, {runs} runs")
        res["sizes"][side] = run_program(bindir / "mss-bench-history", side, runs)
    if baseline is not None and (baseline / "mss-bench-history").exists():
        res["baseline"] = {"dir": baseline.resolve().name, "sizes": {}}
        for side in BASELINE_SIZES:
            progress(f"edits: the baseline's {side} x {side} cloth")
            res["baseline"]["sizes"][side] = run_program(baseline / "mss-bench-history", side, runs)
    res["load_end"] = os.getloadavg()[0]
    res["elapsed_s"] = time.perf_counter() - t0
    res["goals"] = goals(res)
    return res


def _median(v: List[float]) -> float:
    return statistics.median(v)


def goals(res: dict) -> List[dict]:
    side = max(res["sizes"])
    r = res["sizes"][side]
    ratio = _median(r["on"]["seconds"]) / _median(r["off"]["seconds"])
    return [{"goal": f"a {side} x {side} cloth built by single calls, history on over off",
             "target": f"at most {GOAL_RATIO:g}x", "measured": f"{ratio:.2f}x", "met": ratio <= GOAL_RATIO}]


def _s(v: List[float]) -> str:
    return f"{_median(v):.4g} [{min(v):.4g}, {max(v):.4g}]"


def _mb(b: int) -> str:
    return f"{b / 1e6:.3g} MB" if b >= 1e5 else f"{b / 1e3:.3g} kB"


def write_section(w: Callable[[str], None], res: dict) -> None:
    w(HEADING)
    w("")
    w("bench/edits.py with mss-bench-history (bench/history.c)"
      + (" in **--quick** mode: a smoke test, not a measurement" if res["quick"] else "")
      + f"; load average {res['load_start']:.2f} at the start, {res['load_end']:.2f} at the end; "
      f"{res['elapsed_s']:.0f} s.")
    w("")
    w("An n x n cloth built by single calls (n^2 `mss_world_add_particle` and 2 n (n - 1) "
      "`mss_world_add_spring`), with the edit history off (`mss_world_set_history_limits(w, 0, 0)`) and on "
      f"(its defaults: 256 levels, 64 MiB), {res['runs']} runs each, interleaved; seconds for the build, "
      "median [min, max]; the history's bytes after the build and after the first step (where it takes one "
      "snapshot of the scene for the levels of the build, or drops them when that snapshot does not fit its "
      "bound).")
    w("")
    w("| cloth | calls | history off, s | history on, s | on / off | bytes after the build | after a step |")
    w("|---|---|---|---|---|---|---|")
    for side, r in res["sizes"].items():
        ratio = _median(r["on"]["seconds"]) / _median(r["off"]["seconds"])
        w(f"| {side} x {side} | {r['particles'] + r['springs']} | {_s(r['off']['seconds'])} | "
          f"{_s(r['on']['seconds'])} | {ratio:.2f}x | {_mb(r['on']['bytes_built'])} | "
          f"{_mb(r['on']['bytes_stepped'])} |")
    if res["baseline"]:
        w("")
        w(f"The same program linked to the baseline's library (`--baseline-bin` directory `{res['baseline']['dir']}`), "
          "in the same run:")
        w("")
        w("| cloth | history off, s | history on, s | on / off | bytes after the build |")
        w("|---|---|---|---|---|")
        for side, r in res["baseline"]["sizes"].items():
            ratio = _median(r["on"]["seconds"]) / _median(r["off"]["seconds"])
            w(f"| {side} x {side} | {_s(r['off']['seconds'])} | {_s(r['on']['seconds'])} | {ratio:.0f}x | "
              f"{_mb(r['on']['bytes_built'])} |")
    w("")
    goals_table.write(w, res["goals"])

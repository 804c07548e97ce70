# SPDX-License-Identifier: MIT
"""Python call overhead of World.step against the same step called from C++.

Scene: the benchmark grid of docs/benchmarks.md at 10 x 10 (libmss.benchmark_grid(10), defined in
bindings/libmss/_scenes.py: 180 structural springs, spring damping, no walls), stepped in its
frames of 1/60 s with 4 sub-steps, semi-implicit Euler.

Timings per run, interleaved, each over `--calls` frames:
  python  a Python loop calling w.step(1/60, 4)
  c       libmss._libmss._step_loop: the same mss_world_step calls made from C++ (no Python between)
  auto    a Python loop calling w.step(1/60, "auto") (mss_world_step_auto; it may pick fewer sub-steps)
  tiny    the same two loops on a world of one free particle, where the C work is a few ns, so the
          difference is the per-call overhead without the grid's noise on top
The overhead is python - c per call. Prints the minimum, median and maximum over `--runs` runs;
these machines are noisy, so compare numbers from one run of this script only.

    .venv/bin/python bench/python_overhead.py [--calls 20000] [--runs 7]
"""

from __future__ import annotations

import argparse
import gc
import statistics
import time

import numpy as np

import libmss
from libmss import _libmss
from libmss._scenes import BENCHMARK_GRID_FRAME_DT as DT
from libmss._scenes import BENCHMARK_GRID_SUBSTEPS as SUBSTEPS
from libmss._scenes import benchmark_grid

N = 10


def throughput_scene() -> libmss.World:
    return benchmark_grid(N)


def tiny_world() -> libmss.World:
    w = libmss.World(1, walls=None)
    w.add_particle(0.0, 0.0)
    return w


def time_python(w: libmss.World, calls: int, substeps: object) -> float:
    step = w.step
    start = time.perf_counter()
    for _ in range(calls):
        step(DT, substeps)
    return (time.perf_counter() - start) / calls


def time_c(w: libmss.World, calls: int, substeps: int = SUBSTEPS) -> float:
    start = time.perf_counter()
    _libmss._step_loop(w, DT, substeps, calls)
    return (time.perf_counter() - start) / calls


def time_attribute(w: libmss.World, calls: int) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        w.particle_count
    return (time.perf_counter() - start) / calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=20000, help="frames per timing (default 20000)")
    parser.add_argument("--runs", type=int, default=7, help="interleaved runs (default 7)")
    args = parser.parse_args()

    # Same physics first: the Python loop and the C++ loop must give bit-identical worlds.
    a, b = throughput_scene(), throughput_scene()
    for _ in range(600):
        a.step(DT, SUBSTEPS)
    _libmss._step_loop(b, DT, SUBSTEPS, 600)
    assert a.state_hash() == b.state_hash(), "python and C loops disagree"
    chosen = throughput_scene().step(DT, "auto")

    worlds = {name: throughput_scene() for name in ("python", "c", "auto", "attr")}
    worlds.update({name: tiny_world() for name in ("tiny_python", "tiny_c")})
    samples: dict = {name: [] for name in worlds}
    gc.disable()
    try:
        for _ in range(args.runs):
            samples["python"].append(time_python(worlds["python"], args.calls, SUBSTEPS))
            samples["c"].append(time_c(worlds["c"], args.calls))
            samples["auto"].append(time_python(worlds["auto"], args.calls, "auto"))
            samples["attr"].append(time_attribute(worlds["attr"], args.calls))
            samples["tiny_python"].append(time_python(worlds["tiny_python"], args.calls, 1))
            samples["tiny_c"].append(time_c(worlds["tiny_c"], args.calls, 1))
    finally:
        gc.enable()
    overhead = [p - c for p, c in zip(samples["python"], samples["c"])]
    tiny_overhead = [p - c for p, c in zip(samples["tiny_python"], samples["tiny_c"])]
    for w in worlds.values():
        assert np.all(np.isfinite(w.positions))

    def row(label: str, values: list) -> str:
        us = [v * 1e6 for v in values]
        return f"{label:<46} {min(us):8.3f} {statistics.median(us):8.3f} {max(us):8.3f}"

    print(f"libmss {libmss.__version__}: {N} x {N} grid, {2 * N * (N - 1)} springs, dt = {DT:.6g} s, "
          f"{SUBSTEPS} sub-steps; {args.runs} runs x {args.calls} calls")
    print(f"{'per call, microseconds':<46} {'min':>8} {'median':>8} {'max':>8}")
    print(row(f"w.step(dt, {SUBSTEPS}) from Python", samples["python"]))
    print(row(f"mss_world_step(w, dt, {SUBSTEPS}) from C++", samples["c"]))
    print(row("  difference, per run", overhead))
    print(row(f"w.step(dt, 'auto') from Python (picks n = {chosen})", samples["auto"]))
    print(row("1 particle: w.step(dt, 1) from Python", samples["tiny_python"]))
    print(row("1 particle: mss_world_step(w, dt, 1) from C++", samples["tiny_c"]))
    print(row("  difference = Python call overhead, per run", tiny_overhead))
    print(row("w.particle_count (a bare pybind11 call)", samples["attr"]))
    best_c = min(samples["c"])
    best_overhead = statistics.median(tiny_overhead)
    print(f"grid: min(python) - min(c) = {(min(samples['python']) - best_c) * 1e6:.3f} us; "
          f"median call overhead {best_overhead * 1e6:.3f} us = {best_overhead / best_c:.1%} of the C step; "
          f"C cost per spring-substep {best_c / (SUBSTEPS * 2 * N * (N - 1)) * 1e9:.2f} ns")


if __name__ == "__main__":
    main()

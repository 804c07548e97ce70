# SPDX-License-Identifier: MIT
"""Does libmss let two Python threads work at once? (the GIL benchmark)

Two worlds, the benchmark grid (libmss.benchmark_grid) at 100 x 100 and at
316 x 316, each stepped for its frames (60 Hz, 4 sub-steps) in two Python
threads at once, against the same two one after the other in one thread.
The ratio is (one after the other) / (at once), wall-clock: about 1.0 while
World.step holds the GIL, up to the ideal (t_a + t_b) / max(t_a, t_b) when it
releases it (the goal is >= 1.7x). Two pairs:

  same frames   both worlds N frames: the 316 x 316 world has ten times the
                springs, so even a perfect release gives only about 1.1x
  equal work    the 100 x 100 world as many more frames as a short
                calibration run says it takes less time per frame, so both
                threads have about the same work and the ideal is about 2x

and the same for World.save of the 316 x 316 world to two files, and
libmss.load of two such files. Runs interleaved (one after the other, then at
once, then the next pair), `--runs` times; minimum and spread over the runs.
Each world carries on from run to run. On a machine with other work running,
the "at once" times suffer first: compare the ratios of one run.

    .venv/bin/python bench/gil.py [--frames 50] [--runs 5]

bench/run.py runs the same (measure()) for docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Callable, Dict, List

import libmss
from libmss._scenes import BENCHMARK_GRID_FRAME_DT as DT
from libmss._scenes import BENCHMARK_GRID_SUBSTEPS as SUBSTEPS
from libmss._scenes import benchmark_grid

SIZES = (100, 316)
SAVE_SIZE = 316


def _stepper(world: libmss.World, frames: int) -> Callable[[], float]:
    def job() -> float:
        step = world.step
        t0 = time.perf_counter()
        for _ in range(frames):
            step(DT, SUBSTEPS)
        return time.perf_counter() - t0

    return job


def one_after_the_other(jobs: List[Callable[[], float]]) -> Dict[str, object]:
    t0 = time.perf_counter()
    each = [job() for job in jobs]
    return {"wall": time.perf_counter() - t0, "each": each}


def at_once(jobs: List[Callable[[], float]]) -> Dict[str, object]:
    each = [0.0] * len(jobs)
    barrier = threading.Barrier(len(jobs) + 1)

    def run(i: int) -> None:
        barrier.wait()
        each[i] = jobs[i]()

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(jobs))]
    for t in threads:
        t.start()
    barrier.wait()
    t0 = time.perf_counter()
    for t in threads:
        t.join()
    return {"wall": time.perf_counter() - t0, "each": each}


def _pair(name: str, jobs: List[Callable[[], float]], runs: int, progress) -> dict:
    seq, par, ideal = [], [], []
    for r in range(runs):
        progress(f"GIL {name}: round {r + 1}/{runs}")
        a = one_after_the_other(jobs)
        b = at_once(jobs)
        seq.append(a["wall"])
        par.append(b["wall"])
        ideal.append(sum(a["each"]) / max(a["each"]))
    return {"name": name, "sequential": seq, "threads": par, "ideal": ideal,
            "ratio": min(seq) / min(par)}


def measure(frames: int = 50, runs: int = 5, progress=lambda msg: None, save_size: int = SAVE_SIZE) -> dict:
    """The pairs of the module docstring; seconds of wall-clock time per run.
    save_size: the grid saved and loaded (bench/run.py --quick uses a smaller one)."""
    worlds = {n: benchmark_grid(n) for n in SIZES}
    for w in worlds.values():
        w.step(DT, SUBSTEPS)  # the untimed first frame
    springs = {n: worlds[n].spring_count for n in SIZES}
    # per-frame cost of each world (the best of three short runs), for the equal-work pair
    calib = max(frames // 5, 2)
    per_frame = {n: min(_stepper(worlds[n], calib)() for _ in range(3)) / calib for n in SIZES}
    scale = max(per_frame[SIZES[1]] / per_frame[SIZES[0]], 1.0)
    frames_equal = {SIZES[0]: max(round(frames * scale), 1), SIZES[1]: frames}
    out = {"frames": frames, "frames_equal_work": frames_equal, "springs": springs, "per_frame_s": per_frame,
           "gil_released_by_step": None, "pairs": []}
    out["pairs"].append(dict(_pair("step, same frames", [_stepper(worlds[n], frames) for n in SIZES], runs,
                                   progress), frames={n: frames for n in SIZES}))
    out["pairs"].append(dict(_pair("step, equal work", [_stepper(worlds[n], frames_equal[n]) for n in SIZES], runs,
                                   progress), frames=frames_equal))
    big = worlds[save_size] if save_size in worlds else benchmark_grid(save_size)
    out["save_size"] = save_size
    with tempfile.TemporaryDirectory() as tmp:
        paths = [str(Path(tmp) / f"grid-{i}.mss") for i in range(2)]

        def saver(path: str) -> Callable[[], float]:
            def job() -> float:
                t0 = time.perf_counter()
                big.save(path)
                return time.perf_counter() - t0
            return job

        def loader(path: str) -> Callable[[], float]:
            def job() -> float:
                t0 = time.perf_counter()
                libmss.load(path)
                return time.perf_counter() - t0
            return job

        out["pairs"].append(dict(_pair(f"save {save_size} x {save_size}", [saver(p) for p in paths], runs, progress),
                                 frames=None))
        out["file_bytes"] = os.path.getsize(paths[0])
        out["pairs"].append(dict(_pair(f"load {save_size} x {save_size}", [loader(p) for p in paths], runs, progress),
                                 frames=None))
        loaded = [libmss.load(p) for p in paths]
        # scene text, not state_hash(): the hash also covers run-time state a scene file does not hold
        out["load_same_world"] = all(w.scene_text() == big.scene_text() for w in loaded)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=50, help="frames of the 316 x 316 world per run (default 50)")
    ap.add_argument("--runs", type=int, default=5, help="interleaved runs (default 5)")
    args = ap.parse_args(argv)
    res = measure(args.frames, args.runs, lambda msg: print(msg, file=sys.stderr, flush=True))
    print(f"libmss {libmss.__version__}; {os.cpu_count()} cores; {args.runs} runs")
    print(f"{'pair':<22} {'one after the other s':>22} {'at once s':>10} {'ratio':>6} {'ideal':>6} "
          "spreads (after, at once)")
    for p in res["pairs"]:
        seq, par = p["sequential"], p["threads"]
        print(f"{p['name']:<22} {min(seq):22.4f} {min(par):10.4f} {p['ratio']:6.2f} {min(p['ideal']):6.2f} "
              f"{max(seq) / min(seq):.2f} {max(par) / min(par):.2f}")
    print(f"scene file: {res['file_bytes']} bytes; loaded worlds equal the saved one: {res['load_same_world']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

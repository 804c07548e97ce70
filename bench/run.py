# SPDX-License-Identifier: MIT
"""The libmss benchmark suite: runs everything and writes docs/benchmarks.md
with its plots (docs/img/bench-*.png). Progress goes to stderr.

    ./run.sh bench                       # builds, then runs this (the README command)
    .venv/bin/python bench/run.py [--bin build/bench] [--out docs] [--quick] [--baseline-bin DIR]
    .venv/bin/python bench/run.py --only rollouts [--out docs] [--quick]   # section 8 alone

It builds nothing: the C programs (mss-bench-grid, mss-bench-triad) come from
--bin (default: build/bench under the repository), the Python package libmss
from the venv it runs in. --quick runs the smallest size with few runs and a
reduced work-precision and stability sweep (the smoke test in tests/bench
uses it, writing into a temporary --out).

1. Throughput on the benchmark grid (libmss.benchmark_grid; bench/peers.py) at
   10, 100, 316 and 1000 squared, for libmss from C (mss-bench-grid), libmss from Python, Box2D
   (pyb2d3), numpy, and where their packages are installed warp (CPU), numba
   (serial and parallel) and pymunk (Chipmunk2D, up to 316 squared),
   interleaved round by round with the machine's triad (mss-bench-triad)
   sized like each scene's data; minimum and spread (max / min) of the runs;
   a same-physics check first. --baseline-bin DIR adds DIR's mss-bench-grid
   (an older build) to the same rounds: before and after in one run.
2. Cost breakdown: the C grid with spring damping and walls off and on.
3. Work-precision on three scenes with exact answers (bench/accuracy.py).
4. Stability map of the default scene (bench/accuracy.py).
5. Threads: mss-bench-grid --threads T and World(threads=T) for T = 1, 2 at
   every size, speed-up and bit identity across T ("not available in this
   build" where the C program or libmss.SETTINGS lacks the setting).
6. Two Python threads at once against one after the other (bench/gil.py).
7. Guarantees: orders, limits, automatic sub-steps, implicit solves (bench/guarantees.py).
8. Rollouts, many worlds at once (bench/rollouts.py): trajectories per second of
   libmss.rollout on one thread and on all cores against numpy, a Python loop of
   World.step, numba (serial and parallel over the worlds) and warp, on random
   spring systems (libmss.random_systems) and on variations of the default
   scene; the threads ratio. --only rollouts runs this section alone and puts it
   into --out's benchmarks.md in place of the one there (or at its end), the
   other sections as they were.
9. Contacts (bench/contacts.py, bench/contact_peers.py); --only contacts.
10. Edits: what the edit history costs a cloth built by single calls
   (bench/edits.py, mss-bench-history), history on against off; with
   --baseline-bin, DIR's mss-bench-history too; --only edits.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import goals_table  # noqa: E402
import peers  # noqa: E402

START = time.perf_counter()


def progress(msg: str) -> None:
    print(f"[{time.perf_counter() - START:7.1f} s] {msg}", file=sys.stderr, flush=True)


# ---- the C programs ------------------------------------------------------------

def find_bin(arg: Optional[str]) -> Path:
    candidates = [Path(arg)] if arg else [ROOT / "build" / "bench"]
    for c in candidates:
        if (c / "mss-bench-grid").exists() and (c / "mss-bench-triad").exists():
            return c
    raise SystemExit(f"bench/run.py: mss-bench-grid and mss-bench-triad not found in {candidates[0]}; "
                     "build first (./run.sh bench does) or pass --bin DIR")


def run_json(cmd: List[str]) -> dict:
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


# Where libmss is timed against the peers, its previous build or itself on more threads, the
# energy guard (on by default) is off: the peers and the previous build check nothing, the
# guard's pass is single-threaded, and section 2 gives its cost on its own row.
TIMED_FLAGS = ["--no-energy-guard"]


def c_grid(bindir: Path, n: int, frames: int, extra: List[str] = ()) -> dict:
    return run_json([str(bindir / "mss-bench-grid"), str(n), "--runs", "1", "--frames", str(frames), "--json",
                     *extra])


def divider_floor(bindir: Path, runs: int) -> Optional[dict]:
    """mss-bench-divider: the seconds of one float64 square root and division,
    the pair every spring of every sub-step needs, on the width of the
    library's widest spring loop (None for a build without the program)."""
    exe = bindir / "mss-bench-divider"
    if not exe.exists():
        return None
    return run_json([str(exe), "--runs", str(max(runs, 3)), "--json"])


def triad_seconds(bindir: Path, doubles: int) -> float:
    r = run_json([str(bindir / "mss-bench-triad"), "--doubles", str(doubles), "--runs", "1", "--json"])
    return float(r["seconds"][0])


def scene_bytes(n: int) -> int:
    """Bytes one semi-implicit sub-step of the n x n grid must read and write
    at least once, in libmss's layout: per spring the two int32 ends, the rest
    length and k (24); per particle x and v read and written (2 x 2 x 16) and
    the inverse mass read (8). The force scratch, the masses, the nails and the
    per-step checks are extra traffic of the implementation, not counted."""
    return BYTES_PER_SPRING * 2 * n * (n - 1) + BYTES_PER_PARTICLE * n * n


BYTES_PER_SPRING = 4 + 4 + 8 + 8  # two int32 ends, rest length, k
BYTES_PER_PARTICLE = 2 * 2 * 16 + 8  # x and v read and written, inverse mass read


# ---- 1. throughput ---------------------------------------------------------------

# frames per timed run: each run takes roughly 0.05-0.3 s on this kind of machine
FRAMES = {
    "c": {10: 20000, 100: 200, 316: 20, 1000: 4},
    "python": {10: 20000, 100: 200, 316: 20, 1000: 4},
    "numpy": {10: 1000, 100: 20, 316: 3, 1000: 1},
    "box2d": {10: 1000, 100: 10, 316: 2, 1000: 1},
    "warp": {10: 10000, 100: 100, 316: 10, 1000: 1},
    "warp_launch": {10: 2000, 100: 100, 316: 10, 1000: 1},
    "numba": {10: 10000, 100: 100, 316: 10, 1000: 2},
    "numba_par": {10: 5000, 100: 100, 316: 10, 1000: 2},
    "pymunk": {10: 1000, 100: 10, 316: 1},
}
FRAMES["c_base"] = FRAMES["c"]
QUICK_FRAMES = {"c": 2000, "python": 2000, "numpy": 100, "box2d": 100, "warp": 1000, "warp_launch": 200,
                "numba": 1000, "numba_par": 500, "pymunk": 100, "c_base": 2000}
CORE = ("c", "python", "numpy", "box2d")
# the peers from optional packages (bench/peers.py): each is left out, with the
# reason in its row, when its package is missing or fails here
OPTIONAL = ("warp", "warp_launch", "numba", "numba_par", "pymunk")
PEERS = CORE + OPTIONAL
LABEL = {"c": "libmss (C)", "python": "libmss (Python)", "numpy": "numpy (bincount)", "box2d": "Box2D (pyb2d3)",
         "warp": "warp (CPU graph)", "warp_launch": "warp (Launch replay)", "numba": "numba (serial)",
         "numba_par": "numba (parallel)", "pymunk": "pymunk (Chipmunk2D)", "c_base": "libmss (C), baseline",
         "triad": "triad bound"}
MAKE = {
    "warp": lambda g: peers.WarpGrid(g, replay="graph"),
    "warp_launch": lambda g: peers.WarpGrid(g, replay="launch"),
    "numba": lambda g: peers.NumbaGrid(g, parallel=False),
    "numba_par": lambda g: peers.NumbaGrid(g, parallel=True),
    "pymunk": lambda g: peers.PymunkGrid(g),
}
# pymunk costs a few hundred ns per spring-substep: not run above this size
PYMUNK_MAX = 316
CHECK_FRAMES = 60
CHECK_FRAMES_LARGE, LARGE = 5, 316  # above 316 x 316: Box2D takes about a second per frame at 1000 x 1000
# pymunk's own check length where 60 frames would take long (a fresh libmss reference is stepped as far;
# not below 30: see PYMUNK_TOLERANCE)
PYMUNK_CHECK_FRAMES = {316: 30}


NUMPY_TOLERANCE = 1e-6  # relative to the largest displacement: the same float64 arithmetic, another order
BOX2D_TOLERANCE = 0.1  # relative to the largest displacement: Box2D's model error is a few per cent
# warp and numba: the same float64 arithmetic as numpy's tolerance says (in practice they do libmss's
# operations in libmss's order and agree bit for bit; the table says when they do)
JIT_TOLERANCE = NUMPY_TOLERANCE
# pymunk (Chipmunk2D, float64) differs from libmss's semi-implicit Euler in two ways:
#  1. The order of a step. Chipmunk's cpSpaceStep moves the bodies with their old velocities first, then
#     applies the spring impulses computed at the new positions: y' = y + h u, u' = u + h a(y'). libmss
#     updates the velocity first: v' = v + h a(x), x' = x + h v'. From the same start (u = v = 0) the two
#     sequences are the same leapfrog with Chipmunk's positions one sub-step behind: y_{n+1} = x_n, so
#     y_n + h u_n = x_n exactly for Hooke's springs and gravity. The check compares that "lead" position
#     y + h u with libmss's x; the raw y differs by about h |v|, which for a grid falling from rest is
#     about 2 h / t of the largest displacement after t seconds (0.8 % after one second), and is printed.
#  2. The damping. libmss adds c (dv . d) / |d|^2 d explicitly from the sub-step's velocities; Chipmunk's
#     DampedSpring removes the fraction 1 - exp(-c h / m_eff) of each spring's relative normal velocity
#     implicitly, spring after spring (Gauss-Seidel, 10 solver iterations): the per-step damping differs
#     by O(c h / (2 m_eff)) = 1.3 % of itself at this grid's c, h and m_eff.
# Measured with pymunk 7.3.1, relative to the largest displacement, for the lead position: 1.3e-4 (10 x 10)
# and 1.6e-4 (100 x 100) after 60 frames, 6.7e-4 and 4.1e-4 after 30, 1.6e-3 after 10 (the grid has moved
# little then); the same comparison with pymunk given k off by 2 % gives 4.2e-3 to 6.4e-3 (10 to 60
# frames), without the spring damping 2.0e-2 (30 frames) and 6.9e-3 (60), with c 1.5x 9.7e-3 and 3.5e-3.
# 2e-3 passes the model difference from 30 frames on with a margin of 3x and fails a wrong k or c or a
# missing damping term; hence pymunk's check runs at least 30 frames (PYMUNK_CHECK_FRAMES).
PYMUNK_TOLERANCE = 2e-3
TOLERANCE = {"numpy": NUMPY_TOLERANCE, "box2d": BOX2D_TOLERANCE, "warp": JIT_TOLERANCE,
             "warp_launch": JIT_TOLERANCE, "numba": JIT_TOLERANCE, "numba_par": JIT_TOLERANCE,
             "pymunk": PYMUNK_TOLERANCE}


def _compare(name: str, engine, ref: np.ndarray, start: np.ndarray, frames: int) -> dict:
    disp = float(np.abs(ref - start).max())
    pos = engine.positions(lead=True) if name == "pymunk" else engine.positions()
    diff = float(np.abs(pos - ref).max())
    r = {"frames": frames, "max_diff": diff, "rel": diff / disp, "ok": diff / disp < TOLERANCE[name],
         "bits": diff == 0.0}
    if name == "pymunk":
        raw = float(np.abs(engine.positions() - ref).max())
        r["raw_max_diff"], r["raw_rel"] = raw, raw / disp
    return r


def physics_check(bindir: Path, grid: peers.Grid, engines: Dict[str, object], frames: int,
                  baseline: Optional[Path] = None) -> dict:
    """Each engine from its first frame to frame `frames` (pymunk at some sizes
    to PYMUNK_CHECK_FRAMES, against a fresh libmss reference stepped as far);
    positions compared with libmss from Python."""
    c = c_grid(bindir, grid.n, frames - 1)
    own = {"pymunk": PYMUNK_CHECK_FRAMES.get(grid.n, frames)}
    for name, e in engines.items():
        if own.get(name, frames) == frames:
            e.run(frames - 1)
    ref = engines["python"].positions()
    disp = np.abs(ref - grid.positions).max()
    res = {"frames": frames, "c_probe": c["position"], "python_probe": list(engines["python"].probe()),
           "displacement": float(disp)}
    res["c_equals_python"] = res["c_probe"] == res["python_probe"]
    if baseline is not None:
        res["c_base_probe"] = c_grid(baseline, grid.n, frames - 1)["position"]
        res["c_base_equals_c"] = res["c_base_probe"] == res["c_probe"]
    res["numpy_max_diff"] = float(np.abs(engines["numpy"].positions() - ref).max())
    res["box2d_max_diff"] = float(np.abs(engines["box2d"].positions() - ref).max())
    res["numpy_rel"] = res["numpy_max_diff"] / disp
    res["box2d_rel"] = res["box2d_max_diff"] / disp
    res["numpy_ok"] = res["numpy_rel"] < NUMPY_TOLERANCE
    res["box2d_ok"] = res["box2d_rel"] < BOX2D_TOLERANCE
    res["peers"] = {}
    for name in OPTIONAL:
        if name not in engines:
            continue
        f = own.get(name, frames)
        if f == frames:
            res["peers"][name] = _compare(name, engines[name], ref, grid.positions, f)
        else:
            other = peers.LibmssPython(grid)
            other.run(f - 1)
            engines[name].run(f - 1)
            res["peers"][name] = _compare(name, engines[name], other.positions(), grid.positions, f)
            del other
        res[name + "_ok"] = res["peers"][name]["ok"]
    return res


def build_optional(grid: peers.Grid) -> Tuple[Dict[str, object], Dict[str, str], Dict[str, float]]:
    """The optional peers that run at this size; the reason for each that does not."""
    engines, missing, build = {}, {}, {}
    for name in OPTIONAL:
        if name == "pymunk" and grid.n > PYMUNK_MAX:
            missing[name] = f"not run above {PYMUNK_MAX} x {PYMUNK_MAX} (a few hundred ns per spring-substep)"
            continue
        t0 = time.perf_counter()
        try:
            engines[name] = MAKE[name](grid)
        except peers.Unavailable as e:
            missing[name] = f"not available: {e}"
            continue
        build[name] = time.perf_counter() - t0
    return engines, missing, build


def throughput(bindir: Path, sizes: List[int], runs: int, quick: bool, baseline: Optional[Path] = None) -> dict:
    out = {}
    for n in sizes:
        grid = peers.Grid(n)
        t0 = time.perf_counter()
        progress(f"throughput {n}x{n}: building the peers ({grid.springs} springs)")
        engines = {"python": peers.LibmssPython(grid), "numpy": peers.NumpyGrid(grid)}
        tb = time.perf_counter()
        engines["box2d"] = peers.Box2DGrid(grid)
        box2d_build = time.perf_counter() - tb
        optional, missing, build = build_optional(grid)
        engines.update(optional)
        for name, why in missing.items():
            progress(f"throughput {n}x{n}: {LABEL[name]}: {why}")
        check_frames = CHECK_FRAMES if n <= LARGE else CHECK_FRAMES_LARGE
        progress(f"throughput {n}x{n}: same-physics check ({check_frames} frames each)")
        check = physics_check(bindir, grid, engines, check_frames, baseline)
        timed = ["c", *engines] + (["c_base"] if baseline is not None else [])
        frames = {p: (QUICK_FRAMES[p] if quick else FRAMES[p][n]) for p in timed}
        doubles = max(scene_bytes(n) // 24, 1)
        samples: Dict[str, List[float]] = {p: [] for p in (*timed, "c_loop", "triad")}  # seconds per frame
        order = ["triad", "c", "python", "c_loop", *[p for p in timed if p not in ("c", "python")]]
        for r in range(runs):
            progress(f"throughput {n}x{n}: round {r + 1}/{runs}")
            for name in order[r % len(order):] + order[:r % len(order)]:  # rotate the order each round
                if name == "triad":
                    # one triad pass moves the scene's bytes once: the sub-step's floor
                    samples["triad"].append(triad_seconds(bindir, doubles) * scene_bytes(n) / (24.0 * doubles))
                elif name == "c":
                    samples["c"].append(c_grid(bindir, n, frames["c"], TIMED_FLAGS)["seconds"][0] / frames["c"])
                elif name == "c_base":
                    samples["c_base"].append(c_grid(baseline, n, frames["c_base"])["seconds"][0] / frames["c_base"])
                elif name == "c_loop":
                    samples["c_loop"].append(engines["python"].run_c_loop(frames["python"]) / frames["python"])
                else:
                    samples[name].append(engines[name].run(frames[name]) / frames[name])
        finite = {p: bool(np.all(np.isfinite(engines[p].positions()))) for p in engines}
        labels = {p: getattr(engines[p], "name", LABEL[p]) for p in optional}
        out[n] = {"springs": grid.springs, "particles": grid.count, "frames": frames, "samples": samples,
                  "check": check, "box2d_build_s": box2d_build, "finite": finite, "bytes": scene_bytes(n),
                  "missing": missing, "build_s": build, "labels": labels}
        progress(f"throughput {n}x{n}: done in {time.perf_counter() - t0:.1f} s")
        del engines, optional
    return out


def call_overhead(runs: int, calls: int) -> dict:
    """Python's per-call cost of World.step on a world of one free particle,
    where the C work is a few ns: a Python loop against the C++ loop."""
    import libmss
    from libmss import _libmss

    w = libmss.World(1, walls=None)
    w.add_particle(0.0, 0.0)
    w.step(peers.DT, 1)
    py, cc = [], []
    for r in range(runs):
        py.append(peers._timed(lambda f: [w.step(peers.DT, 1) for _ in range(f)], calls) / calls)
        cc.append(peers._timed(lambda f: _libmss._step_loop(w, peers.DT, 1, f), calls) / calls)
    return {"python": py, "c_loop": cc, "calls": calls}


def per_spring_substep(seconds_per_frame: float, springs: int, substeps: int = peers.SUBSTEPS) -> float:
    return seconds_per_frame / (springs * substeps) * 1e9


# ---- threads ------------------------------------------------------------------------

THREADS = (1, 2)


def threads_missing(bindir: Path) -> Tuple[Optional[str], Optional[str]]:
    """Why the C program and the Python package cannot run on several threads
    (None where they can): the world setting `threads` (C mss_world_def.threads,
    Python World(threads=N), grid.c --threads N) is new, and older builds lack it."""
    import libmss

    p = subprocess.run([str(bindir / "mss-bench-grid"), "2", "--threads", "1", "--runs", "1", "--frames", "1",
                        "--json"], capture_output=True, text=True)
    c = None
    if p.returncode != 0:
        c = f"mss-bench-grid refuses --threads (exit {p.returncode}" + (", usage error)" if "usage" in p.stderr else ")")
    else:
        try:
            json.loads(p.stdout.strip().splitlines()[-1])["position"]
        except (ValueError, IndexError, KeyError):
            c = "mss-bench-grid --threads 1 --json printed no result"
    names = [r["name"] for r in libmss.SETTINGS]
    py = None if "threads" in names else "libmss.SETTINGS has no 'threads' row"
    return c, py


def threaded_world(n: int, threads: int):
    """libmss.benchmark_grid(n) on `threads` threads: the setting set on the
    world, or, where it is fixed at creation, the same world built with
    World(threads=...) (checked against benchmark_grid's scene text)."""
    import libmss
    from libmss import _scenes as sc

    row = next(r for r in libmss.SETTINGS if r["name"] == "threads")
    if not row.get("fixed"):
        w = sc.benchmark_grid(n)
        w.threads = threads
        w.set_energy_guard(False)  # as TIMED_FLAGS
        return w
    grid = peers.Grid(n)
    w = libmss.World(n * n, spring_capacity=max(grid.springs, 1), gravity=sc.BENCHMARK_GRID_GRAVITY, walls=None,
                     restitution=sc.BENCHMARK_GRID_RESTITUTION, spring_damping=sc.BENCHMARK_GRID_SPRING_DAMPING,
                     threads=threads)
    w.add_particles(grid.positions, mass=sc.BENCHMARK_GRID_MASS, radius=float(grid.radii[0]), nailed=grid.nailed)
    if grid.springs:
        w.add_springs(grid.ends.astype(np.int64), stiffness=sc.BENCHMARK_GRID_STIFFNESS)

    def text(world) -> str:
        return "\n".join(line for line in world.scene_text().splitlines() if not line.startswith("threads"))

    assert text(w) == text(sc.benchmark_grid(n)), "threaded_world: not the benchmark grid"
    w.set_energy_guard(False)  # as TIMED_FLAGS
    return w


def thread_scaling(bindir: Path, sizes: List[int], runs: int, quick: bool) -> dict:
    """mss-bench-grid --threads T and World(threads=T) for T in THREADS at
    every size, interleaved; the final positions compared across T."""
    c_missing, py_missing = threads_missing(bindir)
    out = {"threads": list(THREADS), "c_missing": c_missing, "python_missing": py_missing, "sizes": {}}
    if c_missing and py_missing:
        progress(f"threads: not available in this build ({c_missing}; {py_missing})")
        return out
    for n in sizes:
        frames = {p: (QUICK_FRAMES[p] if quick else FRAMES[p][n]) for p in ("c", "python")}
        e = {"frames": frames, "rounds": runs, "load_start": os.getloadavg()[0]}
        c = {T: [] for T in THREADS}
        cpos = {T: [] for T in THREADS}
        chash = {T: [] for T in THREADS}
        worlds = {}
        py = {T: [] for T in THREADS}
        if not py_missing:
            worlds = {T: threaded_world(n, T) for T in THREADS}
            for w in worlds.values():
                w.step(peers.DT, peers.SUBSTEPS)  # the untimed first frame
        jobs = ([("c", T) for T in THREADS] if not c_missing else []) + \
               ([("python", T) for T in THREADS] if not py_missing else [])
        for r in range(runs):
            progress(f"threads {n}x{n}: round {r + 1}/{runs}")
            for kind, T in jobs[r % len(jobs):] + jobs[:r % len(jobs)]:
                if kind == "c":
                    j = c_grid(bindir, n, frames["c"], ["--threads", str(T), *TIMED_FLAGS])
                    c[T].append(j["seconds"][0] / frames["c"])
                    cpos[T].append(j["position"])
                    chash[T].extend(j["hashes"])
                else:
                    step = worlds[T].step
                    py[T].append(peers._timed(lambda f: [step(peers.DT, peers.SUBSTEPS) for _ in range(f)],
                                              frames["python"]) / frames["python"])
        if not c_missing:
            first = chash[THREADS[0]][0]
            e["c"] = {"samples": c, "positions": cpos, "hashes": chash,
                      "bits_equal": all(h == first for T in THREADS for h in chash[T])}
        if not py_missing:
            ref = worlds[THREADS[0]]
            e["python"] = {
                "samples": py,
                "positions_equal": all(np.array_equal(np.asarray(w.positions), np.asarray(ref.positions))
                                       for w in worlds.values()),
                "velocities_equal": all(np.array_equal(np.asarray(w.velocities), np.asarray(ref.velocities))
                                        for w in worlds.values()),
                "hash_equal": len({w.state_hash() for w in worlds.values()}) == 1,
            }
        e["load_end"] = os.getloadavg()[0]
        out["sizes"][n] = e
        del worlds
    return out


def gil_section(quick: bool, runs: int) -> dict:
    import gil

    if quick:
        return gil.measure(frames=10, runs=runs, progress=progress, save_size=100)
    return gil.measure(frames=50, runs=runs, progress=progress)


# ---- 2. breakdown --------------------------------------------------------------------

VARIANTS = [("no damping, no walls", ["--no-damping"]), ("damping", []),
            ("walls", ["--no-damping", "--walls"]), ("damping + walls", ["--walls"]),
            ("damping, flush_subnormals off", ["--keep-subnormals"]),
            ("damping, energy guard off", ["--no-energy-guard"])]


def breakdown(bindir: Path, sizes: List[int], runs: int, quick: bool) -> dict:
    out = {}
    for n in sizes:
        frames = QUICK_FRAMES["c"] if quick else FRAMES["c"][n]
        samples = {v: [] for v, _ in VARIANTS}
        for r in range(runs):
            progress(f"breakdown {n}x{n}: round {r + 1}/{runs}")
            for v, extra in VARIANTS:
                samples[v].append(c_grid(bindir, n, frames, extra)["seconds"][0] / frames)
        out[n] = {"springs": 2 * n * (n - 1), "frames": frames, "samples": samples}
    return out


# ---- report --------------------------------------------------------------------------

def label_dir(d: Path) -> str:
    """A directory as the report names it: relative to the repository when
    inside it, else by its last two parts only (no machine paths in the report)."""
    rel = os.path.relpath(d.resolve(), ROOT)
    return rel if not rel.startswith("..") else "/".join(d.resolve().parts[-2:])


def fmt(x: Optional[float], digits: int = 3) -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and not math.isfinite(x):
        return "inf" if x > 0 else "nan"
    if x == 0:
        return "0"
    a = abs(x)
    if a >= 1000 or a < 0.01:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}" if a < 100 else f"{x:.0f}"


def spread(v: List[float]) -> float:
    return max(v) / min(v)


def _version(dist: str) -> str:
    try:
        from importlib.metadata import version

        return version(dist)
    except Exception:  # noqa: BLE001 (a version is only a label here)
        return "?"


def machine_info() -> dict:
    cpu = platform.processor() or "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import libmss
    import matplotlib
    import pyb2d3

    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--", "libmss", "bindings"],
                               capture_output=True, text=True).stdout.strip()
        if dirty:
            commit += " + uncommitted changes in libmss/ or bindings/"
    except OSError:
        commit = "?"
    try:
        from importlib.metadata import metadata

        pyb2d3_summary = metadata("pyb2d3")["Summary"] or "?"
    except Exception:  # noqa: BLE001 (a label only)
        pyb2d3_summary = "?"
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__,
            "pyb2d3": _version("pyb2d3"), "pyb2d3_summary": pyb2d3_summary, "matplotlib": matplotlib.__version__,
            "libmss": libmss.__version__, "commit": commit,
            "optional": {d: _version(d) for d in ("warp-lang", "numba", "pymunk")},
            "date": datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
            "load_start": os.getloadavg()[0] if hasattr(os, "getloadavg") else None}


def plots(res: dict, img: Path) -> Dict[str, str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = {}
    img.mkdir(parents=True, exist_ok=True)
    # throughput
    tp = res["throughput"]
    sizes = sorted(tp)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    styles = (("c", "o-"), ("c_base", "o:"), ("python", "s--"), ("numpy", "^-"), ("box2d", "v-"), ("warp", "D-"),
              ("warp_launch", "d--"), ("numba", "P-"), ("numba_par", "X--"), ("pymunk", "*-"), ("triad", "k:"))
    for p, style in styles:
        # a peer that did not run at a size (package missing, size cap) has no point there
        pts = [(tp[n]["springs"], per_spring_substep(min(tp[n]["samples"][p]), tp[n]["springs"])) for n in sizes
               if tp[n]["samples"].get(p)]
        if pts:
            xs, ys = zip(*pts)
            ax.plot(xs, ys, style, label=LABEL[p])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("springs (grid n x n, 2 n (n - 1) springs)")
    ax.set_ylabel("ns per spring per sub-step (min of runs)")
    ax.set_title("Throughput on the grid scene, semi-implicit Euler, float64 (Box2D float32)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    files["throughput"] = "bench-throughput.png"
    fig.savefig(img / files["throughput"], dpi=110)
    plt.close(fig)
    # work-precision
    colors = {"euler": "C0", "semi_implicit": "C1", "verlet": "C2", "implicit": "C3", "rk4": "C4", "box2d": "k"}
    for scene, d in res["work_precision"].items():
        fig, ax = plt.subplots(figsize=(7, 4.5))
        groups: Dict[str, list] = {}
        for r in d["rows"]:
            groups.setdefault(r["integrator"], []).append(r)
        for integ, rows in groups.items():
            pts = [(r["cost"], r["error"], r["substeps"]) for r in rows if math.isfinite(r["error"]) and r["error"] > 0]
            if not pts:
                continue
            xs, ys, ns = zip(*pts)
            label = "Box2D" if integ == "box2d" else f"libmss {integ}"
            ax.plot(xs, ys, "o-" if integ != "box2d" else "s--", color=colors[integ], label=label)
            for x, y, n in pts:
                ax.annotate(str(n), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=7,
                            color=colors[integ])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cost: wall-clock seconds of stepping per simulated second (measured)")
        ax.set_ylabel("error (see the table)")
        ax.set_title(f"Work-precision: {scene} (labels: sub-steps per 60 Hz frame)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        files[f"wp-{scene}"] = f"bench-wp-{scene}.png"
        fig.savefig(img / files[f"wp-{scene}"], dpi=110)
        plt.close(fig)
    # stability
    fig, ax = plt.subplots(figsize=(7, 4.5))
    groups = {}
    for r in res["stability"]:
        groups.setdefault(r["integrator"], []).append(r)
    for integ, rows in groups.items():
        ns = [r["substeps"] for r in rows]
        meas = [r["measured"] if r["measured"] is not None else np.nan for r in rows]
        pred = [r["predicted"] if r["predicted"] is not None else np.nan for r in rows]
        ax.plot(ns, meas, "o-", color=colors[integ], label=f"{integ} measured")
        ax.plot(ns, pred, "x:", color=colors[integ], label=f"{integ} predicted")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("sub-steps per 60 Hz frame")
    ax.set_ylabel("largest stable K (N)")
    ax.set_title("Stability map of the default scene (capped at the bisection range)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    files["stability"] = "bench-stability.png"
    fig.savefig(img / files["stability"], dpi=110)
    plt.close(fig)
    return files


# The goals (targets, not measurements): see the Goals table of docs/benchmarks.md.
# The issue "Speed" tightened the 100 x 100 (was 3.5 ns) and 10 x 10 (was 5 us) targets and added the
# warp and numba ones; all are for libmss on one thread. Absolute nanoseconds differ between the
# machines the project runs on, so the 100 x 100 goal is a ratio to the spring loop's floor
# (mss-bench-divider, measured in the same run), where the run has it.
GOAL_NS_100 = 2.0  # ns per spring per sub-step at 100 x 100, where the run has no floor
GOAL_FLOOR_100 = 2.0  # 100 x 100 at most this many times the spring loop's floor
GOAL_FASTER = {"box2d": 25.0, "numpy": 15.0, "warp": 2.5, "numba": 3.0}  # libmss (C) at least this many times
# faster at 100 x 100; "warp" is the faster of its two replays (CPU graph, Launch objects) in the run
GOAL_US_10 = 2.8  # us per frame at 10 x 10
GOAL_BANDWIDTH = 2.0  # 1000 x 1000 within this factor of the triad bound
GOAL_GIL = 1.7  # two Python threads stepping two worlds of equal work: at least this much faster than one
GOAL_THREADS = 1.8  # one world on 2 threads at 316 x 316 and 1000 x 1000: at least this much faster than on 1
GOAL_THREADS_SIZES = (316, 1000)


def goals(res: dict) -> List[dict]:
    import accuracy

    tp = res["throughput"]
    g = []

    def mn(n, p):
        return min(tp[n]["samples"][p])

    def add(name, target, value, met, note="", key=""):
        g.append({"goal": name, "target": target, "measured": value, "met": met, "note": note, "key": key})

    if 100 in tp:
        ns = per_spring_substep(mn(100, "c"), tp[100]["springs"])
        dv = res.get("divider")
        if dv:
            over = ns / (1e9 * min(dv["seconds_per_pair"]))
            add("100 x 100, one thread: ns per spring per sub-step over the spring loop's floor (mss-bench-divider)",
                f"<= {GOAL_FLOOR_100:g}x", f"{over:.2f}x ({ns:.2f} ns)", over <= GOAL_FLOOR_100,
                "" if over <= GOAL_FLOOR_100 else f"missed by {over / GOAL_FLOOR_100:.2f}x", key="ns_100")
        else:
            add("100 x 100, one thread: ns per spring per sub-step, float64", f"<= {GOAL_NS_100:g}", f"{ns:.2f}",
                ns <= GOAL_NS_100, "" if ns <= GOAL_NS_100 else f"missed by {ns / GOAL_NS_100:.2f}x", key="ns_100")
        for peer, target in GOAL_FASTER.items():
            names = [p for p in ((peer, "warp_launch") if peer == "warp" else (peer,)) if tp[100]["samples"].get(p)]
            label = "warp (the faster replay)" if peer == "warp" else LABEL[peer]
            if not names:
                why = tp[100].get("missing", {}).get(peer, "not run").removeprefix("not available: ")
                add(f"100 x 100, one thread: libmss faster than {label}", f">= {target:g}x", "-", None, why,
                    key="faster_" + peer)
                continue
            best = min(names, key=lambda p: mn(100, p))
            ratio = mn(100, best) / mn(100, "c")
            check_ok = tp[100]["check"].get(best + "_ok", True)
            value = f"{ratio:.1f}x" + (f" ({LABEL[best]})" if peer == "warp" else "")
            note = "" if ratio >= target else f"missed by {target / ratio:.2f}x"
            if not check_ok:
                note = (note + "; " if note else "") + "the peer fails the physics check"
            add(f"100 x 100, one thread: libmss faster than {label}", f">= {target:g}x", value, ratio >= target,
                note, key="faster_" + peer)
    if 10 in tp:
        us = mn(10, "c") * 1e6
        add("10 x 10, one thread: microseconds per frame", f"<= {GOAL_US_10:g}",
            f"{us:.2f} (Box2D {mn(10, 'box2d') * 1e6:.0f})",
            us <= GOAL_US_10, "" if us <= GOAL_US_10 else f"missed by {us / GOAL_US_10:.2f}x", key="us_10")
    if 1000 in tp:
        ratio = mn(1000, "c") / mn(1000, "triad")
        add(f"1000 x 1000: within {GOAL_BANDWIDTH:g}x of the memory-bandwidth bound (triad)",
            f"<= {GOAL_BANDWIDTH:g}x", f"{ratio:.2f}x", ratio <= GOAL_BANDWIDTH,
            "" if ratio <= GOAL_BANDWIDTH else f"missed by {ratio / GOAL_BANDWIDTH:.2f}x", key="bandwidth")
    th = res.get("threads", {}).get("sizes", {})
    t1, t2 = (res["threads"]["threads"][0], res["threads"]["threads"][-1]) if th else (1, 2)
    for n in GOAL_THREADS_SIZES:
        if n in th and "c" in th[n]:
            c = th[n]["c"]["samples"]
            up = min(c[t1]) / min(c[t2])
            bits = th[n]["c"]["bits_equal"] and th[n].get("python", {}).get("hash_equal", True)
            add(f"{n} x {n}: one world on {t2} threads faster than on {t1} (libmss C), the same bits",
                f">= {GOAL_THREADS:g}x", f"{up:.2f}x" + ("" if bits else ", bits differ"),
                up >= GOAL_THREADS and bits, "" if up >= GOAL_THREADS else f"missed by {GOAL_THREADS / up:.2f}x",
                key=f"threads_{n}")
    if 10 in th and "c" in th[10]:
        c = th[10]["c"]["samples"]
        up = min(c[t1]) / min(c[t2])
        add(f"10 x 10: no loss on {t2} threads (a small world stays on one)", ">= 0.95x (noise)",
            f"{up:.2f}x", up >= 0.95, "" if up >= 0.95 else f"missed by {0.95 / up:.2f}x", key="threads_10")
    eq = next((p for p in res.get("gil", {}).get("pairs", []) if p["name"] == "step, equal work"), None)
    if eq is not None:
        add("two Python threads stepping two worlds of equal work (the GIL released)", f">= {GOAL_GIL:g}x",
            f"{eq['ratio']:.2f}x (ideal {min(eq['ideal']):.2f}x)", eq["ratio"] >= GOAL_GIL,
            "" if eq["ratio"] >= GOAL_GIL else f"missed by {GOAL_GIL / eq['ratio']:.2f}x", key="gil")
    for scene, d in res["work_precision"].items():
        pts = accuracy.wp_goal(d["rows"])
        ok = all(p["ratio"] is not None and p["ratio"] > 1 for p in pts)
        worst = min((p["ratio"] for p in pts if p["ratio"] is not None), default=None)
        missing = [p["box2d_substeps"] for p in pts if p["ratio"] is None]
        note = f"Box2D at {missing} sub-steps reaches errors libmss does not" if missing else ""
        if not ok and worst is not None and worst <= 1:
            note += f" libmss costs {1 / worst:.2f}x Box2D at the worst point"
        add(f"work-precision {scene}: libmss cheapest at every Box2D error", "cost ratio > 1 at every Box2D point",
            "-" if worst is None else f"smallest Box2D/libmss cost ratio {worst:.1f}x", ok, note)
    g.extend(res.get("rollouts", {}).get("goals", []))
    return g


goal_verdict = goals_table.verdict


def bisect_factor(row: dict, key: str) -> float:
    """How far above a bisection's answer the true limit can be: its bracket's
    width on log K after row[key] halvings of [lo, hi]."""
    return math.exp((math.log(row["hi"]) - math.log(row["lo"])) / 2 ** row[key])


def _order_cell(v: float) -> str:
    return "exact" if v == float("inf") else f"{v:.2f}"


def _doc_table(w, fn, header: List[str], rows: List[list]) -> None:
    """fn's docstring as a paragraph (what the table measures), then the table."""
    w(" ".join(fn.__doc__.split()))
    w("")
    w("| " + " | ".join(header) + " |")
    w("|" + "---|" * len(header))
    for row in rows:
        w("| " + " | ".join(str(c) for c in row) + " |")
    w("")


def guarantees_section(w, g: dict) -> None:
    """Section 7: the numbers behind docs/physics.md's guarantees (bench/guarantees.py, bench/spectrum.py)."""
    import guarantees
    import spectrum

    w("## 7. Guarantees: orders, limits, automatic sub-steps, implicit solves")
    w("")
    w("bench/guarantees.py; every number below comes from libmss through its Python API. "
      + " ".join(guarantees.observed_orders.__doc__.split()))
    w("")
    cols = [c for c in g["orders"][0] if c != "integrator"]
    w("| integrator | " + " | ".join(cols) + " |")
    w("|---|" + "---|" * len(cols))
    for row in g["orders"]:
        w(f"| {row['integrator']} | " + " | ".join(_order_cell(row[c]) for c in cols) + " |")
    w("")
    w(" ".join(guarantees.stability_limits.__doc__.split()) + " A ratio above 1 by more than the bisection's "
      "1e-9 would be a limit the estimate overstates.")
    w("")
    zetas = sorted({r["zeta"] for r in g["limits"]})
    w("| integrator | " + " | ".join(f"zeta {z:g}: predicted / true (s)" for z in zetas) + " |")
    w("|---|" + "---|" * len(zetas))
    for integ in dict.fromkeys(r["integrator"] for r in g["limits"]):
        cells = []
        for z in zetas:
            r = next(r for r in g["limits"] if r["integrator"] == integ and r["zeta"] == z)
            cells.append("none stable (0 / 0)" if r["true"] == 0 else
                         f"{r['predicted']:.6g} / {r['true']:.6g} ({r['ratio']:.6f})")
        w(f"| {integ} | " + " | ".join(cells) + " |")
    w("")
    _doc_table(w, spectrum.network_limits,
               ["scene", "damping", "integrator", "estimate / true limit, least", "largest", "ratios"],
               [[r["scene"], r["damping"], r["integrator"], f"{r['least']:.4f}", f"{r['largest']:.4f}", r["cases"]]
                for r in g["networks"]])
    _doc_table(w, guarantees.auto_hard_cases,
               ["case", "integrator", "frame (s)", "largest energy rise over the start", "most sub-steps", "reruns",
                "UNSTABLE frames"],
               [[r["case"], r["integrator"], r["frame"], f"{r['energy_max_over_start']:.3g}", r["most_substeps"],
                 r["retries"], r["unstable"]] for r in g["auto"]])
    _doc_table(w, guarantees.implicit_solves,
               ["cloth", "K (N)", "random speed (m/s)", "most Newton iterations", "most CG iterations", "CG cap",
                "largest energy change (J)", "converged"],
               [[r["grid"], f"{r['K']:g}", f"{r['speed']:g}", r["newton"], r["iterations"], r["cap"],
                 f"{r['energy_change']:.3g}", "yes" if r["converged"] else "NO"] for r in g["implicit"]])


def write_report(res: dict, out: Path, quick: bool) -> Path:
    """docs/benchmarks.md from one run's results: every number in it is either
    measured in this run, read at run time (versions, machine), or a parameter
    of what ran (the scenes' constants, sub-step counts, tolerances, goals)."""
    import accuracy
    import libmss
    from libmss import _scenes as scenes

    img = out / "img"
    files = plots(res, img)
    tp = res["throughput"]
    m = res["machine"]
    all_samples = [s for d in tp.values() for s in d["samples"].values()]
    all_samples += [s for d in res["breakdown"].values() for s in d["samples"].values()]
    noise = max(spread(s) for s in all_samples if len(s) > 1) if any(len(s) > 1 for s in all_samples) else 1.0
    L: List[str] = []
    w = L.append
    w("# Benchmarks")
    w("")
    w("Generated by `./run.sh bench` (bench/run.py); every number below was measured in one run of it"
      + (" in **--quick** mode (smallest size, few runs: a smoke test, not a measurement)" if quick else "")
      + ", or is a parameter of what it ran.")
    w(f"Machine: {m['cpu']}, {m['cores']} cores (everything runs on one thread but numba (parallel), sections 5 and 6 and section 8's all-cores rows); Python {m['python']}, "
      f"numpy {m['numpy']}, pyb2d3 {m['pyb2d3']} (\"{m['pyb2d3_summary']}\"); libmss {m['libmss']} at {m['commit']}; "
      + ", ".join(f"{d} {v if v != '?' else 'not installed'}" for d, v in m.get("optional", {}).items()) + "; "
      f"{m['date']}; C programs from `{res['bindir']}`; the whole run took {res['elapsed_s'] / 60:.1f} minutes ({res['elapsed_s']:.0f} s).")
    if m.get("load_start") is not None:
        w(f"Load average (1 min) at the start: {m['load_start']:.2f}, at the end: {res['load_end']:.2f}, on "
          f"{m['cores']} cores: above about {m['cores'] - 1} something else was running, and the sections that use "
          "two threads at once (5 and 6) measure what was left.")
    w(f"The runs of one peer at one size differ by up to {noise:.2f}x in this run: compare ratios taken from this "
      "one run, and read each minimum with its spread (max / min over the runs).")
    w("")
    w("## Goals")
    w("")
    goals_table.write(w, res["goals"])
    missed = {gl["key"] for gl in res["goals"] if gl["met"] is False}
    thread_goals = {f"threads_{n}" for n in GOAL_THREADS_SIZES}
    if missed & ({"ns_100", "faster_numpy", "faster_numba", "bandwidth"} | thread_goals):
        w("**What this run says about the missed goals.**")
        w("")
        dv = res.get("divider")
        if dv and 100 in tp and missed & {"ns_100", "faster_numba", "bandwidth"}:
            floor = 1e9 * min(dv["seconds_per_pair"])
            c_ns = per_spring_substep(min(tp[100]["samples"]["c"]), tp[100]["springs"])
            w(f"- *The spring loop's floor*: every spring of every sub-step needs a float64 square root and a "
              f"division (its length and 1 / length), both correctly rounded, which is what gives every path the "
              f"same bits. On this CPU that pair alone takes {floor:.2f} ns (`mss-bench-divider`, {dv['lanes']} "
              f"lanes, the library's widest loop), {floor / c_ns:.0%} of libmss's {c_ns:.2f} ns per spring-substep "
              "at 100 x 100; the rest of the sub-step (the spring's other arithmetic and its scatter, the "
              f"integration, the check before the sub-steps) has to fit in what is left of a goal.")
            if "ns_100" in missed:
                w(f"- *{GOAL_FLOOR_100:g}x the floor at 100 x 100* ({GOAL_FLOOR_100 * floor:.2f} ns): leaves "
                  f"{(GOAL_FLOOR_100 - 1.0) * floor:.2f} ns per spring-substep beside the square root and division; "
                  f"libmss spends {c_ns - floor:.2f} ns there.")
            if "faster_numba" in missed and tp[100]["samples"].get("numba"):
                need = per_spring_substep(min(tp[100]["samples"]["numba"]), tp[100]["springs"]) / GOAL_FASTER["numba"]
                w(f"- *{GOAL_FASTER['numba']:g}x numba*: would need libmss at {need:.2f} ns per spring-substep, "
                  f"{need - floor:.2f} ns beside the square root and division.")
            if "bandwidth" in missed and 1000 in tp:
                bound = GOAL_BANDWIDTH * per_spring_substep(min(tp[1000]["samples"]["triad"]), tp[1000]["springs"])
                w(f"- *{GOAL_BANDWIDTH:g}x the triad bound at 1000 x 1000*: {bound:.2f} ns per spring-substep, "
                  f"{bound - floor:.2f} ns beside the square root and division.")
        if "ns_100" in missed and 100 in res.get("breakdown", {}):
            d = res["breakdown"][100]
            plain = per_spring_substep(min(d["samples"][VARIANTS[0][0]]), d["springs"])
            damped = per_spring_substep(min(d["samples"]["damping"]), d["springs"])
            w(f"- *100 x 100, ns per spring-substep*: in the cost breakdown (section 2) the same grid takes "
              f"{plain:.2f} ns without spring damping and {damped:.2f} ns with it.")
        if "faster_numpy" in missed:
            numpy_ns = per_spring_substep(min(tp[100]["samples"]["numpy"]), tp[100]["springs"])
            c_ns = per_spring_substep(min(tp[100]["samples"]["c"]), tp[100]["springs"])
            f = GOAL_FASTER["numpy"]
            w(f"- *{f:g}x numpy*: numpy {m['numpy']} with `np.bincount` runs this scene at {numpy_ns:.1f} ns per "
              f"spring-substep here; {f:g}x would need libmss at {numpy_ns / f:.2f} ns, against its {c_ns:.2f} ns "
              "in this run.")
        if "bandwidth" in missed:
            ratio = min(tp[1000]["samples"]["c"]) / min(tp[1000]["samples"]["triad"])
            extra = (ratio - 1.0) * tp[1000]["bytes"] / tp[1000]["particles"]
            w(f"- *1000 x 1000 against the bandwidth bound*: the bound counts only the bytes a sub-step cannot "
              f"avoid ({BYTES_PER_SPRING} B per spring, {BYTES_PER_PARTICLE} B per particle). At the triad's "
              f"bandwidth in this run, libmss's sub-step takes as long as moving {ratio:.2f}x those bytes, "
              f"{extra:.0f} B more per particle and sub-step. Beyond the bound's bytes libmss's sub-step writes and "
              "reads its force array (the springs scatter into it, the integration reads it right after and writes "
              "the next sub-step's external forces), and each step adds the state check (which also keeps the copy "
              "for an unstable step) and a finiteness check.")
            if 100 in tp:
                triad_ns = per_spring_substep(min(tp[1000]["samples"]["triad"]), tp[1000]["springs"])
                cached_ns = per_spring_substep(min(tp[100]["samples"]["c"]), tp[100]["springs"])
                w(f"- *the arithmetic against the bound*: the same sub-step on the 100 x 100 grid, whose state stays "
                  f"in the cache, takes {cached_ns:.2f} ns per spring-substep, {cached_ns / triad_ns:.2f}x the "
                  f"bound's {triad_ns:.2f} ns at 1000 x 1000: were every byte free, the arithmetic alone would "
                  "leave libmss there.")
        th = res.get("threads", {})
        for n in GOAL_THREADS_SIZES:
            if f"threads_{n}" in missed and n in th.get("sizes", {}):
                c = th["sizes"][n]["c"]["samples"]
                t1, t2 = th["threads"][0], th["threads"][-1]
                w(f"- *{t2} threads at {n} x {n}*: {min(c[t2]) * 1e6:.0f} us a frame against {min(c[t1]) * 1e6:.0f} "
                  f"on {t1}. One thread runs each frame's sub-steps in waves (docs/physics.md 2.0: a sweep over the "
                  "springs serves several sub-steps while they are in the cache); several threads go sub-step by "
                  "sub-step, because a part's first springs reach the particles at its cut, whose forces come last "
                  "from the part before it: a wave on a part would wait there for the whole sub-step of the part "
                  "before.")
        w("")
    w("## 1. Throughput")
    w("")
    k = scenes.BENCHMARK_GRID_STIFFNESS
    w("libmss runs with the energy guard off in this section and in section 5 (`--no-energy-guard`, "
      "`set_energy_guard(False)`): the peers and the previous build check nothing, and section 2 gives the "
      "guard's cost.")
    w("")
    w("The benchmark grid (`libmss.benchmark_grid`, bindings/libmss/_scenes.py; mss-bench-grid builds the same "
      f"world in C, bit for bit, tests/bench/test_bench_scene.py): n x n particles of {scenes.BENCHMARK_GRID_MASS:g} "
      f"kg, spacing {scenes.BENCHMARK_GRID_SPACING:g} m, structural springs only (2 n (n - 1)), each "
      f"{scenes.BENCHMARK_GRID_HZ:g} Hz with damping ratio {scenes.BENCHMARK_GRID_DAMPING_RATIO:g} "
      f"(k = m_eff (2 pi f)^2 = {k:.4g} N/m, m_eff = m / 2; c_s = {scenes.BENCHMARK_GRID_SPRING_DAMPING:.4g} N s/m), "
      f"gravity {scenes.BENCHMARK_GRID_GRAVITY[1]:g} m/s^2, the two top corners nailed, no walls, "
      f"{1 / peers.DT:.0f} Hz frames of {peers.SUBSTEPS} sub-steps of semi-implicit Euler; float64 except Box2D "
      "(float32). Peers: **libmss (C)**, `mss-bench-grid` (a fresh world per run, one untimed frame, then a timed "
      f"loop of `mss_world_step`); **libmss (Python)**, a Python loop of `World.step(dt, {peers.SUBSTEPS})`; "
      "**numpy**, the same integrator written in bench/peers.py, vectorised with `np.bincount` scatter; **Box2D**, "
      "pyb2d3 with libmss.box2d's translation (circle bodies that touch nothing, distance-joint springs, sleeping "
      f"off), one `world.step(dt, {peers.SUBSTEPS})` per frame; **warp**, NVIDIA Warp's CPU device, float64: "
      "three kernels per sub-step (external force, springs scattered with atomic adds, integration; "
      "bench/warp_kernels.py), the frame's twelve launches recorded once and replayed, either as a CPU graph "
      "(`wp.ScopedCapture(device=\"cpu\")`, replayed by `wp.capture_launch`) or as the `wp.Launch` objects of "
      "`wp.launch(..., record_cmd=True)` called from a Python loop; **numba**, the same loops compiled with "
      "`@njit` (fastmath off): serial, scattering into a force array as libmss, and `parallel=True` with "
      "`prange` over the springs (into a per-spring force array) and over the particles (each gathering its "
      "springs), on numba's default thread count; **pymunk**, Chipmunk2D (float64) with a body per particle "
      "(the grid's mass, infinite moment, no shape), a `DampedSpring` per spring (the grid's rest length, k and "
      f"c_s), the grid's gravity, {peers.SUBSTEPS} `space.step(dt / {peers.SUBSTEPS})` per frame, run up to "
      f"{PYMUNK_MAX} x {PYMUNK_MAX}. The peers of optional packages (warp-lang, numba, pymunk) say so in their row "
      "when their package is missing. **triad bound**: `mss-bench-triad` "
      "(a[i] = b[i] + s c[i], STREAM counting) on three arrays holding together as many bytes as one sub-step must "
      f"move in libmss's layout ({BYTES_PER_SPRING} B per spring, {BYTES_PER_PARTICLE} B per particle: "
      "ends, rest length, k; x and v read and written, inverse mass), converted to the time those bytes take: a "
      "sub-step that sweeps the whole state once cannot be faster than that (libmss's waves, up to four "
      "sub-steps a sweep on one thread, with walls while no particle reaches one, docs/physics.md 2.0, need "
      "not). All peers run interleaved, round by round, in rotating order.")
    w("")
    if res.get("divider"):
        dv = res["divider"]
        w(f"**The spring loop's floor**: `mss-bench-divider` times the float64 square root and division every "
          f"spring needs, alone, {dv['lanes']} lanes at a time (the library's widest spring loop on this CPU) on data "
          f"in the L1 cache: {1e9 * min(dv['seconds_per_pair']):.2f} ns per spring (best of {len(dv['seconds_per_pair'])} "
          "runs), a time no sub-step can beat per spring.")
        w("")
    w("| grid | springs | peer | frames per run | ns / spring / sub-step: min | spread | us / frame: min "
      "| peer / libmss (C) | libmss (C) / triad bound |")
    w("|---|---|---|---|---|---|---|---|---|")
    for n in sorted(tp):
        d = tp[n]
        c_min = min(d["samples"]["c"])
        for p in ("c", "c_base", *PEERS[1:], "triad"):
            label = d.get("labels", {}).get(p, LABEL[p])
            if p in d.get("missing", {}):
                w(f"| {n} x {n} | {d['springs']} | {label} | - | - | - | - | {d['missing'][p]} | |")
                continue
            if p not in d["samples"]:
                continue  # c_base without --baseline-bin
            s = d["samples"][p]
            frames = d["frames"].get(p, "-") if p != "triad" else "-"
            ratio = f"{min(s) / c_min:.1f}x" if p != "c" else "1"
            if p != "c" and not d["check"].get(p + "_ok", True):
                ratio = f"({ratio}: not the same physics, see the check)"
            bound = f"{c_min / min(d['samples']['triad']):.2f}x" if p == "c" else ""
            w(f"| {n} x {n} | {d['springs']} | {label} | {frames} | {per_spring_substep(min(s), d['springs']):.2f} "
              f"| {spread(s):.2f} | {min(s) * 1e6:.2f} | {ratio} | {bound} |")
    w("")
    runs = len(next(iter(tp.values()))["samples"]["c"])
    w(f"Runs per peer and size: {runs}. ![throughput]({'img/' + files['throughput']})")
    w("")
    oh = res["overhead"]
    diffs = sorted(p - c for p, c in zip(oh["python"], oh["c_loop"]))
    overhead = diffs[len(diffs) // 2]
    py_minus_c = ", ".join(f"{(min(tp[n]['samples']['python']) - min(tp[n]['samples']['c'])) * 1e6:+.2f} us at "
                           f"{n} x {n}" for n in sorted(tp))
    w("")
    w(f"**Python overhead per call**: on a world of one free particle, a Python loop of `World.step(dt, 1)` takes "
      f"{min(oh['python']) * 1e6:.2f} us per call and the C++ loop {min(oh['c_loop']) * 1e6:.2f} us: the Python "
      f"call overhead is {overhead * 1e6:.2f} us per call (median over the runs of the difference). Per frame, "
      f"libmss (Python) minus libmss (C) (the minima in the table) is {py_minus_c}. The two are not the same "
      "binary: the Python extension is its own build of the core (scikit-build-core, Release, installed into the "
      "venv), not the one mss-bench-grid links, and it steps one long-lived world in the Python process, while "
      "mss-bench-grid builds a fresh world per run.")
    w("")
    large = [n for n in sorted(tp) if tp[n]["check"] is not None and tp[n]["check"]["frames"] != CHECK_FRAMES]
    w(f"**Same physics** (every engine from its first frame to frame {CHECK_FRAMES}"
      + (" (" + ", ".join(f"{tp[n]['check']['frames']} at {n} x {n}" for n in large) + ")" if large else "")
      + ", then all particle positions compared with libmss from Python; relative to the largest displacement of "
      f"any particle; numpy passes below {NUMPY_TOLERANCE:g}, Box2D below {BOX2D_TOLERANCE:g}):")
    w("")
    w("| grid | C == Python (bottom-left particle, bit for bit) | numpy: max difference (relative) | "
      "Box2D: max difference (relative) |")
    w("|---|---|---|---|")
    for n in sorted(tp):
        c = tp[n]["check"]
        if c is None:
            continue
        w(f"| {n} x {n} | {'yes' if c['c_equals_python'] else 'NO: ' + str(c['c_probe']) + ' vs ' + str(c['python_probe'])} "
          f"| {c['numpy_max_diff']:.2e} m ({c['numpy_rel']:.1e}){'' if c['numpy_ok'] else ' FAILS'} "
          f"| {c['box2d_max_diff']:.2e} m ({c['box2d_rel']:.1e}){'' if c['box2d_ok'] else ' FAILS'} |")
    w("")
    passed = [tp[n]["check"]["box2d_rel"] for n in sorted(tp) if tp[n]["check"] and tp[n]["check"]["box2d_ok"]]
    failed = [n for n in sorted(tp) if tp[n]["check"] and not (tp[n]["check"]["box2d_ok"] and tp[n]["check"]["numpy_ok"])]
    text = ("numpy runs the same float64 arithmetic in another summation order, so it agrees to rounding; Box2D "
            "integrates the same springs as soft constraints in float32 (libmss.box2d, bindings/libmss/box2d.py, "
            "notes 1 and 2), so it agrees to its model error")
    if passed:
        lo, hi = f"{min(passed):.1e}", f"{max(passed):.1e}"
        span = lo if lo == hi else f"{lo} to {hi}"
        text += f", here {span} of the largest displacement where it passes"
    text += "."
    if failed:
        text += (" Where an engine fails the check (" + ", ".join(f"{n} x {n}" for n in failed) + "), its ratios "
                 "are printed in parentheses: it is not running the same physics there.")
    w(text + " After the check every run continues from the state it reached. Box2D build times: "
      + ", ".join(f"{n} x {n}: {tp[n]['box2d_build_s']:.1f} s" for n in sorted(tp))
      + " (each body is created with its joints to already existing neighbours, so the grid stays one island).")
    w("")
    w("The peers of optional packages, checked the same way (pymunk against a fresh libmss reference where "
      "its check is shorter): warp and numba below "
      f"{JIT_TOLERANCE:g} (the same float64 arithmetic), pymunk below {PYMUNK_TOLERANCE:g} on its lead position "
      "y + h v (bench/run.py, PYMUNK_TOLERANCE: Chipmunk moves the bodies before it applies the springs, so its "
      "positions trail libmss's by exactly one sub-step for Hooke's springs and gravity, and y + h v is libmss's "
      "position; what remains is Chipmunk's implicit, spring-by-spring damping against libmss's explicit one). "
      "The raw position y is printed too.")
    w("")
    w("| grid | peer | frames | max difference (relative) | |")
    w("|---|---|---|---|---|")
    for n in sorted(tp):
        c = tp[n]["check"]
        for p in OPTIONAL:
            if p in tp[n].get("missing", {}):
                w(f"| {n} x {n} | {LABEL[p]} | - | - | {tp[n]['missing'][p]} |")
                continue
            r = c["peers"][p]
            verdict = ("bit for bit" if r["bits"] else "passes") if r["ok"] else "FAILS"
            extra = ""
            if p == "pymunk":
                extra = f"; raw position y: {r['raw_max_diff']:.2e} m ({r['raw_rel']:.1e})"
            w(f"| {n} x {n} | {tp[n].get('labels', {}).get(p, LABEL[p])} | {r['frames']} | {r['max_diff']:.2e} m "
              f"({r['rel']:.1e}) | {verdict}{extra} |")
    w("")
    w("Build times of the optional peers (numba's and warp's include compiling, once per process): "
      + "; ".join(f"{n} x {n}: " + ", ".join(f"{LABEL[p]} {t:.1f} s" for p, t in tp[n].get("build_s", {}).items())
                  for n in sorted(tp)) + ".")
    w("")
    if res.get("baseline"):
        w(f"**Before and after** (`--baseline-bin {res['baseline']}`): the baseline's mss-bench-grid ran "
          "interleaved with the others in the same rounds; new / old is the ratio of the minima (below 1: the new "
          "build is faster).")
        w("")
        w("| grid | libmss (C) us / frame: min | baseline us / frame: min | new / old | old / new | "
          "same position after the check (bit for bit) |")
        w("|---|---|---|---|---|---|")
        for n in sorted(tp):
            d = tp[n]
            new_, old_ = min(d["samples"]["c"]), min(d["samples"]["c_base"])
            same = "yes" if d["check"]["c_base_equals_c"] else (f"no: {d['check']['c_base_probe']} vs "
                                                                  f"{d['check']['c_probe']}")
            w(f"| {n} x {n} | {new_ * 1e6:.2f} | {old_ * 1e6:.2f} | {new_ / old_:.3f} | {old_ / new_:.2f}x | {same} |")
        w("")
    w("## 2. Cost breakdown: a scene pays for what it uses")
    w("")
    w("libmss from C on the same grid with spring damping and walls off and on (walls: the box "
      "`libmss._scenes.benchmark_grid_walls(n)`, x in [-1, n] and y in [-3 n, 1], set out of the grid's reach so "
      "that they cost their check), and with the setting `flush_subnormals` off (IEEE subnormal numbers, "
      "docs/physics.md 2.0: the grid, released from rest, makes them at the front of its first disturbance once "
      "that front is some 150 springs out, so within the frames timed at 100 x 100 and not within those at "
      "1000 x 1000). Every variant but the last has the energy guard on (the default since 0.3.0: one energy pass "
      "over particles and springs per frame, whatever the sub-step count, docs/physics.md section 5); the last "
      "turns it off, so 'damping' against it is the guard's cost. Interleaved runs.")
    w("")
    w("| grid | variant | ns / spring / sub-step: min | spread | against no damping, no walls |")
    w("|---|---|---|---|---|")
    for n, d in sorted(res["breakdown"].items()):
        base = min(d["samples"][VARIANTS[0][0]])
        for v, _ in VARIANTS:
            s = d["samples"][v]
            w(f"| {n} x {n} | {v} | {per_spring_substep(min(s), d['springs']):.2f} | {spread(s):.2f} | "
              f"{min(s) / base:.2f}x |")
    w("")
    w("## 3. Work-precision")
    w("")
    wc = res["wp_config"]
    ch = res["work_precision"]["chain"]
    for line in accuracy.work_precision_method(wc["libmss_substeps"], wc["box2d_substeps"], wc["repeats"],
                                               ch["reference_substeps"]):
        w(line)
    chain_errors = [r["error"] for r in ch["rows"] if math.isfinite(r["error"]) and r["error"] > 0]
    smallest = min(chain_errors) if chain_errors else None
    if smallest is None:
        compare = ""
    elif ch["reference_check"] < smallest:
        compare = f", below the smallest error in its table ({smallest:.1e})"
    else:
        compare = f", NOT below the smallest error in its table ({smallest:.1e}): the reference is too coarse"
    w("")
    w(f"The chain's reference (RK4, {ch['reference_substeps']} sub-steps per frame) differs from RK4 at half its "
      f"sub-steps by {ch['reference_check']:.1e} (relative){compare}.")
    w("")
    for scene, d in res["work_precision"].items():
        w(f"### {scene}")
        w("")
        w(f"![{scene}](img/{files['wp-' + scene]})")
        w("")
        w("| engine | integrator | sub-steps | error | cost (s per simulated s) | cost spread |")
        w("|---|---|---|---|---|---|")
        for r in d["rows"]:
            err = "blew up" if r["blew_up"] else fmt(r["error"])
            w(f"| {r['engine']} | {r['integrator']} | {r['substeps']} | {err} | {fmt(r['cost'])} | "
              f"{fmt(r['cost_spread'])} |")
        w("")
        w("Against Box2D: for every Box2D run, the cheapest libmss run (any integrator) with at most its error.")
        w("")
        w("| Box2D sub-steps | Box2D error | Box2D cost | libmss | libmss error | libmss cost | Box2D / libmss cost |")
        w("|---|---|---|---|---|---|---|")
        for p in accuracy.wp_goal(d["rows"]):
            ratio = "-" if p["ratio"] is None else f"{p['ratio']:.1f}x"
            w(f"| {p['box2d_substeps']} | {fmt(p['box2d_error'])} | {fmt(p['box2d_cost'])} | {p['libmss'] or 'none'} | "
              f"{fmt(p['libmss_error'])} | {fmt(p['libmss_cost'])} | {ratio} |")
        w("")
    w("## 4. Stability map of the default scene")
    w("")
    ds = libmss.default_scene()
    free = ~np.asarray(ds.nailed, dtype=bool)
    masses = sorted({float(x) for x in np.asarray(ds.masses)[free]})
    damping = ("no damping" if ds.point_damping == 0 and ds.spring_damping == 0 else
               f"point damping {ds.point_damping:g} N s/m, spring damping {ds.spring_damping:g} N s/m")
    guard = accuracy.STAB_GUARD
    st = res["stability"]
    w(f"The default scene (`libmss.default_scene()`: {int(free.sum())} free particles of "
      f"{', '.join(f'{x:g}' for x in masses)} kg in a chain from a nail, walls, restitution {ds.restitution:g}, "
      f"{damping}) with K changed: for each integrator and sub-step count, the largest K that survives "
      f"{res['stability_seconds']:g} s of simulated time in {1 / accuracy.DT:.0f} Hz frames with the energy guard "
      f"(`set_energy_guard(True, {guard:g})`: blow-up = non-finite, or the energy above the lowest reachable "
      f"potential over {guard:g}x its start), found by {st[0]['iters']} bisection steps on log K (so the largest "
      f"K that survived is within a factor {bisect_factor(st[0], 'iters'):.4g} of the limit); and the K at which "
      "`max_stable_dt()` "
      "(the Gershgorin bound with damping, docs/physics.md) equals the sub-step, also by bisection. The search "
      f"range is [{fmt(st[0]['lo'])}, {fmt(st[0]['hi'])}]: a value at the top means 'at least'; 'none' means no K "
      "in the range.")
    w("")
    if any(r["integrator"] == "euler" for r in st) and all(r["predicted"] is None for r in st if r["integrator"] == "euler"):
        w("Explicit Euler on an undamped scene has no stable step by the formula (its energy grows by "
          "(1 + (omega h)^2) every step, docs/physics.md), hence 'none' predicted; the measured K is the largest "
          f"whose growth stays under the guard's {guard:g}x within the run.")
        w("")
    both = [r for r in st if r["measured"] is not None and r["predicted"] is not None
            and r["measured"] < r["hi"] and r["predicted"] < r["hi"]]
    # below the prediction by more than the bisection can tell apart
    below = [r for r in both if r["measured"] * bisect_factor(r, "iters") < r["predicted"]]
    if both:
        text = (f"Of the {len(both)} rows with both limits inside the range, {len(both) - len(below)} have the "
                "measured limit at or above the predicted one, to the bisection's resolution")
        if below:
            text += (", and these below it: " + ", ".join(f"{r['integrator']} at {r['substeps']} sub-steps"
                                                          for r in below))
        w(text + ". The Gershgorin bound over-estimates omega_max, so the prediction should be on the safe side; "
          "a measured limit below it points at `max_stable_dt()` or at the integrator.")
        w("")
    w(f"![stability](img/{files['stability']})")
    w("")
    w("| integrator | sub-steps | largest stable K, measured | predicted | measured / predicted |")
    w("|---|---|---|---|---|")
    for r in st:
        meas, pred = r["measured"], r["predicted"]
        ratio = f"{meas / pred:.2f}" if meas and pred and meas < r["hi"] and pred < r["hi"] else "-"
        top = lambda v: "none" if v is None else (f">= {fmt(v)}" if v >= r["hi"] else fmt(v))  # noqa: E731
        w(f"| {r['integrator']} | {r['substeps']} | {top(meas)} | {top(pred)} | {ratio} |")
    w("")
    w("## 5. Threads")
    w("")
    th = res["threads"]
    w(f"The benchmark grid on {' and '.join(str(t) for t in th['threads'])} threads (the world setting `threads`: C "
      "`mss_world_def.threads`, Python `World(threads=N)`, `mss-bench-grid --threads N`), at every size of "
      "section 1: libmss (C) and libmss (Python), interleaved round by round; speed-up = the 1-thread minimum "
      "over the 2-thread minimum. Bit identity: in C the hash of the whole final state (`mss_world_hash`: every "
      "position, velocity, mass and spring value, which leaves out the thread count) of every run on every thread "
      "count; in Python the whole positions and velocities arrays and `state_hash()` of the worlds stepped the "
      "same frames on each thread count.")
    w("")
    if th["c_missing"] and th["python_missing"]:
        w(f"Threads: not available in this build ({th['c_missing']}; {th['python_missing']}).")
    else:
        for side, why in (("C", th["c_missing"]), ("Python", th["python_missing"])):
            if why:
                w(f"libmss ({side}) on threads: not available in this build ({why}).")
                w("")
        w("Rounds and the one-minute load average at the start and end of each size's rounds: " + "; ".join(
            f"{n} x {n}: {e['rounds']} rounds, load {e['load_start']:.2f} to {e['load_end']:.2f}"
            for n, e in th["sizes"].items() if "rounds" in e) + ".")
        w("")
        w("| grid | peer | frames per run | us / frame, 1 thread: min | 2 threads: min | spread (1, 2) | "
          "speed-up | same result on 1 and 2 threads |")
        w("|---|---|---|---|---|---|---|---|")
        t1, t2 = th["threads"][0], th["threads"][-1]
        for n, e in sorted(th["sizes"].items()):
            for kind in ("c", "python"):
                if kind not in e:
                    continue
                d = e[kind]
                a, b = d["samples"][t1], d["samples"][t2]
                if kind == "c":
                    same = "yes, bit for bit" if d["bits_equal"] else "NO: " + ", ".join(
                        f"{T} threads: hash {d['hashes'][T][0]}" for T in th["threads"])
                else:
                    same = ("positions and velocities bit for bit" if d["positions_equal"] and d["velocities_equal"]
                            else "NO: positions " + ("equal" if d["positions_equal"] else "differ") + ", velocities "
                            + ("equal" if d["velocities_equal"] else "differ"))
                    same += "; state_hash " + ("equal" if d["hash_equal"] else "differs")
                w(f"| {n} x {n} | {LABEL[kind]} | {e['frames'][kind]} | {min(a) * 1e6:.2f} | {min(b) * 1e6:.2f} | "
                  f"{spread(a):.2f}, {spread(b):.2f} | {min(a) / min(b):.2f}x | {same} |")
    w("")
    w("## 6. Two Python threads (the GIL)")
    w("")
    g = res["gil"]
    sz = sorted(g["springs"])
    w(f"bench/gil.py: two benchmark grids, {sz[0]} x {sz[0]} and {sz[1]} x {sz[1]}, stepped in two Python threads "
      "at once against the same two one after the other in one thread (wall-clock; each world carries on from "
      "run to run); and World.save of the "
      f"{g['save_size']} x {g['save_size']} grid to two files ({g['file_bytes'] / 1e6:.1f} MB each), and "
      "libmss.load of two such files, the same way. Ratio = one after the other / at once (minima): 1.0x while "
      "the call holds the GIL; the ideal, (t_a + t_b) / max(t_a, t_b) from the one-after-the-other runs, is "
      "what a perfect release would give. With the same frames the larger grid has "
      f"{g['springs'][sz[1]] / g['springs'][sz[0]]:.0f}x the springs, so the ideal stays near 1.1x; the equal-work "
      f"pair gives the {sz[0]} x {sz[0]} world {g['frames_equal_work'][sz[0]]} frames to the "
      f"{g['frames_equal_work'][sz[1]]} of the other (their per-frame times in a short calibration run first: "
      f"{g['per_frame_s'][sz[0]] * 1e3:.2f} and {g['per_frame_s'][sz[1]] * 1e3:.2f} ms). Goal: >= {GOAL_GIL:g}x "
      "on the equal-work pair once World.step releases the GIL.")
    w("")
    w("| pair | frames | one after the other: min (s) | at once: min (s) | spread (after, at once) | ratio | ideal |")
    w("|---|---|---|---|---|---|---|")
    for pr in g["pairs"]:
        frames = "-" if pr["frames"] is None else ", ".join(f"{v} at {k} x {k}" for k, v in sorted(pr["frames"].items()))
        w(f"| {pr['name']} | {frames} | {min(pr['sequential']):.4f} | {min(pr['threads']):.4f} | "
          f"{spread(pr['sequential']):.2f}, {spread(pr['threads']):.2f} | {pr['ratio']:.2f}x | "
          f"{min(pr['ideal']):.2f}x |")
    w("")
    w(f"The loaded worlds equal the saved one (scene text): {'yes' if g['load_same_world'] else 'NO'}. "
      f"The machine has {m['cores']} cores; whatever else runs on it takes from the 'at once' runs first.")
    w("")
    guarantees_section(w, res["guarantees"])
    if "rollouts" in res:
        import rollouts

        rollouts.write_section(w, res["rollouts"])
    if "contacts" in res:
        import contacts

        contacts.write_section(w, res["contacts"])
    if "edits" in res:
        import edits

        edits.write_section(w, res["edits"])
    out.mkdir(parents=True, exist_ok=True)
    path = out / "benchmarks.md"
    path.write_text("\n".join(L) + "\n")
    return path


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description="libmss benchmark suite: writes benchmarks.md and plots")
    ap.add_argument("--bin", help="directory holding mss-bench-grid and mss-bench-triad (default build/bench)")
    ap.add_argument("--out", default=str(ROOT / "docs"), help="where benchmarks.md and img/ go (default docs)")
    ap.add_argument("--quick", action="store_true", help="smallest size, few runs: the smoke test")
    ap.add_argument("--runs", type=int, help="runs per peer and size (default 7; quick 2)")
    ap.add_argument("--sizes", type=int, nargs="+", help="grid sizes (default 10 100 316 1000; quick 10)")
    ap.add_argument("--raw", help="also write every measurement as JSON here")
    ap.add_argument("--baseline-bin", metavar="DIR",
                    help="an older build's mss-bench-grid directory: timed in the same rounds, new / old reported")
    ap.add_argument("--only", choices=["rollouts", "contacts", "edits"],
                    help="run this section alone and put it into OUT/benchmarks.md (the rest of the file kept)")
    args = ap.parse_args(argv)
    if args.only:
        return only_section(args.only, Path(args.out), args.quick, args.runs, args.raw, args.bin,
                            args.baseline_bin)
    import accuracy

    bindir = find_bin(args.bin)
    quick = args.quick
    sizes = args.sizes or ([10] if quick else [10, 100, 316, 1000])
    runs = args.runs or (2 if quick else 7)
    progress(f"libmss benchmarks: sizes {sizes}, {runs} runs, C programs from {bindir}")
    res: dict = {"machine": machine_info(), "quick": quick, "bindir": os.path.relpath(bindir, ROOT)}
    baseline = None
    if args.baseline_bin:
        baseline = Path(args.baseline_bin)
        if not (baseline / "mss-bench-grid").exists():
            raise SystemExit(f"bench/run.py: no mss-bench-grid in --baseline-bin {baseline}")
        res["baseline"] = label_dir(baseline)
    res["throughput"] = throughput(bindir, sizes, runs, quick, baseline)
    res["divider"] = divider_floor(bindir, runs)
    progress("threads")
    res["threads"] = thread_scaling(bindir, sizes, runs, quick)
    progress("two Python threads (the GIL)")
    res["gil"] = gil_section(quick, runs)
    progress("Python call overhead on a one-particle world")
    res["overhead"] = call_overhead(runs, 2000 if quick else 20000)
    res["breakdown"] = breakdown(bindir, [10] if quick else [100, 1000], runs, quick)
    if quick:
        res["wp_config"] = {"libmss_substeps": [1, 4], "box2d_substeps": [1, 4], "repeats": 1}
        res["work_precision"] = accuracy.work_precision(*res["wp_config"].values(), progress, ref_substeps=256)
        res["stability_seconds"] = 1.0
        res["stability"] = accuracy.stability_map([1, 4], 6, progress, seconds=1.0)
    else:
        res["wp_config"] = {"libmss_substeps": [1, 2, 4, 8, 16, 32, 64], "box2d_substeps": [1, 2, 4, 8, 16],
                            "repeats": 5}
        res["work_precision"] = accuracy.work_precision(*res["wp_config"].values(), progress)
        res["stability_seconds"] = accuracy.STAB_SECONDS
        res["stability"] = accuracy.stability_map([1, 2, 4, 8, 16, 32, 64], 16, progress)
    progress("guarantees: orders, limits, automatic sub-steps, implicit solves")
    import guarantees
    import rollouts
    import spectrum

    res["guarantees"] = {"orders": guarantees.observed_orders(), "limits": guarantees.stability_limits(),
                         "networks": spectrum.network_limits(),
                         "auto": guarantees.auto_hard_cases(60 if quick else 600),
                         "implicit": guarantees.implicit_solves(1 if quick else 3)}
    progress("rollouts: many worlds at once")
    res["rollouts"] = rollouts.measure(quick, progress, args.runs)
    import contacts

    progress("contacts: the cost of contact, the broad phase, the pile against the peers")
    res["contacts"] = contacts.measure(quick, progress, args.runs)
    import edits

    progress("edits: what the edit history costs")
    res["edits"] = edits.measure(bindir, quick, progress, args.runs, baseline)
    res["goals"] = goals(res)
    res["elapsed_s"] = time.perf_counter() - START
    res["load_end"] = os.getloadavg()[0] if hasattr(os, "getloadavg") else 0.0
    path = write_report(res, Path(args.out), quick)
    if args.raw:
        Path(args.raw).write_text(json.dumps(res, indent=1, default=str))
    progress(f"wrote {path} and its plots in {Path(args.out) / 'img'}")
    for gl in res["goals"]:
        print(f"goal: {gl['goal']}: target {gl['target']}, measured {gl['measured']}: {goal_verdict(gl, 'met', 'NOT met')}",
              file=sys.stderr)
    return 0


def only_section(name: str, out: Path, quick: bool, runs: Optional[int], raw: Optional[str],
                 bin_arg: Optional[str] = None, baseline: Optional[str] = None) -> int:
    """One section alone (8, rollouts; 9, contacts; 10, edits): measured, then written into
    out/benchmarks.md in place of that section there (or after its last section, or into a
    new file), the rest of the file as it was; the section says that it comes from a run of
    its own."""
    import contacts
    import edits
    import rollouts

    module = {"rollouts": rollouts, "contacts": contacts, "edits": edits}[name]
    m = machine_info()
    progress(f"{name} alone{' (--quick)' if quick else ''}: libmss {m['libmss']} at {m['commit']}")
    if module is edits:
        res = edits.measure(find_bin(bin_arg), quick, progress, runs, Path(baseline) if baseline else None)
    else:
        res = module.measure(quick, progress, runs)
    lines: List[str] = []
    module.write_section(lines.append, res)
    lines[1:1] = ["", f"*Measured in a run of its own* (`bench/run.py --only {name}`{' --quick' if quick else ''}, "
                  f"{m['date']}, libmss {m['libmss']} at {m['commit']}, on {m['cpu']}, {m['cores']} cores), not in "
                  "the run of the sections before it; the Goals table at the top does not list its goals, the table "
                  "at its end does."]
    path = out / "benchmarks.md"
    old = path.read_text().splitlines() if path.exists() else ["# Benchmarks", ""]
    start = next((i for i, line in enumerate(old) if line.startswith(module.HEADING)), None)
    if start is None:
        new = old + ([""] if old and old[-1] else []) + lines
    else:
        end = next((j for j in range(start + 1, len(old)) if old[j].startswith("## ")), len(old))
        new = old[:start] + lines + old[end:]
    out.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(new).rstrip("\n") + "\n")
    if raw:
        Path(raw).write_text(json.dumps({"machine": m, name: res}, indent=1, default=str))
    progress(f"wrote {module.HEADING[3:]} into {path}")
    for gl in res["goals"]:
        print(f"goal: {gl['goal']}: target {gl['target']}, measured {gl['measured']}: "
              f"{goal_verdict(gl, 'met', 'NOT met')}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

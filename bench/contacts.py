# SPDX-License-Identifier: MIT
"""Contacts, for bench/run.py (section 9 of docs/benchmarks.md; ``bench/run.py --only contacts``).

Three measurements, each timed by ``contact_peers.time_frames`` (untimed frames first, then
the median, min and max of several runs, ``time.perf_counter``):

(a) the cost of contact: a 100 x 100 cloth (0.012 m spacing, radius 0.005 m, K = 5, point
    damping) falling onto a circle obstacle with self-contact on (``collisions=True``: every
    pair not joined by a spring) against the same cloth with no contact at all, at the same
    sub-steps, interleaved; goal: at most 2.5x;
(b) the broad phase's scaling: N particles of radius 0.005 m at rest on a jittered grid
    (one per 0.012 m square, so every particle has neighbours in reach and a few touch:
    the first frame pushes those apart, and every frame after does the same work), no
    gravity, no walls, collisions on, one sub-step a frame, from 10^3 to 10^6: the time per
    particle and sub-step should stay flat (O(n));
(c) the pile against Box2D and pymunk at equal sub-steps (bench/contact_peers.py: the
    same discs in the same box); goal: libmss at least 20x faster than each.
"""

from __future__ import annotations

import os
import statistics
import time
from typing import Callable, Dict, List, Optional

import numpy as np

import contact_peers
import goals_table
import libmss

CLOTH = {"n": 100, "spacing": 0.012, "radius": 0.005, "shear": 0.003, "top": 1.4, "stiffness": 5.0,
         "point_damping": 0.002, "substeps": 8, "frames": 30, "warmup": 60}
CIRCLE = (0.0, -0.5, 0.3)
SCALING = (1_000, 10_000, 100_000, 1_000_000)
SCALING_RADIUS, SCALING_CELL = 0.005, 0.012
PILE_SIZES = (100, 300, 1000)
OBSTACLE_COUNTS = (1, 10, 50, 200)
QUICK = {"cloth_n": 30, "scaling": (1_000, 10_000), "pile": (100,), "repeats": 2, "obstacles": (1, 10)}
REPEATS = 5
HEADING = "## 9. Contacts"


def cloth(contact: bool, n: int = CLOTH["n"]) -> libmss.World:
    """The 100 x 100 cloth (row i shifted by i times the shear, so it does not fall flat), free,
    from 1.4 m onto the circle and the floor; contact on or off. No two particles touch at the
    start (the rows and columns are 0.012 m apart, the diagonals 0.015 m, the reach 0.01 m)."""
    s = CLOTH["spacing"]
    w = libmss.World(n * n, spring_capacity=2 * n * (n - 1), walls=(-1.5, -1.5, 1.5, 1.5),
                     stiffness=CLOTH["stiffness"], point_damping=CLOTH["point_damping"], collisions=contact)
    w.set_history_limits(0, 0)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    xy = np.column_stack([(j.ravel() - (n - 1) / 2) * s + CLOTH["shear"] * i.ravel(), CLOTH["top"] - i.ravel() * s])
    w.add_particles(xy, radius=CLOTH["radius"])
    idx = np.arange(n * n).reshape(n, n)
    ends = np.concatenate([np.column_stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()]),
                           np.column_stack([idx[:-1, :].ravel(), idx[1:, :].ravel()])])
    w.add_springs(ends.astype(np.int64))
    if contact:
        w.add_circle(*CIRCLE)
    w.set_energy_guard(False)
    return w


def time_worlds(worlds: dict, repeats: int, progress: Callable[[str], None], label: str) -> dict:
    """Seconds per frame of each world, CLOTH's sub-steps and frames a run, after its warm-up,
    the worlds interleaved run by run (forward, then backward)."""
    sub = CLOTH["substeps"]
    for name, w in worlds.items():
        progress(f"contacts: {label} ({name}) warm-up")
        for _ in range(CLOTH["warmup"]):
            w.step(libmss.FRAME_DT_DEFAULT, sub)
    runs: Dict[object, List[float]] = {k: [] for k in worlds}
    order = list(worlds)
    for r in range(repeats):
        for name in (order if r % 2 == 0 else order[::-1]):
            w = worlds[name]
            t0 = time.perf_counter()
            for _ in range(CLOTH["frames"]):
                w.step(libmss.FRAME_DT_DEFAULT, sub)
            runs[name].append((time.perf_counter() - t0) / CLOTH["frames"])
    return runs


def measure_cloth(quick: bool, repeats: int, progress: Callable[[str], None]) -> dict:
    n = QUICK["cloth_n"] if quick else CLOTH["n"]
    worlds = {"contact": cloth(True, n), "none": cloth(False, n)}
    sub = CLOTH["substeps"]
    runs = time_worlds(worlds, repeats, progress, f"cloth {n} x {n}")
    info = worlds["contact"].contact_info
    med = {k: statistics.median(v) for k, v in runs.items()}
    return {"n": n, "substeps": sub, "frames": CLOTH["frames"], "repeats": repeats, "runs": runs, "median": med,
            "ratio": med["contact"] / med["none"], "pairs": info.particle_pairs, "obstacle_hits": info.obstacle_hits}


def obstacle_cloth(k: int, n: int) -> libmss.World:
    """The cloth without self-contact and without gravity, at rest where it starts, above k circles
    of radius 0.03 m: the first k places of a lattice over the lower part of the box (20 a row,
    0.12 m apart, 10 rows 0.08 m apart, from y = -0.7 m down), none within reach of a particle.
    Every frame does the same work, and what it costs beyond the spring step is finding, for each
    particle, that no obstacle is near: the obstacles' broad phase."""
    w = cloth(False, n)
    w.gravity = (0.0, 0.0)
    for j in range(k):
        r, c = divmod(j, 20)
        w.add_circle(-1.14 + 0.12 * c + 0.06 * (r % 2), -0.7 - 0.08 * r, 0.03)
    return w


def measure_obstacles(counts, n: int, repeats: int, progress: Callable[[str], None]) -> dict:
    """ms per frame of the cloth falling through k obstacles, for each k, interleaved run by run
    after the same warm-up as the cloth above: what the obstacles' broad phase keeps from growing
    with k."""
    worlds = {k: obstacle_cloth(k, n) for k in counts}
    runs = time_worlds(worlds, repeats, progress, f"cloth {n} x {n} through k obstacles")
    return {"n": n, "substeps": CLOTH["substeps"], "frames": CLOTH["frames"], "runs": runs,
            "hits": {k: w.contact_info.obstacle_hits for k, w in worlds.items()}}


def scaling_world(n: int) -> libmss.World:
    side = int(np.ceil(np.sqrt(n)))
    rng = np.random.default_rng(0)
    k = np.arange(n)
    xy = np.column_stack([(k % side) * SCALING_CELL, (k // side) * SCALING_CELL])
    xy = xy + rng.uniform(-0.002, 0.002, size=xy.shape)
    w = libmss.World(n, spring_capacity=0, gravity=(0.0, 0.0), has_walls=False, collisions=True)
    w.set_history_limits(0, 0)
    w.add_particles(xy, radius=SCALING_RADIUS)  # at rest: every frame does the same work
    w.set_energy_guard(False)
    return w


def measure_scaling(sizes, repeats: int, progress: Callable[[str], None]) -> dict:
    rows = []
    for n in sizes:
        progress(f"contacts: broad phase, {n} particles")
        w = scaling_world(n)
        frames = max(1, 200_000 // n)
        w.step(libmss.FRAME_DT_DEFAULT, 1)
        runs = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(frames):
                w.step(libmss.FRAME_DT_DEFAULT, 1)
            runs.append((time.perf_counter() - t0) / frames / n)
        rows.append({"n": n, "frames": frames, "runs": runs, "median": statistics.median(runs),
                     "pairs": w.contact_info.particle_pairs})
    return {"rows": rows, "repeats": repeats}


def measure_pile(sizes, repeats: int, progress: Callable[[str], None]) -> dict:
    out = {}
    for n in sizes:
        progress(f"contacts: pile of {n} against Box2D and pymunk")
        out[n] = contact_peers.pile_peer_times(n, contact_peers.SUBSTEPS, contact_peers.FRAMES, repeats,
                                               contact_peers.WARMUP)
    return {"sizes": list(sizes), "substeps": contact_peers.SUBSTEPS, "frames": contact_peers.FRAMES,
            "repeats": repeats, "warmup": contact_peers.WARMUP, "results": out}


def measure(quick: bool, progress: Callable[[str], None], repeats: Optional[int] = None) -> dict:
    t0 = time.perf_counter()
    reps = repeats or (QUICK["repeats"] if quick else REPEATS)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else 0.0
    res = {"quick": quick, "load_start": load,
           "cloth": measure_cloth(quick, reps, progress),
           "scaling": measure_scaling(QUICK["scaling"] if quick else SCALING, reps, progress),
           "pile": measure_pile(QUICK["pile"] if quick else PILE_SIZES, reps, progress),
           "obstacles": measure_obstacles(QUICK["obstacles"] if quick else OBSTACLE_COUNTS,
                                          QUICK["cloth_n"] if quick else CLOTH["n"], reps, progress)}
    res["load_end"] = os.getloadavg()[0] if hasattr(os, "getloadavg") else 0.0
    res["elapsed_s"] = time.perf_counter() - t0
    res["goals"] = goals(res)
    return res


def _pile_ratio(per: dict, peer: str) -> Optional[float]:
    a, b = per.get("libmss (Python)", {}), per.get(peer, {})
    if "median" not in a or "median" not in b:
        return None
    return b["median"] / a["median"]


def goals(res: dict) -> List[dict]:
    c = res["cloth"]
    out = [{"goal": f"the {c['n']} x {c['n']} cloth with self-contact on a circle costs at most 2.5x the "
                    "spring-only step (same sub-steps)",
            "target": "<= 2.5x", "measured": f"{c['ratio']:.2f}x", "met": c["ratio"] <= 2.5,
            "note": "the contact passes cost more than the SIMD spring step they follow"}]
    rows = res["scaling"]["rows"]
    if len(rows) >= 2:
        ratio = rows[-1]["median"] / rows[0]["median"]
        out.append({"goal": f"the broad phase is linear: ns per particle-sub-step at {rows[-1]['n']} over "
                            f"{rows[0]['n']}", "target": "<= 2x", "measured": f"{ratio:.2f}x", "met": ratio <= 2.0,
                    "note": "the cost per particle grows with N (the caches)"})
    for peer in ("Box2D (pyb2d3)", "pymunk (Chipmunk2D)"):
        ratios = [_pile_ratio(per, peer) for per in res["pile"]["results"].values()]
        ratios = [r for r in ratios if r is not None]
        if ratios:
            worst = min(ratios)
            out.append({"goal": f"the pile: libmss at least 20x faster than {peer} at equal sub-steps (every N)",
                        "target": ">= 20x", "measured": f"{worst:.1f}x (lowest over N)", "met": worst >= 20.0,
                        "note": "the scalar contact passes are about as costly as the peer's solver"})
    return out


def _ms(v: float) -> str:
    return f"{1e3 * v:.3f}"


def write_section(w: Callable[[str], None], res: dict) -> None:
    w(HEADING)
    w("")
    w("bench/contacts.py" + (" in **--quick** mode: a smoke test, not a measurement" if res["quick"] else "")
      + f"; load average {res['load_start']:.2f} at the start, {res['load_end']:.2f} at the end; "
      f"{res['elapsed_s']:.0f} s.")
    w("")
    c = res["cloth"]
    w(f"**The cost of contact.** A {c['n']} x {c['n']} cloth (spacing {CLOTH['spacing']} m, radius "
      f"{CLOTH['radius']} m, K = {CLOTH['stiffness']}) falling onto a circle, self-contact on, against the same "
      f"cloth with no contact, {c['substeps']} sub-steps a frame, {c['frames']} frames a run, {c['repeats']} runs "
      f"interleaved; ms per frame, median [min, max]. At the end, the contact cloth had {c['pairs']} touching "
      f"pairs and {c['obstacle_hits']} contacts with the circle in its last sub-step.")
    w("")
    w("| cloth | ms per frame | ratio |")
    w("|---|---|---|")
    for k, label in (("none", "no contact"), ("contact", "self-contact and the circle")):
        v = c["runs"][k]
        w(f"| {label} | {_ms(c['median'][k])} [{_ms(min(v))}, {_ms(max(v))}] | "
          f"{c['median'][k] / c['median']['none']:.2f}x |")
    w("")
    w(f"**The broad phase.** N particles of radius {SCALING_RADIUS} m at rest, one to a {SCALING_CELL} m "
      "square (jittered), no gravity, no walls, collisions on, one sub-step a frame; ns per particle and "
      "sub-step (the whole step: integration, grid, passes), median [min, max].")
    w("")
    w("| N | ns per particle-sub-step | pairs touching |")
    w("|---|---|---|")
    for r in res["scaling"]["rows"]:
        w(f"| {r['n']} | {1e9 * r['median']:.1f} [{1e9 * min(r['runs']):.1f}, {1e9 * max(r['runs']):.1f}] | "
          f"{r['pairs']} |")
    w("")
    p = res["pile"]
    w("**The pile against the peers** (bench/contact_peers.py). "
      + contact_peers.table(p["results"], p["substeps"], p["frames"], p["repeats"], p["warmup"]).strip())
    w("")
    w("| N | Box2D / libmss | pymunk / libmss |")
    w("|---|---|---|")
    for n, per in p["results"].items():
        cells = []
        for peer in ("Box2D (pyb2d3)", "pymunk (Chipmunk2D)"):
            r = _pile_ratio(per, peer)
            cells.append("n/a" if r is None else f"{r:.1f}x")
        w(f"| {n} | " + " | ".join(cells) + " |")
    w("")
    if "obstacles" in res:
        o = res["obstacles"]
        w(f"**Many obstacles.** The {o['n']} x {o['n']} cloth without self-contact or gravity, at rest above "
          f"k circles (radius 0.03 m, on a lattice 0.12 m apart, none within reach), {o['substeps']} sub-steps "
          f"a frame, {o['frames']} frames a run, interleaved; ms per frame, median [min, max], against one "
          "obstacle, and the contacts with obstacles in the last sub-step (none). Testing every particle "
          "against every obstacle made this grow with k; the obstacles' broad phase visits only the obstacles "
          "near each particle, in the order testing every obstacle did (the same bits: "
          "tests/c/test_contacts.c).")
        w("")
        w("| obstacles | ms per frame | over one obstacle | contacts |")
        w("|---|---|---|---|")
        one = statistics.median(o["runs"][min(o["runs"])])
        for k, v in o["runs"].items():
            w(f"| {k} | {_ms(statistics.median(v))} [{_ms(min(v))}, {_ms(max(v))}] | "
              f"{statistics.median(v) / one:.2f}x | {o['hits'][k]} |")
        w("")
    goals_table.write(w, res["goals"])

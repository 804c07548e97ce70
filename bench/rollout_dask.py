# SPDX-License-Identifier: MIT
"""A rollout on a Dask cluster: two worker processes against one, for bench/run.py.

The batch is variations of the default scene (its stiffness swept), stepped for 600 frames,
every 10th state kept, by ``libmss.rollout(..., client=client)`` in 16 chunks on a ``distributed.LocalCluster`` of one worker
process and on one of two, each worker one thread (``threads=1`` inside it), in interleaved
rounds; the ratio is of the minima, and the load average is read before and after. The
results of both clusters are checked against the local call, bit for bit.
"""

from __future__ import annotations

import os
import time
from typing import Dict, List

import numpy as np

import libmss

FRAMES = 600
EVERY = 10  # kept states: what travels back from the workers
GOAL = 1.7  # two worker processes over one
CHUNKS = 16


def _batch(worlds: int):
    # a compact world (capacity = its particles): the copies travel to the workers as pickles
    return libmss.default_scene(capacity=5), {"stiffness": np.linspace(0.5, 4.0, worlds)}


def measure(quick: bool, runs: int) -> Dict[str, object]:
    """Seconds of the same rollout on clusters of 1 and 2 worker processes (minimum and all
    rounds), their ratio, the load average at the start and the end, and the bits check."""
    try:
        from distributed import Client, LocalCluster
    except ImportError as e:
        return {"missing": f"distributed is not installed ({e})"}
    worlds = 256 if quick else 4096
    rounds = 1 if quick else max(3, runs)
    world, params = _batch(worlds)
    local = libmss.rollout(world, FRAMES, every=EVERY, params=params, record=("positions",), threads=1)
    clusters = {}
    clients = {}
    try:
        for n in (1, 2):
            clusters[n] = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
            clients[n] = Client(clusters[n])
            clients[n].run(lambda: __import__("libmss"))  # the import before the clock starts
        seconds: Dict[int, List[float]] = {1: [], 2: []}
        same = True
        load_start = os.getloadavg()
        for _ in range(rounds):
            for n in (1, 2):
                t0 = time.perf_counter()
                got = libmss.rollout(world, FRAMES, every=EVERY, params=params, record=("positions",), threads=1,
                                     client=clients[n], chunk=max(1, worlds // CHUNKS))
                seconds[n].append(time.perf_counter() - t0)
                same = same and np.array_equal(got.positions, local.positions) and bool((got.status == 0).all())
        load_end = os.getloadavg()
    finally:
        for n in list(clients):
            clients[n].close()
        for n in list(clusters):
            clusters[n].close()
    best = {n: min(v) for n, v in seconds.items()}
    return {
        "worlds": worlds,
        "frames": FRAMES,
        "every": EVERY,
        "rounds": rounds,
        "chunks": CHUNKS,
        "seconds": seconds,
        "best": best,
        "ratio": best[1] / best[2],
        "same_bits": same,
        "load": (load_start[0], load_end[0]),
    }


if __name__ == "__main__":
    print(measure(quick=False, runs=3))


def goal(res: Dict[str, object]) -> dict:
    """The goal row: two worker processes at least GOAL times one, the same bits."""
    name = "rollouts on Dask: two worker processes faster than one, the same bits as the local call"
    if "missing" in res:
        return {"goal": name, "target": f">= {GOAL:g}x", "measured": "-", "met": None, "note": res["missing"],
                "key": "rollout_dask"}
    ratio = res["ratio"]
    return {"goal": name, "target": f">= {GOAL:g}x",
            "measured": f"{ratio:.2f}x" + ("" if res["same_bits"] else ", bits differ"),
            "met": ratio >= GOAL and res["same_bits"],
            "note": "" if ratio >= GOAL else f"missed by {GOAL / ratio:.2f}x", "key": "rollout_dask"}


def write(w, res: Dict[str, object]) -> None:
    """The Dask paragraph of the rollouts section."""
    if "missing" in res:
        w(f"**Dask**: not measured: {res['missing']}.")
        return
    one, two = res["seconds"][1], res["seconds"][2]
    w(f"**Dask**: `libmss.rollout(..., client=client)` of {res['worlds']} variations of the default scene (K swept), "
      f"{res['frames']} frames, every {res['every']}th state kept, in {res['chunks']} chunks, on a "
      "`distributed.LocalCluster` of one worker process and of two (one thread each, `threads=1`), alternating over "
      f"{res['rounds']} rounds (bench/rollout_dask.py); load average (1 min) {res['load'][0]:.2f} at the start, "
      f"{res['load'][1]:.2f} at the end. One worker: {min(one):.3g} s (spread {max(one) / min(one):.2f}), two: "
      f"{min(two):.3g} s (spread {max(two) / min(two):.2f}): {res['ratio']:.2f}x (ratio of the minima); the kept "
      "states of both " + ("equal the local call's bit for bit." if res["same_bits"] else "DIFFER from the local call's."))

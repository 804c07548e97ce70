# SPDX-License-Identifier: MIT
"""A rollout on a Dask cluster: two worker processes against one, for bench/run.py.

The batch is variations of the default scene (its stiffness swept), stepped for 600 frames
by ``libmss.rollout(..., client=client)`` on a ``distributed.LocalCluster`` of one worker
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
    local = libmss.rollout(world, FRAMES, params=params, record=("positions",), threads=1)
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
                got = libmss.rollout(world, FRAMES, params=params, record=("positions",), threads=1,
                                     client=clients[n], chunk=max(1, worlds // 8))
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
        "rounds": rounds,
        "chunks": 8,
        "seconds": seconds,
        "best": best,
        "ratio": best[1] / best[2],
        "same_bits": same,
        "load": (load_start[0], load_end[0]),
    }


if __name__ == "__main__":
    print(measure(quick=False, runs=3))

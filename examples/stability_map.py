# SPDX-License-Identifier: MIT
"""A stability map of the default scene in one rollout: 25 stiffnesses K x 25 frame lengths h
(one sub-step a frame, 600 frames each), coloured by the largest rise of the total energy over
its start, with the predicted limit (World.max_stable_dt at each K) drawn over it, for each of
semi-implicit Euler and RK4. Writes, into the directory given (default docs/img):

  rollout-stability-map.png

    .venv/bin/python examples/stability_map.py [OUT_DIR]
"""

from __future__ import annotations

import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")

import libmss  # noqa: E402
import libmss.plot  # noqa: E402

FRAMES = 600
K = np.logspace(-1, 3, 25)
H = np.logspace(-3.5, -0.5, 25)


def sweep(integrator: str):
    """The rollout of every (K, h) pair, and the predicted limit at each K."""
    w = libmss.default_scene(integrator=integrator)
    w.set_energy_guard(True, 100.0)  # a run stops once its energy is 100 times its reference
    k, h = (a.ravel() for a in np.meshgrid(K, H))
    result = libmss.rollout(w, FRAMES, dt=h, every=10, record=("energy",), params={"stiffness": k})
    limit = []
    for stiffness in K:
        c = w.__copy__()
        c.stiffness = stiffness
        limit.append(c.max_stable_dt())
    return result, k, h, np.array(limit)


def main(out: str) -> None:
    plt = libmss.plot._pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    for ax, integrator in zip(axes, ("semi_implicit", "rk4")):
        result, k, h, limit = sweep(integrator)
        libmss.plot.stability_map(result, k, h, ax=ax, predicted=(K, limit))
        stopped = int(np.count_nonzero(result.status))
        ax.set_title(f"default scene, {integrator}: {len(result)} runs of {FRAMES} frames, {stopped} stopped")
        ax.set_ylim(H[0], H[-1])
    fig.tight_layout()
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "rollout-stability-map.png")
    fig.savefig(path, dpi=80)
    print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "docs", "img"))

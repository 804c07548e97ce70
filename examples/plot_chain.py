# SPDX-License-Identifier: MIT
"""The specification's falling item from Python: the default chain, its nail removed after 1 s,
recorded for 6 s and drawn with libmss.plot. Writes, into the directory given (default docs/img):

  python-chain.gif       the run, animated (Pillow)
  python-energies.png    kinetic, gravity, spring and total energy over time
  python-final.png       the last frame

    .venv/bin/python examples/plot_chain.py [OUT_DIR]
"""

from __future__ import annotations

import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")

import libmss  # noqa: E402
import libmss.plot  # noqa: E402


def main(out: str) -> None:
    os.makedirs(out, exist_ok=True)
    w = libmss.default_scene()
    w.spring_damping = 0.01
    first = w.run(60, 1 / 60, 4, every=2)   # hanging from its nail
    w.remove_all_nails()
    rest = w.run(300, 1 / 60, 4, every=2, progress=True)
    # one recording of the whole run: the second starts where the first ended
    times = list(first.times) + [first.times[-1] + t for t in rest.times[1:]]
    rec = libmss.Recording(
        times=np.array(times),
        positions=np.concatenate([first.positions, rest.positions[1:]]),
        velocities=None,
        energy=np.concatenate([first.energy, rest.energy[1:]]),
        substeps=None,
        frames=first.frames + rest.frames,
    )
    libmss.plot.animate(rec, w, os.path.join(out, "python-chain.gif"), fps=30, dpi=50)
    ax = libmss.plot.energies(rec)
    ax.set_title("default chain: nail removed at t = 1 s")
    ax.figure.savefig(os.path.join(out, "python-energies.png"), dpi=80)
    ax = libmss.plot.draw(w)
    ax.set_title(f"at rest on the floor, t = {rec.times[-1]:.1f} s")
    ax.figure.savefig(os.path.join(out, "python-final.png"), dpi=80)
    print(f"wrote python-chain.gif, python-energies.png and python-final.png into {out}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "docs", "img"))

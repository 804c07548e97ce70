# SPDX-License-Identifier: MIT
"""Helpers shared by the viewer tests: the default scene's geometry, the
screen-to-world map, reading dumps and screenshots, and motion measures.

The geometry is the library's own (mss_world_add_default_chain, which the viewer's default
scene is built from): a nail at (-0.3, 0.6) and four free particles 0.15 m apart to its
right, joined in a chain; read here from libmss, not restated.
"""

import json
import math
from pathlib import Path

from PIL import Image

import libmss

_chain = libmss.default_scene()
CHAIN = [tuple(float(c) for c in p) for p in _chain.positions]
NAIL = CHAIN[0]
SPACING = CHAIN[1][0] - CHAIN[0][0]
FREE = len(CHAIN) - 1
END = FREE  # index of the free end of the chain
MASS = float(_chain.masses[1])  # kg, the course's default
RADIUS = float(_chain.radii[1])  # m, the course's default
FRAME_DT = 1.0 / 60.0

# viewer/render.h
FREE_RGB = (40, 200, 60)
NAILED_RGB = (240, 220, 30)
SELECTED_RGB = (235, 40, 40)
BACKGROUND_RGB = (18, 20, 28)
WALL_RGB = (120, 124, 150)


# The default window's scene box (viewer/view.h: the walls' margin VIEW_WALL_PX = 3 around it,
# the HUD's strip VIEW_HUD_PX = 40 above): 800 x 600 pixels, the specification's window. A
# dump's "view" gives the box of any other window, zoom and pan.
DEFAULT_VIEW = {"box": [3, 43, 800, 600], "zoom": 1.0, "centre": [0.0, 0.0]}


def _map(view):
    v = view or DEFAULT_VIEW
    bx, by, bw, bh = v["box"]
    scale = 0.5 * bh * v["zoom"]
    return bx + 0.5 * bw, by + 0.5 * bh, scale, v["centre"]


def world_to_px(x, y, view=None):
    """The pixel the viewer draws the world point (x, y) at: view.c's map (box centre, zoom,
    pan), rounded to the nearest pixel. view: a dump's "view" (default: the default window)."""
    cx, cy, s, c = _map(view)
    sx = cx + (x - c[0]) * s
    sy = cy - (y - c[1]) * s
    return int(math.floor(sx + 0.5)), int(math.floor(sy + 0.5))


def px_to_world(sx, sy, view=None):
    cx, cy, s, c = _map(view)
    return c[0] + (sx - cx) / s, c[1] - (sy - cy) / s


class ViewerRun:
    def __init__(self, out, proc):
        self.out = Path(out)
        self.proc = proc

    def dump(self, name):
        with open(self.out / name) as f:
            return json.load(f)

    def image(self, name):
        return Image.open(self.out / name).convert("RGB")

    def exists(self, name):
        return (self.out / name).exists()


def spring_lengths(d):
    p = d["positions"]
    return [math.dist(p[a], p[b]) for a, b, _rest, _k in d["springs"]]


def max_strain(d):
    return max(abs(L - s[2]) / s[2] for L, s in zip(spring_lengths(d), d["springs"]))


def dumps_every_frame(prefix, first_frame, count):
    """Script lines that dump the state on each of `count` frames starting at
    absolute frame `first_frame`: `frame N` then `dump prefixN.json`."""
    lines = []
    for k in range(count):
        lines.append(f"frame {first_frame + k}")
        lines.append(f"dump {prefix}{k}.json")
    return "\n".join(lines) + "\n"


def swing_and_jitter(dumps):
    """Two measures over a window of per-frame dumps:
    swing  = range of the free end's x (m): the pendulum motion;
    jitter = mean |second difference| of the spring lengths per frame (m):
             the fast stretching ("bouncing") along the springs, which a slow
             swing hardly changes from one frame to the next."""
    xs = [d["positions"][END][0] for d in dumps]
    lengths = [spring_lengths(d) for d in dumps]
    total = 0.0
    n = 0
    for k in range(1, len(lengths) - 1):
        for s in range(len(lengths[k])):
            total += abs(lengths[k + 1][s] - 2 * lengths[k][s] + lengths[k - 1][s])
            n += 1
    return max(xs) - min(xs), total / n


def is_colour(rgb, want, tol=10):
    return all(abs(a - b) <= tol for a, b in zip(rgb, want))

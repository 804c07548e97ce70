# SPDX-License-Identifier: MIT
"""Contacts throughput: a pile of N discs dropped into the course's box,
stepped by Box2D and by pymunk at equal sub-steps, timed per frame.

    .venv/bin/python bench/contact_peers.py [--sizes 100 300 1000] [--substeps 4] [--frames 60] [--repeats 5]

The scene (every parameter read from libmss, none repeated here): N discs of
the course's particle (libmss.DEFAULT_PARTICLE_MASS, DEFAULT_PARTICLE_RADIUS),
with libmss's default walls, gravity, restitution and friction
(libmss.SETTINGS), starting on the loose grid of ``libmss.box2d.pile_positions``
(the pile of tests/reference/test_ref_box2d_contacts.py), at rest. A frame is
libmss.FRAME_DT_DEFAULT (1/60 s) of ``substeps`` sub-steps, h = dt / substeps
in every peer:

- ``Box2DPile``: the pile translated by libmss.box2d (dynamic fixed-rotation
  circles, particle collisions on, the walls as four 1 m thick static boxes,
  restitution threshold |g| h), one ``world.step(dt, substeps)`` per frame
  (Box2D's own sub-steps; one collision pass per frame), single threaded, float32.
- ``PymunkPile``: Chipmunk2D built directly: a dynamic body per disc (the
  particle's mass, infinite moment: no rotation, like Box2D's fixed rotation),
  a circle shape of its radius, the walls as four 1 m thick static boxes on the
  space's static body, ``substeps`` calls of ``space.step(h)`` per frame (a
  collision pass every sub-step). Chipmunk mixes a pair's elasticity and
  friction by product, so every shape gets sqrt(e) and sqrt(mu) (the pair gets
  e and mu). ``collision_slop`` is set to Box2D's linear slop (5 mm; pymunk's
  default of 0.1 is meant for pixel units and would let 4 cm discs sink 10 cm
  into each other); the other space defaults stay (10 iterations, no sleeping,
  no damping, the bounding-box tree).
- libmss: ``LibmssPile`` (World(collisions=True)), its frame timed by the same
  ``time_frames``.

Timing, for each peer: build (untimed), ``warmup`` frames (untimed: the pile
falls and mostly settles, 2 s by default), then ``repeats`` runs of
``frames`` frames, each timed with ``time.perf_counter`` with the garbage
collector off, as bench/peers.py; the state carries on from run to run. Per
frame: the median, min and max over the runs. The check column is the mean
centre height above the floor at the end (the peers should agree to a few
millimetres: Box2D's soft contacts overlap, pymunk's sink by up to its slop).
"""

from __future__ import annotations

import argparse
import gc
import math
import statistics
import sys
import time
from typing import Callable, Dict, List

import numpy as np

import libmss
from libmss import box2d

SETTINGS = {row["name"]: row["default"] for row in libmss.SETTINGS}
MASS = libmss.DEFAULT_PARTICLE_MASS
RADIUS = libmss.DEFAULT_PARTICLE_RADIUS
WALLS = tuple(float(v) for v in SETTINGS["walls"])
GRAVITY = tuple(float(v) for v in SETTINGS["gravity"])
RESTITUTION = float(SETTINGS["restitution"])
FRICTION = float(SETTINGS["friction"])
DT = libmss.FRAME_DT_DEFAULT
SIZES = (100, 300, 1000)
SUBSTEPS = 4
FRAMES = 60  # a timed run: 1 s of frames
REPEATS = 5
WARMUP = 120  # untimed frames first: 2 s, the pile falls and settles


class Unavailable(RuntimeError):
    """A peer's package is missing, or the feature it needs is not built: the message says which."""


def pile(n: int) -> np.ndarray:
    """The starting positions of the n-disc pile."""
    return box2d.pile_positions(n, WALLS, RADIUS)


def _timed(fn: Callable[[], None], frames: int) -> float:
    gc_was = gc.isenabled()
    gc.disable()
    try:
        start = time.perf_counter()
        for _ in range(frames):
            fn()
        return time.perf_counter() - start
    finally:
        if gc_was:
            gc.enable()


def time_frames(frame: Callable[[], None], frames: int = FRAMES, repeats: int = REPEATS,
                warmup: int = WARMUP) -> Dict[str, float]:
    """Seconds per frame of ``frame()`` (one call advances one frame): warmup
    calls untimed, then repeats runs of frames calls; median, min and max per
    frame over the runs, and the runs themselves."""
    for _ in range(warmup):
        frame()
    runs = [_timed(frame, frames) / frames for _ in range(repeats)]
    return {"median": statistics.median(runs), "min": min(runs), "max": max(runs), "runs": runs}


def mean_height(positions: np.ndarray) -> float:
    """Mean centre height above the floor (m)."""
    return float(np.mean(np.asarray(positions, float)[:, 1]) - WALLS[1])


class Box2DPile:
    """The pile in Box2D through libmss.box2d (contacts from a ContactSpec:
    particle collisions on, the world's friction and restitution)."""

    name = "Box2D (pyb2d3)"

    def __init__(self, n: int, substeps: int = SUBSTEPS):
        box2d._b2d()  # raises ImportError (pyb2d3 missing) before any work
        scene = box2d.Scene.build(pile(n), [], masses=MASS, radii=RADIUS, gravity=GRAVITY, walls=WALLS,
                                  restitution=RESTITUTION)
        spec = box2d.ContactSpec(collisions=True, friction=FRICTION, restitution=RESTITUTION)
        self.scene = box2d.Box2DScene(scene, substeps=substeps, contacts=spec)

    def frame(self) -> None:
        self.scene.step(DT)

    def positions(self) -> np.ndarray:
        return self.scene.positions


class PymunkPile:
    """The pile in Chipmunk2D through pymunk, built directly (see the module
    docstring for the mapping and the space's settings)."""

    name = "pymunk (Chipmunk2D)"

    def __init__(self, n: int, substeps: int = SUBSTEPS):
        try:
            import pymunk
        except ImportError as e:
            raise Unavailable("pymunk not installed") from e
        self.space = space = pymunk.Space()
        space.gravity = GRAVITY
        space.collision_slop = box2d.MIN_RADIUS  # Box2D's linear slop, 5 mm
        elasticity, friction = math.sqrt(RESTITUTION), math.sqrt(FRICTION)  # Chipmunk multiplies the two sides'
        self.bodies = []
        shapes = []
        for x, y in pile(n).tolist():
            body = pymunk.Body(MASS, math.inf)
            body.position = (x, y)
            shape = pymunk.Circle(body, RADIUS)
            shape.elasticity, shape.friction = elasticity, friction
            self.bodies.append(body)
            shapes.append(shape)
        xmin, ymin, xmax, ymax = WALLS
        t = box2d.WALL_THICKNESS
        for x0, y0, x1, y1 in ((xmin - t, ymin - t, xmax + t, ymin), (xmin - t, ymax, xmax + t, ymax + t),
                               (xmin - t, ymin - t, xmin, ymax + t), (xmax, ymin - t, xmax + t, ymax + t)):
            wall = pymunk.Poly(space.static_body, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
            wall.elasticity, wall.friction = elasticity, friction
            shapes.append(wall)
        space.add(*self.bodies, *shapes)
        self.h = DT / substeps
        self.substeps = substeps

    def frame(self) -> None:
        step, h = self.space.step, self.h
        for _ in range(self.substeps):
            step(h)

    def positions(self) -> np.ndarray:
        return np.array([tuple(b.position) for b in self.bodies], dtype=float)


# ---- libmss -----------------------------------------------------------------------

class LibmssPile:
    """The pile in libmss: World(collisions=True) with the same particles, one
    ``World.step(dt, substeps)`` per frame from Python."""

    name = "libmss (Python)"

    def __init__(self, n: int, substeps: int = SUBSTEPS):
        self.world = libmss.World(n, collisions=True, walls=WALLS, gravity=GRAVITY, restitution=RESTITUTION,
                                  friction=FRICTION)
        self.world.add_particles(pile(n), mass=MASS, radius=RADIUS)
        self.substeps = substeps

    def frame(self) -> None:
        self.world.step(DT, self.substeps)

    def positions(self) -> np.ndarray:
        return np.array(self.world.positions, dtype=float)


PEERS = (LibmssPile, Box2DPile, PymunkPile)


def pile_peer_times(n: int, substeps: int = SUBSTEPS, frames: int = FRAMES, repeats: int = REPEATS,
                    warmup: int = WARMUP) -> Dict[str, dict]:
    """Per-frame times of every peer on the n-disc pile: {peer name:
    time_frames' dict plus "height" (the mean centre height at the end, m),
    or {"unavailable": reason}}."""
    out: Dict[str, dict] = {}
    for peer in PEERS:
        try:
            p = peer(n, substeps)
        except (Unavailable, ImportError) as e:
            out[peer.name] = {"unavailable": str(e)}
            continue
        r = time_frames(p.frame, frames, repeats, warmup)
        r["height"] = mean_height(p.positions())
        out[peer.name] = r
    return out


def table(results: Dict[int, Dict[str, dict]], substeps: int, frames: int, repeats: int, warmup: int) -> str:
    names = [p.name for p in PEERS]
    lines = [
        f"Pile of N discs (r = {RADIUS} m, m = {MASS} kg, e = {RESTITUTION}, mu = {FRICTION}) in the "
        f"{WALLS[2] - WALLS[0]:g} x {WALLS[3] - WALLS[1]:g} m box, {substeps} sub-steps a {1 / DT:.0f} Hz frame; "
        f"ms per frame, median [min, max] of {repeats} runs of {frames} frames after {warmup} untimed; "
        "the mean centre height at the end (m) in brackets.",
        "",
        "| N | " + " | ".join(names) + " |",
        "|---|" + "---|" * len(names),
    ]
    for n, per in results.items():
        cells = []
        for name in names:
            r = per[name]
            if "unavailable" in r:
                cells.append(f"n/a ({r['unavailable']})")
            else:
                cells.append(f"{1e3 * r['median']:.3f} [{1e3 * r['min']:.3f}, {1e3 * r['max']:.3f}] "
                             f"({r['height']:.4f})")
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: List[str] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=list(SIZES))
    ap.add_argument("--substeps", type=int, default=SUBSTEPS)
    ap.add_argument("--frames", type=int, default=FRAMES)
    ap.add_argument("--repeats", type=int, default=REPEATS)
    ap.add_argument("--warmup", type=int, default=WARMUP)
    args = ap.parse_args(argv)
    results = {}
    for n in args.sizes:
        print(f"pile of {n} ...", file=sys.stderr)
        results[n] = pile_peer_times(n, args.substeps, args.frames, args.repeats, args.warmup)
    sys.stdout.write(table(results, args.substeps, args.frames, args.repeats, args.warmup))
    return 0


if __name__ == "__main__":
    sys.exit(main())

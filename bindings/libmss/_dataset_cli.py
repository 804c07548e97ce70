# SPDX-License-Identifier: MIT
"""``python -m libmss dataset``: a dataset (libmss.dataset) from a scene file or from random
spring systems in a box (libmss.random_systems)."""

from __future__ import annotations

import argparse
from typing import List, Optional

import numpy as np

from . import dataset
from ._libmss import FRAME_DT_DEFAULT, Error, load


def _vary(text: str):
    """NAME=LO:HI, a setting swept linearly over the worlds."""
    name, sep, span = text.partition("=")
    lo, sep2, hi = span.partition(":")
    try:
        if not (sep and sep2):
            raise ValueError
        return name, float(lo), float(hi)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--vary {text!r}: give NAME=LO:HI, e.g. stiffness=0.5:4") from None


def _particles(text: str):
    lo, sep, hi = text.partition(":")
    try:
        return (int(lo), int(hi)) if sep else int(lo)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--particles {text!r}: give N or LO:HI") from None


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m libmss dataset",
        description="Write a libmss dataset (a zarr store of rollouts, with every world's starting scene) "
        "from a scene file's world, copied --count times (settings swept with --vary), or from --random "
        "spring systems in a box.",
    )
    parser.add_argument("out", help="the zarr store to write (refused if it exists, unless --overwrite)")
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--scene", help="a scene file (.mss): its world, copied --count times")
    source.add_argument("--random", type=int, metavar="B", help="B random spring systems in a box")
    parser.add_argument("--count", type=int, default=1, help="copies of the --scene world (default 1)")
    parser.add_argument("--vary", type=_vary, action="append", default=[], metavar="NAME=LO:HI",
                        help="sweep a setting linearly over the copies (repeatable)")
    parser.add_argument("--particles", type=_particles, default=5, metavar="N|LO:HI",
                        help="particles of each --random system (default 5)")
    parser.add_argument("--seed", type=int, default=0, help="the --random systems' seed (default 0)")
    parser.add_argument("--frames", type=int, required=True)
    parser.add_argument("--dt", type=float, default=FRAME_DT_DEFAULT, help="frame length, s (default 1/60)")
    parser.add_argument("--every", type=int, default=1, help="keep a record every EVERY frames (default 1)")
    parser.add_argument("--record", default="positions,velocities",
                        help="comma-separated: positions, velocities, energy, substeps")
    parser.add_argument("--threads", type=int, default=0, help="native threads (default 0: one per core)")
    parser.add_argument("--chunk", type=int, default=256, help="worlds per chunk (default 256)")
    parser.add_argument("--scheduler", help="a Dask scheduler address (tcp://host:8786): run the chunks there")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing libmss dataset")
    parser.add_argument("--progress", action="store_true", help="a progress bar per chunk (tqdm)")
    args = parser.parse_args(argv)

    params = None
    if args.scene is not None:
        try:
            world = load(args.scene)
        except (OSError, ValueError, Error) as e:
            parser.exit(1, f"{parser.prog}: error: {e}\n")
        params = {name: np.linspace(lo, hi, args.count) for name, lo, hi in args.vary}
        if args.count > 1 and not params:
            params = {"stiffness": np.full(args.count, world.stiffness)}
        generator = f"scene {args.scene!r} x {args.count}" + "".join(
            f", {name} {lo:g} to {hi:g}" for name, lo, hi in args.vary)
        seed = None
    else:
        if args.vary:
            parser.error("--vary goes with --scene")
        from ._systems import random_systems

        world = random_systems(args.random, particles=args.particles, seed=args.seed)
        generator = f"libmss.random_systems({args.random}, particles={args.particles!r}, seed={args.seed})"
        seed = args.seed
    client = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
    try:
        path = dataset.write(
            args.out, world, args.frames, dt=args.dt, every=args.every, record=tuple(args.record.split(",")),
            threads=args.threads, params=params, client=client, progress=args.progress, chunk=args.chunk,
            seed=seed, generator=generator, overwrite=args.overwrite,
        )
    except (OSError, ValueError, TypeError, Error) as e:  # the message names the value; no traceback
        parser.exit(1, f"{parser.prog}: error: {e}\n")
    root = dataset.open(path)
    status = root["status"][:]
    print(f"{path}: {len(status)} worlds, {root['times'].shape[0]} records each, "
          f"{int(np.count_nonzero(status))} stopped early ({generator})")
    return 0

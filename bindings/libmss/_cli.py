# SPDX-License-Identifier: MIT
"""The ``python -m libmss`` report: the default scene run headless."""

from __future__ import annotations

import argparse
import math
from typing import List, Optional

import numpy as np

from ._libmss import INTEGRATORS, UnstableError, __version__
from ._scenes import default_scene


def main(argv: Optional[List[str]] = None) -> int:
    """Run the default scene and print positions, energies and stability; 0 when it stayed stable."""
    parser = argparse.ArgumentParser(
        prog="python -m libmss",
        description="Run libmss's default scene (a chain of 5 held out from a nail) headless and report.",
    )
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated time, s (default 10)")
    parser.add_argument("--hz", type=float, default=60.0, help="frames per second (default 60)")
    parser.add_argument("--substeps", type=int, default=1, help="sub-steps per frame (default 1)")
    parser.add_argument("--stiffness", type=float, default=1.0, help="global spring constant K, N (default 1)")
    parser.add_argument("--integrator", default="semi_implicit", choices=INTEGRATORS)
    parser.add_argument("--point-damping", type=float, default=0.0, help="c_p, N s/m (default 0)")
    parser.add_argument("--spring-damping", type=float, default=0.0, help="c_s, N s/m (default 0)")
    args = parser.parse_args(argv)

    world = default_scene(
        stiffness=args.stiffness,
        integrator=args.integrator,
        point_damping=args.point_damping,
        spring_damping=args.spring_damping,
    )
    dt = 1.0 / args.hz
    frames = int(round(args.seconds * args.hz))
    start = world.energy()
    peak = start.total
    failed_frame = None
    for frame in range(frames):
        try:
            world.step(dt, args.substeps)
        except UnstableError:
            failed_frame = frame
            break
        peak = max(peak, world.energy().total)
    end = world.energy()
    finite = bool(np.all(np.isfinite(world.positions)) and np.all(np.isfinite(world.velocities)))
    # The blow-up flag described in docs/physics.md (section 5): non-finite, or energy above 10x its start.
    blew_up = not finite or not math.isfinite(peak) or peak > 10.0 * abs(start.total)
    stable = failed_frame is None and not blew_up and world.inside_walls()

    h = dt / args.substeps
    print(f"libmss {__version__}: default scene, {world.particle_count} particles, {world.spring_count} springs")
    print(
        f"{args.integrator}, K = {args.stiffness:g} N, {frames} frames of {dt:.6g} s x {args.substeps} "
        f"sub-steps (h = {h:.6g} s; max stable h = {world.max_stable_dt():.6g} s, "
        f"omega_max h = {world.omega_max() * h:.3g})"
    )
    print("final positions (m):")
    for i, (x, y) in enumerate(world.positions):
        print(f"  {i}: ({x: .5f}, {y: .5f}){'  nailed' if world.nailed[i] else ''}")
    print(
        f"energy (J): start total {start.total:.6g}, end kinetic {end.kinetic:.6g} gravity {end.gravity:.6g} "
        f"spring {end.spring:.6g} total {end.total:.6g}"
    )
    print(f"peak total energy / start: {peak / start.total:.3g}; end / start: {end.total / start.total:.3g}")
    if stable:
        print(f"stable: yes ({frames * dt:g} s simulated, state finite, every particle inside the walls)")
    elif failed_frame is not None:
        print(f"stable: no (UnstableError at frame {failed_frame}, t = {failed_frame * dt:.3f} s; state kept)")
    elif blew_up:
        print("stable: no (blew up: the state went non-finite or the energy rose above 10x its start)")
    else:
        print("stable: no (a particle left the walls)")
    return 0 if stable else 1

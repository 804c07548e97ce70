# SPDX-License-Identifier: MIT
"""Writes tests/reference/README.md: libmss against Box2D v3, behaviour by behaviour.

    .venv/bin/python tests/reference/report.py          # writes README.md
    .venv/bin/python tests/reference/report.py --stdout # prints it

Every number comes from the scene runners in ref_runs.py, the same functions
the tests in test_ref_*.py assert on, so the report is not a second copy.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from importlib import metadata

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import ref_runs as R  # noqa: E402
from libmss.box2d import BOX2D_SUBSTEPS, MAX_LINEAR_SPEED, MIN_RADIUS, WALL_THICKNESS  # noqa: E402

M, B = R.LIBMSS, R.BOX2D


def pct(x: float) -> str:
    return f"{100.0 * x:+.3f}%"


def f(x: float, digits: int = 5) -> str:
    return f"{x:.{digits}f}"


def table(header, rows) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "?"


def summary_rows():
    rows = []
    # 1. hanging
    hm, hb = R.hanging_equilibrium(M), R.hanging_equilibrium(B)
    rows.append([
        "hanging equilibrium: lowest particle y (m)",
        f(hm["positions"][-1, 1], 7), f(hb["positions"][-1, 1], 7), f(hm["analytic"][-1, 1], 7),
        f"max over particles: libmss {hm['max_error']:.1e} m, Box2D {hb['max_error']:.1e} m, "
        f"between {np.max(np.abs(hm['positions'] - hb['positions'])):.1e} m",
    ])
    # 2. period
    for zeta in R.PERIOD_ZETAS:
        pm, pb = R.spring_period(M, zeta), R.spring_period(B, zeta)
        rows.append([
            f"spring period, zeta = {zeta} (s)",
            f(pm["period"]), f(pb["period"]), f(pm["analytic"]),
            f"libmss {pct(pm['period'] / pm['analytic'] - 1)}, Box2D {pct(pb['period'] / pb['analytic'] - 1)}, "
            f"between {pct(pm['period'] / pb['period'] - 1)}",
        ])
    # 3. decay
    dm, db = R.damped_decay(M), R.damped_decay(B)
    rows.append([
        f"envelope decay rate, c_s = {R.DECAY_C_S} (1/s)",
        f(dm["rate"], 4), f(db["rate"], 4), f(dm["analytic"], 4),
        f"libmss {pct(dm['rate'] / dm['analytic'] - 1)}; Box2D +{db['rate'] - db['analytic']:.3f} /s "
        f"(band up to +{db['soft_step_rate']:.3f})",
    ])
    dm0, db0 = R.damped_decay(M, 0.0), R.damped_decay(B, 0.0)
    rows.append([
        "envelope decay rate, undamped (1/s)",
        f"{dm0['rate']:.1e}", f(db0["rate"], 4), "0",
        f"Box2D's soft step alone: ln(1 + (omega h)^2) / h = {math.log(1 + db0['omega_h'] ** 2) / db0['h']:.4f}",
    ])
    # 4. bounce
    bm, bb = R.bounce(M), R.bounce(B)
    rows.append([
        f"bounce ratio H(n+1)/H(n), mean of {R.BOUNCE_COUNT}",
        f(float(np.mean(bm["ratios"])), 4), f(float(np.mean(bb["ratios"])), 4), f(bm["analytic"], 4),
        f"libmss {pct(float(np.mean(bm['relative'])))}, Box2D {pct(float(np.mean(bb['relative'])))}",
    ])
    # 5. pendulum
    qm, qb = R.pendulum(M), R.pendulum(B)
    rows.append([
        "stiff pendulum, first-cycle period (s)",
        f(qm["period"]), f(qb["period"]), f"{f(qm['rigid'])} (rigid)",
        f"vs rigid: libmss {pct(qm['period'] / qm['rigid'] - 1)}, Box2D {pct(qb['period'] / qb['rigid'] - 1)}; "
        f"between {pct(qm['period'] / qb['period'] - 1)}",
    ])
    # 6. falling
    fm, fb = R.falling(M), R.falling(B)
    rows.append([
        "falling chain: final centre of mass x (m)",
        f(fm["com"][0], 6), f(fb["com"][0], 6), f"{f(fb['continuous_x'], 6)} (x_r + V_r/gamma)",
        f"between {abs(fm['com'][0] - fb['com'][0]) * 1e3:.2f} mm (|V_r| h = {abs(fm['release_vx']) * fm['h'] * 1e3:.2f} mm)",
    ])
    rows.append([
        "falling chain: final centre of mass y (m)",
        f(fm["com"][1], 6), f(fb["com"][1], 6), f(fm["floor_y"], 6),
        f"libmss +{(fm['com'][1] - fm['floor_y']) * 1e6:.1f} um (contact epsilon), "
        f"Box2D {(fb['com'][1] - fb['floor_y']) * 1e6:.1f} um (resting sink)",
    ])
    # 7. stiff
    sb = R.stiff(B, substeps=1)
    se = R.stiff(M, "euler", 1)
    s1 = R.stiff(M, "semi_implicit", 1)
    s2 = R.stiff(M, "semi_implicit", 2)
    rows.append([
        "K = 10, 1 sub-step: largest L / l in 10 s",
        f"{s1['max_length_ratio']:.2f} (semi-implicit), {se['max_length_ratio']:.2f} (Euler)",
        f"{sb['max_length_ratio']:.3f}", f"<= {sb['cap']:.2f} (energy cap)",
        f"libmss semi-implicit at 2 sub-steps: {s2['max_length_ratio']:.3f}",
    ])
    return rows


def section_details() -> str:
    parts = []

    # period detail
    rows = []
    for zeta in R.PERIOD_ZETAS:
        for eng in (M, B):
            r = R.spring_period(eng, zeta)
            rows.append([eng, zeta, r["substeps"], f(r["omega_h"], 4), f(r["period"], 6), f(r["discrete"], 6),
                         f(r["analytic"], 6), pct(r["period"] / r["analytic"] - 1), pct(r["period"] / r["discrete"] - 1)])
        r4 = R.spring_period(B, zeta, BOX2D_SUBSTEPS)
        rows.append([B + " (default 4)", zeta, r4["substeps"], f(r4["omega_h"], 4), f(r4["period"], 6),
                     f(r4["discrete"], 6), f(r4["analytic"], 6), pct(r4["period"] / r4["analytic"] - 1),
                     pct(r4["period"] / r4["discrete"] - 1)])
    parts.append("### Spring period (test_ref_spring.py)\n\n"
                 "One mass (0.01 kg) on a spring k = 2 N/m from a nail, omega = 14.14 rad/s, 60 Hz frames. "
                 "`discrete` is what the engine's own step predicts: semi-implicit Euler's amplification "
                 "matrix for libmss, the soft-step model `box2d_spring_mode` for Box2D.\n\n"
                 + table(["engine", "zeta", "sub-steps", "omega h", "measured (s)", "discrete (s)", "2 pi / omega_d (s)",
                          "vs analytic", "vs discrete"], rows)
                 + "\n\nAt its default 4 sub-steps Box2D's damped period is 2% long: its soft step adds damping "
                 "(about omega^2 h to the decay rate) and its period error is first order, about "
                 "+1.7 zeta omega h; the comparison gives it 16 sub-steps. libmss's error at zeta = 0.2, "
                 "-zeta omega h / 2 - (omega h)^2 / 24, comes from the explicit damping.")

    # decay detail
    rows = []
    for cs in (R.DECAY_C_S, 0.0):
        for eng in (M, B):
            r = R.damped_decay(eng, cs)
            rows.append([eng, cs, f(r["omega_h"], 4), f(r["rate"], 5), f(r["discrete"], 5), f(r["analytic"], 5),
                         f(r["analytic"] + r["soft_step_rate"], 5) if eng == B else "-"])
    parts.append("### Damped decay (test_ref_spring.py)\n\n"
                 "Envelope rate fitted to the peaks (down to 1e-3 of the first) over 4 s. Box2D's band is "
                 "[zeta omega, zeta omega + omega^2 h]: its soft spring is solved twice per sub-step "
                 "(solve and relax), each an implicit, backward-Euler-like pass that dissipates about "
                 "omega^2 h / 2 even at damping ratio 0.\n\n"
                 + table(["engine", "c_s (N s/m)", "omega h", "measured (1/s)", "discrete (1/s)", "zeta omega (1/s)",
                          "band top (1/s)"], rows))

    # bounce detail
    rows = []
    for eng in (M, B):
        r = R.bounce(eng)
        for n in range(R.BOUNCE_COUNT):
            rows.append([eng, n + 1, f(r["heights"][n], 4), f(r["heights"][n + 1], 4), f(r["ratios"][n], 4),
                         pct(r["relative"][n]), f"[{pct(r['band_low'][n])}, {pct(r['band_high'][n])}]"])
    parts.append("### Bounce (test_ref_bounce.py)\n\n"
                 "A particle dropped from y = 0.8 on the floor (e = 0.75, e^2 = 0.5625). libmss: 60 Hz with 4 "
                 "sub-steps; Box2D: 300 Hz steps with 4 sub-steps (its restitution acts once per step from the "
                 "step-start speed, and at 300 Hz its 2 cm speculative contact always exists before an impact). "
                 "The band is each engine's first-order error, derived in `ref_runs.bounce`.\n\n"
                 + table(["engine", "bounce", "H_n (m)", "H_n+1 (m)", "ratio", "ratio / e^2 - 1", "band"], rows))

    # pendulum detail
    rows = []
    for eng in (M, B):
        r = R.pendulum(eng)
        rows.append([eng, f(r["omega_h"], 3), " ".join(f(c, 5) for c in r["cycles"]), f"{r['drift'] * 1e3:.3f}",
                     f"{r['max_stretch'] * 1e3:.2f}"])
    parts.append("### Pendulum (test_ref_pendulum.py)\n\n"
                 f"l = 0.3 m, K = 10 (k = 33.3 N/m), released at 90 degrees. Rigid pendulum: "
                 f"{f(R.pendulum(M)['rigid'])} s; the tension stretches the spring by up to 3 m g / k = 8.8 mm "
                 "(2.9% of l), which lengthens the period by a first-order amount. Box2D's soft step damps the "
                 "radial motion and so drains the swing: its large-amplitude period shortens every cycle.\n\n"
                 + table(["engine", "spring omega h", "periods of cycles 1-5 (s)", "largest change per cycle (ms)",
                          "largest stretch (mm)"], rows))

    # falling detail
    rows = []
    for eng in (M, B):
        r = R.falling(eng)
        rows.append([eng, f(r["com"][0], 7), f(r["predicted_x"], 7), f"{(r['com'][0] - r['predicted_x']) * 1e6:.3f}",
                     f(r["com"][1], 6), f"{r['max_speed']:.2e}", f"{r['final_motion']:.1e}",
                     f"{r['min_side_gap']:.3f}"])
    parts.append("### Falling item (test_ref_falling.py)\n\n"
                 f"The default chain (K = 1, c_p = 0.01) swings {R.FALL_RELEASE} s in libmss, its nails are "
                 "removed, and both engines continue from that state for 30 s (Box2D from the translated libmss "
                 "world). Horizontally the centre of mass obeys dV/dt = -gamma V (frictionless floor, internal "
                 "springs), so it ends at x_r + V_r (1 - gamma h) / gamma in libmss and x_r + V_r / gamma in "
                 "Box2D (their damping steps). libmss's resting particle is at rest on the floor (an impact "
                 "no faster than the g h of a sub-step is a rest, not a bounce), "
                 "while its position stays at r + eps; along the floor its folded chain still rings by under "
                 "a micrometre (the stretching modes decay as exp(-gamma t / 2)). Box2D's float32 bodies stop moving altogether (no "
                 f"coordinate changes over the last {R.FALL_STILL:g} s) with a residue in their velocities "
                 "below the float32 stop speed F32 / (2 h).\n\n"
                 + table(["engine", "final x (m)", "predicted x (m)", "difference (um)", "final y (m)", "max speed (m/s)",
                          f"moved in the last {R.FALL_STILL:g} s (m)", "closest side-wall gap (m)"], rows))

    # stiff detail
    rows = []
    for eng, integ, n in [(B, "-", 1), (B, "-", 4), (M, "euler", 1), (M, "euler", 9), (M, "semi_implicit", 1),
                          (M, "semi_implicit", 2), (M, "semi_implicit", 9)]:
        r = R.stiff(eng, "semi_implicit" if integ == "-" else integ, n)
        verdict = "blew up" if (r["unstable_error"] or r["max_length_ratio"] > r["cap"]) else "bounded"
        rows.append([eng, integ, n, f(r["omega_max_h"], 3), f"{r['max_length_ratio']:.3f}",
                     "yes" if r["unstable_error"] else "no", verdict])
    sc = R.default_scene(K=R.STIFF_K)
    n_needed = R.substeps_needed(sc)
    parts.append("### The stiff case (test_ref_stiff.py)\n\n"
                 f"Default chain ({R.CHAIN_N} particles, l = {R.CHAIN_SPACING} m) at K = {R.STIFF_K:g} "
                 f"(k = {R.STIFF_K / R.CHAIN_SPACING:.1f} N/m), no damping, 10 s of 60 Hz frames. Gershgorin: "
                 f"omega_max = {sc.omega_max():.1f} rad/s (libmss's max_stable_dt = 2 / omega_max = "
                 f"{sc.to_libmss().max_stable_dt():.4f} s), so semi-implicit Euler needs "
                 f"{n_needed} sub-steps (omega_max h = {sc.omega_max() * R.FRAME_DT / n_needed:.2f} < 2). "
                 "Energy conservation caps any "
                 f"spring at L / l = {R.stiff_stretch_cap():.2f}. Undamped explicit Euler is unstable at every h; "
                 "with walls the blow-up stays finite (the walls clamp positions, so the largest L / l of a "
                 "blown-up run is the box's diagonal between circle centres over l, "
                 f"{math.hypot(R.WALLS[2] - R.WALLS[0] - 2 * R.RADIUS, R.WALLS[3] - R.WALLS[1] - 2 * R.RADIUS) / R.CHAIN_SPACING:.2f}), "
                 "so libmss's UnstableError does not fire within 10 s.\n\n"
                 + table(["engine", "integrator", "sub-steps", "omega_max h", "largest L / l", "UnstableError",
                          "verdict"], rows))
    return "\n\n".join(parts)


MAPPING = f"""## The translation (libmss.box2d, bindings/libmss/box2d.py)

| libmss | Box2D v3.1 (pyb2d3) |
|---|---|
| free particle | dynamic body, fixed rotation, circle of the particle's radius, density m / (pi r^2) so the mass matches |
| radius 0 | circle of {MIN_RADIUS} m (Box2D's linear slop); the mass still matches; it touches walls {MIN_RADIUS * 1e3:.0f} mm early |
| nailed particle | static body, no shape |
| spring (k, l) | distance joint, enable_spring, length l, hertz sqrt(k / m_eff) / (2 pi), damping ratio c_s / (2 sqrt(k m_eff)); m_eff = m1 m2 / (m1 + m2), the free mass for a nailed end |
| point damping c_p | linear_damping = c_p / m (a rate in 1/s) |
| walls | one static body, four {WALL_THICKNESS:.0f} m thick boxes outside the wall lines |
| restitution e | material restitution e on both shapes, restitution threshold 0 |
| frictionless walls | friction 0 |
| no particle contacts | filter: particles collide with walls only |
| gravity | the same |
| (world) | sleeping off, continuous collision off, maximum linear speed {MAX_LINEAR_SPEED:.0e} m/s |

Where it cannot be exact (each is documented next to the code, and each test's tolerance comes from one):
float32 state (6e-8 relative; a creeping body stops early by ulp / (2 h gamma));
Box2D's springs are implicit soft constraints, stable at any stiffness but dissipating about
omega^2 h of decay rate even undamped, with a first-order damped-period error (`box2d_spring_mode`
reproduces both to ~1e-4); its speed cap (raised); its soft speculative contacts
(restitution once per step from the step-start speed, a resting sink under 0.28 mm, contacts only
within 2 cm); its continuous collision (off: it rewinds a fast body's motion along the wall too);
its minimum joint length (5 mm, so a rest length 0 becomes 5 mm); the Pade point damping
v / (1 + h gamma) against libmss's explicit -c_p v.
"""


def contacts_section() -> str:
    """The contact scenes of test_ref_box2d_contacts.py, both engines run by the tests' own
    functions, and where they differ and why."""
    import test_ref_box2d_contacts as C

    ref_slope, b_slope, l_slope = C.slope_analytic(), C.box2d_slope(), C.libmss_slope()
    b_pile, l_pile = C.box2d_pile(), C.libmss_pile()
    b_chain, l_chain = C.box2d_chain(), C.libmss_chain()
    hex_mean = C.hex_pile_mean_height(C.PILE_N, C.WALLS[2] - C.WALLS[0], C.RADIUS)

    def cradle(v) -> str:
        v = np.asarray(v, float)[:, 0] / C.CRADLE_V
        return f"last {v[-1]:.4f} v, the others within {np.max(np.abs(v[:-1])):.1e} v"

    rows = [
        ["Newton's cradle, 5 discs, e = 1, gaps v dt", "last leaves at v, the others still (equal-mass elastic impacts)",
         cradle(C.libmss_cradle(C.CRADLE_GAP)), cradle(C.box2d_cradle(C.CRADLE_GAP)),
         "none (both exact: libmss to rounding, Box2D to float32)"],
        ["the same cradle, touching", "the same", cradle(C.libmss_cradle(0.0)), cradle(C.box2d_cradle(0.0)),
         "Box2D's restitution acts only on contacts approaching at a step's start: the touching row takes the "
         "impulse inelastically; libmss solves each approaching pair in order"],
        [f"slide down a {math.degrees(C.SLOPE_THETA):.0f} degree segment, mu = {C.SLOPE_MU}, {C.SLOPE_T:g} s",
         f"{ref_slope['s']:.4f} m (g (sin - mu cos) t^2 / 2)",
         f"{l_slope['s']:.4f} m ({l_slope['s'] / ref_slope['s'] - 1:+.3%}), {1e6 * (l_slope['normal'] - C.RADIUS):+.1f} um off the surface",
         f"{b_slope['s']:.4f} m ({b_slope['s'] / ref_slope['s'] - 1:+.3%}), {1e6 * (b_slope['normal'] - C.RADIUS):+.1f} um",
         f"both semi-implicit Euler along the slope, +h/t = {ref_slope['h_over_t']:+.3%}; Box2D's soft contact rides inside"],
        [f"pile of {C.PILE_N} discs", f"hexagonal packing: mean centre height {hex_mean:.4f} m",
         f"mean {l_pile['mean']:.4f} m, max {l_pile['max']:.4f} m, deepest overlap {1e3 * l_pile['deepest']:.2f} mm, "
         f"RMS speed {100 * l_pile['rms'][-1]:.2f} cm/s at {C.PILE_SECONDS:g} s",
         f"mean {b_pile['mean']:.4f} m, max {b_pile['max']:.4f} m, deepest {1e3 * b_pile['deepest']:.2f} mm, "
         f"at rest (< 1 cm/s) from {b_pile['rest']:.2f} s",
         "Box2D's soft contacts sink into each other (stiffness capped at 1 / (8 h)); libmss projects pairs apart "
         "but keeps a jitter (no warm start of its contacts between sub-steps)"],
        [f"chain of {C.CHAIN_N} on a circle", "rests draped, centred, no particle inside",
         f"max speed {l_chain['vmax']:.1e} m/s over the last second, deepest {1e3 * -l_chain['worst_gap']:.3f} mm",
         f"max speed {b_chain['vmax']:.1e} m/s, deepest {1e3 * -b_chain['worst_gap']:.3f} mm",
         "libmss's projection keeps the chain on the surface; Box2D's soft contact lets it sink a little"],
    ]
    return "\n".join([
        "## Contacts (test_ref_box2d_contacts.py)",
        "",
        "Particle collisions and static obstacles in both engines, 60 Hz frames of 4 sub-steps (the pile's Box2D "
        "in steps of 1/240 s: a contact exists in Box2D only within 2 cm at a step's start), the course's particle.",
        "",
        table(["scene", "expected (source)", "libmss", "Box2D", "where they differ, and why"], rows),
        "",
        "What Box2D cannot do here, each the reason for a tolerance: its contact stiffness is clamped to "
        "1 / (8 h) (30 Hz at h = 1/240 s), so piles sink into themselves (1000 discs: 6 cm below a hexagonal "
        "packing, against pymunk's 4 mm in bench/contact_peers.py); a contact exists only within 2 cm at a "
        "step's start; restitution acts once per step, from the step-start speed, above a restitution threshold, "
        "which the translation sets to |g| h (with 0 the pile rests at 1.92 s instead of 0.78 s). The pile's rest "
        "time is where libmss is behind (an expected failure in the tests, docs/physics.md 3.2).",
    ])


def build() -> str:
    header = ["behaviour", "libmss", "Box2D", "analytic", "difference"]
    text = [
        "# libmss against Box2D v3: the behavioural reference",
        "",
        "Generated by `tests/reference/report.py` (do not edit by hand); the numbers come from the scene "
        "runners in `ref_runs.py`, the same functions the tests in `test_ref_*.py` assert on.",
        "",
        "    .venv/bin/python tests/reference/report.py",
        "    .venv/bin/python -m pytest tests/reference -q",
        "",
        f"libmss {version('libmss')}, pyb2d3 {version('pyb2d3')} (Box2D v3.1), numpy {version('numpy')}. "
        "All runs are deterministic.",
        "",
        "## Summary",
        "",
        table(header, summary_rows()),
        "",
        "## Details",
        "",
        section_details(),
        "",
        contacts_section(),
        "",
        MAPPING,
    ]
    return "\n".join(text) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stdout", action="store_true", help="print instead of writing README.md")
    ap.add_argument("--output", default=os.path.join(HERE, "README.md"))
    args = ap.parse_args(argv)
    text = build()
    if args.stdout:
        sys.stdout.write(text)
    else:
        with open(args.output, "w", encoding="utf-8") as fh:
            fh.write(text)
        print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

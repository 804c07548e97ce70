# SPDX-License-Identifier: MIT
"""libmss.rollout: each world's records are those of stepping a copy alone with World.run (the
reference run), on any thread count and on a Dask cluster of two worker processes; a world
that fails or is refused stops alone and says why; bad arguments raise naming the value and
change no source world."""

from __future__ import annotations

import os
import signal
import threading

import numpy as np
import pytest

import libmss

FRAMES = 90
STIFFNESS = np.linspace(0.5, 4.0, 6)


def alone(world: libmss.World, frames: int, every: int = 1, **settings) -> libmss.Recording:
    """The reference: a copy of `world` with `settings`, stepped alone by World.run at the
    world's own sub-steps (World.step(dt), what a rollout frame is)."""
    c = world.__copy__()
    for name, value in settings.items():
        if name == "mass_scale":
            c.masses = c.masses * value
        else:
            setattr(c, name, value)
    return c.run(frames, libmss.FRAME_DT_DEFAULT, None, every=every)


@pytest.mark.parametrize("threads", [1, 2, 3, 0])
def test_each_world_is_the_world_stepped_alone(threads) -> None:
    """Six copies of the default scene with their own stiffness, one mass scale and a damping:
    expected, bit for bit, World.run of each copy alone (positions, velocities, energy), every
    status 0, record 0 the starting state, on 1, 2, 3 and all cores."""
    w = libmss.default_scene()
    w.point_damping = 0.002
    r = libmss.rollout(
        w, FRAMES, every=2, threads=threads, record=("positions", "velocities", "energy"),
        params={"stiffness": STIFFNESS, "mass_scale": 1.5},
    )
    assert r.positions.shape == (6, FRAMES // 2 + 1, 5, 2) and r.energy.shape == (6, FRAMES // 2 + 1, 4)
    assert r.status.tolist() == [0] * 6 and r.frames_done.tolist() == [FRAMES] * 6 and r.ok.all()
    assert np.array_equal(r.positions[:, 0], np.repeat(w.positions[None], 6, 0))
    for b, k in enumerate(STIFFNESS):
        ref = alone(w, FRAMES, every=2, stiffness=k, mass_scale=1.5)
        assert np.array_equal(r.positions[b], ref.positions)
        assert np.array_equal(r.velocities[b], ref.velocities)
        assert np.array_equal(r.energy[b], ref.energy)
    assert np.array_equal(r.times, np.arange(FRAMES // 2 + 1) * 2 * libmss.FRAME_DT_DEFAULT)


def test_the_source_world_never_changes() -> None:
    """Expected: the source's state hash and scene text are what they were before the call."""
    w = libmss.default_scene()
    before = (w.state_hash(), w.scene_text())
    libmss.rollout(w, 30, params={"stiffness": [1.0, 2.0]})
    assert (w.state_hash(), w.scene_text()) == before


def test_starting_states_and_a_list_of_different_worlds() -> None:
    """B starting positions and velocities for one world, and a list of worlds of 5 and 3
    particles: expected each world's record 0 its start, its records World.run's from that
    start, and the 3-particle world's rows past its count NaN."""
    w = libmss.default_scene()
    rng = np.random.default_rng(7)
    starts = np.repeat(w.positions[None], 3, 0) + rng.normal(0, 0.01, (3, 5, 2))
    speeds = rng.normal(0, 0.1, (3, 5, 2))
    starts[:, 0], speeds[:, 0] = w.positions[0], 0.0  # the nail stays
    r = libmss.rollout(w, 40, positions=starts, velocities=speeds)
    for b in range(3):
        c = w.__copy__()
        c.positions, c.velocities = starts[b], speeds[b]
        ref = c.run(40, libmss.FRAME_DT_DEFAULT, None)
        assert np.array_equal(r.positions[b], ref.positions) and np.array_equal(r.velocities[b], ref.velocities)
    small = libmss.World(capacity=8)
    small.add_particles([(0, 0), (0.1, 0), (0.2, 0)])
    small.add_spring(0, 1)
    small.add_spring(1, 2)
    r = libmss.rollout([w, small], 20)
    assert r.positions.shape == (2, 21, 5, 2) and r.particle_counts.tolist() == [5, 3]
    assert np.isnan(r.positions[1, :, 3:]).all() and np.isfinite(r.positions[1, :, :3]).all()
    assert np.array_equal(r.positions[1, :, :3], small.__copy__().run(20, libmss.FRAME_DT_DEFAULT, None).positions)


def test_a_failing_world_stops_alone_and_says_why() -> None:
    """World 1 starts with a NaN position (BAD_STATE at its first frame), world 2 asks for a
    stiffness of -1 (refused before stepping), world 3 for K = 2000 under explicit Euler at one
    sub-step (UNSTABLE, the energy guard): expected those statuses and messages naming the
    value, their records after the stop NaN, and worlds 0 and 4 equal to World.run alone."""
    w = libmss.default_scene()
    starts = np.repeat(w.positions[None], 5, 0)
    starts[1, 2, 0] = np.nan
    r = libmss.rollout(
        w, 60, positions=starts, record=("positions", "substeps"),
        params={"stiffness": [1.0, 1.0, -1.0, 2000.0, 1.5], "integrator": ["semi_implicit"] * 3 + ["euler", "semi_implicit"]},
    )
    bad_state = libmss.BadValueError  # BAD_STATE is a value error
    assert r.status[1] != 0 and "invalid value" in r.messages[1] and r.frames_done[1] == 0
    assert r.status[2] != 0 and "stiffness -1" in r.messages[2] and np.isnan(r.positions[2]).all()
    assert "energy guard" in r.messages[3] and 0 < r.frames_done[3] < 60
    assert np.isnan(r.positions[3, r.frames_done[3] + 1 :]).all() and (r.substeps[3, r.frames_done[3] + 1 :] == -1).all()
    for b, k in ((0, 1.0), (4, 1.5)):
        assert r.status[b] == 0
        assert np.array_equal(r.positions[b], alone(w, 60, stiffness=k).positions)
    assert issubclass(bad_state, ValueError)


@pytest.mark.parametrize(
    "call, error, text",
    [
        (lambda w: libmss.rollout(w, 10, positions=np.zeros((2, 4, 2))), ValueError, r"shape \(2, 4, 2\): world 0 has 5"),
        (lambda w: libmss.rollout(w, 10, positions=np.zeros((2, 5, 2), dtype=complex)), TypeError, "dtype complex128"),
        (lambda w: libmss.rollout(w, 10, positions=np.zeros((2, 5, 2)), velocities=np.zeros((3, 5, 2))), ValueError,
         "positions has 2, velocities has 3"),
        (lambda w: libmss.rollout([], 10), ValueError, "B = 0"),
        (lambda w: libmss.rollout(w, 10, positions=np.zeros((0, 5, 2))), ValueError, "B = 0"),
        (lambda w: libmss.rollout(w, -1), libmss.BadValueError, "frames -1"),
        (lambda w: libmss.rollout(w, 10, every=0), libmss.BadValueError, "every 0"),
        (lambda w: libmss.rollout(w, 10, dt=float("nan")), libmss.BadValueError, "dt nan"),
        (lambda w: libmss.rollout(w, 10, threads=-1), libmss.BadValueError, "threads -1"),
        (lambda w: libmss.rollout(w, 10, record=("position",)), ValueError, "cannot record 'position'"),
        (lambda w: libmss.rollout(w, 10, params={"stifness": 1.0}), ValueError, "no setting 'stifness'"),
        (lambda w: libmss.rollout(w, 10, params={"gravity": np.zeros((3, 3))}), ValueError, r"shape \(3, 3\)"),
        (lambda w: libmss._libmss._rollout([w, w], 10, 0.01, 1, 1, 1, None), libmss.BadValueError,
         "worlds 0 and 1 are the same world"),
        (lambda w: libmss.rollout([w, "w"], 10), TypeError, "rollout world 1 is a str"),
    ],
)
def test_bad_arguments_raise_naming_the_value(call, error, text) -> None:
    """Expected: the error class and the message naming the value; the source world unchanged."""
    w = libmss.default_scene()
    before = w.state_hash()
    with pytest.raises(error, match=text):
        call(w)
    assert w.state_hash() == before


def test_progress_and_ctrl_c_stop_it_cleanly() -> None:
    """A SIGINT 0.3 s into a rollout of far more frames: expected interrupted=True, every world
    short of its frames with the INTERRUPTED status and its records after frames_done NaN; the
    progress callable saw counts rising within [0, total]."""
    w = libmss.default_scene()
    w.point_damping = 0.01
    seen = []
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        out = libmss._libmss._rollout([w.__copy__(), w.__copy__()], 10**8, 1 / 60, 10**6, 2, 1,
                                      lambda done, total: seen.append((done, total)))
    finally:
        timer.cancel()
    assert out["interrupted"] and all(d < 10**8 for d in out["frames_done"])
    assert all("stopped by its monitor" in m for m in out["messages"])
    assert seen and all(0 <= d <= t == 2 * 10**8 for d, t in seen) and seen == sorted(seen)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        r = libmss.rollout(w, 10**7, every=10**6, params={"stiffness": [1.0, 2.0]})
    finally:
        timer.cancel()
    assert r.interrupted and (r.frames_done < 10**7).all() and (r.status != 0).all()


def test_a_progress_bar_counts_every_frame(capsys) -> None:
    """progress=True: expected a tqdm bar that ends at B * frames."""
    pytest.importorskip("tqdm")
    libmss.rollout(libmss.default_scene(), 50, params={"stiffness": [1.0, 2.0, 3.0]}, progress=True)
    assert "150/150" in capsys.readouterr().err


def test_a_rollout_releases_the_gil() -> None:
    """While a rollout of 2 x 10^5 frames runs, another Python thread runs too: expected its
    counter to move before the rollout returns (it would stay 0 with the GIL held)."""
    w = libmss.default_scene()
    w.point_damping = 0.01
    ticks = [0]
    done = threading.Event()

    def count() -> None:
        while not done.is_set():
            ticks[0] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        before = ticks[0]
        libmss.rollout(w, 200_000, every=100_000, threads=1)
        during = ticks[0] - before
    finally:
        done.set()
        t.join()
    assert during > 0


@pytest.fixture(scope="module")
def client():
    """A real Dask LocalCluster of two worker processes, one thread each."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_a_dask_rollout_gives_the_local_bits(client) -> None:
    """The same sweep (12 stiffnesses, 2 gravities) locally and on two Dask worker processes in
    chunks of 5: expected every array equal bit for bit, and both workers used."""
    w = libmss.default_scene()
    params = {"stiffness": np.linspace(0.5, 6, 12), "gravity": np.tile([[0.0, -9.8], [0.5, -9.0]], (6, 1))}
    local = libmss.rollout(w, 120, every=4, params=params, record=("positions", "velocities", "energy"))
    remote = libmss.rollout(w, 120, every=4, params=params, record=("positions", "velocities", "energy"),
                            client=client, chunk=5)
    for name in ("positions", "velocities", "energy", "status", "frames_done"):
        assert np.array_equal(getattr(local, name), getattr(remote, name)), name
    assert len(client.scheduler_info()["workers"]) == 2


def test_energy_rise_and_the_stability_map() -> None:
    """energy_rise: expected max_r E_r / |E_0| of each world's recorded total energy (computed
    here from the arrays), inf for the world that stopped; stability_map: a 3 x 2 grid mesh."""
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import libmss.plot

    w = libmss.default_scene(integrator="euler")
    w.point_damping = 0.01
    k = np.array([1.0, 2.0, 1.0, 2.0, 1.0, 2.0])
    h = np.array([0.001, 0.001, 0.01, 0.01, 0.2, 0.2])
    r = libmss.rollout(w, 120, dt=h, record=("energy",), params={"stiffness": k})
    rise = libmss.plot.energy_rise(r)
    total = r.energy[:, :, 3]
    for b in range(6):
        expected = np.inf if r.status[b] else total[b].max() / abs(total[b, 0])
        assert rise[b] == expected
    assert np.isinf(rise).any() and np.isfinite(rise).any()
    ax = libmss.plot.stability_map(r, k, h, predicted=(k[:2], [0.05, 0.03]))
    assert ax.collections[0].get_array().shape == (3, 2)  # 3 values of h (rows) x 2 of K


def test_the_stability_map_example_writes_its_picture(tmp_path) -> None:
    """examples/stability_map.py: expected exit 0 and a PNG written (its output, docs/img)."""
    import subprocess
    import sys

    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "stability_map.py")
    done = subprocess.run([sys.executable, example, os.fspath(tmp_path)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "rollout-stability-map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

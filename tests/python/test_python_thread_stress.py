# SPDX-License-Identifier: MIT
"""Two threads on one World (docs/python.md, "Threads and signal handlers"): every call takes its
turn, so an edit never runs inside a step or a save. A child interpreter runs each mix for a
bounded time (MIX_SECONDS, 3 s; MSS_STRESS_SCALE=N multiplies it: the long form, docs/python.md)
and the test is its watchdog: a child that does not end within WATCHDOG seconds is killed and
the test fails (a step spinning without the GIL is out of reach of everything else).

  step + edit   a 60 x 60 cloth stepped by step(1/600, 20) in one thread; remove_particle, undo,
                restore_initial and `stiffness = 50` in the other. Expected: both threads end,
                and the world's scene text loads and steps.
  save + edit   save and pickle.dumps in one thread; remove_particle, undo and stiffness in the
                other, which records the scene text (its hash) after each of its edits (it is
                the only one changing the world, so that list holds every scene the world went
                through). Expected: every saved file loads, every pickle loads, and the scene of
                each is one of those recorded."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

SCALE = int(os.environ.get("MSS_STRESS_SCALE", "1"))
MIX_SECONDS = 3.0 * SCALE
WATCHDOG = 60.0 + 4 * MIX_SECONDS

CHILD = textwrap.dedent(
    """
    import os, pickle, sys, threading, time
    import libmss

    seconds = float(sys.argv[1])
    directory = sys.argv[2]

    def run_together(a, b):
        stop = threading.Event()
        errors = []

        def loop(body):
            try:
                while not stop.is_set():
                    body()
            except BaseException as e:  # reported by the main thread
                errors.append(e)
                stop.set()

        threads = [threading.Thread(target=loop, args=(f,)) for f in (a, b)]
        for t in threads:
            t.start()
        stop.wait(seconds)
        stop.set()
        for t in threads:
            t.join()
        if errors:
            raise errors[0]

    def editor(w, record=None):
        state = {"k": 0}

        def edit():
            k = state["k"] = state["k"] + 1
            try:
                if k % 4 == 0 and w.particle_count > 1:
                    w.remove_particle(k % w.particle_count)
                elif k % 4 == 1:
                    w.undo()
                elif k % 4 == 2:
                    w.stiffness = 50.0 if k % 8 == 2 else 100.0
                else:
                    w.restore_initial()
            except libmss.StateError:  # nothing to undo: a refusal leaves the world as it was
                pass
            if record is not None:
                record.add(hash(w.scene_text()))
        return edit

    # step + edit
    w = libmss.benchmark_grid(60)
    w.mark_initial()
    steps = [0]

    def stepper():
        try:
            w.step(1 / 600, 20)
        except libmss.UnstableError:  # undone by the library: the world is as before the step
            pass
        steps[0] += 1

    run_together(stepper, editor(w))
    libmss.load_text(w.scene_text()).step(1 / 60)
    print("step + edit:", steps[0], "steps", flush=True)

    # save + edit
    w = libmss.benchmark_grid(30)
    w.mark_initial()  # what restore_initial brings back
    scenes = {hash(w.scene_text())}
    saved = []

    def saver():
        i = len(saved)
        path = os.path.join(directory, f"s{i % 4}.mss")
        w.save(path)
        loaded = libmss.load(path)
        saved.append(hash(loaded.scene_text()))
        saved.append(hash(pickle.loads(pickle.dumps(w)).scene_text()))

    run_together(saver, editor(w, scenes))
    missing = [h for h in saved if h not in scenes]
    assert not missing, f"{len(missing)} of {len(saved)} saved scenes are none the world went through"
    print("save + edit:", len(saved) // 2, "saves and pickles, all loaded", flush=True)
    """
)


def test_two_threads_on_one_world_never_hang_and_every_save_loads(tmp_path) -> None:
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(MIX_SECONDS), str(tmp_path)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = child.communicate(timeout=WATCHDOG)
    except subprocess.TimeoutExpired:
        child.kill()
        out, err = child.communicate()
        raise AssertionError(f"the two-thread mixes hung (killed after {WATCHDOG} s): {out}{err}")
    assert child.returncode == 0, out + err
    assert "step + edit:" in out and "all loaded" in out
    print(out)  # the figures, with pytest -s

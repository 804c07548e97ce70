// SPDX-License-Identifier: MIT
// libmss.World: stepping, the stable step bound, and the benchmarks' step loop.
#include "world.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

#include "convert.hpp"

namespace mss_py {

namespace {

// Ctrl+C in a long step: the C step asks check_signals every `every`
// sub-steps (mss_world_set_interrupt), which takes the GIL back for a
// moment and runs Python's signal handlers (PyErr_CheckSignals). When one
// raises (KeyboardInterrupt for Ctrl+C) the step stops after the last whole
// sub-step, and that exception is raised once the GIL is held again.
// `every` keeps a check to about kInterruptWork particle-and-spring updates
// (a few milliseconds), whatever the scene's size, and to no fewer than
// MSS_WAVE_SUBSTEPS sub-steps, so that the checks do not cut the step's
// waves shorter (one check per wave: tens of milliseconds at a million
// particles).
constexpr long long kInterruptWork = 1LL << 20;

struct PendingSignal {
  PyObject* type = nullptr;
  PyObject* value = nullptr;
  PyObject* traceback = nullptr;
};

bool check_signals(void* user) {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  auto* pending = static_cast<PendingSignal*>(user);
  PyErr_Fetch(&pending->type, &pending->value, &pending->traceback);
  return true;
}

template <typename F>
void step_checking_signals(World& W, F&& call) {
  PendingSignal pending;
  const long long work = static_cast<long long>(W.particles()) + W.springs() + 1;
  const auto every = static_cast<int32_t>(std::max<long long>(MSS_WAVE_SUBSTEPS, kInterruptWork / work));
  const mss_result r = without_gil([&] {
    mss_result set = mss_world_set_interrupt(W.get(), check_signals, &pending, every);
    if (set != MSS_OK) return set;
    const mss_result stepped = call();
    mss_world_set_interrupt(W.get(), nullptr, nullptr, 0);
    return stepped;
  });
  if (pending.type != nullptr) {
    PyErr_Restore(pending.type, pending.value, pending.traceback);
    throw py::error_already_set();
  }
  check(r);
}

}  // namespace

void init_world_step(py::module_& m, py::class_<World>& world) {
  m.attr("MAX_SUBSTEPS") = MSS_MAX_SUBSTEPS;  // the most sub-steps one step call takes
  world.def(
      "step",
      [](World& W, Real dt, SubstepsArg substeps, Real safety, Integer max_substeps) -> long long {
        const auto turn = W.writing("step");
        PyObject* obj = substeps.ptr();
        if (substeps.is_none()) {
          // the world's own settings (mss_world_step_frame), with this call's safety and cap
          mss_world_def d{};
          check(mss_world_get_def(W.get(), &d));
          if (!d.auto_substeps) {
            step_checking_signals(W, [&] { return mss_world_step(W.get(), dt, d.substeps); });
            return d.substeps;
          }
          obj = nullptr;
        }
        if (obj != nullptr && (PyLong_Check(obj) || (!PyUnicode_Check(obj) && PyIndex_Check(obj)))) {
          int overflow = 0;
          py::object as_int = py::reinterpret_steal<py::object>(PyNumber_Index(obj));
          if (!as_int) throw py::error_already_set();
          const long long n = PyLong_AsLongLongAndOverflow(as_int.ptr(), &overflow);
          if (overflow != 0) fail(MSS_ERR_BAD_STEP, "substeps does not fit in int32");
          const int32_t count = to_int32(n, MSS_ERR_BAD_STEP, "substeps");
          step_checking_signals(W, [&] { return mss_world_step(W.get(), dt, count); });
          return n;
        }
        if (obj == nullptr || (PyUnicode_Check(obj) && substeps.cast<std::string>() == "auto")) {
          // the number given, named when it does not fit (not the int32 it was cut to)
          const int32_t limit = to_int32(max_substeps, MSS_ERR_BAD_VALUE, "max_substeps");
          int32_t used = 0;
          step_checking_signals(W, [&] { return mss_world_step_auto(W.get(), dt, safety, limit, &used); });
          return used;
        }
        throw py::type_error("substeps must be an int >= 1 or \"auto\"");
      },
      py::arg("dt"), py::arg("substeps") = py::none(), py::kw_only(), py::arg("safety") = MSS_AUTO_SAFETY_DEFAULT,
      py::arg("max_substeps") = MSS_AUTO_MAX_SUBSTEPS_DEFAULT,
      R"doc(Advance the world by dt seconds in `substeps` equal sub-steps (mss_world_step);
returns the number of sub-steps used.

substeps=None (the default) steps as the world's settings say: `substeps`
sub-steps, or "auto" when `auto_substeps` is on (mss_world_step_frame), so a
scene file reopens stepping as it was saved. substeps="auto" picks the fewest n <= max_substeps with dt / n <= safety *
max_stable_dt() (mss_world_step_auto).
The GIL is released while the C library steps: other Python threads run
meanwhile, and a call on this world from one of them waits for the step to
end (every call on a World takes its turn: docs/python.md). Writes through
the numpy views are not calls and do not wait: make them between steps.
A signal handler that calls into this world while it steps gets StateError
(MSS_ERR_BUSY) naming both calls. One call does at most
libmss.MAX_SUBSTEPS sub-steps (C's MSS_MAX_SUBSTEPS): call again for more. Ctrl+C (any
signal handler that raises) is honoured within a few milliseconds: the step
stops after its last whole sub-step, the world keeps that state (as if the
call had asked for that many sub-steps of dt / substeps; w.last_error says
how many) and KeyboardInterrupt is raised. Raises BadValueError for a bad dt or substeps, or an invalid state written
through a view (NaN, mass <= 0, ...; nothing moved); UnstableError when the
step went non-finite (or tripped the energy guard, on by default) or no n <= max_substeps is
stable: the state from before the call is kept; its message names the energy ratio, the
sub-step and the largest stable one, and the cure (substeps="auto" or at least N sub-steps).

>>> w = libmss.default_scene()
>>> w.step(1 / 60)
1
>>> w.step(1 / 60, 4)
4
>>> w.step(1 / 60, libmss.MAX_SUBSTEPS + 1)
Traceback (most recent call last):
    ...
libmss.BadValueError: dt must be finite and > 0, and substeps from 1 to MSS_MAX_SUBSTEPS (dt 0.016666666666666666, substeps 1000001; MSS_MAX_SUBSTEPS is 1000000))doc");

  world.def(
      "max_stable_dt",
      [](const World& W) {
        const auto turn = W.reading("max_stable_dt");
        return mss_world_max_stable_dt(W.get());
      },
      "The largest stable sub-step in s for the current scene and integrator (mss_world_max_stable_dt), from "
      "the Gershgorin bound on omega_max with damping; inf when nothing limits the step. A sub-step at or "
      "below it does not grow the small oscillations about the current state, but a scene that moves leaves "
      "that linear range (springs compressed under gravity, contacts) and can still blow up at it: the energy "
      "guard (on by default) and substeps='auto' check what it cannot.");
  world.def(
      "solver_info",
      [](const World& W) {
        const auto turn = W.reading("solver_info");
        mss_solver_info info{};
        check(mss_world_solver_info(W.get(), &info));
        return info;
      },
      "How implicit Euler's conjugate-gradient solves went in the last step (mss_world_solver_info): a "
      "SolverInfo of iterations (CG, the most of any sub-step), max_iterations (the cap of one solve), "
      "newton_iterations and max_newton_iterations, residual (|grad Phi| left relative to its start), energy_change "
      "(J) and converged. A step that does not converge raises UnstableError and is undone.");
  world.def(
      "auto_info",
      [](const World& W) {
        const auto turn = W.reading("auto_info");
        mss_auto_info info{};
        check(mss_world_auto_info(W.get(), &info));
        return info;
      },
      "How the last automatic step went (mss_world_auto_info): an AutoInfo of estimated (the sub-steps the "
      "stable-step estimate picked), retries (reruns with twice the sub-steps after a frame heated the scene), "
      "reestimates (reruns because the estimate at the frame's end asked for a finer step), "
      "substeps (what the frame used; 0 if it ended UNSTABLE), energy_ratio (the scene's energy above its "
      "lowest gravity potential after the frame over before it) and held_to_loss (a damped scene with no drag: "
      "no kept frame gained energy beyond rounding).");
  world.def(
      "omega_max",
      [](const World& W) {
        const auto turn = W.reading("omega_max");
        return mss_world_omega_max(W.get());
      },
      "The Gershgorin bound on the highest angular frequency in rad/s (mss_world_omega_max); 0 without springs.");

  // World.run: written in Python over step (libmss/_run.py: the recording, the
  // progress bar, Ctrl+C between frames); the method and its defaults are here.
  world.def(
      "run",
      [](World& W, Integer frames, Real dt, SubstepsArg substeps, RecordArg record, Integer every, bool progress,
         OptionalReal safety, OptionalInt max_substeps) -> RecordingResult {
        py::object run = py::module_::import("libmss._run").attr("run");
        // the Python object already wrapping W (pybind11 finds the registered instance)
        py::object self = py::cast(&W, py::return_value_policy::reference);
        return RecordingResult(run(self, static_cast<long long>(frames), static_cast<double>(dt), substeps, record,
                                   static_cast<long long>(every), progress, safety, max_substeps));
      },
      py::arg("frames"), py::arg("dt") = MSS_FRAME_DT_DEFAULT, py::arg("substeps") = 1, py::kw_only(),
      py::arg("record") = py::none(), py::arg("every") = 1, py::arg("progress") = false,
      py::arg("safety") = py::none(), py::arg("max_substeps") = py::none(),
      R"doc(Step the world `frames` frames of `dt` seconds (step() with `substeps`, an int or
"auto") and return a libmss.Recording of the state every `every` frames, its first row the
state before the first frame.

record: which arrays to keep, of "positions", "velocities", "energy", "substeps" (None: all).
progress: show a progress bar (tqdm, the libmss[plot] extra). safety, max_substeps: as step()
takes them for substeps="auto" (None: step()'s defaults).
Ctrl+C stops the run at the next frame boundary and returns what was recorded, with
interrupted=True. A step error is raised as step() raises it, the frames before it stepped;
UnstableError (the energy guard, on by default, or a non-finite state) names the frame too,
and carries the Recording of the frames before as `recording`.)doc");

  // Benchmark aid (bench/python_overhead.py): the same step called `count`
  // times from C++, to separate the C cost from the Python call overhead.
  m.def(
      "_step_loop",
      [](World& W, double dt, int32_t substeps, long long count) {
        const auto turn = W.writing("_step_loop");
        for (long long k = 0; k < count; ++k) check(mss_world_step(W.get(), dt, substeps));
      },
      py::arg("world"), py::arg("dt"), py::arg("substeps"), py::arg("count"),
      "Call mss_world_step(world, dt, substeps) `count` times without returning to Python (benchmarks only).");
}

}  // namespace mss_py

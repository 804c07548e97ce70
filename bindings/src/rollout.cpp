// SPDX-License-Identifier: MIT
// libmss._rollout: mss_rollout over a list of Worlds, without the GIL, into
// numpy arrays; Ctrl+C and a progress callable through its monitor. The
// public function, its arguments and its result are libmss.rollout
// (bindings/libmss/_rollout.py).
#include "world.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "convert.hpp"

namespace mss_py {

namespace {

// What the monitor carries between the C rollout and Python: the callable
// to tell (done, total), and the exception that stopped the rollout (a
// signal handler's, Ctrl+C's KeyboardInterrupt, or the callable's own).
struct Monitor {
  py::object progress;
  PyObject* type = nullptr;
  PyObject* value = nullptr;
  PyObject* traceback = nullptr;
};

bool monitor(void* user, int64_t done, int64_t total) {
  py::gil_scoped_acquire gil;
  auto* m = static_cast<Monitor*>(user);
  if (m->type != nullptr) return true;
  if (PyErr_CheckSignals() != 0) {
    PyErr_Fetch(&m->type, &m->value, &m->traceback);
    return true;
  }
  if (!m->progress.is_none()) {
    try {
      m->progress(done, total);
    } catch (py::error_already_set& e) {
      e.restore();
      PyErr_Fetch(&m->type, &m->value, &m->traceback);
      return true;
    }
  }
  return false;
}

// The worlds' turns, given back last first: a thread's turns nest (each
// knows the one it was taken inside), so they end in the reverse order.
struct Turns {
  std::vector<std::unique_ptr<World::Turn>> held;
  Turns() = default;
  Turns(const Turns&) = delete;
  Turns& operator=(const Turns&) = delete;
  ~Turns() {
    while (!held.empty()) held.pop_back();
  }
};

// A C-order float64 array of `shape`, or None when not recorded.
py::object doubles(bool wanted, std::vector<py::ssize_t> shape, double** data) {
  *data = nullptr;
  if (!wanted) return py::none();
  py::array_t<double> a(shape);
  *data = a.mutable_data();
  return std::move(a);
}

}  // namespace

void init_rollout(py::module_& m) {
  m.attr("FRAME_DT_DEFAULT") = MSS_FRAME_DT_DEFAULT;
  m.attr("RECORD_POSITIONS") = MSS_RECORD_POSITIONS;
  m.attr("RECORD_VELOCITIES") = MSS_RECORD_VELOCITIES;
  m.attr("RECORD_ENERGY") = MSS_RECORD_ENERGY;
  m.attr("RECORD_SUBSTEPS") = MSS_RECORD_SUBSTEPS;
  // the statuses libmss.rollout gives itself: a world refused before the C
  // call (a params value), and one whose Dask chunk never ran
  m.attr("_STATUS_BAD_VALUE") = static_cast<int>(MSS_ERR_BAD_VALUE);
  m.attr("_STATUS_INTERRUPTED") = static_cast<int>(MSS_ERR_INTERRUPTED);
  m.def(
      "_rollout",
      [](const std::vector<World*>& worlds, Integer frames, py::object dt, Integer every, Integer threads,
         unsigned record, py::object progress) {
        const int32_t count = to_int32(static_cast<long long>(worlds.size()), MSS_ERR_BAD_VALUE, "rollout count");
        mss_rollout_def d = mss_default_rollout_def();
        d.frames = to_int32(frames, MSS_ERR_BAD_VALUE, "frames");
        d.every = to_int32(every, MSS_ERR_BAD_VALUE, "every");
        d.threads = to_int32(threads, MSS_ERR_BAD_VALUE, "threads");
        // one frame length, or one a world
        DoubleArray dts;
        if (PyFloat_Check(dt.ptr()) || PyLong_Check(dt.ptr()) || py::isinstance<py::int_>(dt)) {
          d.dt = to_number(dt, "dt");
        } else {
          refuse_complex(dt, "dt");
          dts = DoubleArray::ensure(dt);
          if (!dts || dts.ndim() != 1 || dts.shape(0) != static_cast<py::ssize_t>(worlds.size())) {
            throw py::value_error("dt must be a number or one frame length per world (" +
                                  std::to_string(worlds.size()) + " of them)");
          }
          d.dts = dts.data();
        }
        d.record = record;
        // each world's turn, in address order (two rollouts sharing worlds
        // never wait on each other in a cycle); a world given twice is
        // taken once, and the C call refuses the list, naming both places
        std::vector<World*> order(worlds);
        for (World* w : order) {
          if (w == nullptr) throw py::type_error("rollout worlds must be libmss.World objects, not None");
        }
        std::sort(order.begin(), order.end());
        order.erase(std::unique(order.begin(), order.end()), order.end());
        Turns turns;
        turns.held.reserve(order.size());
        for (World* w : order) turns.held.push_back(std::make_unique<World::Turn>(*w, "rollout", true));
        std::vector<mss_world*> c(worlds.size());
        int32_t stride = 0;
        for (size_t b = 0; b < worlds.size(); ++b) {
          c[b] = worlds[b]->get();
          stride = std::max(stride, worlds[b]->particles());
        }
        d.stride = stride;
        const int32_t records = mss_rollout_records(d.frames, d.every);
        const py::ssize_t B = static_cast<py::ssize_t>(worlds.size()), R = records, n = stride;
        py::object positions = doubles(record & MSS_RECORD_POSITIONS, {B, R, n, 2}, &d.positions);
        py::object velocities = doubles(record & MSS_RECORD_VELOCITIES, {B, R, n, 2}, &d.velocities);
        py::object energy = doubles(record & MSS_RECORD_ENERGY, {B, R, 4}, &d.energy);
        py::object substeps = py::none();
        if (record & MSS_RECORD_SUBSTEPS) {
          py::array_t<int32_t> a({B, R});
          d.substeps = a.mutable_data();
          substeps = std::move(a);
        }
        // a status the C library never returns: still there after the call, the
        // call refused its arguments before stepping anything
        constexpr int32_t kNotRun = -1;
        py::array_t<int32_t> status(B), done(B);
        std::fill(status.mutable_data(), status.mutable_data() + B, kNotRun);
        std::fill(done.mutable_data(), done.mutable_data() + B, 0);
        d.status = reinterpret_cast<mss_result*>(status.mutable_data());
        static_assert(sizeof(mss_result) == sizeof(int32_t), "mss_result is an int32 in the status array");
        d.frames_done = done.mutable_data();
        Monitor watch;
        watch.progress = progress;
        d.monitor = monitor;
        d.monitor_user = &watch;
        const mss_result r = without_gil([&] { return mss_rollout(c.data(), count, &d); });
        const bool ran = B > 0 && status.data()[0] != kNotRun;
        if (!ran) {
          if (watch.type != nullptr) PyErr_Restore(watch.type, watch.value, watch.traceback);
          check(r == MSS_OK ? MSS_ERR_BAD_VALUE : r);
        }
        py::list messages;
        for (size_t b = 0; b < worlds.size(); ++b) {
          messages.append(status.data()[b] == MSS_OK ? std::string() : std::string(mss_world_last_error(c[b])));
        }
        py::dict out;
        out["positions"] = positions;
        out["velocities"] = velocities;
        out["energy"] = energy;
        out["substeps"] = substeps;
        out["status"] = status;
        out["frames_done"] = done;
        out["messages"] = messages;
        out["interrupted"] = r == MSS_ERR_INTERRUPTED && watch.type != nullptr;
        if (watch.type != nullptr) {
          // the exception that stopped it: KeyboardInterrupt is the caller's to
          // turn into a partial result; any other is raised
          PyErr_Restore(watch.type, watch.value, watch.traceback);
          py::error_already_set pending;
          if (!pending.matches(PyExc_KeyboardInterrupt)) throw pending;
        }
        return out;
      },
      py::arg("worlds"), py::arg("frames"), py::arg("dt"), py::arg("every"), py::arg("threads"), py::arg("record"),
      py::arg("progress"),
      "mss_rollout over `worlds` (stepped in place): a dict of the record arrays (None where not asked), "
      "status, frames_done, messages and interrupted. Private: libmss.rollout copies the worlds first.");
}

}  // namespace mss_py

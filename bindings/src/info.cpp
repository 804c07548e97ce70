// SPDX-License-Identifier: MIT
// The reports a world gives of its last step and of its edit history
// (mss_solver_info, mss_auto_info, mss_history_info) as classes with typed,
// read-only fields. Indexing one by a field's name, as the dicts of 0.2 were,
// still works for this release and warns (DeprecationWarning).
#include <string>
#include <vector>

#include "world.hpp"

namespace mss_py {

namespace {

// "Name(a=1, b=2.5, ...)": each field as Python writes it.
std::string info_repr(py::handle self, const char* name, const std::vector<const char*>& fields) {
  std::string s = std::string(name) + "(";
  for (size_t i = 0; i < fields.size(); ++i) {
    s += std::string(i ? ", " : "") + fields[i] + "=" + py::repr(self.attr(fields[i])).cast<std::string>();
  }
  return s + ")";
}

template <typename T>
void finish(py::class_<T>& cls, const char* name, std::vector<const char*> fields) {
  cls.def("__repr__", [name, fields](py::handle self) { return info_repr(self, name, fields); });
  cls.def(
      "__getitem__",
      [name, fields](py::handle self, const std::string& key) -> py::object {
        for (const char* f : fields) {
          if (key == f) {
            if (PyErr_WarnEx(PyExc_DeprecationWarning,
                             (std::string(name) + "['" + key + "'] is deprecated: use ." + key).c_str(), 1) < 0)
              throw py::error_already_set();
            return self.attr(f);
          }
        }
        throw py::key_error(key);
      },
      py::arg("field"), "The field called `field` (deprecated: read the attribute).");
}

}  // namespace

void init_info(py::module_& m) {
  py::class_<mss_solver_info> solver(m, "SolverInfo",
                                     "How implicit Euler's Newton iterations and conjugate-gradient solves went "
                                     "in the last step (mss_world_solver_info).");
  solver
      .def_readonly("iterations", &mss_solver_info::iterations,
                    "CG iterations of the sub-step that took the most (all its Newton iterations).")
      .def_readonly("max_iterations", &mss_solver_info::max_iterations, "The cap of one solve.")
      .def_readonly("newton_iterations", &mss_solver_info::newton_iterations,
                    "Newton iterations of the sub-step that took the most.")
      .def_readonly("max_newton_iterations", &mss_solver_info::max_newton_iterations, "Their cap.")
      .def_readonly("residual", &mss_solver_info::residual,
                    "The largest |grad Phi| at a sub-step's end relative to its start.")
      .def_readonly("energy_change", &mss_solver_info::energy_change,
                    "J: kinetic + spring + gravity after the step less before it.")
      .def_readonly("converged", &mss_solver_info::converged, "Every sub-step reached the tolerance.");
  finish(solver, "SolverInfo",
         {"iterations", "max_iterations", "newton_iterations", "max_newton_iterations", "residual", "energy_change",
          "converged"});

  py::class_<mss_auto_info> automatic(m, "AutoInfo", "How the last automatic step went (mss_world_auto_info).");
  automatic
      .def_readonly("estimated", &mss_auto_info::estimated,
                    "Sub-steps the stable-step estimate picked at the frame's start.")
      .def_readonly("retries", &mss_auto_info::retries,
                    "Reruns with twice the sub-steps after a frame heated the scene.")
      .def_readonly("reestimates", &mss_auto_info::reestimates,
                    "Reruns because the estimate at the frame's end asked for a finer step.")
      .def_readonly("substeps", &mss_auto_info::substeps, "Sub-steps the frame used (0 if it ended UNSTABLE).")
      .def_readonly("energy_ratio", &mss_auto_info::energy_ratio,
                    "The scene's energy above its lowest gravity potential after the frame over before it.")
      .def_readonly("held_to_loss", &mss_auto_info::held_to_loss,
                    "The scene is damped and not dragged, so no kept frame gained energy beyond rounding.");
  finish(automatic, "AutoInfo", {"estimated", "retries", "reestimates", "substeps", "energy_ratio", "held_to_loss"});

  py::class_<mss_history_info> history(m, "HistoryInfo", "The edit history's state (mss_world_history_info).");
  history.def_readonly("undo_levels", &mss_history_info::undo_levels, "Edits undo() can undo now.")
      .def_readonly("redo_levels", &mss_history_info::redo_levels, "Undone edits redo() can redo now.")
      .def_readonly("max_levels", &mss_history_info::max_levels, "The most levels kept.")
      .def_readonly("bytes", &mss_history_info::bytes, "Memory the history holds now, <= max_bytes.")
      .def_readonly("max_bytes", &mss_history_info::max_bytes, "The history's memory bound.")
      .def_readonly("recording", &mss_history_info::recording, "False while recording is switched off.");
  finish(history, "HistoryInfo", {"undo_levels", "redo_levels", "max_levels", "bytes", "max_bytes", "recording"});
}

}  // namespace mss_py

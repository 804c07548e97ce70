// SPDX-License-Identifier: MIT
// libmss.World: the edit history (undo, redo, its limits and its state).
#include "world.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>

namespace mss_py {

namespace {

mss_history_info history_info(const World& W) {
  mss_history_info h{};
  check(mss_world_history_info(W.get(), &h));
  return h;
}

}  // namespace

void init_world_history(py::class_<World>& world) {
  world.def(
      "undo",
      [](World& W) {
        const auto turn = W.writing("undo");
        check(mss_world_undo_edit(W.get()));
      },
      R"doc(Undo the last edit (mss_world_undo_edit): the scene comes back bit for bit as it
was just before it, positions and velocities included (the motion since the
edit is undone too). Edits: adding particles or springs, set_spring, nails,
remove_all_nails, a whole drag, every setting change, restore_backup() (U),
restore_initial() (I) and load_into(); stepping is not an edit. backup() and
restore_backup() are the specification's B and U, separate from this. Raises
StateError when there is nothing to undo, during a drag, or when the scene is
too large for the history's memory bound.)doc");
  world.def(
      "redo",
      [](World& W) {
        const auto turn = W.writing("redo");
        check(mss_world_redo_edit(W.get()));
      },
      "Redo the last undone edit (mss_world_redo_edit): back to the scene as it was at the undo, bit for bit. A "
      "new edit clears the redo steps. Raises StateError when there is nothing to redo or during a drag.");
  world.def(
      "undo_edit",
      [](World& W) {
        deprecated("World.undo_edit()", "World.undo()");
        const auto turn = W.writing("undo_edit");
        check(mss_world_undo_edit(W.get()));
      },
      "Deprecated name of undo(), kept for one release.");
  world.def(
      "redo_edit",
      [](World& W) {
        deprecated("World.redo_edit()", "World.redo()");
        const auto turn = W.writing("redo_edit");
        check(mss_world_redo_edit(W.get()));
      },
      "Deprecated name of redo(), kept for one release.");
  world.def(
      "clear_history",
      [](World& W) {
        const auto turn = W.writing("clear_history");
        check(mss_world_clear_history(W.get()));
      },
      "Forget every undo and redo step (mss_world_clear_history).");
  world.def(
      "set_history_limits",
      [](World& W, Integer max_levels, Integer max_bytes) {
        if (max_levels < 0 || max_levels > std::numeric_limits<int32_t>::max() || max_bytes < 0)
          fail(MSS_ERR_BAD_VALUE, "max_levels and max_bytes must be >= 0");
        const auto turn = W.writing("set_history_limits");
        check(mss_world_set_history_limits(W.get(), static_cast<int32_t>(max_levels),
                                           static_cast<size_t>(max_bytes)));
      },
      py::arg("max_levels") = static_cast<long long>(MSS_HISTORY_DEFAULT_LEVELS),
      py::arg("max_bytes") = static_cast<long long>(MSS_HISTORY_DEFAULT_BYTES),
      "Bound the edit history (mss_world_set_history_limits): at most max_levels snapshots using at most "
      "max_bytes in all (default 256 levels, 64 MiB); the oldest go first. max_levels=0 turns it off.");
  world.def_property(
      "history_recording",
      [](const World& W) {
        const auto turn = W.reading("history_recording");
        return history_info(W).recording;
      },
      [](World& W, bool on) {
        const auto turn = W.writing("history_recording");
        check(mss_world_set_history_recording(W.get(), on));
      },
      "True while edits are recorded (mss_world_set_history_recording); False applies edits without recording "
      "them and keeps the recorded steps.");
  world.def_property_readonly("history",
                              [](const World& W) {
                                const auto turn = W.reading("history");
                                return history_info(W);
                              },
                              "The edit history now: a HistoryInfo of undo_levels, redo_levels, max_levels, "
                              "bytes, max_bytes and recording (mss_world_history_info).");
}

}  // namespace mss_py

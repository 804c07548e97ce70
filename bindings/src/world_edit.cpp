// SPDX-License-Identifier: MIT
// libmss.World: picking particles and springs, nails, dragging, backup / restore_backup, the default
// chain and restore_initial.
#include "world.hpp"

#include <cstdint>
#include <optional>

#include "convert.hpp"

namespace mss_py {

namespace {

// Both picks: the index the C call found, or None for none within the radius.
template <mss_result (*Pick)(const mss_world*, double, double, double, int32_t*), const char* Name>
std::optional<int32_t> pick_index(const World& W, Real x, Real y, Real radius) {
  const auto turn = W.reading(Name);
  int32_t index = -1;
  check(Pick(W.get(), x, y, radius, &index));
  if (index < 0) return std::nullopt;
  return index;
}

constexpr char kPick[] = "pick";
constexpr char kPickSpring[] = "pick_spring";

}  // namespace

void init_world_edit(py::class_<World>& world) {
  world.def("pick", &pick_index<mss_world_pick, kPick>, py::arg("x"), py::arg("y"),
            py::arg("radius") = MSS_PICK_RADIUS_DEFAULT,
            "The index of the particle nearest (x, y) within `radius` m, or None (mss_world_pick). The drag anchor "
            "is never picked; 0.25 m is the course's pick radius.");
  world.def("pick_spring", &pick_index<mss_world_pick_spring, kPickSpring>, py::arg("x"), py::arg("y"),
            py::arg("radius") = MSS_PICK_RADIUS_DEFAULT,
            "The index of the spring whose segment is nearest (x, y) within `radius` m, ties to the lower index, "
            "or None (mss_world_pick_spring). The drag spring is never picked; the default radius is pick's.");
  world.def(
      "nail",
      [](World& W, Integer i) {
        const auto turn = W.writing("nail");
        check(mss_world_nail(W.get(), to_index(i)));
      },
      py::arg("i"),
      "Nail particle i: it keeps its position and has zero velocity. Raises BadIndexError, StateError (the drag "
      "anchor).");
  world.def(
      "unnail",
      [](World& W, Integer i) {
        const auto turn = W.writing("unnail");
        check(mss_world_unnail(W.get(), to_index(i)));
      },
      py::arg("i"),
      "Free particle i. Raises BadIndexError, StateError (the drag anchor).");
  world.def(
      "toggle_nail",
      [](World& W, Integer i) {
        const auto turn = W.writing("toggle_nail");
        check(mss_world_toggle_nail(W.get(), to_index(i)));
      },
      py::arg("i"), "Nail particle i if it is free, free it if it is nailed. Raises as nail.");
  world.def(
      "remove_all_nails",
      [](World& W) {
        const auto turn = W.writing("remove_all_nails");
        check(mss_world_remove_all_nails(W.get()));
      },
      "Free every particle (but the drag anchor).");
  world.def(
      "begin_drag",
      [](World& W, Integer i, Real x, Real y) {
        const auto turn = W.writing("begin_drag");
        check(mss_world_begin_drag(W.get(), to_index(i), x, y));
      },
      py::arg("i"), py::arg("x"), py::arg("y"),
      "Start dragging particle i toward (x, y) m: a temporary nailed anchor particle (always the last one) is "
      "joined to i by a spring of rest length 0 and drag_stiffness. Adding particles or springs is refused "
      "until end_drag. Raises BadIndexError, BadValueError, StateError (already dragging).");
  world.def(
      "drag_to",
      [](World& W, Real x, Real y) {
        const auto turn = W.writing("drag_to");
        check(mss_world_drag_to(W.get(), x, y));
      },
      py::arg("x"), py::arg("y"), "Move the drag anchor to (x, y) m. Raises StateError with no drag, BadValueError.");
  world.def(
      "end_drag",
      [](World& W) {
        const auto turn = W.writing("end_drag");
        check(mss_world_end_drag(W.get()));
      },
      "End the drag: remove the anchor particle and its spring. Raises StateError with no drag.");
  world.def_property_readonly(
      "drag_target",
      [](const World& W) -> py::object {
        const auto turn = W.reading("drag_target");
        const int32_t target = mss_world_drag_target(W.get());
        if (target < 0) return py::none();
        return py::int_(target);
      },
      "The particle being dragged, or None.");
  world.def(
      "backup",
      [](World& W) {
        const auto turn = W.writing("backup");
        check(mss_world_backup(W.get()));
      },
      "Back up every particle's position and velocity (not nails, not springs). Raises StateError while "
      "dragging.");
  world.def(
      "restore_backup",
      [](World& W) {
        const auto turn = W.writing("restore_backup");
        check(mss_world_restore_backup(W.get()));
      },
      "Restore the positions and velocities of the last backup (the specification's U; nails and springs "
      "stay); the backup is kept (mss_world_restore_backup). Raises StateError before any backup or while "
      "dragging. Not the edit history's undo().");
  world.def_property_readonly(
      "has_backup",
      [](const World& W) {
        const auto turn = W.reading("has_backup");
        return mss_world_has_backup(W.get()) != 0;
      },
      "True once backup() has been called.");
  world.def(
      "add_default_chain",
      [](World& W) {
        const auto turn = W.writing("add_default_chain");
        int32_t first = 0;
        check(mss_world_add_default_chain(W.get(), &first));
        return first;
      },
      "Add the specification's default chain (the library's one definition, shared with C and the viewer): "
      "a nail at (-0.3, 0.6) and 4 free particles of 0.01 kg and radius 0.02 m, 0.15 m apart to its right, "
      "joined by springs with k = K / l. Returns the index of the nailed particle.");
  world.def(
      "mark_initial",
      [](World& W) {
        const auto turn = W.writing("mark_initial");
        check(mss_world_mark_initial(W.get()));
      },
      "Record the whole scene (particles, springs, nails, parameters) as the one restore_initial() brings back; the "
      "first step records it by itself if this was never called.");
  world.def(
      "restore_initial",
      [](World& W) {
        const auto turn = W.writing("restore_initial");
        check(mss_world_restore_initial(W.get()));
      },
      "Bring back the recorded initial scene (the specification's I, 'initialize'; see mark_initial), or with "
      "none recorded empty the world and restore the creation parameters; the backup is kept "
      "(mss_world_restore_initial). Raises StateError while dragging.");
  world.def(
      "initialize",
      [](World& W) {
        deprecated("World.initialize()", "World.restore_initial()");
        const auto turn = W.writing("initialize");
        check(mss_world_restore_initial(W.get()));
      },
      "Deprecated name of restore_initial(), kept for one release.");
}

}  // namespace mss_py

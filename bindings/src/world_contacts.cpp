// SPDX-License-Identifier: MIT
// libmss.World: contacts: the collision groups, the static obstacles (segments, circles, boxes) and the
// contacts of the last sub-step (docs/physics.md, 3.2).
#include "world.hpp"

#include <cstdint>
#include <optional>
#include <vector>

#include "convert.hpp"
#include "errors.hpp"

namespace mss_py {

namespace {

// The index of the obstacle just added.
int32_t add_obstacle(World& W, const char* name, mss_obstacle_kind kind, std::vector<double> g) {
  const auto turn = W.writing(name);
  int32_t index = -1;
  check(mss_world_add_obstacle(W.get(), kind, g.data(), &index));
  return index;
}

// An obstacle kind from its code (OBSTACLE_SEGMENT, ...) or its name ("segment", ...).
mss_obstacle_kind to_kind(py::handle obj) {
  static const char* const names[MSS_OBSTACLE_KIND_COUNT_] = {"segment", "circle", "box"};
  if (py::isinstance<py::str>(obj)) {
    const std::string s = obj.cast<std::string>();
    for (int k = 0; k < MSS_OBSTACLE_KIND_COUNT_; ++k) {
      if (s == names[k]) return static_cast<mss_obstacle_kind>(k);
    }
    fail(MSS_ERR_BAD_VALUE, "obstacle kind '" + s + "': segment, circle or box");
  }
  if (!py::isinstance<py::int_>(obj) || py::isinstance<py::bool_>(obj))
    throw py::type_error("an obstacle kind is OBSTACLE_SEGMENT, OBSTACLE_CIRCLE, OBSTACLE_BOX or their names");
  return static_cast<mss_obstacle_kind>(to_int32(obj.cast<long long>(), MSS_ERR_BAD_VALUE, "obstacle kind"));
}

std::vector<double> to_geometry(py::handle obj) {
  std::vector<double> g = to_column(obj, MSS_OBSTACLE_GEOMETRY, "geometry");
  return g;
}

}  // namespace

void init_world_contacts(py::module_& m, py::class_<World>& world) {
  m.attr("OBSTACLE_SEGMENT") = static_cast<int>(MSS_OBSTACLE_SEGMENT);
  m.attr("OBSTACLE_CIRCLE") = static_cast<int>(MSS_OBSTACLE_CIRCLE);
  m.attr("OBSTACLE_BOX") = static_cast<int>(MSS_OBSTACLE_BOX);

  world.def(
      "add_segment",
      [](World& W, Real x0, Real y0, Real x1, Real y1, Real radius) {
        return add_obstacle(W, "add_segment", MSS_OBSTACLE_SEGMENT, {x0, y0, x1, y1, radius});
      },
      py::arg("x0"), py::arg("y0"), py::arg("x1"), py::arg("y1"), py::arg("radius") = 0.0,
      R"doc(Add a static segment from (x0, y0) to (x1, y1) m, a capsule of `radius` m (0: a thin
line); returns its index (mss_world_add_segment). Every free particle collides with it.
Raises BadValueError (zero length with radius 0, a negative or non-finite number),
CapacityError (obstacle_capacity), StateError (while dragging).)doc");
  world.def(
      "add_circle",
      [](World& W, Real x, Real y, Real radius) {
        return add_obstacle(W, "add_circle", MSS_OBSTACLE_CIRCLE, {x, y, radius, 0.0, 0.0});
      },
      py::arg("x"), py::arg("y"), py::arg("radius"),
      "Add a static circle about (x, y) m of `radius` m (> 0); returns its index (mss_world_add_circle). Raises "
      "as add_segment.");
  world.def(
      "add_box",
      [](World& W, Real cx, Real cy, Real half_width, Real half_height, Real angle) {
        return add_obstacle(W, "add_box", MSS_OBSTACLE_BOX, {cx, cy, half_width, half_height, angle});
      },
      py::arg("cx"), py::arg("cy"), py::arg("half_width"), py::arg("half_height"), py::arg("angle") = 0.0,
      "Add a static box about (cx, cy) m with half sizes (> 0) in m, turned by `angle` rad counter-clockwise; "
      "returns its index (mss_world_add_box). Raises as add_segment.");
  world.def(
      "set_obstacle",
      [](World& W, Integer i, ObstacleKindArg kind, ArrayLike geometry) {
        const int32_t index = to_index(i);
        const mss_obstacle_kind k = to_kind(kind);
        const std::vector<double> g = to_geometry(geometry);
        const auto turn = W.writing("set_obstacle");
        check(mss_world_set_obstacle(W.get(), index, k, g.data()));
      },
      py::arg("i"), py::arg("kind"), py::arg("geometry"),
      "Give obstacle i a kind (OBSTACLE_* or 'segment', 'circle', 'box') and five geometry numbers (see "
      "obstacle_geometry): a move or a reshape, one edit (mss_world_set_obstacle). Raises BadIndexError and as "
      "add_segment.");
  world.def(
      "remove_obstacle",
      [](World& W, Integer i) {
        const auto turn = W.writing("remove_obstacle");
        check(mss_world_remove_obstacle(W.get(), to_index(i)));
      },
      py::arg("i"),
      "Remove obstacle i; the ones after it move down by one (mss_world_remove_obstacle). Raises BadIndexError, "
      "StateError (while dragging).");
  world.def_property_readonly(
      "obstacle_count",
      [](const World& W) {
        const auto turn = W.reading("obstacle_count");
        return mss_world_obstacle_count(W.get());
      },
      "Number of obstacles (mss_world_obstacle_count).");
  world.def(
      "obstacle_distance",
      [](const World& W, Integer i, Real x, Real y) {
        const auto turn = W.reading("obstacle_distance");
        double d = 0.0, n[2] = {0.0, 0.0};
        check(mss_world_obstacle_distance(W.get(), to_index(i), x, y, &d, n));
        return py::make_tuple(d, py::make_tuple(n[0], n[1]));
      },
      py::arg("i"), py::arg("x"), py::arg("y"),
      "(distance, (nx, ny)): the signed distance in m of (x, y) from obstacle i's surface (negative inside) and "
      "the outward normal there (mss_world_obstacle_distance).");
  world.def(
      "pick_obstacle",
      [](const World& W, Real x, Real y, Real radius) -> std::optional<int32_t> {
        const auto turn = W.reading("pick_obstacle");
        int32_t index = -1;
        check(mss_world_pick_obstacle(W.get(), x, y, radius, &index));
        if (index < 0) return std::nullopt;
        return index;
      },
      py::arg("x"), py::arg("y"), py::arg("radius") = MSS_PICK_RADIUS_DEFAULT,
      "The obstacle whose surface is nearest (x, y) within `radius` m, or None (mss_world_pick_obstacle).");
  world.def(
      "set_group",
      [](World& W, Integer i, Integer group) {
        const auto turn = W.writing("set_group");
        check(mss_world_set_group(W.get(), to_index(i), to_int32(group, MSS_ERR_BAD_VALUE, "group")));
      },
      py::arg("i"), py::arg("group"),
      "Put particle i in collision `group`, one edit (mss_world_set_group); writing `groups` does it without "
      "the history. Raises BadIndexError, StateError (while dragging).");
  world.def_property_readonly(
      "contact_info",
      [](const World& W) {
        const auto turn = W.reading("contact_info");
        mss_contact_info info;
        check(mss_world_contact_info(W.get(), &info));
        return info;
      },
      "ContactInfo of the last sub-step of the last step (mss_world_contact_info).");
  world.def_property_readonly(
      "contact_count",
      [](const World& W) {
        const auto turn = W.reading("contact_count");
        mss_contact_info info;
        check(mss_world_contact_info(W.get(), &info));
        return info.particle_pairs + info.obstacle_hits;
      },
      "Contacts of the last sub-step: particle pairs plus particle-obstacle contacts.");
  world.def(
      "keep_contacts",
      [](World& W, Integer capacity) {
        const auto turn = W.writing("keep_contacts");
        check(mss_world_set_contact_log(W.get(), to_int32(capacity, MSS_ERR_BAD_VALUE, "capacity")));
      },
      py::arg("capacity"),
      "From the next step on, keep up to `capacity` contacts of each step's last sub-step for contacts(); 0 "
      "stops (mss_world_set_contact_log).");
  world.def(
      "contacts",
      [](const World& W) {
        const auto turn = W.reading("contacts");
        int32_t n = 0;
        int64_t total = 0;
        const int32_t* pairs = nullptr;
        const double* impulses = nullptr;
        check(mss_world_contact_log(W.get(), &n, &total, &pairs, &impulses));
        py::array_t<int32_t> p({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(2)});
        py::array_t<double> j(static_cast<py::ssize_t>(n));
        for (int32_t k = 0; k < n; ++k) {
          p.mutable_at(k, 0) = pairs[2 * k];
          p.mutable_at(k, 1) = pairs[2 * k + 1];
          j.mutable_at(k) = impulses[k];
        }
        return py::make_tuple(p, j, total);
      },
      R"doc((pairs, impulses, total): the contacts keep_contacts() asked to keep, of the last
sub-step: pairs an (n, 2) int32 copy, (i, j) with j >= 0 a particle and j = -1 - k
obstacle k; impulses the normal impulse of each in N s; total how many there were
(more than n when the capacity was too small). Empty before keep_contacts().)doc");
}

void init_contact_info(py::module_& m) {
  py::class_<mss_contact_info> info(m, "ContactInfo", "The contacts of the last sub-step (mss_world_contact_info).");
  info.def_readonly("particle_pairs", &mss_contact_info::particle_pairs, "Particle pairs that touched.")
      .def_readonly("obstacle_hits", &mss_contact_info::obstacle_hits, "Particle-obstacle contacts.")
      .def_readonly("swept", &mss_contact_info::swept, "Of those, found by the sweep alone (the end was clear).")
      .def_readonly("max_overlap", &mss_contact_info::max_overlap,
                    "m: the largest pair overlap the last pass met (0 if it met none).");
  info.def("__repr__", [](const mss_contact_info& c) {
    return "ContactInfo(particle_pairs=" + std::to_string(c.particle_pairs) +
           ", obstacle_hits=" + std::to_string(c.obstacle_hits) + ", swept=" + std::to_string(c.swept) +
           ", max_overlap=" + py::repr(py::float_(c.max_overlap)).cast<std::string>() + ")";
  });
}

}  // namespace mss_py

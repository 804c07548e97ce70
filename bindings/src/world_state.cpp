// SPDX-License-Identifier: MIT
// libmss.World: the counts, the capacities and the numpy views of the state.
#include "world.hpp"

#include "convert.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace mss_py {

namespace {

// A view of C memory owned by the world `self`: no copy; the array's base
// holds a reference to `self`, so the world lives as long as any view.
template <typename T>
py::array view(py::handle self, const T* data, py::ssize_t rows, py::ssize_t cols, bool writable) {
  std::vector<py::ssize_t> shape{rows};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(cols * sizeof(T))};
  if (cols > 1) {
    shape.push_back(cols);
    strides.push_back(sizeof(T));
  }
  py::array_t<T> a(shape, strides, data, self);
  // pybind11 marks a view of a non-array base writable; drop the flag for the
  // arrays only the library may change, through numpy's own setflags (numpy
  // then refuses to turn it back on, the base being no array of its own).
  if (!writable) a.attr("setflags")(py::arg("write") = false);
  return std::move(a);
}

// numpy's bool is one byte: the C flag arrays are viewed as bool.
static_assert(sizeof(bool) == sizeof(uint8_t), "numpy bool is one byte");
const bool* as_bool(const uint8_t* flags) { return reinterpret_cast<const bool*>(flags); }

// A writable view of a particle array: `data` gives its C pointer.
// Assigning to the attribute writes in place (numpy broadcasting), in the
// world's turn, so never inside a step.
template <typename Data>
void particle_view(py::class_<World>& world, const char* name, Data data, py::ssize_t cols, const char* doc) {
  world.def_property(
      name,
      [name, data, cols](py::object self) {
        World& W = world_of(self);
        const auto turn = W.reading(name);
        return view(self, data(W.get()), W.particles(), cols, true);
      },
      [name, data, cols](py::object self, py::handle value) {
        refuse_complex(value, name);
        World& W = world_of(self);
        const auto turn = W.writing(name);
        view(self, data(W.get()), W.particles(), cols, true)[py::ellipsis()] = value;
      },
      doc);
}

// A read-only view of a spring array.
template <typename Data>
void spring_view(py::class_<World>& world, const char* name, Data data, py::ssize_t cols, const char* doc) {
  world.def_property_readonly(
      name,
      [name, data, cols](py::object self) {
        World& W = world_of(self);
        const auto turn = W.reading(name);
        return view(self, data(W.get()), W.springs(), cols, false);
      },
      doc);
}

}  // namespace

void init_world_state(py::class_<World>& world) {
  // -- counts and capacities
  world
      .def_property_readonly(
          "particle_count",
          [](const World& W) {
            const auto turn = W.reading("particle_count");
            return W.particles();
          },
          "Number of particles (mss_world_particle_count).")
      .def_property_readonly(
          "spring_count",
          [](const World& W) {
            const auto turn = W.reading("spring_count");
            return W.springs();
          },
          "Number of springs (mss_world_spring_count).")
      .def_property_readonly(
          "capacity",
          [](const World& W) {
            const auto turn = W.reading("capacity");
            return mss_world_particle_capacity(W.get());
          },
          "Particles the world can hold: the particle_capacity setting, by its short name.");

  // -- state views (writable): no copy; assigning writes in place
  particle_view(world, "positions", [](mss_world* w) { return mss_world_positions(w); }, 2,
                "(n, 2) float64 view of the positions in m: no copy, writable; assigning writes in place.");
  particle_view(world, "velocities", [](mss_world* w) { return mss_world_velocities(w); }, 2,
                "(n, 2) float64 view of the velocities in m/s: no copy, writable.");
  particle_view(world, "masses", [](mss_world* w) { return mss_world_masses(w); }, 1,
                "(n,) float64 view of the masses in kg: no copy, writable (step rejects a mass <= 0).");
  particle_view(world, "radii", [](mss_world* w) { return mss_world_radii(w); }, 1,
                "(n,) float64 view of the wall-contact radii in m: no copy, writable.");
  particle_view(world, "nailed", [](mss_world* w) { return as_bool(mss_world_nailed(w)); }, 1,
                "(n,) bool view of the nailed flags: no copy, writable. Prefer nail()/unnail(), which also zero "
                "the velocity.");

  particle_view(world, "groups", [](mss_world* w) { return mss_world_groups(w); }, 1,
                "(n,) int32 view of the collision groups: no copy, writable. Two particles of one nonzero group "
                "never collide; 0 (the default) collides with everything.");

  // -- obstacle views (read-only: change obstacles through add_*, set_obstacle, remove_obstacle)
  world.def_property_readonly(
      "obstacle_kinds",
      [](py::object self) {
        World& W = world_of(self);
        const auto turn = W.reading("obstacle_kinds");
        return view(self, mss_world_obstacle_kinds(W.get()), mss_world_obstacle_count(W.get()), 1, false);
      },
      "(k,) uint8 read-only view of the obstacles' kinds: OBSTACLE_SEGMENT, OBSTACLE_CIRCLE or OBSTACLE_BOX.");
  world.def_property_readonly(
      "obstacle_geometry",
      [](py::object self) {
        World& W = world_of(self);
        const auto turn = W.reading("obstacle_geometry");
        return view(self, mss_world_obstacle_geometry(W.get()), mss_world_obstacle_count(W.get()),
                    MSS_OBSTACLE_GEOMETRY, false);
      },
      "(k, 5) float64 read-only view of the obstacles' geometry in m (the angle in rad): a segment "
      "(x0, y0, x1, y1, radius), a circle (x, y, radius, 0, 0), a box (cx, cy, half_width, half_height, angle).");

  // -- spring views (read-only)
  spring_view(world, "springs", [](mss_world* w) { return mss_world_spring_ends(w); }, 2,
              "(m, 2) int32 read-only view of the spring ends (particle indices).");
  spring_view(world, "rest_lengths", [](mss_world* w) { return mss_world_rest_lengths(w); }, 1,
              "(m,) float64 read-only view of the rest lengths in m.");
  spring_view(world, "stiffnesses", [](mss_world* w) { return mss_world_stiffnesses(w); }, 1,
              "(m,) float64 read-only view of the spring constants k in N/m (K / l for derived springs).");
  spring_view(world, "derived", [](mss_world* w) { return as_bool(mss_world_derived_flags(w)); }, 1,
              "(m,) bool read-only view: True where k = K / rest_length follows the global K.");
}

}  // namespace mss_py

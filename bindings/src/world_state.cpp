// libmss.World: the counts, the capacities and the numpy views of the state.
#include "world.hpp"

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
  // arrays only the library may change (numpy then refuses to turn it back on).
  if (!writable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(a);
}

// Assigning to a writable view attribute writes in place (numpy broadcasting).
void assign(py::object view_array, py::handle value) { view_array[py::ellipsis()] = value; }

}  // namespace

void init_world_state(py::class_<World>& world) {
  // -- counts and capacities
  world.def_property_readonly("particle_count", &World::particles, "Number of particles (mss_world_particle_count).")
      .def_property_readonly("spring_count", &World::springs, "Number of springs (mss_world_spring_count).")
      .def_property_readonly(
          "capacity", [](const World& W) { return mss_world_particle_capacity(W.get()); },
          "Particles the world can hold: the particle_capacity setting, by its short name.");

  // -- state views (writable)
  world
      .def_property(
          "positions",
          [](py::object self) {
            World& W = world_of(self);
            return view(self, mss_world_positions(W.get()), W.particles(), 2, true);
          },
          [](py::object self, py::handle value) { assign(self.attr("positions"), value); },
          "(n, 2) float64 view of the positions in m: no copy, writable; assigning writes in place.")
      .def_property(
          "velocities",
          [](py::object self) {
            World& W = world_of(self);
            return view(self, mss_world_velocities(W.get()), W.particles(), 2, true);
          },
          [](py::object self, py::handle value) { assign(self.attr("velocities"), value); },
          "(n, 2) float64 view of the velocities in m/s: no copy, writable.")
      .def_property(
          "masses",
          [](py::object self) {
            World& W = world_of(self);
            return view(self, mss_world_masses(W.get()), W.particles(), 1, true);
          },
          [](py::object self, py::handle value) { assign(self.attr("masses"), value); },
          "(n,) float64 view of the masses in kg: no copy, writable (step rejects a mass <= 0).")
      .def_property(
          "radii",
          [](py::object self) {
            World& W = world_of(self);
            return view(self, mss_world_radii(W.get()), W.particles(), 1, true);
          },
          [](py::object self, py::handle value) { assign(self.attr("radii"), value); },
          "(n,) float64 view of the wall-contact radii in m: no copy, writable.")
      .def_property(
          "nailed",
          [](py::object self) {
            World& W = world_of(self);
            const uint8_t* flags = mss_world_nailed(W.get());
            static_assert(sizeof(bool) == sizeof(uint8_t), "numpy bool is one byte");
            return view(self, reinterpret_cast<const bool*>(flags), W.particles(), 1, true);
          },
          [](py::object self, py::handle value) { assign(self.attr("nailed"), value); },
          "(n,) bool view of the nailed flags: no copy, writable. Prefer nail()/unnail(), which also zero the "
          "velocity.");

  // -- spring views (read-only)
  world
      .def_property_readonly(
          "springs",
          [](py::object self) {
            World& W = world_of(self);
            return view(self, mss_world_spring_ends(W.get()), W.springs(), 2, false);
          },
          "(m, 2) int32 read-only view of the spring ends (particle indices).")
      .def_property_readonly(
          "rest_lengths",
          [](py::object self) {
            World& W = world_of(self);
            return view(self, mss_world_rest_lengths(W.get()), W.springs(), 1, false);
          },
          "(m,) float64 read-only view of the rest lengths in m.")
      .def_property_readonly(
          "stiffnesses",
          [](py::object self) {
            World& W = world_of(self);
            return view(self, mss_world_stiffnesses(W.get()), W.springs(), 1, false);
          },
          "(m,) float64 read-only view of the spring constants k in N/m (K / l for derived springs).")
      .def_property_readonly(
          "derived",
          [](py::object self) {
            World& W = world_of(self);
            static_assert(sizeof(bool) == sizeof(uint8_t), "numpy bool is one byte");
            return view(self, reinterpret_cast<const bool*>(mss_world_derived_flags(W.get())), W.springs(), 1, false);
          },
          "(m,) bool read-only view: True where k = K / rest_length follows the global K.");
}

}  // namespace mss_py

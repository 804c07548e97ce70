// SPDX-License-Identifier: MIT
// libmss.World: adding particles and springs, one or many at a time, and changing a spring.
#include "world.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "convert.hpp"

namespace mss_py {

namespace {

// One particle's definition from add_particle's (and add_linked_particle's) arguments.
mss_particle_def particle_def(Real x, Real y, Real mass, Real radius, bool nailed, Real vx, Real vy, Integer group) {
  mss_particle_def p = mss_default_particle_def();
  p.group = to_int32(group, MSS_ERR_BAD_VALUE, "group");
  p.x = x;
  p.y = y;
  p.vx = vx;
  p.vy = vy;
  p.mass = mass;
  p.radius = radius;
  p.nailed = nailed ? 1 : 0;
  return p;
}

}  // namespace

void init_world_particles(py::class_<World>& world) {
  // -- particles
  world.def(
      "add_particle",
      [](World& W, Real x, Real y, Real mass, Real radius, bool nailed, Real vx, Real vy, Integer group) {
        const mss_particle_def p = particle_def(x, y, mass, radius, nailed, vx, vy, group);
        const auto turn = W.writing("add_particle");
        int32_t index = -1;
        check(mss_world_add_particle(W.get(), &p, &index));
        return index;
      },
      py::arg("x"), py::arg("y"), py::arg("mass") = mss_default_particle_def().mass,
      py::arg("radius") = mss_default_particle_def().radius, py::arg("nailed") = false,
      py::arg("vx") = 0.0, py::arg("vy") = 0.0, py::arg("group") = mss_default_particle_def().group,
      R"doc(Add one particle at (x, y) m with mass (kg, > 0), contact radius (m, >= 0),
nailed flag, velocity (vx, vy) m/s and collision group (an int32: two
particles of one nonzero group never collide; 0 collides with all); returns
its index (mss_world_add_particle).
Raises BadValueError, CapacityError, StateError (while dragging).)doc");

  world.def(
      "add_linked_particle",
      [](World& W, Real x, Real y, Real link_radius, Real mass, Real radius, bool nailed, Real vx, Real vy,
         Integer group) {
        const mss_particle_def p = particle_def(x, y, mass, radius, nailed, vx, vy, group);
        const auto turn = W.writing("add_linked_particle");
        int32_t index = -1, springs = 0;
        check(mss_world_add_linked_particle(W.get(), &p, link_radius, &index, &springs));
        return py::make_tuple(index, springs);
      },
      py::arg("x"), py::arg("y"), py::arg("link_radius"), py::arg("mass") = mss_default_particle_def().mass,
      py::arg("radius") = mss_default_particle_def().radius, py::arg("nailed") = false,
      py::arg("vx") = 0.0, py::arg("vy") = 0.0, py::arg("group") = mss_default_particle_def().group,
      R"doc(Add one particle as add_particle does, and a spring from every particle whose
centre is within link_radius m of (x, y) to it (rest length: that distance;
stiffness K / l), all as ONE edit: one undo() removes the particle and its
springs. The springs are the last ones, in the order of the particles'
indices. Returns (index, number of springs) (mss_world_add_linked_particle).
All or none: raises BadValueError (link_radius not finite or < 0, a particle
at the very point: a spring of length 0), CapacityError, StateError (while
dragging); the world is then unchanged.)doc");

  world.def(
      "add_particles",
      [](World& W, ArrayLike positions, ArrayLike velocities, ArrayLike mass, ArrayLike radius,
         ArrayLike nailed) -> RangeResult {
        const auto turn = W.writing("add_particles");
        DoubleArray xy = to_pairs(positions, "positions");
        const int32_t n = batch_size(xy.size() / 2);
        if (n == 0) return RangeResult(make_range(W.particles(), 0));
        std::optional<DoubleArray> vxy;
        if (!velocities.is_none()) {
          vxy = to_pairs(velocities, "velocities");
          if (vxy->size() != xy.size()) throw py::value_error("velocities must have the shape of positions");
        }
        // None means the default, as for velocities (and NULL in C)
        auto or_default = [](py::handle h, py::object fallback) {
          return h.is_none() ? fallback : py::reinterpret_borrow<py::object>(h);
        };
        const std::vector<double> masses = to_column(or_default(mass, py::float_(mss_default_particle_def().mass)), n, "mass");
        const std::vector<double> radii = to_column(or_default(radius, py::float_(mss_default_particle_def().radius)), n, "radius");
        const std::vector<double> flags = to_column(or_default(nailed, py::float_(0.0)), n, "nailed");
        std::vector<uint8_t> nails(flags.size());
        for (size_t i = 0; i < flags.size(); ++i) {
          if (flags[i] != 0.0 && flags[i] != 1.0) throw py::value_error("nailed must be True / False (or 1 / 0)");
          nails[i] = flags[i] != 0.0 ? 1 : 0;
        }
        int32_t first = -1;
        check(mss_world_add_particles(W.get(), n, xy.data(), vxy ? vxy->data() : nullptr, masses.data(),
                                      radii.data(), nails.data(), &first));
        return RangeResult(make_range(first, n));
      },
      py::arg("positions"), py::arg("velocities") = py::none(), py::arg("mass") = mss_default_particle_def().mass,
      py::arg("radius") = mss_default_particle_def().radius,
      py::arg("nailed") = false,
      R"doc(Add n particles in one call, all or none (mss_world_add_particles).

positions: (n, 2) in m; velocities: (n, 2) in m/s or None (at rest);
mass, radius, nailed: a scalar for all or one value per particle; None is the default (0.01 kg, 0.02 m, free).
Returns the new indices as a range. Raises as add_particle.)doc");

  // -- springs
  world.def(
      "add_spring",
      [](World& W, Integer i, Integer j, std::optional<Real> stiffness, std::optional<Real> rest_length) {
        mss_spring_def s = mss_default_spring_def();
        s.a = to_index(i);
        s.b = to_index(j);
        if (rest_length) {
          s.rest_from_distance = false;
          s.rest_length = *rest_length;
        }
        if (stiffness) {
          s.derived_stiffness = false;
          s.stiffness = *stiffness;
        }
        const auto turn = W.writing("add_spring");
        int32_t index = -1;
        check(mss_world_add_spring(W.get(), &s, &index));
        return index;
      },
      py::arg("i"), py::arg("j"), py::arg("stiffness") = py::none(), py::arg("rest_length") = py::none(),
      R"doc(Join particles i and j by a spring; returns its index (mss_world_add_spring).

stiffness: k in N/m, or None for k = K / rest_length (follows the global K).
rest_length: in m, or None for the current distance of i and j.
Raises BadIndexError, BadValueError (self spring, duplicate, zero length with
derived stiffness, negative values), CapacityError, StateError (while dragging).)doc");

  world.def(
      "add_springs",
      [](World& W, ArrayLike ends, ArrayLike stiffness, ArrayLike rest_length) -> RangeResult {
        const auto turn = W.writing("add_springs");
        py::array raw = py::array::ensure(ends);
        if (!raw) throw py::type_error("ends must be an (m, 2) array of particle indices");
        if (raw.size() == 0) return RangeResult(make_range(W.springs(), 0));
        const char kind = raw.dtype().kind();
        if (kind != 'i' && kind != 'u') throw py::type_error("ends must hold integers (particle indices)");
        if (raw.ndim() != 2 || raw.shape(1) != 2) throw py::value_error("ends must have shape (m, 2)");
        auto wide = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(raw);
        if (!wide) throw py::error_already_set();
        const int32_t n = batch_size(wide.shape(0));
        std::vector<int32_t> pairs(static_cast<size_t>(2) * n);
        for (size_t k = 0; k < pairs.size(); ++k) pairs[k] = to_index(wide.data()[k]);
        std::vector<double> rest, stiff;
        if (!rest_length.is_none()) rest = to_column(rest_length, n, "rest_length");
        if (!stiffness.is_none()) stiff = to_column(stiffness, n, "stiffness");
        int32_t first = -1;
        check(mss_world_add_springs(W.get(), n, pairs.data(), rest.empty() ? nullptr : rest.data(),
                                    stiff.empty() ? nullptr : stiff.data(), &first));
        return RangeResult(make_range(first, n));
      },
      py::arg("ends"), py::arg("stiffness") = py::none(), py::arg("rest_length") = py::none(),
      R"doc(Add m springs in one call, all or none (mss_world_add_springs).

ends: (m, 2) integer particle indices; stiffness: None (derived, K / l),
a scalar or m values in N/m; rest_length: None (current distances), a scalar
or m values in m. Returns the new indices as a range. Raises as add_spring.)doc");

  world.def(
      "set_spring",
      [](World& W, Integer s, std::optional<Real> rest_length, std::optional<Real> stiffness) {
        const int32_t index = to_index(s);
        const auto turn = W.writing("set_spring");
        double rest = 0.0;  // an out-of-range index is reported by the C call below
        if (rest_length) {
          rest = *rest_length;
        } else if (index >= 0 && index < W.springs()) {
          rest = mss_world_rest_lengths(W.get())[index];
        }
        check(stiffness ? mss_world_set_spring_stiffness(W.get(), index, rest, *stiffness)
                              : mss_world_set_spring_derived(W.get(), index, rest));
      },
      py::arg("s"), py::arg("rest_length") = py::none(), py::arg("stiffness") = py::none(),
      "Change spring s (mss_world_set_spring): rest_length in m (None keeps it) and stiffness k in N/m "
      "(None: derived, k = K / rest_length). Raises as add_spring.");
}

}  // namespace mss_py

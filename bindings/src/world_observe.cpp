// SPDX-License-Identifier: MIT
// libmss.Energy and the observing side of libmss.World: repr, energy, hash, inside_walls.
#include "world.hpp"

#include <cstdint>
#include <cstdio>
#include <string>

#include "convert.hpp"

namespace mss_py {

namespace {

// Six significant digits: enough to tell what a world holds, short enough to read.
std::string format_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string world_repr(const World& W) {
  const mss_world_def d = W.def();
  const int32_t n = W.particles();
  const uint8_t* nailed = mss_world_nailed_const(W.get());
  int32_t nails = 0;
  for (int32_t i = 0; i < n; ++i) nails += nailed[i] != 0;
  std::string s = "<libmss.World: " + std::to_string(n) + "/" + std::to_string(mss_world_particle_capacity(W.get())) +
                  " particles (" + std::to_string(nails) + " nailed), " + std::to_string(W.springs()) + "/" +
                  std::to_string(mss_world_spring_capacity(W.get())) + " springs, " + mss_integrator_name(d.integrator) +
                  ", K=" + format_number(d.stiffness) + ", gravity=(" + format_number(d.gravity[0]) + ", " +
                  format_number(d.gravity[1]) + ")";
  if (d.has_walls) {
    s += ", walls=(" + format_number(d.walls.xmin) + ", " + format_number(d.walls.ymin) + ", " +
         format_number(d.walls.xmax) + ", " + format_number(d.walls.ymax) + ")";
  } else {
    s += ", no walls";
  }
  if (d.point_damping != 0.0) s += ", point_damping=" + format_number(d.point_damping);
  if (d.spring_damping != 0.0) s += ", spring_damping=" + format_number(d.spring_damping);
  const int32_t target = mss_world_drag_target(W.get());
  if (target >= 0) s += ", dragging " + std::to_string(target);
  return s + ">";
}

}  // namespace

void init_energy(py::module_& m) {
  py::class_<mss_energy>(m, "Energy", "Energies of a world's state in J (mss_world_energy).")
      .def_readonly("kinetic", &mss_energy::kinetic, "Kinetic energy, sum of 1/2 m |v|^2, J.")
      .def_readonly("gravity", &mss_energy::gravity, "Gravity potential, -sum of m g . x over free particles, J.")
      .def_readonly("spring", &mss_energy::spring, "Spring potential, sum of 1/2 k (L - l)^2, J.")
      .def_readonly("total", &mss_energy::total, "kinetic + gravity + spring, J.")
      .def("__repr__", [](const mss_energy& e) {
        return "Energy(kinetic=" + format_number(e.kinetic) + ", gravity=" + format_number(e.gravity) +
               ", spring=" + format_number(e.spring) + ", total=" + format_number(e.total) + ")";
      });
}

void init_world_observe(py::class_<World>& world) {
  world.def("__repr__", [](const World& W) {
    const auto turn = W.reading("__repr__");
    return world_repr(W);
  });
  world.def_property_readonly(
      "last_error",
      [](const World& W) {
        const auto turn = W.reading("last_error");
        return std::string(mss_world_last_error(W.get()));
      },
      "The C library's message of the last call that failed among those that change this world "
      "(mss_world_last_error): the text of the exception it raised. '' before the first failure; a "
      "success leaves it as it was. Calls that only read the world (pick, save) set libmss.last_error().\n\n"
      ">>> w = libmss.default_scene()\n"
      ">>> w.nail(7)\n"
      "Traceback (most recent call last):\n"
      "    ...\n"
      "libmss.BadIndexError: particle or spring index is out of range (particle 7: the world has 5, numbered from 0)\n"
      ">>> w.last_error\n"
      "'particle or spring index is out of range (particle 7: the world has 5, numbered from 0)'\n");

  // -- observing
  world.def(
      "energy",
      [](const World& W) {
        const auto turn = W.reading("energy");
        mss_energy e{};
        check(mss_world_energy(W.get(), &e));
        return e;
      },
      "The kinetic, gravity and spring energies and their total in J (mss_world_energy).");
  world.def(
      "state_hash",
      [](const World& W) {
        const auto turn = W.reading("state_hash");
        return mss_world_hash(W.get());
      },
      "A 64-bit FNV-1a hash of the whole world (mss_world_hash): equal worlds hash equal.");
  world.def(
      "inside_walls",
      [](const World& W) {
        const auto turn = W.reading("inside_walls");
        return mss_world_inside_walls(W.get()) != 0;
      },
      "True when every particle is inside the walls by at least its radius (always True without walls).");
}

}  // namespace mss_py

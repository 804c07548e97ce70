// SPDX-License-Identifier: MIT
// libmss._libmss: the pybind11 wrapper of the libmss C core.
//
// One C++ class (World) owns one mss_world*. State arrays are exposed as numpy
// views whose base is the owning Python World, so a view keeps the world alive
// and never dangles (the C arrays are allocated once, at creation). Every C
// status code other than MSS_OK becomes a libmss exception carrying the C
// message (mss_result_string) and the code.
//
// This file makes the module and calls one init function a concept, each in
// its own file (the layout of pybind11's FAQ, "How can I reduce the build
// time?"): errors.cpp, then the World's parts in world_*.cpp.
#include <pybind11/pybind11.h>

#include "convert.hpp"
#include "errors.hpp"
#include "mss/mss.h"
#include "world.hpp"

namespace py = pybind11;

namespace {

const char* kModuleDoc = R"doc(The compiled core of libmss (use the ``libmss`` package, not this module).

A World holds particles and springs in flat C arrays of fixed capacity; the
state arrays are numpy views of that memory. Every C error becomes a
``libmss.Error`` subclass whose message is the C library's own.)doc";

}  // namespace

PYBIND11_MODULE(_libmss, m) {
  m.doc() = kModuleDoc;
  m.attr("__version__") = mss_version_string();
  m.attr("INTEGRATORS") = mss_py::integrator_names();
  m.attr("SETTINGS") = mss_py::settings_table();
  {
    const mss_particle_def p = mss_default_particle_def();
    m.attr("DEFAULT_PARTICLE_MASS") = p.mass;      // the course's particle: 0.01 kg
    m.attr("DEFAULT_PARTICLE_RADIUS") = p.radius;  // and 0.02 m
  }

  mss_py::init_errors(m);
  mss_py::init_energy(m);  // before World: the signature of World.energy names it
  mss_py::init_info(m);    // and of World.solver_info, auto_info and history
  mss_py::init_contact_info(m);

  // ---- World ----
  py::class_<mss_py::World> world(m, "World", R"doc(A 2D mass-spring world of fixed capacity (SI units).

Particles and springs live in flat C arrays allocated once, so the views
``positions``, ``velocities``, ``masses``, ``radii``, ``nailed`` (writable) and
``springs``, ``rest_lengths``, ``stiffnesses``, ``derived`` (read-only) never
move; each attribute read returns a fresh no-copy numpy view of the first
``particle_count`` (or ``spring_count``) rows, which keeps the world alive.)doc");

  mss_py::init_world_settings(world);
  mss_py::init_world_state(world);
  mss_py::init_world_particles(world);
  mss_py::init_world_remove(m, world);
  mss_py::init_world_step(m, world);
  mss_py::init_world_edit(world);
  mss_py::init_world_observe(world);
  mss_py::init_world_files(m, world);
  mss_py::init_world_history(world);
  mss_py::init_world_contacts(m, world);
  mss_py::init_rollout(m);
}

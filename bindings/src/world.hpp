// SPDX-License-Identifier: MIT
// The World class: one C++ object owning one mss_world*, and the functions
// that bind its Python methods and properties, one file per concept.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <shared_mutex>
#include <utility>

#include "errors.hpp"
#include "typed.hpp"
#include "mss/mss.h"

namespace mss_py {

namespace py = pybind11;

class World {
 public:
  explicit World(const mss_world_def& def) { check(mss_world_create(&def, &w_)); }
  // Takes ownership of a world the C library made (mss_world_load).
  explicit World(mss_world* adopted) : w_(adopted) {}
  ~World() { mss_world_destroy(w_); }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Zeroed storage: pybind11 allocates a World's memory with this operator
  // when a method is called on an instance whose __init__ never ran
  // (World.__new__(World)) and passes it, unconstructed, as `self`; zeroed,
  // its w_ is nullptr, which get() refuses with a TypeError instead of
  // following a garbage pointer.
  static void* operator new(std::size_t size) {
    void* p = std::calloc(1, size);
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }
  static void operator delete(void* p) noexcept { std::free(p); }

  // The C world; every method reaches it through here (TypeError for a
  // World whose __init__ never ran).
  mss_world* get() const {
    if (w_ == nullptr) {
      throw py::type_error(
          "this libmss.World was never initialised (World.__new__ without __init__): make one with "
          "libmss.World(...), libmss.load(...) or libmss.default_scene()");
    }
    return w_;
  }

  mss_world_def def() const {
    mss_world_def d = mss_default_world_def();
    check(mss_world_get_def(get(), &d));
    return d;
  }

  int32_t particles() const { return mss_world_particle_count(get()); }
  int32_t springs() const { return mss_world_spring_count(get()); }

  // Runs a long C call that changes the world (a step, a load into it)
  // without the GIL, so other Python threads run meanwhile; it takes turns
  // with every other long call on this world. An uninitialised World is
  // refused before the GIL is let go.
  template <typename F>
  auto without_gil(F&& call) const -> decltype(call()) {
    get();
    py::gil_scoped_release release;
    std::unique_lock<std::shared_mutex> turn(busy_);
    return call();
  }

  // The same for a long C call that only reads the world (a save, its scene
  // text: functions of a const mss_world*, which may run on several threads
  // at once, mss.h): such calls run at once with each other, and take turns
  // with the calls that change it.
  template <typename F>
  auto without_gil_reading(F&& call) const -> decltype(call()) {
    get();
    py::gil_scoped_release release;
    std::shared_lock<std::shared_mutex> turn(busy_);
    return call();
  }

 private:
  mss_world* w_ = nullptr;
  mutable std::shared_mutex busy_;
};

// A long C call that touches no world (a load into a new one), without the GIL.
template <typename F>
auto without_gil(F&& call) -> decltype(call()) {
  py::gil_scoped_release release;
  return call();
}

inline World& world_of(py::handle self) { return self.cast<World&>(); }

// Each binds one part of libmss.World (and the module functions that go with
// it); module.cpp calls them in this order.
// libmss.SETTINGS: the settings table's rows as dicts (world_settings.cpp).
py::tuple settings_table();

void init_energy(py::module_& m);                                 // world_observe.cpp: the Energy class
void init_info(py::module_& m);                                   // info.cpp: SolverInfo, AutoInfo, HistoryInfo
void init_world_settings(py::class_<World>& world);               // the constructor, the parameters
void init_world_state(py::class_<World>& world);                  // counts, capacities, the numpy views
void init_world_particles(py::class_<World>& world);              // adding particles and springs
void init_world_remove(py::module_& m, py::class_<World>& world); // removing them, ParticleRemoval
void init_world_step(py::module_& m, py::class_<World>& world);   // stepping, the stable step
void init_world_edit(py::class_<World>& world);                   // picks, nails, drag, backup, initialize
void init_world_observe(py::class_<World>& world);                // repr, energy, hash, inside_walls
void init_world_files(py::module_& m, py::class_<World>& world);  // scene files: save, load
void init_world_history(py::class_<World>& world);                // the edit history

}  // namespace mss_py

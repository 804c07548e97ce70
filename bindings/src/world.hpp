// SPDX-License-Identifier: MIT
// The World class: one C++ object owning one mss_world*, and the functions
// that bind its Python methods and properties, one file per concept.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <condition_variable>
#include <mutex>
#include <new>
#include <stdexcept>
#include <utility>

#include "errors.hpp"
#include "typed.hpp"
#include "mss/mss.h"

namespace mss_py {

namespace py = pybind11;

// The lock behind a World's turns: shared by readers, exclusive for a
// writer, and fair both ways, which std::shared_mutex does not promise
// (glibc's lets readers in while a writer waits, so two threads saving in
// turn would keep a step out for ever): a reader arriving while a writer
// waits waits too, and a writer's end lets in the readers that waited for
// it before the next writer. The try_ forms never wait.
//
// One atomic word holds who is inside (a reader count, a writer bit) and
// whether anyone waits. While nobody waits, a turn is one compare-and-swap
// on entry and one atomic operation on exit (the fast path, inline here).
// A caller that must wait takes the mutex, sets the waiting bit (which
// sends every later caller to the mutex too) and waits on the condition
// variable; the last waiter to get its turn clears the bit.
class TurnLock {
 public:
  bool try_read() {
    uint32_t s = state_.load(std::memory_order_relaxed);
    while ((s & (WRITER | WAITING)) == 0) {
      if (state_.compare_exchange_weak(s, s + 1, std::memory_order_acquire, std::memory_order_relaxed)) return true;
    }
    return false;
  }
  void read();
  void end_read() {
    const uint32_t before = state_.fetch_sub(1, std::memory_order_release);
    if ((before & WAITING) != 0 && (before & READERS) == 1) wake();
  }
  bool try_write() {
    uint32_t s = 0;
    return state_.compare_exchange_strong(s, WRITER, std::memory_order_acquire, std::memory_order_relaxed);
  }
  void write();
  void end_write() {
    uint32_t s = WRITER;
    if (!state_.compare_exchange_strong(s, 0, std::memory_order_release, std::memory_order_relaxed)) end_write_slow();
  }
  // Some turn is held (by any thread): World::get's check, one load.
  bool held() const { return (state_.load(std::memory_order_relaxed) & (WRITER | READERS)) != 0; }

 private:
  static constexpr uint32_t WRITER = 1u << 31;   // a writer is inside
  static constexpr uint32_t WAITING = 1u << 30;  // someone waits: every call takes the mutex
  static constexpr uint32_t READERS = WAITING - 1;  // readers inside
  void wake();
  void end_write_slow();
  void settle();  // under m_: clears WAITING when nobody waits any more
  std::atomic<uint32_t> state_{0};
  std::mutex m_;  // guards the waiting counts and readers_turn_; the waits
  std::condition_variable cv_;
  int waiting_readers_ = 0;
  int waiting_writers_ = 0;
  bool readers_turn_ = false;  // a writer ended while readers waited: they go first
};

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

  // The C world, for a call that holds its turn on this world (Turn below):
  // every method and property of libmss.World takes one first, so reaching
  // the world while no turn is held is a binding bug, refused here (a load
  // of the lock's word: which thread holds it is Turn's check, made once
  // per call, since each thread-local access of a module costs a call).
  mss_world* get() const {
    if (!busy_.held()) unturned();
    return w_;
  }

  mss_world_def def() const {
    mss_world_def d = mss_default_world_def();
    check(mss_world_get_def(get(), &d));
    return d;
  }

  int32_t particles() const { return mss_world_particle_count(get()); }
  int32_t springs() const { return mss_world_spring_count(get()); }

  // The one rule every Python call on a World goes through: its turn.
  // Reads (getters, observers, saves) share the world; writes (setters,
  // edits, steps, loads into it) have it alone, so no edit runs inside a step
  // or a save. A turn is taken with the GIL held; one that must wait lets
  // the GIL go while it waits (the call it waits for may need the GIL: a
  // step's Ctrl+C check), so the wait never deadlocks. A call on a world
  // whose turn this very thread holds (a signal handler run by that world's
  // step, a __float__ run by its own argument conversion) is refused with
  // StateError naming both calls, never waited for (it would wait for itself)
  // nor let in (it would edit a world in the middle of a call). `call` is the
  // method's name, a literal.
  class Turn {
   public:
    Turn(const World& world, const char* call, bool write);
    ~Turn();
    Turn(const Turn&) = delete;
    Turn& operator=(const Turn&) = delete;

   private:
    friend class World;
    const World& world_;
    const char* call_;
    bool write_;
    const Turn* outer_;  // the turn this thread held before this one, or nullptr
  };
  Turn reading(const char* call) const { return Turn(*this, call, false); }
  Turn writing(const char* call) const { return Turn(*this, call, true); }

 private:
  [[noreturn]] static void unturned();
  mss_world* w_ = nullptr;
  mutable TurnLock busy_;
};

// Runs a long C call without the GIL, so other Python threads run meanwhile.
// On a world, call it inside the world's turn: the turn keeps every other
// call out (a step, a load into it) or lets only readers in (a save).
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
void init_rollout(py::module_& m);
void init_contact_info(py::module_& m);                          // world_contacts.cpp: ContactInfo
void init_world_contacts(py::module_& m, py::class_<World>& world); // groups, obstacles, contacts                                // rollout.cpp: libmss._rollout

}  // namespace mss_py

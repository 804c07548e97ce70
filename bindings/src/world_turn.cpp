// SPDX-License-Identifier: MIT
// libmss.World's turns (world.hpp, World::Turn): the one rule every method
// and property of a World goes through.
#include "world.hpp"

#include <string>

namespace mss_py {

namespace {

// The innermost turn this thread holds, each linked to the one it held
// before (a signal handler's call inside a step's), or nullptr.
thread_local const World::Turn* t_turn = nullptr;

}  // namespace

bool TurnLock::try_read() {
  std::lock_guard<std::mutex> l(m_);
  if (writer_ || (waiting_writers_ > 0 && !readers_turn_)) return false;
  ++readers_;
  return true;
}

void TurnLock::read() {
  std::unique_lock<std::mutex> l(m_);
  ++waiting_readers_;
  cv_.wait(l, [this] { return !writer_ && (waiting_writers_ == 0 || readers_turn_); });
  if (--waiting_readers_ == 0) readers_turn_ = false;
  ++readers_;
}

void TurnLock::end_read() {
  std::lock_guard<std::mutex> l(m_);
  if (--readers_ == 0 && waiting_writers_ > 0) cv_.notify_all();
}

bool TurnLock::try_write() {
  std::lock_guard<std::mutex> l(m_);
  if (writer_ || readers_ > 0 || waiting_readers_ > 0 || waiting_writers_ > 0) return false;
  writer_ = true;
  return true;
}

void TurnLock::write() {
  std::unique_lock<std::mutex> l(m_);
  ++waiting_writers_;
  cv_.wait(l, [this] { return !writer_ && readers_ == 0 && !readers_turn_; });
  --waiting_writers_;
  writer_ = true;
}

void TurnLock::end_write() {
  std::lock_guard<std::mutex> l(m_);
  writer_ = false;
  if (waiting_readers_ > 0) readers_turn_ = true;
  if (waiting_readers_ > 0 || waiting_writers_ > 0) cv_.notify_all();
}

mss_world* World::get() const {
  for (const Turn* t = t_turn; t != nullptr; t = t->outer_) {
    if (&t->world_ == this) return w_;
  }
  throw std::logic_error("libmss binding bug: a World method reached the C world without taking its turn");
}

World::Turn::Turn(const World& world, const char* call, bool write)
    : world_(world), call_(call), write_(write), outer_(t_turn) {
  if (world.w_ == nullptr) {
    throw py::type_error(
        "this libmss.World was never initialised (World.__new__ without __init__): make one with "
        "libmss.World(...), libmss.load(...) or libmss.default_scene()");
  }
  for (const Turn* t = outer_; t != nullptr; t = t->outer_) {
    if (&t->world_ == &world) {
      fail(MSS_ERR_BUSY, std::string("World.") + call + " called while this thread is inside World." + t->call_ +
                             " on the same world");
    }
  }
  // The common case takes the turn at once, with the GIL held; a wait lets
  // the GIL go (the holder may need it to finish).
  if (write) {
    if (!world.busy_.try_write()) {
      py::gil_scoped_release release;
      world.busy_.write();
    }
  } else if (!world.busy_.try_read()) {
    py::gil_scoped_release release;
    world.busy_.read();
  }
  t_turn = this;
}

World::Turn::~Turn() {
  t_turn = outer_;
  if (write_) {
    world_.busy_.end_write();
  } else {
    world_.busy_.end_read();
  }
}

}  // namespace mss_py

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

// The slow paths: a caller that waits has set WAITING, so until settle()
// clears it no caller takes the fast path and every change of state_ but a
// reader's exit (end_read's fetch_sub, which then wakes the waiters under
// the mutex if it was the last) happens under m_.
void TurnLock::settle() {
  if (waiting_readers_ == 0 && waiting_writers_ == 0) state_.fetch_and(~WAITING, std::memory_order_relaxed);
}

void TurnLock::read() {
  std::unique_lock<std::mutex> l(m_);
  ++waiting_readers_;
  state_.fetch_or(WAITING, std::memory_order_relaxed);
  cv_.wait(l, [this] {
    return (state_.load(std::memory_order_acquire) & WRITER) == 0 && (waiting_writers_ == 0 || readers_turn_);
  });
  if (--waiting_readers_ == 0) readers_turn_ = false;
  state_.fetch_add(1, std::memory_order_acquire);
  settle();
}

void TurnLock::write() {
  std::unique_lock<std::mutex> l(m_);
  ++waiting_writers_;
  state_.fetch_or(WAITING, std::memory_order_relaxed);
  cv_.wait(l, [this] {
    return (state_.load(std::memory_order_acquire) & (WRITER | READERS)) == 0 && !readers_turn_;
  });
  --waiting_writers_;
  state_.fetch_or(WRITER, std::memory_order_acquire);
  settle();
}

void TurnLock::wake() {
  std::lock_guard<std::mutex> l(m_);
  cv_.notify_all();
}

void TurnLock::end_write_slow() {
  std::lock_guard<std::mutex> l(m_);
  state_.fetch_and(~WRITER, std::memory_order_release);
  if (waiting_readers_ > 0) readers_turn_ = true;
  if (waiting_readers_ > 0 || waiting_writers_ > 0) cv_.notify_all();
}

void World::unturned() {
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

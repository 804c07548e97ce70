// SPDX-License-Identifier: MIT
// Scene files (docs/scene-format.md): libmss.World.save, scene_text and load_into, libmss.load and load_text.
#include "world.hpp"

#include <cstddef>
#include <string>

#include "convert.hpp"

namespace mss_py {

namespace {

// Calls a scene-file function without the GIL; its detail (file, line,
// what) is in the C message the exception carries (mss_last_error), so the
// error buffer is not needed.
template <typename F>
void check_with_detail(F&& call) {
  check(without_gil([&] { return call(nullptr, 0); }));
}

// The scene text of a world whose turn the caller holds.
std::string scene_text(const World& W) {
  size_t need = 0;
  const mss_result r = mss_world_save_text(W.get(), nullptr, 0, &need);
  if (r != MSS_ERR_FULL) check(r);
  std::string text(need + 1, '\0');
  size_t len = 0;
  check(without_gil([&] { return mss_world_save_text(W.get(), &text[0], text.size(), &len); }));
  text.resize(len);
  return text;
}

// A new World with W's scene and settings, through the scene text.
World* copy_world(const World& W, const char* call) {
  const std::string text = [&] {
    const auto turn = W.reading(call);
    return scene_text(W);
  }();
  mss_world* w = nullptr;
  check_with_detail([&](char* err, size_t n) { return mss_world_load_text(text.data(), text.size(), &w, err, n); });
  return new World(w);
}

}  // namespace

void init_world_files(py::module_& m, py::class_<World>& world) {
  world.def(
      "save",
      [](const World& W, PathArg path) {
        const std::string p = to_path(path);
        const auto turn = W.reading("save");
        check_with_detail([&](char* err, size_t n) { return mss_world_save(W.get(), p.c_str(), err, n); });
      },
      py::arg("path"),
      R"doc(Write the scene (settings, particles, springs) to `path` as a versioned text file
(mss_world_save). Every double is written as a hex float, so load() gives it
back bit for bit. The text goes to a temporary file of its own beside `path`
first (PATH.tmp.XXXXXX, created exclusively, synced) and is renamed over it,
so a crash or a second saver never leaves a torn file (docs/scene-format.md). During a drag the
temporary anchor is left out. Raises BadValueError when a state array holds an
invalid value, or one the settings cannot simulate (a weight m g that overflows,
a radius that does not fit the walls): the file would not load, so nothing is
written. SceneFileError when the file cannot be written or `path` is not a
regular file (a device, a FIFO, a socket, a directory: left as it is);
ValueError for a path holding a NUL.)doc");
  world.def(
      "scene_text",
      [](const World& W) {
        const auto turn = W.reading("scene_text");
        return scene_text(W);
      },
      "The scene file text that save() would write (mss_world_save_text).");
  world.def(
      "load_into",
      [](World& W, PathArg path) {
        const std::string p = to_path(path);
        const auto turn = W.writing("load_into");
        check_with_detail([&](char* err, size_t n) { return mss_world_load_into(W.get(), p.c_str(), err, n); });
      },
      py::arg("path"),
      "Replace this world's scene and settings by the file's, keeping its capacity, backup, initial scene and "
      "energy guard (mss_world_load_into); one undoable edit. The whole file is checked first: on any error "
      "the world is unchanged. Raises as libmss.load, and CapacityError when the file does not fit.");
  // pickle, copy and deepcopy: through the scene text, so bit for bit
  world.def(py::pickle(
      [](const World& W) {
        const auto turn = W.reading("__getstate__");
        return py::make_tuple(py::bytes(scene_text(W)));
      },
      [](py::tuple state) {
        if (state.size() != 1) throw py::value_error("a pickled libmss.World holds one scene text");
        const std::string text = state[0].cast<std::string>();
        mss_world* w = nullptr;
        check_with_detail(
            [&](char* err, size_t n) { return mss_world_load_text(text.data(), text.size(), &w, err, n); });
        return new World(w);
      }));
  world.def(
      "__copy__", [](const World& W) { return copy_world(W, "__copy__"); },
      "A new World with this one's scene and settings, bit for bit (through the scene text, as pickle: the "
      "backup, the initial scene and the edit history are not copied).");
  world.def(
      "__deepcopy__", [](const World& W, py::dict) { return copy_world(W, "__deepcopy__"); }, py::arg("memo"),
      "As __copy__: a World shares nothing with another.");
  m.def(
      "load",
      [](PathArg path) {
        const std::string p = to_path(path);
        mss_world* w = nullptr;
        check_with_detail([&](char* err, size_t n) { return mss_world_load(p.c_str(), &w, err, n); });
        return new World(w);
      },
      py::arg("path"), py::return_value_policy::take_ownership,
      R"doc(Read a scene file into a new World of the file's capacity (mss_world_load).

The whole file is checked before the world is made. Raises SceneFormatError
(truncated file, unknown version, bad syntax, absurd sizes), BadValueError (NaN
or infinite numbers, negative masses, self or duplicate springs), BadIndexError
(a spring end that is not a particle), CapacityError (more particles than the
file's capacity) or SceneFileError (cannot open); the message names the file
and the line.)doc");
  m.def(
      "load_text",
      [](const std::string& text) {
        mss_world* w = nullptr;
        check_with_detail(
            [&](char* err, size_t n) { return mss_world_load_text(text.data(), text.size(), &w, err, n); });
        return new World(w);
      },
      py::arg("text"), py::return_value_policy::take_ownership,
      "A new World from scene file text (mss_world_load_text); errors as load, the line named in 'scene text:N'.");
}

}  // namespace mss_py

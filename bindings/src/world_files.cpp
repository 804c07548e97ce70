// SPDX-License-Identifier: MIT
// Scene files (docs/scene-format.md): libmss.World.save, scene_text and load_into, libmss.load and load_text.
#include "world.hpp"

#include <cstddef>
#include <string>
#include <vector>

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

// A text that a C function writes into a caller's buffer (mss_world_save_text
// and its kind): asked for its length, then written, without the GIL.
template <typename F>
std::string text_of(F&& save) {
  size_t need = 0;
  const mss_result r = save(nullptr, 0, &need);
  if (r != MSS_ERR_FULL) check(r);
  std::string text(need + 1, '\0');
  size_t len = 0;
  check(without_gil([&] { return save(&text[0], text.size(), &len); }));
  text.resize(len);
  return text;
}

// The scene text of a world whose turn the caller holds.
std::string scene_text(const World& W) {
  return text_of([&](char* buf, size_t size, size_t* len) { return mss_world_save_text(W.get(), buf, size, len); });
}

// A complete copy of W (mss_world_copy): scene, settings, backup, initial
// scene, energy guard.
World* copy_world(const World& W, const char* call) {
  const auto turn = W.reading(call);
  mss_world* w = nullptr;
  check(without_gil([&] { return mss_world_copy(W.get(), &w); }));
  return new World(w);
}

// The pickled state: (PICKLE_VERSION, scene text, the text of the scene
// restore_initial restores, whether that is a marked initial scene (else the
// creation settings), the backup as (positions, velocities) or None). The
// first form, (scene text,), still unpickles.
constexpr int PICKLE_VERSION = 2;
constexpr const char* PICKLE_FORM =
    "a pickled libmss.World's state is (2, scene text, initial scene text, initial marked, backup or None) "
    "or (scene text,)";

py::tuple world_state(const World& W) {
  const auto turn = W.reading("__getstate__");
  const std::string initial = text_of(
      [&](char* buf, size_t size, size_t* len) { return mss_world_save_initial_text(W.get(), buf, size, len); });
  py::object backup = py::none();
  int32_t n = 0;
  const double* x = nullptr;
  const double* v = nullptr;
  if (mss_world_has_backup(W.get())) {
    check(mss_world_get_backup(W.get(), &n, &x, &v));
    const std::vector<py::ssize_t> shape = {n, 2};
    backup = py::make_tuple(DoubleArray(shape, x), DoubleArray(shape, v));
  }
  return py::make_tuple(PICKLE_VERSION, py::bytes(scene_text(W)), py::bytes(initial),
                        mss_world_has_initial(W.get()), backup);
}

// ValueError for a pickled state that is not of PICKLE_FORM: `what` is wrong.
py::value_error bad_state(const std::string& what) { return py::value_error(std::string(PICKLE_FORM) + ": " + what); }

// Item i of a pickled state, bytes or str, or ValueError naming it.
std::string state_text(const py::tuple& state, size_t i, const char* what) {
  if (!py::isinstance<py::bytes>(state[i]) && !py::isinstance<py::str>(state[i])) {
    throw bad_state(std::string("its ") + what + " is a " +
                    std::string(py::str(py::type::of(state[i]).attr("__name__"))) + ", not bytes");
  }
  return state[i].cast<std::string>();
}

// The backup of a pickled state: two float64 arrays of shape (n, 2).
DoubleArray backup_array(py::handle obj, const char* what) {
  py::object a;
  try {
    a = DoubleArray::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a || DoubleArray(a).ndim() != 2 || DoubleArray(a).shape(1) != 2) {
    throw bad_state(std::string("the backup's ") + what + " must be a float array of shape (n, 2)");
  }
  return DoubleArray(a);
}

World* world_from_state(const py::object& obj) {
  if (!py::isinstance<py::tuple>(obj)) {
    throw bad_state("got " + std::string(py::repr(obj)).substr(0, 200) + " (" +
                    std::string(py::str(py::type::of(obj).attr("__name__"))) + ")");
  }
  const py::tuple state = obj.cast<py::tuple>();
  if (state.size() == 1) {
    const std::string text = state_text(state, 0, "scene text");
    mss_world* w = nullptr;
    check_with_detail([&](char* err, size_t n) { return mss_world_load_text(text.data(), text.size(), &w, err, n); });
    return new World(w);
  }
  if (state.size() != 5 || !py::isinstance<py::int_>(state[0]) || py::isinstance<py::bool_>(state[0]) ||
      !py::object(state[0]).equal(py::int_(PICKLE_VERSION))) {
    throw bad_state("got " + std::string(py::repr(state)).substr(0, 200));
  }
  const std::string text = state_text(state, 1, "scene text");
  const std::string initial = state_text(state, 2, "initial scene text");
  if (!py::isinstance<py::bool_>(state[3])) throw bad_state("its initial marked flag must be True or False");
  const bool marked = state[3].cast<bool>();
  DoubleArray x, v;
  const bool has_backup = !state[4].is_none();
  if (has_backup) {
    if (!py::isinstance<py::tuple>(state[4]) || state[4].cast<py::tuple>().size() != 2) {
      throw bad_state("the backup must be None or (positions, velocities)");
    }
    x = backup_array(state[4].cast<py::tuple>()[0], "positions");
    v = backup_array(state[4].cast<py::tuple>()[1], "velocities");
    if (x.shape(0) != v.shape(0)) {
      throw bad_state("the backup has " + std::to_string(x.shape(0)) + " positions and " +
                      std::to_string(v.shape(0)) + " velocities");
    }
  }
  World* world = nullptr;
  try {
    mss_world* w = nullptr;
    check_with_detail([&](char* err, size_t n) { return mss_world_load_text(text.data(), text.size(), &w, err, n); });
    world = new World(w);
    check_with_detail([&](char* err, size_t n) {
      return mss_world_load_initial_text(w, initial.data(), initial.size(), marked, err, n);
    });
    if (has_backup) {
      const int32_t n = to_int32(x.shape(0), MSS_ERR_BAD_VALUE, "backup particles");
      check(mss_world_set_backup(w, n, x.data(), v.data()));
    }
  } catch (const MssError& e) {
    delete world;
    // texts that do not fit each other, or a spring end out of range: a bad state, so a ValueError
    const mss_result_kind kind = mss_result_kind_of(e.code());
    if (kind == MSS_KIND_CAPACITY || kind == MSS_KIND_INDEX) throw bad_state(e.message());
    throw;
  } catch (...) {
    delete world;
    throw;
  }
  return world;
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
  // pickle: the scene, the initial scene and the backup, through their texts, bit for bit
  world.def(py::pickle([](const World& W) { return world_state(W); },
                       [](const py::object& state) { return world_from_state(state); }));
  // pickle's __setstate__ makes the World as __init__ does, and pybind11
  // ignores a second __init__ of a world already made: the state would be
  // dropped without a word. Pickle calls it only on World.__new__'s empty
  // instance, so a live world refuses it (replacing its contents would also
  // bypass its capacity, undo and turn; load_into does that). The check is
  // a function of another name put in __setstate__'s place: pybind11 makes
  // any function named __setstate__ a constructor, which a live world skips.
  const py::object make = world.attr("__setstate__");
  world.attr("__setstate__") = py::cpp_function(
      [make](const py::handle& self, const py::object& state) {
        if (!py::isinstance<World>(self)) throw py::type_error("World.__setstate__ needs a libmss.World");
        auto* inst = reinterpret_cast<py::detail::instance*>(self.ptr());
        // the test pybind11's constructors make before ignoring a second __init__
        if (inst->get_value_and_holder(py::detail::get_type_info(typeid(World)), true).instance_registered()) {
          throw py::type_error(
              "World.__setstate__ called on a live world: pickle calls it only on the empty instance of "
              "World.__new__; to replace a world's scene use load_into, or make a new one with pickle.loads");
        }
        make(self, state);
      },
      py::is_method(world), py::name("_setstate"), py::arg("state"),
      "Unpickling (pickle.loads): makes the empty instance of World.__new__ the pickled world. Raises ValueError "
      "for a state that is not a pickled World's, TypeError on a world already made.");
  world.def(
      "__copy__", [](const World& W) { return copy_world(W, "__copy__"); },
      "A complete, independent copy (mss_world_copy): the scene and settings, the creation settings, the backup, "
      "the initial scene, the energy guard with its reference and the automatic step's, so state_hash() equals "
      "this world's, restore_initial() and restore_backup() do what they do here and stepping gives the same "
      "bits. A drag in progress is copied as it is. Not copied: the edit history (the copy's starts empty, with "
      "this world's limits). Pickle carries the same but for the references and a drag (docs/python.md).");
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

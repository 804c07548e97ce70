// libmss._libmss: the pybind11 wrapper of the libmss C core.
//
// One C++ class (World) owns one mss_world*. State arrays are exposed as numpy
// views whose base is the owning Python World, so a view keeps the world alive
// and never dangles (the C arrays are allocated once, at creation). Every C
// status code other than MSS_OK becomes a libmss exception carrying the C
// message (mss_result_string) and the code.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mss/mss.h"

namespace py = pybind11;

namespace {

// ---- Errors ----------------------------------------------------------------

// A C status code travelling to the exception translator; `detail` is an
// optional note the binding adds after the C message.
class MssError : public std::exception {
 public:
  explicit MssError(mss_result code, std::string detail = {}) : code_(code), detail_(std::move(detail)) {}
  const char* what() const noexcept override { return mss_result_string(code_); }
  mss_result code() const { return code_; }
  const std::string& detail() const { return detail_; }

 private:
  mss_result code_;
  std::string detail_;
};

[[noreturn]] void fail(mss_result code, std::string detail = {}) { throw MssError(code, std::move(detail)); }

inline void check(mss_result r) {
  if (r != MSS_OK) fail(r);
}

// The exception classes, created once at import and kept for the process.
struct ExceptionTypes {
  PyObject* error = nullptr;     // libmss.Error(Exception)
  PyObject* value = nullptr;     // libmss.BadValueError(Error, ValueError)
  PyObject* index = nullptr;     // libmss.BadIndexError(Error, IndexError)
  PyObject* capacity = nullptr;  // libmss.CapacityError(Error)
  PyObject* unstable = nullptr;  // libmss.UnstableError(Error)
  PyObject* state = nullptr;     // libmss.StateError(Error, RuntimeError)
  PyObject* memory = nullptr;    // libmss.OutOfMemoryError(Error, MemoryError)
  PyObject* file_format = nullptr;  // libmss.SceneFormatError(Error, ValueError)
  PyObject* file_io = nullptr;      // libmss.SceneFileError(Error, OSError)
};
ExceptionTypes g_exc;

const char* result_name(mss_result code) {
  switch (code) {
#define MSS_PY_RESULT_NAME_(name, value, text) \
  case name:                                   \
    return #name;
    MSS_RESULT_TABLE(MSS_PY_RESULT_NAME_)
#undef MSS_PY_RESULT_NAME_
    default:
      return "MSS_UNKNOWN";
  }
}

PyObject* exception_type_for(mss_result code) {
  switch (code) {
    case MSS_ERR_NOT_FINITE:
    case MSS_ERR_BAD_MASS:
    case MSS_ERR_BAD_RADIUS:
    case MSS_ERR_BAD_VALUE:
    case MSS_ERR_SELF_SPRING:
    case MSS_ERR_DUPLICATE:
    case MSS_ERR_BAD_STEP:
    case MSS_ERR_BAD_INTEGRATOR:
    case MSS_ERR_BAD_WALLS:
    case MSS_ERR_BAD_STATE:
    case MSS_ERR_ZERO_LENGTH:
      return g_exc.value;
    case MSS_ERR_BAD_INDEX:
      return g_exc.index;
    case MSS_ERR_FULL:
      return g_exc.capacity;
    case MSS_ERR_UNSTABLE:
    case MSS_ERR_SUBSTEP_CAP:
      return g_exc.unstable;
    case MSS_ERR_NO_BACKUP:
    case MSS_ERR_NO_DRAG:
    case MSS_ERR_DRAG_ACTIVE:
    case MSS_ERR_DRAG_ANCHOR:
      return g_exc.state;
    case MSS_ERR_NO_MEMORY:
      return g_exc.memory;
    case MSS_ERR_NO_UNDO:
    case MSS_ERR_NO_REDO:
    case MSS_ERR_HISTORY_BOUND:
      return g_exc.state;
    case MSS_ERR_FILE_FORMAT:
      return g_exc.file_format;
    case MSS_ERR_FILE_IO:
      return g_exc.file_io;
    default:  // MSS_ERR_NULL (a binding bug) and codes newer than this table
      return g_exc.error;
  }
}

void set_python_error(const MssError& e) {
  PyObject* type = exception_type_for(e.code());
  std::string message = mss_result_string(e.code());
  if (!e.detail().empty()) message += " (" + e.detail() + ")";
  // a message may quote bytes from a file, or be cut inside a character:
  // decode it leniently so the libmss error, not a UnicodeDecodeError, arrives
  PyObject* text = PyUnicode_DecodeUTF8(message.data(), static_cast<Py_ssize_t>(message.size()), "replace");
  if (text == nullptr) return;
  PyObject* instance = PyObject_CallFunctionObjArgs(type, text, nullptr);
  Py_DECREF(text);
  if (instance == nullptr) return;  // the failed call left its own error set
  PyObject* code = PyLong_FromLong(static_cast<long>(e.code()));
  PyObject* name = PyUnicode_FromString(result_name(e.code()));
  if (code != nullptr) PyObject_SetAttrString(instance, "code", code);
  if (name != nullptr) PyObject_SetAttrString(instance, "name", name);
  Py_XDECREF(code);
  Py_XDECREF(name);
  PyErr_Clear();  // a failed attribute set must not hide the real error
  PyErr_SetObject(type, instance);
  Py_DECREF(instance);
}

PyObject* new_exception(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  std::string qualified = std::string("libmss.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // add_object takes its own reference
  return type;                          // and ours is kept for the process
}

// ---- Conversions -------------------------------------------------------------

int32_t to_index(long long i) {
  if (i < std::numeric_limits<int32_t>::min() || i > std::numeric_limits<int32_t>::max())
    fail(MSS_ERR_BAD_INDEX, "index " + std::to_string(i) + " does not fit in int32");
  return static_cast<int32_t>(i);
}

// A Python number as a double, or a TypeError naming what it was for (not
// pybind11's "Unable to cast" RuntimeError).
double to_number(py::handle h, const char* what) {
  const double v = PyFloat_AsDouble(h.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::type_error(std::string(what) + " must be numbers");
  }
  return v;
}

std::pair<double, double> to_vec2(py::handle obj, const char* what) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj) || py::len(obj) != 2)
    throw py::type_error(std::string(what) + " must be a sequence of two numbers (x, y)");
  py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  return {to_number(seq[0], what), to_number(seq[1], what)};
}

std::optional<mss_walls> to_walls(py::handle obj) {
  if (obj.is_none()) return std::nullopt;
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj) || py::len(obj) != 4)
    throw py::type_error("walls must be None or a sequence (xmin, ymin, xmax, ymax)");
  py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  mss_walls walls{to_number(seq[0], "walls"), to_number(seq[1], "walls"), to_number(seq[2], "walls"),
                  to_number(seq[3], "walls")};
  return walls;
}

struct IntegratorName {
  const char* name;
  mss_integrator value;
};
// The first name of each integrator is its canonical one (what the getter returns).
const IntegratorName kIntegrators[] = {
    {"euler", MSS_EULER},     {"semi_implicit", MSS_SEMI_IMPLICIT}, {"verlet", MSS_VERLET},
    {"implicit", MSS_IMPLICIT}, {"rk4", MSS_RK4},                   {"modified_euler", MSS_SEMI_IMPLICIT},
};

std::string integrator_choices() {
  std::string s;
  for (const auto& entry : kIntegrators) {
    if (!s.empty()) s += ", ";
    s += std::string("'") + entry.name + "'";
  }
  return s;
}

mss_integrator to_integrator(py::handle obj) {
  if (!py::isinstance<py::str>(obj)) throw py::type_error("integrator must be a string, one of " + integrator_choices());
  const std::string name = obj.cast<std::string>();
  for (const auto& entry : kIntegrators)
    if (name == entry.name) return entry.value;
  fail(MSS_ERR_BAD_INTEGRATOR, "got '" + name + "'; expected one of " + integrator_choices());
}

const char* integrator_name(mss_integrator value) {
  for (const auto& entry : kIntegrators)
    if (entry.value == value) return entry.name;
  return "unknown";
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A per-item column: a scalar repeated n times, or exactly n values.
std::vector<double> to_column(py::handle obj, py::ssize_t n, const char* what) {
  DoubleArray a = DoubleArray(py::reinterpret_borrow<py::object>(obj));
  std::vector<double> out(static_cast<size_t>(n));
  if (a.ndim() == 0 || (a.ndim() == 1 && a.shape(0) == 1 && n != 1)) {
    std::fill(out.begin(), out.end(), a.data()[0]);
  } else if (a.ndim() == 1 && a.shape(0) == n) {
    std::copy(a.data(), a.data() + n, out.begin());
  } else {
    throw py::value_error(std::string(what) + " must be a scalar or have shape (" + std::to_string(n) + ",)");
  }
  return out;
}

// An (n, 2) float64 array (a list of pairs works too), or an empty one.
DoubleArray to_pairs(py::handle obj, const char* what) {
  DoubleArray a = DoubleArray(py::reinterpret_borrow<py::object>(obj));
  if (a.size() == 0) return a;
  if (a.ndim() != 2 || a.shape(1) != 2) throw py::value_error(std::string(what) + " must have shape (n, 2)");
  return a;
}

int32_t batch_size(py::ssize_t n) {
  if (n > std::numeric_limits<int32_t>::max()) fail(MSS_ERR_FULL, std::to_string(n) + " items in one call");
  return static_cast<int32_t>(n);
}

py::object make_range(int32_t first, int32_t n) {
  return py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(&PyRange_Type))(first, first + n);
}

// ---- The world -------------------------------------------------------------

class World {
 public:
  explicit World(const mss_world_def& def) { check(mss_world_create(&def, &w_)); }
  // Takes ownership of a world the C library made (mss_world_load).
  explicit World(mss_world* adopted) : w_(adopted) {}
  ~World() { mss_world_destroy(w_); }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  mss_world* get() const { return w_; }

  mss_world_def def() const {
    mss_world_def d = mss_default_world_def();
    check(mss_world_get_def(w_, &d));
    return d;
  }

  int32_t particles() const { return mss_world_particle_count(w_); }
  int32_t springs() const { return mss_world_spring_count(w_); }

 private:
  mss_world* w_ = nullptr;
};

World& world_of(py::handle self) { return self.cast<World&>(); }

// A str or os.PathLike as the C library's path.
std::string to_path(py::handle path) {
  py::object fs = py::module_::import("os").attr("fspath")(path);
  if (!py::isinstance<py::str>(fs)) throw py::type_error("path must be a str or an os.PathLike of str");
  return fs.cast<std::string>();
}

// Calls a scene-file function that reports details into an error buffer;
// the detail (file, line, what) goes into the exception message.
template <typename F>
void check_with_detail(F&& call) {
  char err[1024] = "";
  const mss_result r = call(err, sizeof err);
  if (r != MSS_OK) fail(r, err);
}

std::string scene_text(const World& W) {
  size_t need = 0;
  const mss_result r = mss_world_save_text(W.get(), nullptr, 0, &need);
  if (r != MSS_ERR_FULL) check(r);
  std::string text(need + 1, '\0');
  size_t len = 0;
  check(mss_world_save_text(W.get(), &text[0], text.size(), &len));
  text.resize(len);
  return text;
}

py::dict history_dict(const World& W) {
  mss_history_info h{};
  check(mss_world_history_info(W.get(), &h));
  py::dict d;
  d["undo_levels"] = h.undo_levels;
  d["redo_levels"] = h.redo_levels;
  d["max_levels"] = h.max_levels;
  d["bytes"] = h.bytes;
  d["max_bytes"] = h.max_bytes;
  d["recording"] = h.recording != 0;
  return d;
}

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
                  std::to_string(mss_world_spring_capacity(W.get())) + " springs, " + integrator_name(d.integrator) +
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

const char* kModuleDoc = R"doc(The compiled core of libmss (use the ``libmss`` package, not this module).

A World holds particles and springs in flat C arrays of fixed capacity; the
state arrays are numpy views of that memory. Every C error becomes a
``libmss.Error`` subclass whose message is the C library's own.)doc";

}  // namespace

PYBIND11_MODULE(_libmss, m) {
  m.doc() = kModuleDoc;
  m.attr("__version__") = mss_version_string();
  {
    py::list names;
    for (const auto& entry : kIntegrators) names.append(entry.name);
    m.attr("INTEGRATORS") = py::tuple(names);
  }
  {
    const mss_particle_def p = mss_default_particle_def();
    m.attr("DEFAULT_PARTICLE_MASS") = p.mass;      // the course's particle: 0.01 kg
    m.attr("DEFAULT_PARTICLE_RADIUS") = p.radius;  // and 0.02 m
  }

  // ---- Exceptions ----
  py::handle exc_base(PyExc_Exception);
  g_exc.error = new_exception(
      m, "Error", py::make_tuple(exc_base),
      "Base class of every error libmss raises. `code` is the C status code (an int) and `name` its C name "
      "(e.g. 'MSS_ERR_FULL'); the message is the C library's (mss_result_string).");
  py::handle err(g_exc.error);
  g_exc.value = new_exception(m, "BadValueError", py::make_tuple(err, py::handle(PyExc_ValueError)),
                              "A value was rejected: NaN or infinity, a bad mass, radius, step, stiffness, "
                              "walls or integrator, a self or duplicate spring, or an invalid state written "
                              "through a view. Also a ValueError.");
  g_exc.index = new_exception(m, "BadIndexError", py::make_tuple(err, py::handle(PyExc_IndexError)),
                              "A particle or spring index is out of range. Also an IndexError.");
  g_exc.capacity = new_exception(m, "CapacityError", py::make_tuple(err),
                                 "The world is full: its capacity is fixed at creation; create it larger.");
  g_exc.unstable = new_exception(m, "UnstableError", py::make_tuple(err),
                                 "A step went unstable (or no allowed sub-step count is stable); the state from "
                                 "before the step was kept. Use more sub-steps or a smaller dt.");
  g_exc.state = new_exception(m, "StateError", py::make_tuple(err, py::handle(PyExc_RuntimeError)),
                              "A call came in the wrong order: undo before backup, a drag call with no drag, "
                              "or an edit while dragging. Also a RuntimeError.");
  g_exc.memory = new_exception(m, "OutOfMemoryError", py::make_tuple(err, py::handle(PyExc_MemoryError)),
                               "The C library could not allocate the world. Also a MemoryError.");
  g_exc.file_format = new_exception(m, "SceneFormatError", py::make_tuple(err, py::handle(PyExc_ValueError)),
                                    "A scene file is not valid (truncated, unknown version, bad syntax, absurd "
                                    "sizes); the message names the file and the line. Also a ValueError. A bad "
                                    "value on a line (NaN, a negative mass, a bad spring end) raises "
                                    "BadValueError or BadIndexError with the same kind of message.");
  g_exc.file_io = new_exception(m, "SceneFileError", py::make_tuple(err, py::handle(PyExc_OSError)),
                                "A scene file could not be opened, read, written or renamed; the message says "
                                "which and why. Also an OSError.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const MssError& e) {
      set_python_error(e);
    }
  });

  m.def("result_message", [](int code) { return std::string(mss_result_string(static_cast<mss_result>(code))); },
        py::arg("code"), "The C library's message for status code `code` (mss_result_string).");

  // ---- Energy ----
  py::class_<mss_energy>(m, "Energy", "Energies of a world's state in J (mss_world_energy).")
      .def_readonly("kinetic", &mss_energy::kinetic, "Kinetic energy, sum of 1/2 m |v|^2, J.")
      .def_readonly("gravity", &mss_energy::gravity, "Gravity potential, -sum of m g . x over free particles, J.")
      .def_readonly("spring", &mss_energy::spring, "Spring potential, sum of 1/2 k (L - l)^2, J.")
      .def_readonly("total", &mss_energy::total, "kinetic + gravity + spring, J.")
      .def("__repr__", [](const mss_energy& e) {
        return "Energy(kinetic=" + format_number(e.kinetic) + ", gravity=" + format_number(e.gravity) +
               ", spring=" + format_number(e.spring) + ", total=" + format_number(e.total) + ")";
      });

  // ---- World ----
  const mss_world_def world_defaults = mss_default_world_def();
  py::class_<World> world(m, "World", R"doc(A 2D mass-spring world of fixed capacity (SI units).

Particles and springs live in flat C arrays allocated once, so the views
``positions``, ``velocities``, ``masses``, ``radii``, ``nailed`` (writable) and
``springs``, ``rest_lengths``, ``stiffnesses``, ``derived`` (read-only) never
move; each attribute read returns a fresh no-copy numpy view of the first
``particle_count`` (or ``spring_count``) rows, which keeps the world alive.)doc");

  world.def(py::init([](long long capacity, std::optional<long long> spring_capacity, py::object gravity,
                        py::object walls, double restitution, py::object integrator, double point_damping,
                        double spring_damping, double stiffness, double contact_epsilon, double drag_stiffness) {
              mss_world_def d = mss_default_world_def();
              const long long springs = spring_capacity ? *spring_capacity : 4 * capacity;
              const long long limit = std::numeric_limits<int32_t>::max();
              if (capacity < 0 || capacity > limit || springs < 0 || springs > limit)
                fail(MSS_ERR_BAD_VALUE, "a capacity is negative or does not fit in int32");
              d.particle_capacity = static_cast<int32_t>(capacity);
              d.spring_capacity = static_cast<int32_t>(springs);
              const auto g = to_vec2(gravity, "gravity");
              d.gravity[0] = g.first;
              d.gravity[1] = g.second;
              const auto box = to_walls(walls);
              d.has_walls = box.has_value() ? 1 : 0;
              if (box) d.walls = *box;
              d.restitution = restitution;
              d.integrator = to_integrator(integrator);
              d.point_damping = point_damping;
              d.spring_damping = spring_damping;
              d.stiffness = stiffness;
              d.contact_epsilon = contact_epsilon;
              d.drag_stiffness = drag_stiffness;
              return new World(d);
            }),
            py::arg("capacity") = 1000, py::kw_only(), py::arg("spring_capacity") = py::none(),
            py::arg("gravity") = py::make_tuple(0.0, -9.8), py::arg("walls") = py::make_tuple(-1.0, -1.0, 1.0, 1.0),
            py::arg("restitution") = 0.5, py::arg("integrator") = "semi_implicit", py::arg("point_damping") = 0.0,
            py::arg("spring_damping") = 0.0, py::arg("stiffness") = 1.0,
            py::arg("contact_epsilon") = world_defaults.contact_epsilon,
            py::arg("drag_stiffness") = world_defaults.drag_stiffness,
            R"doc(Create an empty world (mss_world_create).

capacity: particles the world can hold, fixed for its life.
spring_capacity: springs it can hold; None means 4 * capacity.
gravity: (gx, gy) in m/s^2.
walls: (xmin, ymin, xmax, ymax) in m, or None for no walls.
restitution: share of the normal speed a wall contact returns, in [0, 1].
integrator: 'semi_implicit' (alias 'modified_euler'), 'euler', 'verlet', 'implicit' or 'rk4'.
point_damping: c_p in N s/m, force -c_p v on every particle.
spring_damping: c_s in N s/m, damping along each spring.
stiffness: the global K in N; a derived spring has k = K / rest_length.
contact_epsilon: extra gap (m) kept between a particle's radius and a wall.
drag_stiffness: k (N/m) of the temporary spring a drag uses.
Raises BadValueError for a bad value, OutOfMemoryError when allocation fails.)doc");

  world.def("__repr__", [](const World& W) { return world_repr(W); });

  // -- counts and capacities
  world.def_property_readonly("particle_count", &World::particles, "Number of particles (mss_world_particle_count).")
      .def_property_readonly("spring_count", &World::springs, "Number of springs (mss_world_spring_count).")
      .def_property_readonly(
          "capacity", [](const World& W) { return mss_world_particle_capacity(W.get()); },
          "Particles the world can hold (fixed at creation).")
      .def_property_readonly(
          "spring_capacity", [](const World& W) { return mss_world_spring_capacity(W.get()); },
          "Springs the world can hold (fixed at creation).");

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

  // -- parameters
  world
      .def_property(
          "stiffness", [](const World& W) { return W.def().stiffness; },
          [](World& W, double K) { check(mss_world_set_stiffness(W.get(), K)); },
          "The global spring constant K in N (> 0); setting it rescales every derived spring to k = K / l.")
      .def_property(
          "point_damping", [](const World& W) { return W.def().point_damping; },
          [](World& W, double c) { check(mss_world_set_point_damping(W.get(), c)); },
          "Point damping c_p in N s/m (>= 0): force -c_p v on every particle.")
      .def_property(
          "spring_damping", [](const World& W) { return W.def().spring_damping; },
          [](World& W, double c) { check(mss_world_set_spring_damping(W.get(), c)); },
          "Spring damping c_s in N s/m (>= 0): force c_s ((v_j - v_i) . u) u along each spring.")
      .def_property(
          "integrator", [](const World& W) { return std::string(integrator_name(W.def().integrator)); },
          [](World& W, py::handle name) { check(mss_world_set_integrator(W.get(), to_integrator(name))); },
          "The integrator: 'semi_implicit' (alias 'modified_euler'), 'euler', 'verlet', 'implicit' or 'rk4'.")
      .def_property(
          "walls",
          [](const World& W) -> py::object {
            const mss_world_def d = W.def();
            if (!d.has_walls) return py::none();
            return py::make_tuple(d.walls.xmin, d.walls.ymin, d.walls.xmax, d.walls.ymax);
          },
          [](World& W, py::handle value) {
            const auto box = to_walls(value);
            check(mss_world_set_walls(W.get(), box ? &*box : nullptr));
          },
          "The walls (xmin, ymin, xmax, ymax) in m, or None for no walls.")
      .def_property(
          "restitution", [](const World& W) { return W.def().restitution; },
          [](World& W, double e) { check(mss_world_set_restitution(W.get(), e)); },
          "Wall restitution in [0, 1]: the normal velocity of an impact is multiplied by -restitution.")
      .def_property(
          "gravity",
          [](const World& W) {
            const mss_world_def d = W.def();
            return py::make_tuple(d.gravity[0], d.gravity[1]);
          },
          [](World& W, py::handle value) {
            const auto g = to_vec2(value, "gravity");
            check(mss_world_set_gravity(W.get(), g.first, g.second));
          },
          "Gravity (gx, gy) in m/s^2.")
      .def_property(
          "contact_epsilon", [](const World& W) { return W.def().contact_epsilon; },
          [](World& W, double eps) { check(mss_world_set_contact_epsilon(W.get(), eps)); },
          "Extra gap in m (>= 0) kept between a particle's radius and a wall.")
      .def_property(
          "drag_stiffness", [](const World& W) { return W.def().drag_stiffness; },
          [](World& W, double k) { check(mss_world_set_drag_stiffness(W.get(), k)); },
          "Spring constant in N/m (> 0) of the temporary spring used by begin_drag.")
      .def(
          "set_energy_guard",
          [](World& W, bool on, double factor) { check(mss_world_set_energy_guard(W.get(), on ? 1 : 0, factor)); },
          py::arg("on") = true, py::arg("factor") = 10.0,
          "Turn the energy guard on or off (mss_world_set_energy_guard): when on, a step whose total energy "
          "rises above `factor` (> 1) times the start energy plus the work gravity and the drag can add "
          "raises UnstableError and is undone.");

  // -- particles
  world.def(
      "add_particle",
      [](World& W, double x, double y, double mass, double radius, bool nailed, double vx, double vy) {
        mss_particle_def p = mss_default_particle_def();
        p.x = x;
        p.y = y;
        p.vx = vx;
        p.vy = vy;
        p.mass = mass;
        p.radius = radius;
        p.nailed = nailed ? 1 : 0;
        int32_t index = -1;
        check(mss_world_add_particle(W.get(), &p, &index));
        return index;
      },
      py::arg("x"), py::arg("y"), py::arg("mass") = 1.0, py::arg("radius") = 0.0, py::arg("nailed") = false,
      py::arg("vx") = 0.0, py::arg("vy") = 0.0,
      R"doc(Add one particle at (x, y) m with mass (kg, > 0), wall radius (m, >= 0),
nailed flag and velocity (vx, vy) m/s; returns its index (mss_world_add_particle).
Raises BadValueError, CapacityError, StateError (while dragging).)doc");

  world.def(
      "add_particles",
      [](World& W, py::handle positions, py::handle velocities, py::handle mass, py::handle radius,
         py::handle nailed) {
        DoubleArray xy = to_pairs(positions, "positions");
        const int32_t n = batch_size(xy.size() / 2);
        if (n == 0) return make_range(W.particles(), 0);
        std::optional<DoubleArray> vxy;
        if (!velocities.is_none()) {
          vxy = to_pairs(velocities, "velocities");
          if (vxy->size() != xy.size()) throw py::value_error("velocities must have the shape of positions");
        }
        // None means the default, as for velocities (and NULL in C)
        auto or_default = [](py::handle h, py::object fallback) {
          return h.is_none() ? fallback : py::reinterpret_borrow<py::object>(h);
        };
        const std::vector<double> masses = to_column(or_default(mass, py::float_(1.0)), n, "mass");
        const std::vector<double> radii = to_column(or_default(radius, py::float_(0.0)), n, "radius");
        const std::vector<double> flags = to_column(or_default(nailed, py::float_(0.0)), n, "nailed");
        std::vector<uint8_t> nails(flags.size());
        for (size_t i = 0; i < flags.size(); ++i) {
          if (flags[i] != 0.0 && flags[i] != 1.0) throw py::value_error("nailed must be True / False (or 1 / 0)");
          nails[i] = flags[i] != 0.0 ? 1 : 0;
        }
        int32_t first = -1;
        check(mss_world_add_particles(W.get(), n, xy.data(), vxy ? vxy->data() : nullptr, masses.data(),
                                      radii.data(), nails.data(), &first));
        return make_range(first, n);
      },
      py::arg("positions"), py::arg("velocities") = py::none(), py::arg("mass") = 1.0, py::arg("radius") = 0.0,
      py::arg("nailed") = false,
      R"doc(Add n particles in one call, all or none (mss_world_add_particles).

positions: (n, 2) in m; velocities: (n, 2) in m/s or None (at rest);
mass, radius, nailed: a scalar for all or one value per particle; None is the default (1 kg, 0 m, free).
Returns the new indices as a range. Raises as add_particle.)doc");

  // -- springs
  world.def(
      "add_spring",
      [](World& W, long long i, long long j, std::optional<double> stiffness, std::optional<double> rest_length) {
        mss_spring_def s = mss_default_spring_def();
        s.a = to_index(i);
        s.b = to_index(j);
        if (rest_length) {
          s.rest_from_distance = 0;
          s.rest_length = *rest_length;
        }
        if (stiffness) {
          s.derived_stiffness = 0;
          s.stiffness = *stiffness;
        }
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
      [](World& W, py::handle ends, py::handle stiffness, py::handle rest_length) {
        py::array raw = py::array::ensure(ends);
        if (!raw) throw py::type_error("ends must be an (m, 2) array of particle indices");
        if (raw.size() == 0) return make_range(W.springs(), 0);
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
        return make_range(first, n);
      },
      py::arg("ends"), py::arg("stiffness") = py::none(), py::arg("rest_length") = py::none(),
      R"doc(Add m springs in one call, all or none (mss_world_add_springs).

ends: (m, 2) integer particle indices; stiffness: None (derived, K / l),
a scalar or m values in N/m; rest_length: None (current distances), a scalar
or m values in m. Returns the new indices as a range. Raises as add_spring.)doc");

  world.def(
      "set_spring",
      [](World& W, long long s, std::optional<double> rest_length, std::optional<double> stiffness) {
        const int32_t index = to_index(s);
        double rest = 0.0;  // an out-of-range index is reported by the C call below
        if (rest_length) {
          rest = *rest_length;
        } else if (index >= 0 && index < W.springs()) {
          rest = mss_world_rest_lengths(W.get())[index];
        }
        check(stiffness ? mss_world_set_spring_stiffness(W.get(), index, rest, *stiffness) : mss_world_set_spring_derived(W.get(), index, rest));
      },
      py::arg("s"), py::arg("rest_length") = py::none(), py::arg("stiffness") = py::none(),
      "Change spring s (mss_world_set_spring): rest_length in m (None keeps it) and stiffness k in N/m "
      "(None: derived, k = K / rest_length). Raises as add_spring.");

  // -- stepping
  world.def(
      "step",
      [](World& W, double dt, py::handle substeps, double safety, long long max_substeps) -> long long {
        PyObject* obj = substeps.ptr();
        if (PyLong_Check(obj) || (!PyUnicode_Check(obj) && PyIndex_Check(obj))) {
          int overflow = 0;
          py::object as_int = py::reinterpret_steal<py::object>(PyNumber_Index(obj));
          if (!as_int) throw py::error_already_set();
          const long long n = PyLong_AsLongLongAndOverflow(as_int.ptr(), &overflow);
          if (overflow != 0) fail(MSS_ERR_BAD_STEP, "substeps does not fit in int32");
          if (n > std::numeric_limits<int32_t>::max() || n < std::numeric_limits<int32_t>::min())
            fail(MSS_ERR_BAD_STEP, "substeps " + std::to_string(n) + " does not fit in int32");
          check(mss_world_step(W.get(), dt, static_cast<int32_t>(n)));
          return n;
        }
        if (PyUnicode_Check(obj) && substeps.cast<std::string>() == "auto") {
          const long long cap = std::min<long long>(max_substeps, std::numeric_limits<int32_t>::max());
          int32_t used = 0;
          check(mss_world_step_auto(W.get(), dt, safety, static_cast<int32_t>(std::max<long long>(cap, -1)), &used));
          return used;
        }
        throw py::type_error("substeps must be an int >= 1 or \"auto\"");
      },
      py::arg("dt"), py::arg("substeps") = 1, py::kw_only(), py::arg("safety") = 0.9,
      py::arg("max_substeps") = 1000,
      R"doc(Advance the world by dt seconds in `substeps` equal sub-steps (mss_world_step);
returns the number of sub-steps used.

substeps="auto" picks the fewest n <= max_substeps with dt / n <= safety *
max_stable_dt() (mss_world_step_auto).
Raises BadValueError for a bad dt or substeps, or an invalid state written
through a view (NaN, mass <= 0, ...; nothing moved); UnstableError when the
step went non-finite (or tripped the energy guard) or no n <= max_substeps is
stable: the state from before the call is kept.)doc");

  world.def(
      "max_stable_dt", [](const World& W) { return mss_world_max_stable_dt(W.get()); },
      "The largest stable sub-step in s for the current scene and integrator (mss_world_max_stable_dt), from "
      "the Gershgorin bound on omega_max with damping; inf when nothing limits the step.");
  world.def(
      "omega_max", [](const World& W) { return mss_world_omega_max(W.get()); },
      "The Gershgorin bound on the highest angular frequency in rad/s (mss_world_omega_max); 0 without springs.");

  // -- editing
  world.def(
      "pick",
      [](const World& W, double x, double y, double radius) -> py::object {
        int32_t index = -1;
        check(mss_world_pick(W.get(), x, y, radius, &index));
        if (index < 0) return py::none();
        return py::int_(index);
      },
      py::arg("x"), py::arg("y"), py::arg("radius") = 0.25,
      "The index of the particle nearest (x, y) within `radius` m, or None (mss_world_pick). The drag anchor "
      "is never picked; 0.25 m is the course's pick radius.");
  world.def(
      "nail", [](World& W, long long i) { check(mss_world_nail(W.get(), to_index(i))); }, py::arg("i"),
      "Nail particle i: it keeps its position and has zero velocity. Raises BadIndexError, StateError (the drag "
      "anchor).");
  world.def(
      "unnail", [](World& W, long long i) { check(mss_world_unnail(W.get(), to_index(i))); }, py::arg("i"),
      "Free particle i. Raises BadIndexError, StateError (the drag anchor).");
  world.def(
      "toggle_nail", [](World& W, long long i) { check(mss_world_toggle_nail(W.get(), to_index(i))); },
      py::arg("i"), "Nail particle i if it is free, free it if it is nailed. Raises as nail.");
  world.def(
      "remove_all_nails", [](World& W) { check(mss_world_remove_all_nails(W.get())); },
      "Free every particle (but the drag anchor).");
  world.def(
      "begin_drag",
      [](World& W, long long i, double x, double y) { check(mss_world_begin_drag(W.get(), to_index(i), x, y)); },
      py::arg("i"), py::arg("x"), py::arg("y"),
      "Start dragging particle i toward (x, y) m: a temporary nailed anchor particle (always the last one) is "
      "joined to i by a spring of rest length 0 and drag_stiffness. Adding particles or springs is refused "
      "until end_drag. Raises BadIndexError, BadValueError, StateError (already dragging).");
  world.def(
      "drag_to", [](World& W, double x, double y) { check(mss_world_drag_to(W.get(), x, y)); }, py::arg("x"),
      py::arg("y"), "Move the drag anchor to (x, y) m. Raises StateError with no drag, BadValueError.");
  world.def(
      "end_drag", [](World& W) { check(mss_world_end_drag(W.get())); },
      "End the drag: remove the anchor particle and its spring. Raises StateError with no drag.");
  world.def_property_readonly(
      "drag_target",
      [](const World& W) -> py::object {
        const int32_t target = mss_world_drag_target(W.get());
        if (target < 0) return py::none();
        return py::int_(target);
      },
      "The particle being dragged, or None.");
  world.def(
      "backup", [](World& W) { check(mss_world_backup(W.get())); },
      "Back up every particle's position and velocity (not nails, not springs). Raises StateError while "
      "dragging.");
  world.def(
      "undo", [](World& W) { check(mss_world_restore_backup(W.get())); },
      "Restore the positions and velocities of the last backup (nails and springs stay); the backup is kept. "
      "Raises StateError before any backup or while dragging.");
  world.def_property_readonly(
      "has_backup", [](const World& W) { return mss_world_has_backup(W.get()) != 0; },
      "True once backup() has been called.");
  world.def(
      "add_default_chain",
      [](World& W) {
        int32_t first = 0;
        check(mss_world_add_default_chain(W.get(), &first));
        return first;
      },
      "Add the specification's default chain (the library's one definition, shared with C and the viewer): "
      "a nail at (-0.3, 0.6) and 4 free particles of 0.01 kg and radius 0.02 m, 0.15 m apart to its right, "
      "joined by springs with k = K / l. Returns the index of the nailed particle.");
  world.def(
      "mark_initial", [](World& W) { check(mss_world_mark_initial(W.get())); },
      "Record the whole scene (particles, springs, nails, parameters) as the one initialize() restores; the "
      "first step records it by itself if this was never called.");
  world.def(
      "initialize", [](World& W) { check(mss_world_restore_initial(W.get())); },
      "Bring back the recorded initial scene (see mark_initial), or with none recorded empty the world and "
      "restore the creation parameters; the backup is kept. Raises StateError while dragging.");

  // -- observing
  world.def(
      "energy",
      [](const World& W) {
        mss_energy e{};
        check(mss_world_energy(W.get(), &e));
        return e;
      },
      "The kinetic, gravity and spring energies and their total in J (mss_world_energy).");
  world.def(
      "state_hash", [](const World& W) { return mss_world_hash(W.get()); },
      "A 64-bit FNV-1a hash of the whole world (mss_world_hash): equal worlds hash equal.");
  world.def(
      "inside_walls", [](const World& W) { return mss_world_inside_walls(W.get()) != 0; },
      "True when every particle is inside the walls by at least its radius (always True without walls).");

  // -- scene files (docs/scene-format.md)
  world.def(
      "save",
      [](const World& W, py::handle path) {
        const std::string p = to_path(path);
        check_with_detail([&](char* err, size_t n) { return mss_world_save(W.get(), p.c_str(), err, n); });
      },
      py::arg("path"),
      R"doc(Write the scene (settings, particles, springs) to `path` as a versioned text file
(mss_world_save). Every double is written as a hex float, so load() gives it
back bit for bit. The text goes to "<path>.tmp" first and is renamed over
`path`, so a crash mid-save never damages the previous file. During a drag the
temporary anchor is left out. Raises BadValueError when a state array holds an
invalid value (nothing written), SceneFileError when the file cannot be written.)doc");
  world.def("scene_text", &scene_text,
            "The scene file text that save() would write (mss_world_save_text).");
  world.def(
      "load_into",
      [](World& W, py::handle path) {
        const std::string p = to_path(path);
        check_with_detail([&](char* err, size_t n) { return mss_world_load_into(W.get(), p.c_str(), err, n); });
      },
      py::arg("path"),
      "Replace this world's scene and settings by the file's, keeping its capacity, backup, initial scene and "
      "energy guard (mss_world_load_into); one undoable edit. The whole file is checked first: on any error "
      "the world is unchanged. Raises as libmss.load, and CapacityError when the file does not fit.");
  m.def(
      "load",
      [](py::handle path) {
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

  // -- edit history
  world.def(
      "undo_edit", [](World& W) { check(mss_world_undo_edit(W.get())); },
      R"doc(Undo the last edit (mss_world_undo_edit): the scene comes back bit for bit as it
was just before it, positions and velocities included (the motion since the
edit is undone too). Edits: adding particles or springs, set_spring, nails,
remove_all_nails, a whole drag, every parameter change, undo() (U),
initialize() and load_into(); stepping is not an edit. backup()/undo() are
separate and unchanged. Raises StateError when there is nothing to undo, during
a drag, or when the scene is too large for the history's memory bound.)doc");
  world.def(
      "redo_edit", [](World& W) { check(mss_world_redo_edit(W.get())); },
      "Redo the last undone edit (mss_world_redo_edit): back to the scene as it was at the undo, bit for bit. A "
      "new edit clears the redo steps. Raises StateError when there is nothing to redo or during a drag.");
  world.def(
      "clear_history", [](World& W) { check(mss_world_clear_history(W.get())); },
      "Forget every undo and redo step (mss_world_clear_history).");
  world.def(
      "set_history_limits",
      [](World& W, long long max_levels, long long max_bytes) {
        if (max_levels < 0 || max_levels > std::numeric_limits<int32_t>::max() || max_bytes < 0)
          fail(MSS_ERR_BAD_VALUE, "max_levels and max_bytes must be >= 0");
        check(mss_world_set_history_limits(W.get(), static_cast<int32_t>(max_levels),
                                           static_cast<size_t>(max_bytes)));
      },
      py::arg("max_levels") = static_cast<long long>(MSS_HISTORY_DEFAULT_LEVELS),
      py::arg("max_bytes") = static_cast<long long>(MSS_HISTORY_DEFAULT_BYTES),
      "Bound the edit history (mss_world_set_history_limits): at most max_levels snapshots using at most "
      "max_bytes in all (default 256 levels, 64 MiB); the oldest go first. max_levels=0 turns it off.");
  world.def_property(
      "history_recording",
      [](const World& W) { return history_dict(W)["recording"].cast<bool>(); },
      [](World& W, bool on) { check(mss_world_set_history_recording(W.get(), on ? 1 : 0)); },
      "True while edits are recorded (mss_world_set_history_recording); False applies edits without recording "
      "them and keeps the recorded steps.");
  world.def_property_readonly("history", &history_dict,
                              "The edit history now: a dict of undo_levels, redo_levels, max_levels, bytes, "
                              "max_bytes and recording (mss_world_history_info).");

  // Benchmark aid (bench/python_overhead.py): the same step called `count`
  // times from C++, to separate the C cost from the Python call overhead.
  m.def(
      "_step_loop",
      [](World& W, double dt, int32_t substeps, long long count) {
        for (long long k = 0; k < count; ++k) check(mss_world_step(W.get(), dt, substeps));
      },
      py::arg("world"), py::arg("dt"), py::arg("substeps"), py::arg("count"),
      "Call mss_world_step(world, dt, substeps) `count` times without returning to Python (benchmarks only).");
}

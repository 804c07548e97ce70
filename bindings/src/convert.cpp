// SPDX-License-Identifier: MIT
// Conversions from Python arguments to the C library's values (convert.hpp).
#include "convert.hpp"

#include <algorithm>
#include <limits>

#include "errors.hpp"

namespace mss_py {

int32_t to_int32(long long v, mss_result code, const char* what) {
  if (v < std::numeric_limits<int32_t>::min() || v > std::numeric_limits<int32_t>::max())
    fail(code, std::string(what) + " " + std::to_string(v) + " does not fit in int32");
  return static_cast<int32_t>(v);
}

int32_t to_int32(const Integer& v, mss_result code, const char* what) {
  if (!v.too_big.empty()) fail(code, std::string(what) + " " + v.too_big + " does not fit in int32");
  return to_int32(v.value, code, what);
}

int32_t to_index(long long i) { return to_int32(i, MSS_ERR_BAD_INDEX, "index"); }

int32_t to_index(const Integer& i) { return to_int32(i, MSS_ERR_BAD_INDEX, "index"); }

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

py::tuple integrator_names() {
  py::list names;
  for (int i = 0; i < MSS_INTEGRATOR_COUNT_; ++i) names.append(mss_integrator_name(static_cast<mss_integrator>(i)));
  return py::tuple(names);
}

namespace {

// "'a', 'b'" from an enumerated row's table of names.
std::string enum_choices(const mss_setting_info& row) {
  std::string s;
  for (int32_t i = 0; i < row.name_count; ++i) {
    if (!s.empty()) s += ", ";
    s += std::string("'") + row.names[i] + "'";
  }
  if (row.alias != nullptr) s += std::string(" (or '") + row.alias + "' for '" + row.names[row.alias_value] + "')";
  return s;
}

}  // namespace

int32_t to_enum(const mss_setting_info& row, py::handle obj) {
  if (!py::isinstance<py::str>(obj))
    throw py::type_error(std::string(row.name) + " must be a string, one of " + enum_choices(row));
  const std::string name = obj.cast<std::string>();
  int32_t value = 0;
  const mss_result r = mss_setting_value_from_name(&row, name.c_str(), &value);
  if (r != MSS_OK) fail(r, "got '" + name + "'; expected one of " + enum_choices(row));
  return value;
}

mss_integrator to_integrator(py::handle obj) {
  return static_cast<mss_integrator>(to_enum(*mss_setting_at(MSS_SETTING_ID_integrator), obj));
}

void refuse_complex(py::handle obj, const char* what) {
  const py::array raw = py::array::ensure(obj);
  if (raw && raw.dtype().kind() == 'c')
    throw py::type_error(std::string(what) + " must be real numbers, not complex (" + py::str(raw.dtype()).cast<std::string>() + ")");
}

std::vector<double> to_column(py::handle obj, py::ssize_t n, const char* what) {
  refuse_complex(obj, what);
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

DoubleArray to_pairs(py::handle obj, const char* what) {
  refuse_complex(obj, what);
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

std::string to_path(py::handle path) {
  // str, bytes or os.PathLike, in the file system's own bytes (os.fsencode:
  // names that are not UTF-8 come back as they were)
  py::module_ os = py::module_::import("os");
  py::object fs;
  try {
    fs = os.attr("fsencode")(os.attr("fspath")(path));
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_TypeError)) throw;
    throw py::type_error("path must be a str, bytes or os.PathLike");
  }
  std::string bytes = fs.cast<std::string>();
  // C would stop at a NUL and use a shorter name (Python's own file functions refuse it too)
  if (bytes.find('\0') != std::string::npos) {
    throw py::value_error("path " + py::repr(path).cast<std::string>() +
                          " holds a NUL character, which no file name may contain; nothing was read or written");
  }
  return bytes;
}

}  // namespace mss_py

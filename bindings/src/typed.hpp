// SPDX-License-Identifier: MIT
// Argument types whose signature reads as Python users write it: pybind11
// renders a double argument "typing.SupportsFloat | typing.SupportsIndex" and
// an integer one "typing.SupportsInt | typing.SupportsIndex" (what its
// implicit conversion accepts). Real and Integer accept exactly the same
// values through pybind11's own casters, and sign as "float" and "int"
// (help(), the .pyi). Binding lambdas take them where they took double and
// long long; both convert back implicitly.
#pragma once

#include <pybind11/pybind11.h>

#include <climits>
#include <string>
#include <utility>

namespace py = pybind11;

namespace mss_py {

struct Real {
  double value = 0.0;
  operator double() const { return value; }  // NOLINT(google-explicit-constructor)
};

// A whole Python number (an index, a count). One beyond long long keeps its
// decimal text, so the refusal names the number given (to_int32).
struct Integer {
  long long value = 0;
  std::string too_big;  // the number's text when it does not fit in long long
  operator long long() const { return value; }  // NOLINT(google-explicit-constructor)
};

}  // namespace mss_py

namespace pybind11 {
namespace detail {

// Loads as the caster of Inner (the same conversions and errors), named `Name`.
template <typename Wrapper, typename Inner>
struct renamed_caster {
  bool load(handle src, bool convert) {
    make_caster<Inner> inner;
    if (!inner.load(src, convert)) return false;
    value.value = cast_op<Inner>(inner);
    return true;
  }
  static handle cast(const Wrapper& v, return_value_policy policy, handle parent) {
    return make_caster<Inner>::cast(v.value, policy, parent);
  }

 protected:
  Wrapper value;
};

template <>
struct type_caster<mss_py::Real> : renamed_caster<mss_py::Real, double> {
  static constexpr auto name = const_name("float");
  template <typename T>
  using cast_op_type = mss_py::Real;
  operator mss_py::Real() { return value; }  // NOLINT(google-explicit-constructor)
};

// An int or what has __index__ (numpy's integers); a bool, a float or a
// complex number is no index or count: TypeError naming it (pybind11's own
// caster took True as 1). Other types fail to load: pybind11's TypeError.
template <>
struct type_caster<mss_py::Integer> {
  bool load(handle src, bool) {
    PyObject* o = src.ptr();
    if (PyBool_Check(o) || PyFloat_Check(o) || PyComplex_Check(o)) {
      throw type_error(std::string("an index or a count must be an int, not ") + Py_TYPE(o)->tp_name + " (" +
                       repr(src).cast<std::string>() + ")");
    }
    if (!PyIndex_Check(o)) return false;
    object as_int = reinterpret_steal<object>(PyNumber_Index(o));
    if (!as_int) throw error_already_set();
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(as_int.ptr(), &overflow);
    value.value = overflow > 0 ? LLONG_MAX : overflow < 0 ? LLONG_MIN : v;
    value.too_big = overflow != 0 ? str(as_int).cast<std::string>() : std::string();
    return true;
  }
  static handle cast(const mss_py::Integer& v, return_value_policy, handle) { return PyLong_FromLongLong(v.value); }
  static constexpr auto name = const_name("int");
  template <typename T>
  using cast_op_type = mss_py::Integer;
  operator mss_py::Integer() { return value; }  // NOLINT(google-explicit-constructor)

 protected:
  mss_py::Integer value;
};

}  // namespace detail
}  // namespace pybind11

namespace mss_py {

// A Python object taken as it is, whose signature reads as Tag::text says
// (the binding converts it itself: an array-like, a path, "auto").
template <typename Tag>
class Named : public py::object {
 public:
  using py::object::object;
  Named() = default;
  explicit Named(py::object o) : py::object(std::move(o)) {}
  static bool check_(py::handle) { return true; }
};

// Alias: a Named type whose signature reads `text`.
#define MSS_PY_NAMED(Alias, text_)                \
  struct Alias##Tag {                             \
    static constexpr char text[] = text_;         \
  };                                              \
  using Alias = Named<Alias##Tag>

MSS_PY_NAMED(ArrayLike, "numpy.typing.ArrayLike");
MSS_PY_NAMED(PathArg, "str | bytes | os.PathLike[str] | os.PathLike[bytes]");
MSS_PY_NAMED(SubstepsArg, "int | typing.Literal['auto'] | None");
MSS_PY_NAMED(OptionalInt, "int | None");
MSS_PY_NAMED(ObstacleKindArg, "int | typing.Literal['segment', 'circle', 'box']");
MSS_PY_NAMED(OptionalReal, "float | None");
MSS_PY_NAMED(RecordArg, "typing.Iterable[str] | None");
MSS_PY_NAMED(RecordingResult, "Recording");
MSS_PY_NAMED(RangeResult, "range");
MSS_PY_NAMED(RemovalResult, "ParticleRemoval");
#undef MSS_PY_NAMED

}  // namespace mss_py

namespace pybind11 {
namespace detail {

template <typename Tag>
struct handle_type_name<mss_py::Named<Tag>> {
  static constexpr auto name = const_name(Tag::text);
};

}  // namespace detail
}  // namespace pybind11

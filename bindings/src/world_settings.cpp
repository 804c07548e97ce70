// SPDX-License-Identifier: MIT
// libmss.World: the constructor and one property per setting, all made from
// the C library's settings table (MSS_SETTINGS_TABLE, read through
// mss_setting_at): a new row of the table is a new keyword and property here
// with no change to this file. libmss.SETTINGS describes the rows.
#include "world.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "convert.hpp"

namespace mss_py {

namespace {

// Python's spelling of a number in a docstring: the shortest that reads back.
std::string number_text(double v) {
  if (v == std::numeric_limits<double>::infinity()) return "inf";
  if (v == -std::numeric_limits<double>::infinity()) return "-inf";
  char buffer[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

int32_t row_index(const mss_setting_info* row) { return row->id; }

// The row's value in `d` as Python has it: int, bool, float, a tuple, an
// integrator name; the walls are None while has_walls is off.
py::object setting_value(const mss_world_def& d, const mss_setting_info& row) {
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  check(mss_def_get_setting(&d, row_index(&row), v));
  switch (row.kind) {
    case MSS_SETTING_INT32: return py::int_(static_cast<long long>(v[0]));
    case MSS_SETTING_BOOL: return py::bool_(v[0] != 0.0);
    case MSS_SETTING_DOUBLE: return py::float_(v[0]);
    case MSS_SETTING_ENUM: return py::str(mss_setting_value_name(&row, static_cast<int32_t>(v[0])));
    case MSS_SETTING_BOX:
      if (!d.has_walls) return py::none();
      return py::make_tuple(v[0], v[1], v[2], v[3]);
    default: return py::make_tuple(v[0], v[1]);
  }
}

// A whole Python number for an INT32 row (a TypeError for anything else).
double whole_number(py::handle value, const char* name) {
  if (PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr()))
    throw py::type_error(std::string(name) + " must be an int");
  int overflow = 0;
  py::object as_int = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!as_int) throw py::error_already_set();
  const long long n = PyLong_AsLongLongAndOverflow(as_int.ptr(), &overflow);
  if (overflow != 0) return overflow > 0 ? std::numeric_limits<double>::max() : -std::numeric_limits<double>::max();
  return static_cast<double>(n);
}

// Sets row `row` of `d` from a Python value, with the table's check: a bad
// value raises the libmss error whose message names the setting and the value.
void set_setting(mss_world_def& d, const mss_setting_info& row, py::handle value) {
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  switch (row.kind) {
    case MSS_SETTING_INT32: v[0] = whole_number(value, row.name); break;
    case MSS_SETTING_BOOL: {
      const int truth = PyObject_IsTrue(value.ptr());
      if (truth < 0) throw py::error_already_set();
      v[0] = truth;
      break;
    }
    case MSS_SETTING_DOUBLE: v[0] = to_number(value, row.name); break;
    case MSS_SETTING_ENUM: v[0] = static_cast<double>(to_enum(row, value)); break;
    case MSS_SETTING_VEC2: {
      const auto xy = to_vec2(value, row.name);
      v[0] = xy.first;
      v[1] = xy.second;
      break;
    }
    case MSS_SETTING_BOX: {
      // None is the shorthand for has_walls off (the box is kept)
      const auto box = to_walls(value);
      d.has_walls = box.has_value();
      if (!box) return;
      v[0] = box->xmin;
      v[1] = box->ymin;
      v[2] = box->xmax;
      v[3] = box->ymax;
      break;
    }
  }
  check(mss_def_set_setting(&d, row_index(&row), v, nullptr, 0));
}

// "doc, unit; default D; range" for a property or the constructor.
std::string describe(const mss_setting_info& row, const mss_world_def& defaults) {
  std::string s = row.doc;
  if (row.unit[0] != '\0') s += " (" + std::string(row.unit) + ")";
  s += "; default " + py::repr(setting_value(defaults, row)).cast<std::string>();
  if (row.kind == MSS_SETTING_INT32 || row.kind == MSS_SETTING_DOUBLE || row.kind == MSS_SETTING_VEC2) {
    if (row.min > -std::numeric_limits<double>::infinity()) {
      s += row.max < std::numeric_limits<double>::infinity()
               ? "; in " + std::string(row.min_open ? "(" : "[") + number_text(row.min) + ", " + number_text(row.max) + "]"
               : std::string("; ") + (row.min_open ? "> " : ">= ") + number_text(row.min);
    }
  }
  if (row.kind == MSS_SETTING_BOX) s += "; None sets has_walls to False and keeps the box";
  if (row.names != nullptr) {
    s += "; one of";
    for (int32_t i = 0; i < row.name_count; ++i) s += std::string(i ? ", '" : " '") + row.names[i] + "'";
    if (row.alias != nullptr)
      s += std::string(" ('") + row.alias + "' is '" + row.names[row.alias_value] + "')";
  }
  if (row.fixed) s += "; fixed at creation";
  return s;
}

std::string constructor_doc(const mss_world_def& defaults) {
  std::string s =
      "Create an empty world (mss_world_create). Every setting of the library's table is a keyword,\n"
      "and a property of the same name; ``capacity`` is the particle capacity, and spring_capacity\n"
      "defaults to 4 * capacity when only that is given. A bad value raises BadValueError naming\n"
      "the setting and the value; an unknown keyword raises TypeError.\n\n";
  for (int32_t i = 0; i < mss_setting_count(); ++i) {
    const mss_setting_info& row = *mss_setting_at(i);
    s += std::string(row.name) + ": " + describe(row, defaults) + ".\n";
  }
  return s;
}

// The settings a Python World starts from: C's, and spring_capacity 4 x the
// particle capacity when only that is given.
World* make_world(OptionalInt capacity, py::kwargs kwargs) {
  mss_world_def d = mss_default_world_def();
  const mss_setting_info& particles = *mss_setting_at(MSS_SETTING_ID_particle_capacity);
  const mss_setting_info& springs = *mss_setting_at(MSS_SETTING_ID_spring_capacity);
  bool springs_given = false;
  if (!capacity.is_none()) {
    if (kwargs.contains("particle_capacity"))
      throw py::type_error("give capacity or particle_capacity, not both (they are the same setting)");
    set_setting(d, particles, capacity);
  }
  for (auto item : kwargs) {
    const std::string name = py::str(item.first);
    const mss_setting_info* row = mss_setting_find(name.c_str());
    if (row == nullptr) {
      std::string known;
      for (int32_t i = 0; i < mss_setting_count(); ++i) known += std::string(i ? ", " : "") + mss_setting_at(i)->name;
      throw py::type_error("World() got an unexpected keyword argument '" + name + "'; the settings are: " + known);
    }
    if (row == &springs) {
      if (item.second.is_none()) continue;  // None: the 4 x rule below
      springs_given = true;
    }
    set_setting(d, *row, item.second);
  }
  if (!springs_given) {
    const long long four = 4LL * d.particle_capacity;
    d.spring_capacity = static_cast<int32_t>(four < springs.max ? four : springs.max);
  }
  return new World(d);
}

}  // namespace

py::tuple settings_table() {
  const mss_world_def defaults = mss_default_world_def();
  static const char* const kinds[] = {"int", "bool", "float", "vec2", "box", "enum"};
  py::list rows;
  for (int32_t i = 0; i < mss_setting_count(); ++i) {
    const mss_setting_info& row = *mss_setting_at(i);
    py::dict d;
    d["name"] = row.name;
    d["kind"] = kinds[row.kind];
    d["default"] = setting_value(defaults, row);
    d["min"] = row.min;
    d["max"] = row.max;
    d["min_open"] = row.min_open;
    d["fixed"] = row.fixed;
    d["runtime"] = row.runtime;
    d["unit"] = row.unit;
    d["doc"] = row.doc;
    py::list names;  // an enumeration's names, in value order; empty for other kinds
    for (int32_t k = 0; k < row.name_count; ++k) names.append(row.names[k]);
    d["names"] = py::tuple(names);
    d["alias"] = row.alias != nullptr ? py::object(py::make_tuple(row.alias, row.names[row.alias_value])) : py::none();
    rows.append(d);
  }
  return py::tuple(rows);
}

void init_world_settings(py::class_<World>& world) {
  const mss_world_def defaults = mss_default_world_def();
  static const std::string init_doc = constructor_doc(defaults);
  world.def(py::init(&make_world), py::arg("capacity") = py::none(), init_doc.c_str());

  for (int32_t i = 0; i < mss_setting_count(); ++i) {
    const mss_setting_info* row = mss_setting_at(i);
    const std::string doc = describe(*row, defaults) + ".";
    py::cpp_function getter(
        [row](const World& W) {
          const auto turn = W.reading(row->name);
          return setting_value(W.def(), *row);
        },
        py::is_method(world));
    if (row->fixed) {
      world.def_property_readonly(row->name, getter, doc.c_str());
      continue;
    }
    py::cpp_function setter(
        [row](World& W, py::handle value) {
          const auto turn = W.writing(row->name);
          mss_world_def d = W.def();
          set_setting(d, *row, value);
          check(mss_world_set_def(W.get(), &d));
        },
        py::is_method(world));
    world.def_property(row->name, getter, setter, doc.c_str());
  }

  world.def(
      "set_energy_guard",
      [](World& W, bool on, Real factor) {
        const auto turn = W.writing("set_energy_guard");
        check(mss_world_set_energy_guard(W.get(), on, factor));
      },
      py::arg("on") = true, py::arg("factor") = MSS_ENERGY_GUARD_DEFAULT_FACTOR,
      "Turn the energy guard on or off (mss_world_set_energy_guard). When on, a step is undone and raises "
      "UnstableError when the energy the scene holds above its lowest reachable gravity potential (kinetic + "
      "spring + gravity - floor) exceeds `factor` (> 1) times its value at the reference, which is taken at the "
      "first step after this call and again after every edit (docs/physics.md, \"The energy guard\"). On by "
      "default in every new World (C's MSS_ENERGY_GUARD_DEFAULT_ON, factor 10); the UnstableError names the "
      "energy ratio, the sub-step, the largest stable sub-step and the cure (substeps='auto' or a count).");
}

}  // namespace mss_py

// SPDX-License-Identifier: MIT
// Conversions from Python arguments to the C library's values: indices,
// numbers, vectors, walls, integrator names, per-item columns and paths. A bad
// argument raises TypeError or ValueError naming it, or an MssError.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mss/mss.h"
#include "typed.hpp"

namespace mss_py {

namespace py = pybind11;

// The one conversion of a whole number to the C library's int32: outside
// its range, the error `code` naming `what` and the value
// ("index 4294967296 does not fit in int32").
int32_t to_int32(long long v, mss_result code, const char* what);
int32_t to_int32(const Integer& v, mss_result code, const char* what);
int32_t to_index(long long i);
int32_t to_index(const Integer& i);

// A Python number as a double, or a TypeError naming what it was for (not
// pybind11's "Unable to cast" RuntimeError).
double to_number(py::handle h, const char* what);

std::pair<double, double> to_vec2(py::handle obj, const char* what);

std::optional<mss_walls> to_walls(py::handle obj);

// An integrator name (mss_integrator_from_name: the names of
// mss_integrator_name, or 'modified_euler'), or TypeError / BadValueError.
// A name of an enumerated row of the settings table (its value), or the
// row's error naming the choices; to_integrator for the integrator row.
int32_t to_enum(const mss_setting_info& row, py::handle obj);
mss_integrator to_integrator(py::handle obj);

// The names of every integrator, as the core spells them.
py::tuple integrator_names();

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// TypeError naming `what` when obj is (or becomes, as numpy reads it) a
// complex array: numpy would drop the imaginary part with only a warning.
void refuse_complex(py::handle obj, const char* what);

// A per-item column: a scalar repeated n times, or exactly n values.
std::vector<double> to_column(py::handle obj, py::ssize_t n, const char* what);

// An (n, 2) float64 array (a list of pairs works too), or an empty one.
DoubleArray to_pairs(py::handle obj, const char* what);

int32_t batch_size(py::ssize_t n);

py::object make_range(int32_t first, int32_t n);

// A str, bytes or os.PathLike as the C library's path (the file system's
// bytes); ValueError naming it when it holds a NUL.
std::string to_path(py::handle path);

}  // namespace mss_py

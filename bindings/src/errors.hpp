// Errors: every C status code other than MSS_OK travels as an MssError to the
// exception translator, which raises the libmss exception for the code with
// the C message (mss_result_string), the code and its C name.
#pragma once

#include <pybind11/pybind11.h>

#include <exception>
#include <string>
#include <utility>

#include "mss/mss.h"

namespace mss_py {

namespace py = pybind11;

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

[[noreturn]] inline void fail(mss_result code, std::string detail = {}) { throw MssError(code, std::move(detail)); }

inline void check(mss_result r) {
  if (r != MSS_OK) fail(r);
}

// A DeprecationWarning for a name kept for one release after a rename.
inline void deprecated(const char* old_name, const char* new_name) {
  const std::string message = std::string(old_name) + " is deprecated and will be removed in the next release; use " +
                              new_name + " (CHANGELOG.md)";
  if (PyErr_WarnEx(PyExc_DeprecationWarning, message.c_str(), 1) < 0) throw py::error_already_set();
}

// The exception classes (libmss.Error and its subclasses), their translator
// and result_message.
void init_errors(py::module_& m);

}  // namespace mss_py

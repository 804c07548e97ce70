// SPDX-License-Identifier: MIT
// Errors: every C status code other than MSS_OK travels as an MssError to the
// exception translator, which raises the libmss exception for the code with
// the C library's message of the failed call (mss_last_error: the code's
// sentence and what was refused, with its value), the code and its C name.
// A refusal of the binding's own (a value that does not fit in C) words its
// message the same way: the code's sentence, then " (detail)".
#pragma once

#include <pybind11/pybind11.h>

#include <exception>
#include <string>
#include <utility>

#include "mss/mss.h"

namespace mss_py {

namespace py = pybind11;

// A C status code travelling to the exception translator with its message.
class MssError : public std::exception {
 public:
  MssError(mss_result code, std::string message) : code_(code), message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }
  mss_result code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  mss_result code_;
  std::string message_;
};

// A refusal of the binding's own: the code's sentence, then " (detail)".
[[noreturn]] inline void fail(mss_result code, const std::string& detail = {}) {
  std::string message = mss_result_string(code);
  if (!detail.empty()) message += " (" + detail + ")";
  throw MssError(code, std::move(message));
}

// The C call that returned r failed: its message, from this thread's
// mss_last_error (every failed call writes it; this is the thread that made
// the call, GIL released or not). A message of another code would be a
// library bug: then the code's sentence alone.
inline void check(mss_result r) {
  if (r == MSS_OK) return;
  const std::string sentence = mss_result_string(r);
  std::string message = mss_last_error();
  if (message.compare(0, sentence.size(), sentence) != 0) message = sentence;
  throw MssError(r, std::move(message));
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

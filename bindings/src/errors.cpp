// SPDX-License-Identifier: MIT
// The libmss exception classes and the translator from MssError to them.
#include "errors.hpp"
#include "typed.hpp"

namespace mss_py {

namespace {

// The exception classes, created once at import and kept for the process,
// one per kind of failure (mss_result_kind, the column of MSS_RESULT_TABLE):
// Error(Exception) for MSS_KIND_ERROR, BadValueError(Error, ValueError),
// BadIndexError(Error, IndexError), CapacityError(Error), UnstableError(Error),
// StateError(Error, RuntimeError), OutOfMemoryError(Error, MemoryError),
// SceneFormatError(Error, ValueError), SceneFileError(Error, OSError).
PyObject* g_exc[MSS_KIND_COUNT_] = {};

PyObject* exception_type_for(mss_result code) {
  const mss_result_kind kind = mss_result_kind_of(code);
  return g_exc[kind == MSS_KIND_OK ? MSS_KIND_ERROR : kind];
}

void set_python_error(const MssError& e) {
  PyObject* type = exception_type_for(e.code());
  const std::string& message = e.message();
  // a message may quote bytes from a file, or be cut inside a character:
  // decode it leniently so the libmss error, not a UnicodeDecodeError, arrives
  PyObject* text = PyUnicode_DecodeUTF8(message.data(), static_cast<Py_ssize_t>(message.size()), "replace");
  if (text == nullptr) return;
  PyObject* instance = PyObject_CallFunctionObjArgs(type, text, nullptr);
  Py_DECREF(text);
  if (instance == nullptr) return;  // the failed call left its own error set
  PyObject* code = PyLong_FromLong(static_cast<long>(e.code()));
  PyObject* name = PyUnicode_FromString(mss_result_name(e.code()));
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

}  // namespace

void init_errors(py::module_& m) {
  py::handle exc_base(PyExc_Exception);
  g_exc[MSS_KIND_ERROR] = new_exception(
      m, "Error", py::make_tuple(exc_base),
      "Base class of every error libmss raises. `code` is the C status code (an int) and `name` its C name "
      "(e.g. 'MSS_ERR_FULL'); the message is the C library's (mss_last_error): the code's sentence "
      "(mss_result_string) and, in parentheses, what was refused with its value.");
  py::handle err(g_exc[MSS_KIND_ERROR]);
  g_exc[MSS_KIND_VALUE] = new_exception(m, "BadValueError", py::make_tuple(err, py::handle(PyExc_ValueError)),
                              "A value was rejected: NaN or infinity, a bad mass, radius, step, stiffness, "
                              "walls or integrator, a self or duplicate spring, or an invalid state written "
                              "through a view. Also a ValueError.");
  g_exc[MSS_KIND_INDEX] = new_exception(m, "BadIndexError", py::make_tuple(err, py::handle(PyExc_IndexError)),
                              "A particle or spring index is out of range. Also an IndexError.");
  g_exc[MSS_KIND_CAPACITY] = new_exception(m, "CapacityError", py::make_tuple(err),
                                 "The world is full: its capacity is fixed at creation; create it larger.");
  g_exc[MSS_KIND_UNSTABLE] = new_exception(m, "UnstableError", py::make_tuple(err),
                                 "A step went unstable (or no allowed sub-step count is stable); the state from "
                                 "before the step was kept. Use more sub-steps or a smaller dt.");
  g_exc[MSS_KIND_STATE] = new_exception(m, "StateError", py::make_tuple(err, py::handle(PyExc_RuntimeError)),
                              "A call came in the wrong order: undo before backup, a drag call with no drag, "
                              "or an edit while dragging. Also a RuntimeError.");
  g_exc[MSS_KIND_MEMORY] = new_exception(m, "OutOfMemoryError", py::make_tuple(err, py::handle(PyExc_MemoryError)),
                               "The C library could not allocate the world. Also a MemoryError.");
  g_exc[MSS_KIND_FILE_FORMAT] = new_exception(m, "SceneFormatError", py::make_tuple(err, py::handle(PyExc_ValueError)),
                                    "A scene file is not valid (truncated, unknown version, bad syntax, absurd "
                                    "sizes); the message names the file and the line. Also a ValueError. A bad "
                                    "value on a line (NaN, a negative mass, a bad spring end) raises "
                                    "BadValueError or BadIndexError with the same kind of message.");
  g_exc[MSS_KIND_FILE_IO] = new_exception(m, "SceneFileError", py::make_tuple(err, py::handle(PyExc_OSError)),
                                "A scene file could not be opened, read, written or renamed; the message says "
                                "which and why. Also an OSError.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const MssError& e) {
      set_python_error(e);
    }
  });

  m.def(
      "last_error", [] { return std::string(mss_last_error()); },
      "The C library's message of this thread's last failed call (mss_last_error): the text of the "
      "exception it raised. '' before the first failure; a success leaves it as it was.");
  m.def("result_message", [](Integer code) { return std::string(mss_result_string(static_cast<mss_result>(code.value))); },
        py::arg("code"), "The C library's message for status code `code` (mss_result_string).");
}

}  // namespace mss_py

/* SPDX-License-Identifier: MIT */
/* libmss: a small, fast, exact 2D mass-spring simulation library.
 *
 * base.h: export macro, version, and the status codes every public function
 * returns. The full list of codes and their messages lives in one table
 * (MSS_RESULT_TABLE below); mss_result_string() turns a code into its message.
 */
#ifndef MSS_BASE_H
#define MSS_BASE_H

#if defined(MSS_SHARED) && defined(_WIN32)
#  if defined(MSS_BUILDING)
#    define MSS_API __declspec(dllexport)
#  else
#    define MSS_API __declspec(dllimport)
#  endif
#elif defined(MSS_SHARED) && defined(__GNUC__)
#  define MSS_API __attribute__((visibility("default")))
#else
#  define MSS_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The library's version, written here alone: CMakeLists.txt's project(),
 * the Python package's metadata (pyproject.toml), the Debian package and
 * mss_version_string() read it from these three lines; the CHANGELOG's top
 * entry names it (tests/python/test_version.py checks them all). */
#define MSS_VERSION_MAJOR 0
#define MSS_VERSION_MINOR 3
#define MSS_VERSION_PATCH 0
#define MSS_VERSION_STR_(x) #x
#define MSS_VERSION_XSTR_(x) MSS_VERSION_STR_(x)
/* "MAJOR.MINOR.PATCH", a string literal */
#define MSS_VERSION \
  MSS_VERSION_XSTR_(MSS_VERSION_MAJOR) "." MSS_VERSION_XSTR_(MSS_VERSION_MINOR) "." MSS_VERSION_XSTR_(MSS_VERSION_PATCH)

/* What kind of failure a code is: the class a binding raises for it (Python:
 * BadValueError, BadIndexError, CapacityError, UnstableError, StateError,
 * OutOfMemoryError, SceneFormatError, SceneFileError; MSS_KIND_ERROR, the
 * base class: a NULL argument, which is a binding's own bug, and an
 * interrupted step, which a binding reports its own way). */
typedef enum mss_result_kind {
  MSS_KIND_OK = 0,
  MSS_KIND_ERROR,
  MSS_KIND_VALUE,
  MSS_KIND_INDEX,
  MSS_KIND_CAPACITY,
  MSS_KIND_UNSTABLE,
  MSS_KIND_STATE,
  MSS_KIND_MEMORY,
  MSS_KIND_FILE_FORMAT,
  MSS_KIND_FILE_IO,
  MSS_KIND_COUNT_
} mss_result_kind;

/* X-macro: code, value, kind, message. One place lists every error, its
 * kind and its text. */
#define MSS_RESULT_TABLE(X) \
  X(MSS_OK,                 0, MSS_KIND_OK, "success") \
  X(MSS_ERR_NULL,           1, MSS_KIND_ERROR, "a required pointer argument is NULL") \
  X(MSS_ERR_NOT_FINITE,     2, MSS_KIND_VALUE, "a value is NaN or infinite; pass finite numbers") \
  X(MSS_ERR_BAD_MASS,       3, MSS_KIND_VALUE, "mass must be finite and greater than zero, with a finite inverse (no subnormal masses)") \
  X(MSS_ERR_BAD_RADIUS,     4, MSS_KIND_VALUE, "radius must be finite and zero or greater") \
  X(MSS_ERR_BAD_VALUE,      5, MSS_KIND_VALUE, "a parameter is out of its allowed range") \
  X(MSS_ERR_BAD_INDEX,      6, MSS_KIND_INDEX, "particle or spring index is out of range") \
  X(MSS_ERR_SELF_SPRING,    7, MSS_KIND_VALUE, "a spring must join two different particles") \
  X(MSS_ERR_DUPLICATE,      8, MSS_KIND_VALUE, "a spring already joins these two particles") \
  X(MSS_ERR_FULL,           9, MSS_KIND_CAPACITY, "the world is full: create it with a larger capacity") \
  X(MSS_ERR_BAD_STEP,      10, MSS_KIND_VALUE, "dt must be finite and > 0, and substeps from 1 to MSS_MAX_SUBSTEPS") \
  X(MSS_ERR_UNSTABLE,      11, MSS_KIND_UNSTABLE, "the step went unstable (non-finite or runaway energy); the state before the step was restored") \
  X(MSS_ERR_NO_BACKUP,     12, MSS_KIND_STATE, "no backup to restore: call backup (B) before restore_backup (U); undo is the edit history's") \
  X(MSS_ERR_NO_DRAG,       13, MSS_KIND_STATE, "no drag is in progress: begin a drag first") \
  X(MSS_ERR_DRAG_ACTIVE,   14, MSS_KIND_STATE, "a drag is in progress: end the drag before editing the scene") \
  X(MSS_ERR_NO_MEMORY,     15, MSS_KIND_MEMORY, "out of memory") \
  X(MSS_ERR_BAD_INTEGRATOR,16, MSS_KIND_VALUE, "unknown integrator") \
  X(MSS_ERR_BAD_WALLS,     17, MSS_KIND_VALUE, "walls need finite bounds with xmin < xmax and ymin < ymax") \
  X(MSS_ERR_BAD_STATE,     18, MSS_KIND_VALUE, "the world state holds an invalid value (NaN, infinity, or a bad mass or radius written through a state array); fix it before stepping") \
  X(MSS_ERR_SUBSTEP_CAP,   19, MSS_KIND_UNSTABLE, "no sub-step count within the cap keeps the step below the stable limit") \
  X(MSS_ERR_DRAG_ANCHOR,   20, MSS_KIND_STATE, "the drag anchor particle cannot be edited; end the drag first") \
  X(MSS_ERR_ZERO_LENGTH,   21, MSS_KIND_VALUE, "a spring with derived stiffness K / l needs a rest length > 0; give it an explicit stiffness") \
  X(MSS_ERR_FILE_IO,       22, MSS_KIND_FILE_IO, "a scene file could not be opened, read, written or renamed; the error text says which file and why") \
  X(MSS_ERR_FILE_FORMAT,   23, MSS_KIND_FILE_FORMAT, "the scene file is not a valid libmss scene; the error text names the line and what is wrong") \
  X(MSS_ERR_NO_UNDO,       24, MSS_KIND_STATE, "there is no recorded edit to undo") \
  X(MSS_ERR_NO_REDO,       25, MSS_KIND_STATE, "there is no undone edit to redo: a new edit clears the redo steps") \
  X(MSS_ERR_HISTORY_BOUND, 26, MSS_KIND_STATE, "the scene is too large for the edit history's memory bound; raise it with mss_world_set_history_limits") \
  X(MSS_ERR_NOT_CONVERGED, 27, MSS_KIND_UNSTABLE, "the implicit solver did not converge within its iteration cap; the state before the step was restored: use more sub-steps") \
  X(MSS_ERR_INTERRUPTED,   28, MSS_KIND_ERROR, "the step was interrupted by its interrupt callback; the world holds the state of the last whole sub-step") \
  X(MSS_ERR_BUSY,          29, MSS_KIND_STATE, "the world is in the middle of another call made on this thread (a signal handler or callback run by that call); call it after that call returns")

typedef enum mss_result {
#define MSS_RESULT_ENUM_(name, value, kind, text) name = value,
  MSS_RESULT_TABLE(MSS_RESULT_ENUM_)
#undef MSS_RESULT_ENUM_
  MSS_RESULT_COUNT_
} mss_result;

/* The kind of a status code (the table's column); MSS_KIND_ERROR for a value
 * outside the table. Thread safe. */
MSS_API mss_result_kind mss_result_kind_of(mss_result code);

/* The message of a status code: a full sentence, never NULL ("unknown status
 * code" for a value outside the table). */
MSS_API const char* mss_result_string(mss_result code);

/* Messages that name the value. Every call that fails writes a sentence
 * into a buffer of the calling thread: the code's message (mss_result_string)
 * and, in parentheses, what was refused with its value, such as "particle or
 * spring index is out of range (particle 7: the world has 5, numbered from
 * 0)" or "a parameter is out of its allowed range (restitution 2 is outside
 * [0, 1])"; a refusal with no value to name (a NULL pointer, a drag in
 * progress, out of memory) gives the sentence alone. mss_last_error()
 * returns this thread's message of its last failed call, of any function,
 * with or without a world (creation, loading, the settings table): read it
 * right after the call. A successful call leaves it as it was (as errno);
 * it is "" before the thread's first failure. Never NULL, at most
 * MSS_ERROR_MESSAGE_MAX bytes with the NUL (longer text is cut). The
 * buffer is thread-local (C11 _Thread_local, __thread or
 * __declspec(thread)); a library built with MSS_NO_THREAD_LOCAL defined, or
 * by a compiler with none of these, shares one buffer between threads, and
 * then only mss_world_last_error() (mss.h) is exact while threads fail at
 * once. The pointer stays valid for the thread's life. */
#define MSS_ERROR_MESSAGE_MAX 1024
MSS_API const char* mss_last_error(void);

/* The library's version as "MAJOR.MINOR.PATCH". */
MSS_API const char* mss_version_string(void);

#ifdef __cplusplus
}
#endif

#endif /* MSS_BASE_H */

/* SPDX-License-Identifier: MIT */
/* Error messages: the one place a refusal is worded and stored. Every
 * `return MSS_ERR_...` of the library goes through mss__refuse (or a helper
 * below that calls it), which writes "<the code's sentence> (<what was
 * refused, with its value>)" into the calling thread's buffer
 * (mss_last_error) and, for a call on a world, into that world's
 * (mss_world_last_error). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "world_internal.h"

/* The thread's buffer: C99 has no thread_local; C11's _Thread_local, GCC's
 * and clang's __thread, or MSVC's __declspec(thread). Without any of them
 * (MSS_NO_THREAD_LOCAL) one buffer is shared by every thread, so a message
 * of another thread's failure may replace this thread's (base.h). */
#if defined(MSS_NO_THREAD_LOCAL)
#  define MSS__THREAD_LOCAL
#elif defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L && !defined(__STDC_NO_THREADS__)
#  define MSS__THREAD_LOCAL _Thread_local
#elif defined(__GNUC__) || defined(__clang__)
#  define MSS__THREAD_LOCAL __thread
#elif defined(_MSC_VER)
#  define MSS__THREAD_LOCAL __declspec(thread)
#else
#  define MSS__THREAD_LOCAL
#endif

static MSS__THREAD_LOCAL char mss__thread_error[MSS_ERROR_MESSAGE_MAX];
static MSS__THREAD_LOCAL char mss__thread_detail[MSS_ERROR_MESSAGE_MAX]; /* the part in parentheses */

const char* mss_last_error(void) { return mss__thread_error; }

const char* mss_world_last_error(const mss_world* w) { return w ? w->last_error : mss__thread_error; }

mss_result mss__refuse(mss_world* w, mss_result code, const char* fmt, ...) {
  char detail[MSS_ERROR_MESSAGE_MAX];
  detail[0] = '\0';
  if (fmt) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(detail, sizeof detail, fmt, ap);
    va_end(ap);
  }
  memcpy(mss__thread_detail, detail, sizeof detail);
  /* a message longer than the buffer is cut (the return value says so) */
  if (snprintf(mss__thread_error, sizeof mss__thread_error, detail[0] ? "%s (%s)" : "%s", mss_result_string(code),
               detail) >= (int)sizeof mss__thread_error) {
    mss__thread_error[sizeof mss__thread_error - 1] = '\0';
  }
  if (w) memcpy(w->last_error, mss__thread_error, sizeof w->last_error);
  return code;
}

mss_result mss__refused(mss_world* w, mss_result code) {
  if (w && code != MSS_OK) memcpy(w->last_error, mss__thread_error, sizeof w->last_error);
  return code;
}

mss_result mss__refuse_index(mss_world* w, const char* what, long long i, long long count) {
  return mss__refuse(w, MSS_ERR_BAD_INDEX, "%s %lld: the world has %lld, numbered from 0", what, i, count);
}

const char* mss__last_detail(void) { return mss__thread_detail; }

const char* mss__num(char* buf, size_t size, double v) {
  mss__format_number(buf, size, v);
  return buf;
}

mss_result mss__refuse_full(mss_world* w, const char* what, long long count, long long capacity) {
  return mss__refuse(w, MSS_ERR_FULL, "%lld %s would not fit: the capacity is %lld", count, what, capacity);
}

mss_result mss__refuse_spring_energy(mss_world* w, long spring, double k) {
  char a[32];
  return mss__refuse(w, MSS_ERR_BAD_VALUE, "spring %ld: k %s: its energy in the box, k (D + l)^2, overflows", spring,
                     MSS__NUM(a, k));
}

mss_result mss__refuse_batch(mss_world* w, const char* what, long long n) {
  return mss__refuse(w, MSS_ERR_BAD_VALUE, "a batch of %lld %s: the count must be >= 0", n, what);
}

mss_result mss__refuse_step(mss_world* w, mss_result code, double dt, long substeps) {
  char t[32];
  const mss_solver_info* s = w ? &w->solver : NULL;
  if (code == MSS_ERR_BAD_STEP) {
    return mss__refuse(w, code, "dt %s, substeps %ld; MSS_MAX_SUBSTEPS is %d", MSS__NUM(t, dt), substeps, MSS_MAX_SUBSTEPS);
  }
  if (code == MSS_ERR_NOT_CONVERGED && s) {
    char r[32];
    return mss__refuse(w, code, "dt %s in %ld sub-steps: residual %s after %ld iterations (the cap)", MSS__NUM(t, dt),
                       substeps, MSS__NUM(r, s->residual), (long)s->iterations);
  }
  return mss__refuse(w, code, "dt %s in %ld sub-steps", MSS__NUM(t, dt), substeps);
}

mss_result mss__refuse_auto(mss_world* w, mss_result code, double dt, double safety, long max_substeps, double hmax) {
  char a[32], b[32], c[32];
  if (code == MSS_ERR_SUBSTEP_CAP) {
    return mss__refuse(w, code, "dt %s needs sub-steps of at most %s s, more than max_substeps %ld", MSS__NUM(a, dt),
                       MSS__NUM(b, hmax), max_substeps);
  }
  return mss__refuse(w, code, "dt %s, safety %s, max_substeps %ld: dt finite and > 0, safety in (0, 1], max_substeps in [1, %d]",
                     MSS__NUM(a, dt), MSS__NUM(c, safety), max_substeps, MSS_MAX_SUBSTEPS);
}

mss_result mss__refuse_text(mss_world* w, mss_result code, const char* why, char* err, size_t err_size) {
  if (code == MSS_OK) return code;
  if (err && err_size > 0) snprintf(err, err_size, "%s", why);
  return mss__refuse(w, code, why[0] ? "%s" : NULL, why);
}

long mss__unstable_cure(double dt, long substeps, double hmax) {
  double need;
  if (!(hmax > 0.0)) return 0;
  need = mss__finite(hmax) ? ceil(dt / (MSS_AUTO_SAFETY_DEFAULT * hmax)) : 1.0;
  if (need < 2.0 * (double)substeps) need = 2.0 * (double)substeps;
  return need > (double)MSS_MAX_SUBSTEPS ? MSS_MAX_SUBSTEPS : (long)need;
}

mss_result mss__refuse_unstable(mss_world* w, double dt, long substeps, double ratio) {
  char t[32], h[32], hm[32], what[256], cure[256];
  const double hmax = mss_world_max_stable_dt(w);
  const long n = mss__unstable_cure(dt, substeps, hmax);
  if (ratio < 0.0) {
    snprintf(what, sizeof what, "the state went non-finite");
  } else {
    snprintf(what, sizeof what, "the energy guard: the energy above the lowest reachable potential rose to %.3g times its reference, over the factor %g",
             ratio, w->guard_factor);
  }
  if (n > 0) {
    snprintf(cure, sizeof cure, "use mss_world_step_auto (Python: substeps='auto') or at least %ld sub-steps", n);
  } else {
    snprintf(cure, sizeof cure, "no sub-step is stable for this integrator here: add damping or use another integrator");
  }
  return mss__refuse(w, MSS_ERR_UNSTABLE, "dt %s in %ld sub-steps: %s; the sub-step is %s s, the largest stable sub-step %s s (mss_world_max_stable_dt, a linear estimate at the state before the step); %s",
                     MSS__NUM(t, dt), substeps, what, MSS__NUM(h, dt / (double)substeps), MSS__NUM(hm, hmax), cure);
}

mss_result mss__refuse_interrupted(mss_world* w, double dt, long done, long substeps) {
  char t[32];
  return mss__refuse(w, MSS_ERR_INTERRUPTED, "after sub-step %ld of %ld of a step of dt %s", done, substeps, MSS__NUM(t, dt));
}

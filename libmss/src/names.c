/* Names: status codes (from the table in base.h), integrators, the version. */
#include <string.h>
#include "world_internal.h"

const char* mss_result_string(mss_result code) {
  switch (code) {
#define MSS_RESULT_CASE_(name, value, text) case name: return text;
    MSS_RESULT_TABLE(MSS_RESULT_CASE_)
#undef MSS_RESULT_CASE_
    default: break;
  }
  return "unknown status code";
}

const char* mss_result_name(mss_result code) {
  switch (code) {
#define MSS_RESULT_NAME_(name, value, text) case name: return #name;
    MSS_RESULT_TABLE(MSS_RESULT_NAME_)
#undef MSS_RESULT_NAME_
    default: break;
  }
  return "MSS_UNKNOWN";
}

/* Indexed by mss_integrator. */
static const char* const mss__integrator_names[MSS_INTEGRATOR_COUNT_] = {"euler", "semi_implicit", "verlet",
                                                                        "implicit", "rk4"};

const char* mss_integrator_name(mss_integrator integrator) {
  if ((int)integrator < 0 || (int)integrator >= (int)MSS_INTEGRATOR_COUNT_) return NULL;
  return mss__integrator_names[integrator];
}

mss_result mss_integrator_from_name(const char* name, mss_integrator* out) {
  int i;
  if (!name || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  for (i = 0; i < (int)MSS_INTEGRATOR_COUNT_; i++) {
    if (strcmp(name, mss__integrator_names[i]) == 0) {
      *out = (mss_integrator)i;
      return MSS_OK;
    }
  }
  if (strcmp(name, "modified_euler") == 0) { /* the specification's name */
    *out = MSS_SEMI_IMPLICIT;
    return MSS_OK;
  }
  return mss__refuse(NULL, MSS_ERR_BAD_INTEGRATOR, "'%.40s' (" MSS__INTEGRATOR_CHOICES ")", name);
}

#define MSS_STR_(x) #x
#define MSS_XSTR_(x) MSS_STR_(x)

const char* mss_version_string(void) {
  return MSS_XSTR_(MSS_VERSION_MAJOR) "." MSS_XSTR_(MSS_VERSION_MINOR) "." MSS_XSTR_(MSS_VERSION_PATCH);
}

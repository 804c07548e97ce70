/* Status codes and their messages, from the single table in base.h. */
#include "mss/base.h"

const char* mss_result_string(mss_result code) {
  switch (code) {
#define MSS_RESULT_CASE_(name, value, text) case name: return text;
    MSS_RESULT_TABLE(MSS_RESULT_CASE_)
#undef MSS_RESULT_CASE_
    default: break;
  }
  return "unknown status code";
}

#define MSS_STR_(x) #x
#define MSS_XSTR_(x) MSS_STR_(x)

const char* mss_version_string(void) {
  return MSS_XSTR_(MSS_VERSION_MAJOR) "." MSS_XSTR_(MSS_VERSION_MINOR) "." MSS_XSTR_(MSS_VERSION_PATCH);
}

/* SPDX-License-Identifier: MIT */
/* Names: status codes (from the table in base.h), integrators, the version. */
#include <stdio.h>
#include <string.h>
#include "world_internal.h"

const char* const mss__obstacle_kind_names[MSS_OBSTACLE_KIND_COUNT_] = {"segment", "circle", "box"};

const char* mss_result_string(mss_result code) {
  switch (code) {
#define MSS_RESULT_CASE_(name, value, kind, text) case name: return text;
    MSS_RESULT_TABLE(MSS_RESULT_CASE_)
#undef MSS_RESULT_CASE_
    default: break;
  }
  return "unknown status code";
}

mss_result_kind mss_result_kind_of(mss_result code) {
  switch (code) {
#define MSS_RESULT_KIND_(name, value, kind, text) case name: return kind;
    MSS_RESULT_TABLE(MSS_RESULT_KIND_)
#undef MSS_RESULT_KIND_
    default: break;
  }
  return MSS_KIND_ERROR;
}

const char* mss_result_name(mss_result code) {
  switch (code) {
#define MSS_RESULT_NAME_(name, value, kind, text) case name: return #name;
    MSS_RESULT_TABLE(MSS_RESULT_NAME_)
#undef MSS_RESULT_NAME_
    default: break;
  }
  return "MSS_UNKNOWN";
}

/* The names of each enumeration of the settings table, indexed by its value:
 * one table per enum, shared by the settings rows (mss_setting_info.names),
 * the scene file and the bindings. */
const char* const mss__integrator_names[MSS_INTEGRATOR_COUNT_] = {"euler", "semi_implicit", "verlet", "implicit",
                                                                  "rk4"};
const char* const mss__wall_contact_names[MSS_WALL_CONTACT_COUNT_] = {"clamp", "exact"};

const char* mss_setting_value_name(const mss_setting_info* row, int32_t value) {
  if (!row || !row->names || value < 0 || value >= row->name_count) return NULL;
  return row->names[value];
}

const char* mss__choices(const mss_setting_info* row, char* buf, size_t size) {
  size_t used = 0;
  int32_t i;
  buf[0] = '\0';
  for (i = 0; i < row->name_count && used + 1 < size; i++) {
    const int n = snprintf(buf + used, size - used, "%s%s", i ? ", " : "", row->names[i]);
    if (n < 0) break;
    used += (size_t)n;
  }
  return buf;
}

mss_result mss_setting_value_from_name(const mss_setting_info* row, const char* name, int32_t* out) {
  int32_t i;
  char choices[256];
  if (!row || !name || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  if (!row->names) return mss__refuse(NULL, MSS_ERR_BAD_VALUE, "%s is not an enumerated setting", row->name);
  for (i = 0; i < row->name_count; i++) {
    if (strcmp(name, row->names[i]) == 0) {
      *out = i;
      return MSS_OK;
    }
  }
  if (row->alias && strcmp(name, row->alias) == 0) { /* the table's other name (the specification's modified_euler) */
    *out = row->alias_value;
    return MSS_OK;
  }
  return mss__refuse(NULL, row->id == MSS_SETTING_ID_integrator ? MSS_ERR_BAD_INTEGRATOR : MSS_ERR_BAD_VALUE,
                     "%s '%.40s' (%s)", row->name, name, mss__choices(row, choices, sizeof choices));
}

const char* mss_integrator_name(mss_integrator integrator) {
  return mss_setting_value_name(mss_setting_at(MSS_SETTING_ID_integrator), (int32_t)integrator);
}

mss_result mss_integrator_from_name(const char* name, mss_integrator* out) {
  int32_t v = 0;
  mss_result r;
  if (!name || !out) return mss__refuse(NULL, MSS_ERR_NULL, NULL);
  r = mss_setting_value_from_name(mss_setting_at(MSS_SETTING_ID_integrator), name, &v);
  if (r == MSS_OK) *out = (mss_integrator)v;
  return r;
}


const char* mss_version_string(void) {
  return MSS_VERSION;
}

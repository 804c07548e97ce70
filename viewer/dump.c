/* SPDX-License-Identifier: MIT */
/* dump: JSON state dump (see dump.h). */
#include "dump.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hud.h"
#include "out_file.h"
#include "panel.h"

static void put_double(FILE* f, double v) {
  if (isfinite(v)) {
    fprintf(f, "%.17g", v);
  } else {
    fputs("null", f);
  }
}

static void put_pairs(FILE* f, const double* v, int32_t n) {
  int32_t i;
  fputc('[', f);
  for (i = 0; i < n; ++i) {
    if (i) fputc(',', f);
    fputc('[', f);
    put_double(f, v[2 * i]);
    fputc(',', f);
    put_double(f, v[2 * i + 1]);
    fputc(']', f);
  }
  fputc(']', f);
}

static const char* json_bool(int b) { return b ? "true" : "false"; }

/* Text we write ourselves (names, the HUD line) has no quotes or control
 * characters except what this escapes. */
static void put_string(FILE* f, const char* s) {
  fputc('"', f);
  for (; *s; ++s) {
    if (*s == '"' || *s == '\\') fputc('\\', f);
    if ((unsigned char)*s >= 0x20) fputc(*s, f);
  }
  fputc('"', f);
}

/* "world": every row of the library's settings table, by its name. */
static void put_settings(FILE* f, const mss_world_def* def) {
  int32_t i, k;
  fputs("\"world\": {", f);
  for (i = 0; i < mss_setting_count(); ++i) {
    const mss_setting_info* s = mss_setting_at(i);
    double v[4];
    mss_def_get_setting(def, i, v);
    fprintf(f, "%s\"%s\": ", i ? ", " : "", s->name);
    if (s->names) {
      /* an enumeration (the integrator, the wall contact): by its name */
      put_string(f, mss_setting_value_name(s, (int32_t)v[0]));
      continue;
    }
    switch (s->kind) {
      case MSS_SETTING_INT32: fprintf(f, "%ld", (long)v[0]); break;
      case MSS_SETTING_BOOL: fputs(json_bool(v[0] != 0.0), f); break;
      case MSS_SETTING_DOUBLE: put_double(f, v[0]); break;
      default:
        fputc('[', f);
        for (k = 0; k < s->count; ++k) {
          if (k) fputc(',', f);
          put_double(f, v[k]);
        }
        fputc(']', f);
        break;
    }
  }
  fputs("},\n", f);
}

/* "obstacles": [{"kind", "geometry"}, ...], the obstacle tool and
 * selection, and the last sub-step's contacts. */
static void put_obstacles(FILE* f, const app* a) {
  const int32_t n = mss_world_obstacle_count(a->world);
  const uint8_t* kinds = mss_world_obstacle_kinds(a->world);
  const double* g = mss_world_obstacle_geometry(a->world);
  mss_contact_info c;
  int32_t i;
  int k;
  fprintf(f, "\"obstacle_count\": %d,\n\"obstacles\": [", (int)n);
  for (i = 0; i < n; ++i) {
    fprintf(f, "%s{\"kind\": ", i ? ", " : "");
    put_string(f, app_obstacle_kind_name(kinds[i]));
    fputs(", \"geometry\": [", f);
    for (k = 0; k < MSS_OBSTACLE_GEOMETRY; ++k) {
      if (k) fputc(',', f);
      put_double(f, g[(size_t)i * MSS_OBSTACLE_GEOMETRY + k]);
    }
    fputs("]}", f);
  }
  fputs("],\n\"obstacle_shape\": ", f);
  put_string(f, app_obstacle_kind_name(a->new_shape));
  fprintf(f, ",\n\"selected_obstacle\": %d,\n\"hovered_obstacle\": %d,\n\"drawing\": %s,\n",
          (int)a->obstacle_selected, (int)app_hovered_obstacle(a), json_bool(a->drawing));
  if (mss_world_contact_info(a->world, &c) != MSS_OK) memset(&c, 0, sizeof c);
  fprintf(f, "\"contacts\": {\"particle_pairs\": %lld, \"obstacle_hits\": %lld, \"swept\": %lld, \"max_overlap\": ",
          (long long)c.particle_pairs, (long long)c.obstacle_hits, (long long)c.swept);
  put_double(f, c.max_overlap);
  fputs("},\n", f);
}

int dump_state(const app* a, const char* path, char* err, size_t err_size) {
  mss_world* w = a->world;
  int32_t np = mss_world_particle_count(w);
  int32_t ns = mss_world_spring_count(w);
  const int32_t* ends = mss_world_spring_ends(w);
  const double* rest = mss_world_rest_lengths(w);
  const double* k = mss_world_stiffnesses(w);
  const uint8_t* nailed = mss_world_nailed_const(w);
  const double* radius = mss_world_radii_const(w);
  mss_world_def def;
  mss_energy e;
  char hud[HUD_LINE_LEN];
  int32_t i;
  out_file o;
  FILE* f;
  if (out_file_open(&o, path, err, err_size) != 0) return -1;
  f = o.f;
  mss_world_get_def(w, &def);
  if (mss_world_energy(w, &e) != MSS_OK) e.kinetic = e.gravity = e.spring = e.total = NAN;
  hud_status_line(a, hud, sizeof hud);

  fprintf(f, "{\n\"frame\": %ld,\n\"time\": ", a->frame);
  put_double(f, app_sim_time(a));
  fprintf(f, ",\n\"scene\": ");
  put_string(f, a->scene_label);
  fprintf(f, ",\n\"particle_count\": %d,\n\"spring_count\": %d,\n\"positions\": ", (int)np, (int)ns);
  put_pairs(f, mss_world_positions_const(w), np);
  fputs(",\n\"velocities\": ", f);
  put_pairs(f, mss_world_velocities_const(w), np);
  fputs(",\n\"radii\": [", f);
  for (i = 0; i < np; ++i) {
    if (i) fputc(',', f);
    put_double(f, radius[i]);
  }
  fputs("],\n\"nailed\": [", f);
  for (i = 0; i < np; ++i) fprintf(f, "%s%d", i ? "," : "", nailed[i] ? 1 : 0);
  fputs("],\n\"groups\": [", f);
  for (i = 0; i < np; ++i) fprintf(f, "%s%d", i ? "," : "", (int)mss_world_groups_const(w)[i]);
  fputs("],\n\"springs\": [", f);
  for (i = 0; i < ns; ++i) {
    fprintf(f, "%s[%d,%d,", i ? "," : "", (int)ends[2 * i], (int)ends[2 * i + 1]);
    put_double(f, rest[i]);
    fputc(',', f);
    put_double(f, k[i]);
    fputc(']', f);
  }
  fputs("],\n\"K\": ", f);
  put_double(f, def.stiffness);
  fprintf(f, ",\n\"substeps\": %d,\n\"auto_substeps\": %s,\n\"substeps_used\": %d,\n", (int)def.substeps,
          json_bool(def.auto_substeps), a->substeps_used);
  fputs("\"substep_h\": ", f);
  put_double(f, app_substep_h(a));
  fputs(",\n\"mode\": ", f);
  put_string(f, app_mode_name(a->mode));
  fprintf(f,
          ",\n\"flags\": {\"point_damping\": %s, \"spring_damping\": %s, \"gravity\": %s, \"paused\": %s, "
          "\"help\": %s, \"energy_guard\": %g},\n",
          json_bool(def.point_damping != 0.0), json_bool(def.spring_damping != 0.0),
          json_bool(def.gravity[0] != 0.0 || def.gravity[1] != 0.0), json_bool(a->paused), json_bool(a->show_help),
          a->energy_guard);
  {
    /* the map from metres to pixels, so tests find what they look for */
    const view_rect b = view_box(&a->view), p = view_panel(&a->view);
    fprintf(f, "\"view\": {\"box\": [%d, %d, %d, %d], \"panel\": [%d, %d, %d, %d], \"zoom\": ", b.x, b.y, b.w, b.h,
            p.x, p.y, p.w, p.h);
    put_double(f, a->view.zoom);
    fputs(", \"centre\": [", f);
    put_double(f, a->view.cx);
    fputc(',', f);
    put_double(f, a->view.cy);
    fputs("], \"scale\": ", f);
    put_double(f, view_scale(&a->view));
    fputs("},\n\"new_particle\": {\"mass\": ", f);
    put_double(f, a->new_mass);
    fputs(", \"radius\": ", f);
    put_double(f, a->new_radius);
    fprintf(f, ", \"auto_attach\": %s, \"link_radius\": ", json_bool(a->auto_attach));
    put_double(f, a->link_radius);
    fprintf(f, "},\n\"save_prompt\": %s,\n\"scene_browser\": {\"dir\": ", json_bool(a->save_prompt));
    put_string(f, a->scenes.dir);
    fputs(", \"entries\": [", f);
    for (i = 0; i < browser_entries(&a->scenes); ++i) {
      if (i) fputs(", ", f);
      put_string(f, browser_label(&a->scenes, i));
    }
    fprintf(f, "], \"selected\": %d},\n", a->scenes.selected);
    panel_dump(f, a);
  }
  put_settings(f, &def);
  fprintf(f, "\"window\": {\"width\": %d, \"height\": %d},\n", a->view.width, a->view.height);
  fputs("\"last_status\": ", f);
  put_string(f, mss_result_name(a->last_status));
  fprintf(f, ",\n\"last_status_code\": %d,\n\"unstable\": %s,\n\"stability_warning\": %s,\n",
          (int)a->last_status, json_bool(a->last_status == MSS_ERR_UNSTABLE),
          json_bool(app_stability_warning(a)));
  fputs("\"last_edit\": ", f);
  put_string(f, mss_result_name(a->last_edit));
  fputs(",\n\"max_stable_dt\": ", f);
  put_double(f, mss_world_max_stable_dt(w));
  fputs(",\n\"omega_max\": ", f);
  put_double(f, mss_world_omega_max(w));
  fputs(",\n\"energy\": {\"kinetic\": ", f);
  put_double(f, e.kinetic);
  fputs(", \"gravity\": ", f);
  put_double(f, e.gravity);
  fputs(", \"spring\": ", f);
  put_double(f, e.spring);
  fputs(", \"total\": ", f);
  put_double(f, e.total);
  fputs("},\n\"selection\": [", f);
  for (i = 0; i < a->selection_count; ++i) fprintf(f, "%s%d", i ? "," : "", (int)a->selection[i]);
  fprintf(f, "],\n\"drag_target\": %d,\n\"has_backup\": %s,\n\"inside_walls\": %s,\n",
          (int)mss_world_drag_target(w), json_bool(mss_world_has_backup(w)),
          json_bool(mss_world_inside_walls(w)));
  {
    mss_history_info h;
    mss_world_history_info(w, &h);
    fprintf(f, "\"undo_levels\": %d,\n\"redo_levels\": %d,\n\"scene_file\": ", (int)h.undo_levels,
            (int)h.redo_levels);
    put_string(f, a->scene_path);
    fputs(",\n", f);
  }
  put_obstacles(f, a);
  fprintf(f, "\"hash\": \"%016llx\",\n\"hud\": ", (unsigned long long)mss_world_hash(w));
  put_string(f, hud);
  hud_warning_line(a, hud, sizeof hud);
  fputs(",\n\"hud_warning\": ", f);
  put_string(f, hud);
  fputs(",\n\"message\": ", f);
  put_string(f, a->message);
  fputs("\n}\n", f);
  return out_file_commit(&o, path, ferror(f), err, err_size);
}

// SPDX-License-Identifier: MIT
// panel: the parameter panel with Dear ImGui (see panel.h).
#include "panel.h"

#include <imgui.h>
#include <imgui_impl_sdlrenderer.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct widget_rect {
  std::string label;
  int x, y, w, h;
};

struct panel_state {
  bool ready = false;
  SDL_Renderer* renderer = nullptr;
  // input, from the events' own fields (never SDL_GetMouseState)
  float mouse_x = -1.0f, mouse_y = -1.0f;
  bool down[3] = {false, false, false};
  bool pressed[3] = {false, false, false}; // latched until the next frame, so a click within one frame counts
  bool held[3] = {false, false, false};    // a release waits one frame, so the UI sees where it happened
  float wheel = 0.0f;
  // keys: down now, and latched until the next frame (a key pressed and released between two
  // frames, as a script sends it, still counts); the modifiers likewise
  bool key_down[512] = {};
  bool key_pressed[512] = {};
  Uint16 mod = 0, mod_pressed = 0;
  bool double_click = false;               // a left double click: the frame sees Ctrl held (a slider types)
  bool captured = false;                   // a press on the panel: its drag and release are the panel's too
  bool built = false;                      // a frame was built and rendered
  char save_buf[1024] = "";                // the save-as field's text (the app's save_name prefills it)
  int focus_settling = 0;                  // frames until the field asked to take the keyboard has it
  std::vector<widget_rect> widgets;
};

panel_state P;

int button_index(Uint8 b) {
  return b == SDL_BUTTON_LEFT ? 0 : b == SDL_BUTTON_RIGHT ? 1 : b == SDL_BUTTON_MIDDLE ? 2 : -1;
}

bool inside_panel(const app* a, int x, int y) {
  const view_rect r = view_panel(&a->view);
  return a->show_panel && r.w > 0 && x >= r.x && x < r.x + r.w && y >= r.y && y < r.y + r.h;
}

void remember(const char* label) {
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  P.widgets.push_back({label, (int)lo.x, (int)lo.y, (int)(hi.x - lo.x), (int)(hi.y - lo.y)});
}

// A labelled control's frame alone (a slider's track, a list's box), without its label.
void remember_frame(const char* label, float frame_width) {
  remember(label);
  P.widgets.back().w = (int)frame_width;
}

// ---- controls bound to the world's settings --------------------------------

// Every control bound to a setting is named by its row of the library's
// table (MSS_SETTING_ID_<name>): its value, range check, unit and widget name
// come from the row. A vector's first number is "<name>_x", its second the
// row's name.
std::string widget_name(const mss_setting_info* row, int part) {
  return std::string(row->name) + (row->count == 2 && part == 0 ? "_x" : "");
}

// `shown` and the row's unit, for the label.
std::string label_for(const mss_setting_info* row, const char* shown) {
  std::string label = shown;
  if (row->unit && row->unit[0]) label += std::string(" (") + row->unit + ")";
  return label;
}

// A slider over number `part` of setting `id` in the settings copy d, within
// [lo, hi] (inside the row's range): live while dragged, one edit at release.
void setting_slider(app* a, mss_world_def& d, mss_setting_id id, int part, const char* shown, double lo,
                    double hi, const char* fmt, bool log_scale) {
  const mss_setting_info* row = mss_setting_at(id);
  const std::string label = label_for(row, shown);
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
  if (log_scale) flags |= ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_NoRoundToFormat;
  mss_def_get_setting(&d, id, v);
  const float frame = ImGui::CalcItemWidth();
  const bool changed = ImGui::SliderScalar(label.c_str(), ImGuiDataType_Double, &v[part], &lo, &hi, fmt, flags);
  remember_frame(widget_name(row, part).c_str(), frame);
  if (changed && mss_def_set_setting(&d, id, v, nullptr, 0) == MSS_OK) app_preview_def(a, &d);
  if (ImGui::IsItemDeactivated()) app_commit_preview(a);
}

// A checkbox over the bool setting `id`: a click is one edit.
void setting_checkbox(app* a, mss_world_def& d, mss_setting_id id, const char* shown) {
  const mss_setting_info* row = mss_setting_at(id);
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  mss_def_get_setting(&d, id, v);
  bool on = v[0] != 0.0;
  if (ImGui::Checkbox(shown, &on)) {
    v[0] = on ? 1.0 : 0.0;
    if (mss_def_set_setting(&d, id, v, nullptr, 0) == MSS_OK) app_edit_def(a, &d);
  }
  remember(row->name);
}

// A slider over the whole-number setting `id`, over the row's own range (log scale): live
// while dragged, one edit at release.
void setting_int_slider(app* a, mss_world_def& d, mss_setting_id id, const char* shown) {
  const mss_setting_info* row = mss_setting_at(id);
  double v[4] = {0.0, 0.0, 0.0, 0.0};
  mss_def_get_setting(&d, id, v);
  int n = (int)v[0];
  const int lo = (int)row->min, hi = (int)row->max;
  const float frame = ImGui::CalcItemWidth();
  const bool changed = ImGui::SliderScalar(label_for(row, shown).c_str(), ImGuiDataType_S32, &n, &lo, &hi, "%d",
                                           ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic);
  remember_frame(row->name, frame);
  v[0] = (double)n;
  if (changed && mss_def_set_setting(&d, id, v, nullptr, 0) == MSS_OK) app_preview_def(a, &d);
  if (ImGui::IsItemDeactivated()) app_commit_preview(a);
}

// A switch that keeps its "on" value elsewhere (P, S, G): the key's command.
void switch_checkbox(app* a, const char* id, const char* shown, bool on, void (*toggle)(app*)) {
  bool v = on;
  if (ImGui::Checkbox(shown, &v)) toggle(a);
  remember(id);
}

// One radio button per value of an enumerated row (its names from the library's table),
// per_row to a line; a choice is one edit.
void enum_buttons(app* a, mss_world_def& d, mss_setting_id id, int per_row) {
  const mss_setting_info* row = mss_setting_at(id);
  const int32_t index = row->id;
  double now[4] = {0.0, 0.0, 0.0, 0.0};
  mss_def_get_setting(&d, index, now);
  int value = (int)now[0];
  for (int32_t i = 0; i < row->name_count; ++i) {
    if (i % per_row) ImGui::SameLine();
    const char* name = row->names[i];
    if (ImGui::RadioButton(name, &value, (int)i) && value != (int)now[0]) {
      const double chosen[4] = {(double)value, 0.0, 0.0, 0.0};
      mss_def_set_setting(&d, index, chosen, nullptr, 0);
      app_edit_def(a, &d);
    }
    remember(name);
  }
}

// ---- plots -----------------------------------------------------------------

const ImU32 series_colour[SERIES_COUNT_] = {
    IM_COL32(90, 200, 250, 255),  // kinetic
    IM_COL32(250, 170, 60, 255),  // spring
    IM_COL32(150, 230, 110, 255), // gravity
    IM_COL32(240, 240, 240, 255), // total
    IM_COL32(250, 120, 120, 255), // step
    IM_COL32(170, 150, 250, 255), // frame
    IM_COL32(250, 220, 90, 255),  // h
    IM_COL32(120, 200, 160, 255), // h max
};
const char* const series_name[SERIES_COUNT_] = {"kin", "spr", "grav", "tot",
                                                "step", "frame", "h", "h max"};

float sample(const app_plot& p, app_series s, int k) {
  const int first = (p.next - p.count + APP_PLOT_SAMPLES) % APP_PLOT_SAMPLES;
  return p.v[s][(first + k) % APP_PLOT_SAMPLES];
}

// Several series in one box, sharing its scale (log10 when asked: the sub-steps span decades).
void plot(const char* id, const app* a, const app_series* series, int n, const char* unit, bool log_scale,
          float height) {
  const app_plot& p = a->plot;
  const float width = ImGui::GetContentRegionAvail().x;
  const ImVec2 lo = ImGui::GetCursorScreenPos(), hi(lo.x + width, lo.y + height);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  auto value = [&](app_series s, int k) {
    const float v = sample(p, s, k);
    return log_scale ? (v > 0.0f ? std::log10(v) : NAN) : v;
  };
  float vmin = INFINITY, vmax = -INFINITY;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < p.count; ++k) {
      const float v = value(series[i], k);
      if (std::isfinite(v)) {
        vmin = v < vmin ? v : vmin;
        vmax = v > vmax ? v : vmax;
      }
    }
  }
  if (!(vmax >= vmin)) vmin = vmax = 0.0f;
  if (vmax - vmin < 1e-12f) {
    vmax += 0.5f;
    vmin -= 0.5f;
  }
  // the scale, in a column of its own at the left, so its labels never sit on a curve
  char top[64], bottom[64];
  std::snprintf(top, sizeof top, "%.3g %s%s", log_scale ? std::pow(10.0, vmax) : vmax, unit, log_scale ? " (log)" : "");
  std::snprintf(bottom, sizeof bottom, "%.3g %s", log_scale ? std::pow(10.0, vmin) : vmin, unit);
  const float labels = 6.0f + std::fmax(ImGui::CalcTextSize(top).x, ImGui::CalcTextSize(bottom).x);
  const float x0 = lo.x + (labels < 0.5f * width ? labels : 0.5f * width), span = hi.x - x0;
  dl->AddRectFilled(lo, hi, IM_COL32(20, 22, 30, 255));
  dl->AddRect(lo, hi, IM_COL32(80, 84, 100, 255));
  dl->AddLine(ImVec2(x0, lo.y), ImVec2(x0, hi.y), IM_COL32(80, 84, 100, 255));
  std::vector<ImVec2> pts;
  for (int i = 0; i < n; ++i) {
    pts.clear();
    for (int k = 0; k < p.count; ++k) {
      const float v = value(series[i], k);
      const float x = x0 + span * (float)(APP_PLOT_SAMPLES - p.count + k) / (float)(APP_PLOT_SAMPLES - 1);
      if (!std::isfinite(v)) {
        if (pts.size() > 1) dl->AddPolyline(pts.data(), (int)pts.size(), series_colour[series[i]], 0, 1.5f);
        pts.clear();
        continue;
      }
      pts.emplace_back(x, hi.y - 2.0f - (height - 4.0f) * (v - vmin) / (vmax - vmin));
    }
    if (pts.size() > 1) dl->AddPolyline(pts.data(), (int)pts.size(), series_colour[series[i]], 0, 1.5f);
  }
  ImGui::InvisibleButton(id, ImVec2(width, height));
  remember(id);
  // the scale's labels, and each series' newest value in its colour
  dl->AddText(ImVec2(lo.x + 3.0f, lo.y + 1.0f), IM_COL32(150, 150, 160, 255), top);
  dl->AddText(ImVec2(lo.x + 3.0f, hi.y - ImGui::GetTextLineHeight() - 1.0f), IM_COL32(150, 150, 160, 255), bottom);
  // the legend wraps where the next entry would pass the panel's edge (a narrow window)
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  for (int i = 0; i < n; ++i) {
    char entry[64];
    std::snprintf(entry, sizeof entry, "%s %.3g", series_name[series[i]], app_plot_last(a, series[i]));
    if (i && ImGui::GetItemRectMax().x + 6.0f + ImGui::CalcTextSize(entry).x <= right) ImGui::SameLine(0.0f, 6.0f);
    ImGui::PushStyleColor(ImGuiCol_Text, series_colour[series[i]]);
    ImGui::TextUnformatted(entry);
    ImGui::PopStyleColor();
    remember((std::string("legend_") + series_name[series[i]]).c_str());
  }
}

// ---- the panel -------------------------------------------------------------

void toggle_point(app* a) { app_toggle_point_damping(a); }
void toggle_spring(app* a) { app_toggle_spring_damping(a); }
void toggle_gravity(app* a) { app_toggle_gravity(a); }

bool button(const char* label) {
  const bool hit = ImGui::Button(label);
  remember(label);
  return hit;
}

// The obstacle mode's shape (O cycles it), and the selected obstacle's radius (a segment, a
// circle) or angle (a box): a slider's whole drag is one edit; Delete removes it.
void obstacle_tools(app* a) {
  int shape = (int)a->new_shape;
  for (int k = 0; k < MSS_OBSTACLE_KIND_COUNT_; ++k) {
    if (k) ImGui::SameLine();
    const char* name = app_obstacle_kind_name(k);
    if (ImGui::RadioButton(name, &shape, k)) {
      if (a->mode != MODE_OBSTACLE) app_set_mode(a, MODE_OBSTACLE);
      app_set_obstacle_shape(a, (mss_obstacle_kind)shape);
    }
    remember(name);
  }
  const int32_t i = a->obstacle_selected;
  if (i < 0 || i >= mss_world_obstacle_count(a->world)) {
    ImGui::TextDisabled("drag in the scene to draw one");
    return;
  }
  const int kind = mss_world_obstacle_kinds(a->world)[i];
  double g[MSS_OBSTACLE_GEOMETRY];
  std::memcpy(g, mss_world_obstacle_geometry(a->world) + (size_t)i * MSS_OBSTACLE_GEOMETRY, sizeof g);
  // the number the slider moves: a segment's radius is its fifth, a circle's its third, a box's angle its fifth
  const int part = kind == MSS_OBSTACLE_CIRCLE ? 2 : 4;
  char label[64];
  double lo = kind == MSS_OBSTACLE_CIRCLE ? 0.005 : 0.0, hi = 0.5;
  if (kind == MSS_OBSTACLE_BOX) {
    lo = -3.14159265358979;
    hi = 3.14159265358979;
  }
  std::snprintf(label, sizeof label, "#%d %s (%s)", (int)i, kind == MSS_OBSTACLE_BOX ? "angle" : "radius",
                kind == MSS_OBSTACLE_BOX ? "rad" : "m");
  const float frame = ImGui::CalcItemWidth();
  if (ImGui::SliderScalar(label, ImGuiDataType_Double, &g[part], &lo, &hi, "%.3f", ImGuiSliderFlags_AlwaysClamp))
    app_preview_obstacle(a, i, g);
  remember_frame(kind == MSS_OBSTACLE_BOX ? "obstacle_angle" : "obstacle_radius", frame);
  if (ImGui::IsItemDeactivated()) app_commit_obstacle(a);
  ImGui::SameLine();
  if (button("Delete")) app_delete_obstacle(a, i);
}

// Ctrl+S without a scene file: the name, prefilled and selected (typing replaces it); Enter
// saves (an existing file at a second Enter), Esc or Cancel closes it. While the field is
// being typed in, the keys are its own (panel_event), never the viewer's.
void save_prompt(app* a) {
  if (!a->save_prompt) return;
  ImGui::TextUnformatted(a->save_confirm ? "Exists: Enter again replaces it" : "Save as (Enter saves, Esc cancels)");
  if (a->save_focus) {
    std::snprintf(P.save_buf, sizeof P.save_buf, "%s", a->save_name);
    ImGui::SetKeyboardFocusHere();
    a->save_focus = 0;
    P.focus_settling = 3; // ImGui 1.86: focused in the next frame, io.WantTextInput a frame later
  } else if (P.focus_settling > 0) {
    --P.focus_settling;
  }
  const bool enter = ImGui::InputText("##save_name", P.save_buf, sizeof P.save_buf,
                                      ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
  remember("save_name");
  const bool escape = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false);
  ImGui::SameLine();
  const bool save = button("Save");
  ImGui::SameLine();
  const bool cancel = button("Cancel");
  if (enter || save) {
    app_save_as(a, P.save_buf);
  } else if (escape || cancel) {
    app_cancel_save(a);
  }
  if (!a->save_prompt) P.focus_settling = 0;
}

// The scene browser: the built-in scenes, then the folder's .mss files, sorted; a click opens
// one as one edit (Ctrl+Z undoes it), and Ctrl+O opens it again.
void scene_browser(app* a) {
  browser& b = a->scenes;
  char header[BROWSER_DIR_LEN + 64];
  std::snprintf(header, sizeof header, "Scenes (%s: %d file%s%s)###scenes", b.dir, b.count, b.count == 1 ? "" : "s",
                b.truncated ? ", more not listed" : "");
  const bool open = ImGui::CollapsingHeader(header);
  remember("scenes");
  if (!open) return;
  const int n = browser_entries(&b);
  const float rows = (float)(n < 6 ? n : 6);
  if (ImGui::BeginListBox("##scene_list", ImVec2(-1.0f, rows * ImGui::GetTextLineHeightWithSpacing() + 4.0f))) {
    for (int k = 0; k < n; ++k) {
      const std::string label = (k < SCENE_COUNT_ ? std::string("[built-in] ") : std::string()) + browser_label(&b, k);
      if (ImGui::Selectable((label + "##scene" + std::to_string(k)).c_str(), b.selected == k)) app_open_entry(a, k);
      remember((std::string("scene:") + browser_label(&b, k)).c_str());
    }
    ImGui::EndListBox();
  }
  if (button("Rescan")) {
    char err[BROWSER_DIR_LEN + 128];
    const std::string dir = b.dir;
    if (browser_scan(&b, dir.c_str(), err, sizeof err) != 0) app_message(a, "%s", err);
  }
}

void build(app* a) {
  const view_rect r = view_panel(&a->view);
  mss_world_def d = app_def(a);
  ImGui::SetNextWindowPos(ImVec2((float)r.x, (float)r.y));
  ImGui::SetNextWindowSize(ImVec2((float)r.w, (float)r.h));
  ImGui::Begin("libmss", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoTitleBar);
  if (a->save_focus) ImGui::SetWindowFocus(); // the name field takes the keyboard (save_prompt)
  ImGui::PushItemWidth(r.w * 0.45f);
  ImGui::Text("%s: %d particles, %d springs", a->scene_label, (int)mss_world_particle_count(a->world),
              (int)mss_world_spring_count(a->world));
  ImGui::Text("t = %.2f s%s", app_sim_time(a), a->paused ? "  (paused)" : "");
  if (d.collisions || mss_world_obstacle_count(a->world) > 0) {
    // the last sub-step's contacts (the HUD leaves them out when its strip is narrow)
    mss_contact_info c;
    if (mss_world_contact_info(a->world, &c) != MSS_OK) c.particle_pairs = c.obstacle_hits = 0;
    ImGui::Text("contacts %lld pairs %lld obstacle", (long long)c.particle_pairs, (long long)c.obstacle_hits);
    remember("contacts");
  }

  // the mode: the keys C A N D X
  int mode = (int)a->mode;
  for (int m = 0; m < MODE_COUNT_; ++m) {
    if (m % 3) ImGui::SameLine();
    const char* name = app_mode_name((app_mode)m);
    if (ImGui::RadioButton(name, &mode, m) && mode != (int)a->mode) app_set_mode(a, (app_mode)mode);
    remember(name);
  }
  if (ImGui::Button(a->paused ? "Run###pause" : "Pause###pause")) app_toggle_pause(a);
  remember("Pause");
  ImGui::SameLine();
  if (button("Step")) app_single_step(a);
  ImGui::SameLine();
  if (button("Undo")) app_undo_edit(a);
  ImGui::SameLine();
  if (button("Redo")) app_redo_edit(a);
  ImGui::SameLine();
  if (button("Reset")) app_initialize(a);
  save_prompt(a);
  scene_browser(a);

  if (ImGui::CollapsingHeader("Plots (last 10 s)", ImGuiTreeNodeFlags_DefaultOpen)) {
    const app_series energies[] = {SERIES_KINETIC, SERIES_SPRING, SERIES_GRAVITY, SERIES_TOTAL};
    const app_series times[] = {SERIES_STEP_MS, SERIES_FRAME_MS};
    const app_series steps[] = {SERIES_H, SERIES_H_MAX};
    plot("plot_energy", a, energies, 4, "J", false, 40.0f);
    plot("plot_substep", a, steps, 2, "s", true, 30.0f);
    if (a->wall_clock) {
      plot("plot_time", a, times, a->headless ? 1 : 2, "ms", false, 30.0f);
    } else {
      ImGui::TextDisabled("step, frame times: live only");
      ImGui::TextDisabled("(or --wall-clock)");
    }
  }
  if (ImGui::CollapsingHeader("Springs and damping", ImGuiTreeNodeFlags_DefaultOpen)) {
    setting_slider(a, d, MSS_SETTING_ID_stiffness, 0, "K", APP_K_SLIDER_MIN, APP_K_SLIDER_MAX, "%.3g", true);
    switch_checkbox(a, "point_damping_on", "##P", d.point_damping != 0.0, toggle_point);
    ImGui::SameLine();
    setting_slider(a, d, MSS_SETTING_ID_point_damping, 0, "point c_p", 0.0, 10.0, "%.3g", true);
    switch_checkbox(a, "spring_damping_on", "##S", d.spring_damping != 0.0, toggle_spring);
    ImGui::SameLine();
    setting_slider(a, d, MSS_SETTING_ID_spring_damping, 0, "spring c_s", 0.0, 10.0, "%.3g", true);
  }
  if (ImGui::CollapsingHeader("Stepping", ImGuiTreeNodeFlags_DefaultOpen)) {
    // the integrator: one button each (E, M and Tab on the keys)
    enum_buttons(a, d, MSS_SETTING_ID_integrator, 3);
    int n = (int)d.substeps;
    const int nlo = 1, nhi = APP_AUTO_MAX_SUBSTEPS;
    const bool changed = ImGui::SliderScalar("sub-steps N", ImGuiDataType_S32, &n, &nlo, &nhi, "%d",
                                             ImGuiSliderFlags_AlwaysClamp);
    remember_frame("substeps", ImGui::CalcItemWidth());
    if (changed) {
      d.substeps = n;
      d.auto_substeps = false;
      app_preview_def(a, &d);
    }
    if (ImGui::IsItemDeactivated()) app_commit_preview(a);
    // (h and the largest stable h: the sub-step plot's legend)
    setting_checkbox(a, d, MSS_SETTING_ID_auto_substeps, "automatic sub-steps (T)");
  }
  if (ImGui::CollapsingHeader("Gravity, walls and contacts", ImGuiTreeNodeFlags_DefaultOpen)) {
    switch_checkbox(a, "gravity_on", "##G", d.gravity[0] != 0.0 || d.gravity[1] != 0.0, toggle_gravity);
    ImGui::SameLine();
    setting_slider(a, d, MSS_SETTING_ID_gravity, 1, "g_y", -30.0, 30.0, "%.3g", false);
    setting_slider(a, d, MSS_SETTING_ID_gravity, 0, "g_x", -30.0, 30.0, "%.3g", false);
    setting_checkbox(a, d, MSS_SETTING_ID_has_walls, "walls");
    ImGui::SameLine();
    setting_checkbox(a, d, MSS_SETTING_ID_collisions, "collisions (L)");
    ImGui::SameLine();
    const int obstacles = (int)mss_world_obstacle_count(a->world);
    ImGui::TextDisabled("%d obstacle%s", obstacles, obstacles == 1 ? "" : "s");
    ImGui::TextUnformatted("wall contact");
    ImGui::SameLine();
    enum_buttons(a, d, MSS_SETTING_ID_wall_contact, 4);
    setting_slider(a, d, MSS_SETTING_ID_restitution, 0, "restitution e", 0.0, 1.0, "%.3f", false);
    setting_slider(a, d, MSS_SETTING_ID_friction, 0, "friction mu", 0.0, 2.0, "%.3f", false);
    setting_slider(a, d, MSS_SETTING_ID_contact_epsilon, 0, "contact gap", 0.0, 0.01, "%.2g", true);
    setting_int_slider(a, d, MSS_SETTING_ID_contact_passes, "contact passes");
  }
  // The tools: the obstacle mode's and the selected obstacle's in the obstacle mode or with one
  // selected, otherwise the create mode's (the same room: the panel fits the default window)
  if (a->mode == MODE_OBSTACLE || a->obstacle_selected >= 0) {
    if (ImGui::CollapsingHeader("Obstacles###tools", ImGuiTreeNodeFlags_DefaultOpen)) obstacle_tools(a);
  } else if (ImGui::CollapsingHeader("New particles###tools", ImGuiTreeNodeFlags_DefaultOpen)) {
    // the viewer's tools, not the scene: no edit until a click creates one
    const double mlo = 1e-4, mhi = 1.0, rlo = 0.0, rhi = 0.2;
    ImGui::SliderScalar("mass (kg)", ImGuiDataType_Double, &a->new_mass, &mlo, &mhi, "%.3g",
                        ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
    remember_frame("new_mass", ImGui::CalcItemWidth());
    ImGui::SliderScalar("radius (m)", ImGuiDataType_Double, &a->new_radius, &rlo, &rhi, "%.3f",
                        ImGuiSliderFlags_AlwaysClamp);
    remember_frame("new_radius", ImGui::CalcItemWidth());
    // auto-attach: springs to every particle within the radius, one edit with the particle
    bool link = a->auto_attach != 0;
    if (ImGui::Checkbox("link##auto_attach", &link)) app_set_auto_attach(a, link, 0.0);
    remember("auto_attach");
    ImGui::SameLine();
    const double llo = 0.01, lhi = APP_LINK_RADIUS_MAX;
    ImGui::SetNextItemWidth(r.w * 0.45f - ImGui::GetItemRectSize().x - 6.0f);
    const float frame = ImGui::CalcItemWidth();
    ImGui::SliderScalar("link radius (m)##link_radius", ImGuiDataType_Double, &a->link_radius, &llo, &lhi, "%.3f",
                        ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic); // a tool: no edit
    remember_frame("link_radius", frame);
  }
  ImGui::PopItemWidth();
  ImGui::End();
}

} // namespace

extern "C" int panel_init(const char* font_path, float size_px) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr; // nothing written beside the user's files
  io.LogFilename = nullptr;
  io.BackendPlatformName = "mss-viewer";
  static const SDL_Scancode keys[][2] = {
      {(SDL_Scancode)ImGuiKey_Tab, SDL_SCANCODE_TAB},         {(SDL_Scancode)ImGuiKey_LeftArrow, SDL_SCANCODE_LEFT},
      {(SDL_Scancode)ImGuiKey_RightArrow, SDL_SCANCODE_RIGHT}, {(SDL_Scancode)ImGuiKey_Home, SDL_SCANCODE_HOME},
      {(SDL_Scancode)ImGuiKey_End, SDL_SCANCODE_END},         {(SDL_Scancode)ImGuiKey_Delete, SDL_SCANCODE_DELETE},
      {(SDL_Scancode)ImGuiKey_Backspace, SDL_SCANCODE_BACKSPACE}, {(SDL_Scancode)ImGuiKey_Enter, SDL_SCANCODE_RETURN},
      {(SDL_Scancode)ImGuiKey_Escape, SDL_SCANCODE_ESCAPE},   {(SDL_Scancode)ImGuiKey_KeyPadEnter, SDL_SCANCODE_KP_ENTER},
      {(SDL_Scancode)ImGuiKey_A, SDL_SCANCODE_A},             {(SDL_Scancode)ImGuiKey_C, SDL_SCANCODE_C},
      {(SDL_Scancode)ImGuiKey_V, SDL_SCANCODE_V},             {(SDL_Scancode)ImGuiKey_X, SDL_SCANCODE_X}};
  for (const auto& k : keys) io.KeyMap[(int)k[0]] = (int)k[1];
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  // compact, so the whole panel fits the default window (668 px) without scrolling
  style.ItemSpacing = ImVec2(6.0f, 1.0f);
  style.FramePadding = ImVec2(4.0f, 1.0f);
  if (font_path && font_path[0] && !io.Fonts->AddFontFromFileTTF(font_path, size_px)) {
    std::fprintf(stderr, "mss-viewer: the panel cannot load the font %s; using ImGui's own\n", font_path);
  }
  P.ready = true;
  return 0;
}

extern "C" void panel_shutdown(void) {
  if (!P.ready) return;
  if (P.renderer) ImGui_ImplSDLRenderer_Shutdown();
  ImGui::DestroyContext();
  P = panel_state();
}

extern "C" int panel_attach(SDL_Renderer* r) {
  if (!P.ready) return 0;
  if (P.renderer) ImGui_ImplSDLRenderer_Shutdown();
  P.renderer = r;
  P.built = false;
  return ImGui_ImplSDLRenderer_Init(r) ? 0 : -1;
}

// A field is being typed in, or the save-as field is about to be (from Ctrl+S on): the keys
// are the panel's, never the viewer's hotkeys.
static bool text_wanted(const app* a) {
  return ImGui::GetIO().WantTextInput || (a->show_panel && a->save_prompt && (a->save_focus || P.focus_settling > 0));
}

extern "C" int panel_event(app* a, const SDL_Event* e) {
  if (!P.ready) return 0;
  ImGuiIO& io = ImGui::GetIO();
  switch (e->type) {
    case SDL_MOUSEMOTION:
      P.mouse_x = (float)e->motion.x;
      P.mouse_y = (float)e->motion.y;
      return P.captured ? 1 : 0; // the scene still sees the pointer move, unless the panel holds it
    case SDL_MOUSEBUTTONDOWN: {
      const int b = button_index(e->button.button);
      if (b < 0 || !inside_panel(a, e->button.x, e->button.y)) return 0;
      P.mouse_x = (float)e->button.x;
      P.mouse_y = (float)e->button.y;
      P.down[b] = P.pressed[b] = true;
      P.captured = true;
      if (b == 0 && e->button.clicks >= 2) P.double_click = true;
      return 1;
    }
    case SDL_MOUSEBUTTONUP: {
      const int b = button_index(e->button.button);
      if (b < 0 || !P.down[b]) return 0;
      P.down[b] = false;
      P.held[b] = true;
      P.mouse_x = (float)e->button.x;
      P.mouse_y = (float)e->button.y;
      P.captured = P.down[0] || P.down[1] || P.down[2];
      return 1;
    }
    case SDL_MOUSEWHEEL:
      if (!inside_panel(a, e->wheel.mouseX, e->wheel.mouseY)) return 0;
      P.wheel += e->wheel.preciseY != 0.0f ? e->wheel.preciseY : (float)e->wheel.y;
      return 1;
    case SDL_TEXTINPUT:
      if (!text_wanted(a)) return 0;
      io.AddInputCharactersUTF8(e->text.text);
      return 1;
    case SDL_KEYDOWN:
    case SDL_KEYUP: {
      // The modifiers always reach the panel (Ctrl held over a slider's click types its value);
      // the keys whenever it wants the keyboard (a value being typed, or a control held down
      // with the mouse), and then not the viewer: the digits typed into a field do not fire the
      // hotkeys. Otherwise the viewer's keys work, the pointer over the panel or not.
      const bool down = e->type == SDL_KEYDOWN;
      P.mod = e->key.keysym.mod;
      if (down) P.mod_pressed |= e->key.keysym.mod;
      const bool held = P.down[0] || P.down[1] || P.down[2];
      if (!text_wanted(a) && !(io.WantCaptureKeyboard && held)) return 0;
      const int sc = (int)e->key.keysym.scancode;
      if (sc >= 0 && sc < (int)IM_ARRAYSIZE(P.key_down)) {
        P.key_down[sc] = down;
        if (down) P.key_pressed[sc] = true;
      }
      return 1;
    }
    default: return 0;
  }
}

extern "C" void panel_frame(app* a) {
  if (!P.ready || !P.renderer) return;
  if (!a->show_panel) {
    P.widgets.clear();
    P.built = false;
    return;
  }
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2((float)a->view.width, (float)a->view.height);
  io.DeltaTime = (float)APP_FRAME_DT; // the simulated frame: the same UI on every machine
  io.MousePos = ImVec2(P.mouse_x, P.mouse_y);
  for (int b = 0; b < 3; ++b) {
    // a press seen for one frame at least, a release one frame after the pointer got there
    io.MouseDown[b] = P.down[b] || P.pressed[b] || P.held[b];
    P.pressed[b] = P.held[b] = false;
  }
  io.MouseWheel = P.wheel;
  P.wheel = 0.0f;
  for (int k = 0; k < (int)IM_ARRAYSIZE(P.key_down); ++k) {
    io.KeysDown[k] = P.key_down[k] || P.key_pressed[k];
    P.key_pressed[k] = false;
  }
  const Uint16 mod = P.mod | P.mod_pressed;
  P.mod_pressed = 0;
  io.KeyShift = (mod & KMOD_SHIFT) != 0;
  // a double click on a slider opens its value for typing, as Ctrl+click does (ImGui 1.86's
  // sliders know only the latter): the second click's frame sees Ctrl held
  io.KeyCtrl = (mod & KMOD_CTRL) != 0 || P.double_click;
  P.double_click = false;
  io.KeyAlt = (mod & KMOD_ALT) != 0;
  ImGui_ImplSDLRenderer_NewFrame();
  ImGui::NewFrame();
  P.widgets.clear();
  build(a);
  ImGui::Render();
  P.built = true;
}

extern "C" int panel_has_frame(void) { return P.ready && P.built ? 1 : 0; }

extern "C" void panel_render(SDL_Renderer* r) {
  if (!P.ready || !P.built || r != P.renderer) return;
  ImGui_ImplSDLRenderer_RenderDrawData(ImGui::GetDrawData());
}

extern "C" void panel_dump(FILE* f, const app* a) {
  std::fputs("\"panel_widgets\": {", f);
  for (size_t i = 0; a->show_panel && i < P.widgets.size(); ++i) {
    const widget_rect& w = P.widgets[i];
    std::fprintf(f, "%s\"%s\": [%d, %d, %d, %d]", i ? ", " : "", w.label.c_str(), w.x, w.y, w.w, w.h);
  }
  std::fputs("},\n", f);
}

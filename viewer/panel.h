/* SPDX-License-Identifier: MIT */
/* panel: the parameter panel, drawn with Dear ImGui (panel.cpp, C++; the
 * rest of the viewer and libmss stay C).
 *
 * It sits in the window's right-hand room (view_panel), shown by F1 or
 * --panel. Its controls are the world's settings (K, damping, restitution,
 * friction, gravity, walls, sub-steps, the integrator), each change an edit
 * that Ctrl+Z takes back (a slider's whole drag is one edit), plus the
 * viewer's own: the mode, the mass and radius of new particles, pause and
 * step. Its plots show the last APP_PLOT_SAMPLES frames: energies, step and
 * frame time, and the sub-step in use against the largest stable one.
 *
 * Input reaches it through input_handle_event() only, from the events'
 * own fields, so a script drives it exactly as a hand would (a click acts
 * within two frames: pressed in one, released in the next). The UI is built
 * every frame, headless too; drawing it is a separate call. */
#ifndef MSS_VIEWER_PANEL_H
#define MSS_VIEWER_PANEL_H

#include <SDL.h>
#include <stdio.h>

#include "app.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Creates the UI context with the TTF font at font_path (NULL: ImGui's
 * own). Returns 0, or -1 with a message on stderr. */
int panel_init(const char* font_path, float size_px);
void panel_shutdown(void);

/* (Re)binds the renderer the panel draws with (after every new render
 * target). Returns 0 or -1. */
int panel_attach(SDL_Renderer* r);

/* Feeds one event; returns 1 when the panel took it (a press on the panel,
 * the drag or release that follows it, the wheel over it, keys while one of
 * its fields is being typed in), which the scene then never sees. */
int panel_event(app* a, const SDL_Event* e);

/* Builds this frame's UI and applies what its controls changed. Nothing
 * when the panel is hidden. */
void panel_frame(app* a);

/* Draws the UI built last into r (after the scene and the HUD). */
void panel_render(SDL_Renderer* r);

/* Whether a frame of the UI is built to draw (none before the first
 * panel_frame after start, a resize or showing the panel). */
int panel_has_frame(void);

/* Writes "panel_widgets": {label: [x, y, w, h], ...}, with a trailing
 * comma and newline, for the state dump (tests click on these): a
 * slider's or a list's rectangle is its frame, without the label; {} when
 * the panel is hidden. */
void panel_dump(FILE* f, const app* a);

#ifdef __cplusplus
}
#endif

#endif

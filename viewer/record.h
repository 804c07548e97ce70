/* SPDX-License-Identifier: MIT */
/* record: a viewer run as a video file, encoded by ffmpeg.
 *
 * ffmpeg runs as a child process (spawned directly, no shell) reading raw
 * frames from a pipe: the render target's pixels, one frame per simulated
 * 1/60 s, so a video plays in real time (a GIF at 50/60 of it). The container follows the target's
 * extension (RECORD_EXTENSIONS). ffmpeg writes a temporary file beside the
 * target; only a clean close (every frame written, ffmpeg exited 0) renames
 * it onto the target, and every failure removes it, so no crash of the
 * viewer or of ffmpeg leaves a torn video under the target's name.
 * Formats and encoders: docs/viewer.md. */
#ifndef MSS_VIEWER_RECORD_H
#define MSS_VIEWER_RECORD_H

#include <SDL.h>
#include <stddef.h>

#define RECORD_FPS 60 /* frames per second fed: one per simulated frame (APP_FRAME_HZ); a GIF plays them at 50 */
#define RECORD_EXTENSIONS ".mp4, .mkv, .webm, .gif"

typedef struct recorder recorder;

/* Before anything runs: the extension is one of RECORD_EXTENSIONS and
 * ffmpeg is on PATH. Returns 0, or -1 with the reason in err. */
int record_check(const char* path, char* err, size_t err_size);

/* Starts ffmpeg for a width x height video in the pixel format of SDL
 * `format`. Returns NULL with the reason in err (nothing is left on disk). */
recorder* record_open(const char* path, int width, int height, Uint32 format, char* err, size_t err_size);

/* Feeds one frame. A surface of another size (the window was resized) is
 * scaled into the video's size, keeping its aspect. Returns 0, or -1 with
 * the reason in err (ffmpeg died, the pipe broke): then only record_abort
 * is left to call. The viewer never dies of the broken pipe. */
int record_frame(recorder* r, SDL_Surface* frame, char* err, size_t err_size);

/* Ends the input, waits for ffmpeg and, if it succeeded, moves the video
 * onto the target. Writes what was written (or why not) into msg and frees
 * the recorder either way. Returns 0 on success, -1 on failure. */
int record_close(recorder* r, char* msg, size_t msg_size);

/* Stops ffmpeg, removes the temporary file, frees the recorder (NULL: nothing). */
void record_abort(recorder* r);

#endif

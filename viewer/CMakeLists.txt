# SPDX-License-Identifier: MIT
# mss-viewer: the SDL2 viewer (MSS_BUILD_VIEWER=ON). Needs SDL2, SDL2_ttf and
# SDL2_image through pkg-config (Debian: libsdl2-dev libsdl2-ttf-dev
# libsdl2-image-dev), Dear ImGui for the parameter panel (Debian:
# libimgui-dev, which ships the SDL_Renderer backend's source among its
# examples) and a monospace TTF font (fonts-dejavu-core). The panel is C++;
# the rest of the viewer and the library stay C99.
enable_language(CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MSS_IMGUI REQUIRED IMPORTED_TARGET imgui)
find_file(MSS_IMGUI_SDLRENDERER imgui_impl_sdlrenderer.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends /usr/share/imgui/backends /usr/local/share/imgui/backends
  DOC "Dear ImGui's SDL_Renderer backend source (Debian: libimgui-dev)")
find_path(MSS_IMGUI_BACKENDS imgui_impl_sdlrenderer.h
  PATHS /usr/include/imgui/backends /usr/local/include/imgui/backends
  DOC "the directory of Dear ImGui's backend headers")
if(NOT MSS_IMGUI_SDLRENDERER OR NOT MSS_IMGUI_BACKENDS)
  message(FATAL_ERROR "mss-viewer: Dear ImGui's SDL_Renderer backend (imgui_impl_sdlrenderer.cpp/.h) not found: "
                      "install libimgui-dev, or set MSS_IMGUI_SDLRENDERER and MSS_IMGUI_BACKENDS")
endif()
pkg_check_modules(MSS_SDL2 REQUIRED IMPORTED_TARGET sdl2)
pkg_check_modules(MSS_SDL2_TTF REQUIRED IMPORTED_TARGET SDL2_ttf)
pkg_check_modules(MSS_SDL2_IMAGE REQUIRED IMPORTED_TARGET SDL2_image)

# The HUD font: found now so the binary knows where to look; $MSS_VIEWER_FONT
# overrides it at run time.
find_file(MSS_VIEWER_FONT DejaVuSansMono.ttf
  PATHS /usr/share/fonts/truetype/dejavu /usr/share/fonts/dejavu /usr/share/fonts/TTF
        /usr/local/share/fonts /opt/homebrew/share/fonts
  DOC "Monospace TTF font for the viewer's HUD")
if(NOT MSS_VIEWER_FONT)
  message(WARNING "mss-viewer: DejaVuSansMono.ttf not found (install fonts-dejavu-core); "
                  "set MSS_VIEWER_FONT at configure or run time, or the viewer will refuse to start")
  set(MSS_VIEWER_FONT "")
endif()

add_executable(mss-viewer
  main.c
  app.c
  input.c
  view.c
  render.c
  hud.c
  script.c
  dump.c
  out_file.c
  scene.c
  browser.c
  parse.c
  panel.cpp
  record.c
)
# ImGui's backend is its code, built with its own warnings, not ours
add_library(mss-imgui-sdlrenderer STATIC ${MSS_IMGUI_SDLRENDERER})
target_include_directories(mss-imgui-sdlrenderer PUBLIC ${MSS_IMGUI_BACKENDS})
target_link_libraries(mss-imgui-sdlrenderer PUBLIC PkgConfig::MSS_IMGUI PkgConfig::MSS_SDL2)
target_link_libraries(mss-viewer PRIVATE mss::mss mss-imgui-sdlrenderer PkgConfig::MSS_SDL2 PkgConfig::MSS_SDL2_TTF
                                         PkgConfig::MSS_SDL2_IMAGE)
target_compile_options(mss-viewer PRIVATE ${MSS_WARNINGS})
set_source_files_properties(panel.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
# out_file.c uses the library's internal atomic writer (libmss/src/atomic_file.h): the viewer links the static
# library, whose internal symbols it reaches; only this source sees the library's private headers
set_source_files_properties(out_file.c PROPERTIES INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/../libmss/src")
# _POSIX_C_SOURCE: mkdir() for --out-dir under strict C99
target_compile_definitions(mss-viewer PRIVATE _POSIX_C_SOURCE=200809L
  MSS_VIEWER_FONT_PATH="${MSS_VIEWER_FONT}")
set_target_properties(mss-viewer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
install(TARGETS mss-viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

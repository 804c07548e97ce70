# SPDX-License-Identifier: MIT
# The Python extension libmss._libmss: the C core (mss::mss, static, PIC)
# wrapped by pybind11. Built by scikit-build-core from the top-level
# pyproject.toml, which sets SKBUILD and so MSS_BUILD_PYTHON.
enable_language(CXX)

set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)

# scikit-build-core puts the build environment's site-packages on
# CMAKE_PREFIX_PATH; a plain `cmake` run asks the pybind11 package instead.
if(NOT pybind11_DIR)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
    OUTPUT_VARIABLE _mss_pybind11_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _mss_pybind11_rc
    ERROR_QUIET)
  if(_mss_pybind11_rc EQUAL 0)
    list(APPEND CMAKE_PREFIX_PATH "${_mss_pybind11_dir}")
  endif()
endif()
find_package(pybind11 CONFIG REQUIRED)

# One file a concept, each with an init function module.cpp calls (pybind11's
# FAQ, "How can I reduce the build time?").
pybind11_add_module(_libmss
  src/module.cpp
  src/errors.cpp
  src/info.cpp
  src/convert.cpp
  src/world_settings.cpp
  src/world_state.cpp
  src/world_contacts.cpp
  src/world_particles.cpp
  src/world_remove.cpp
  src/world_step.cpp
  src/world_edit.cpp
  src/world_observe.cpp
  src/world_files.cpp
  src/world_history.cpp
  src/world_turn.cpp
  src/rollout.cpp)
target_link_libraries(_libmss PRIVATE mss::mss)
set_target_properties(_libmss PROPERTIES
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# -pedantic is for the C core; PYBIND11_MODULE trips it in C++.
target_compile_options(_libmss PRIVATE -Wall -Wextra)

install(TARGETS _libmss DESTINATION libmss)

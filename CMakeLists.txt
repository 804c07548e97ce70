cmake_minimum_required(VERSION 3.22)
project(mss VERSION 0.1.0 LANGUAGES C)

# Top-level project only: tests, viewer, examples. A parent project that
# add_subdirectory()s libmss gets just the library.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(MSS_IS_TOP ON)
else()
  set(MSS_IS_TOP OFF)
endif()

option(MSS_BUILD_TESTS "Build the C tests" ${MSS_IS_TOP})
option(MSS_BUILD_VIEWER "Build the SDL2 viewer" OFF)
option(MSS_BUILD_PYTHON "Build the Python extension (scikit-build-core sets this)" OFF)
option(MSS_BUILD_BENCH "Build the C benchmarks" ${MSS_IS_TOP})
option(MSS_WERROR "Treat warnings as errors" OFF)
option(MSS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(DEFINED SKBUILD)
  set(MSS_BUILD_PYTHON ON)
  set(MSS_BUILD_TESTS OFF)
  set(MSS_BUILD_BENCH OFF)
  set(MSS_BUILD_VIEWER OFF)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(MSS_WARNINGS -Wall -Wextra -pedantic)
if(MSS_WERROR)
  list(APPEND MSS_WARNINGS -Werror)
endif()

if(MSS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libmss)

if(MSS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/c)
endif()
if(MSS_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
if(MSS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(MSS_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()

# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
# The version is written once, in libmss/include/mss/base.h
file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/libmss/include/mss/base.h MSS_VERSION_LINES
     REGEX "^#define MSS_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
string(REGEX REPLACE "[^;]*MAJOR ([0-9]+);[^;]*MINOR ([0-9]+);[^;]*PATCH ([0-9]+)" "\\1.\\2.\\3" MSS_VERSION
       "${MSS_VERSION_LINES}")
project(mss VERSION ${MSS_VERSION} LANGUAGES C)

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
set(MSS_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON or address (AddressSanitizer and UndefinedBehaviorSanitizer), thread (ThreadSanitizer)")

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

if(MSS_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(MSS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libmss)

if(MSS_BUILD_TESTS)
  # the C tests need cmocka; an embedder building only the library need not have it
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(MSS_CMOCKA QUIET cmocka)
  endif()
  if(NOT MSS_CMOCKA_FOUND)
    message(STATUS "libmss: cmocka not found, the C tests are not built (MSS_BUILD_TESTS=OFF to silence this)")
    set(MSS_BUILD_TESTS OFF)
  endif()
endif()
if(MSS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/c)
  add_subdirectory(tests/simd)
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

# The Debian package for C users: `cpack -G DEB` in a build directory makes
# libmss-dev_<version>_<arch>.deb with what `cmake --install` puts under /usr
# (headers, the static and the shared library, the CMake package, mss.pc,
# the copyright file share/doc/libmss-dev/copyright);
# tests/install/check_deb.sh builds it and the example against it.
if(MSS_IS_TOP AND NOT MSS_BUILD_PYTHON)
  # The licence (MIT, LICENSE at the root) as Debian's machine-readable
  # copyright file (copyright-format 1.0): its text indented, a blank line as " .".
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE MSS_LICENSE_TEXT)
  string(REGEX MATCH "Copyright \\(c\\) ([^\n]*)" MSS_COPYRIGHT_LINE "${MSS_LICENSE_TEXT}")
  set(MSS_COPYRIGHT_HOLDER "${CMAKE_MATCH_1}")
  string(REGEX REPLACE "\n+$" "" MSS_LICENSE_BODY "${MSS_LICENSE_TEXT}")
  string(REPLACE "\n\n" "\n.\n" MSS_LICENSE_BODY "${MSS_LICENSE_BODY}")
  string(REPLACE "\n" "\n " MSS_LICENSE_BODY "${MSS_LICENSE_BODY}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/copyright
       "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/\n"
       "Upstream-Name: libmss\n\n"
       "Files: *\n"
       "Copyright: ${MSS_COPYRIGHT_HOLDER}\n"
       "License: MIT\n ${MSS_LICENSE_BODY}\n")
  include(GNUInstallDirs)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/libmss-dev)

  set(CPACK_PACKAGE_NAME libmss-dev)
  set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE)
  set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "small, fast, exact 2D mass-spring simulation library (C development files)")
  set(CPACK_PACKAGE_DESCRIPTION
      "libmss simulates particles joined by springs in 2D, with walls, five integrators and an edit history. This package holds its C headers, static and shared library, CMake package (find_package(mss)) and pkg-config file (mss).")
  set(CPACK_PACKAGE_CONTACT "libmss developers <libmss@localhost>")
  set(CPACK_GENERATOR DEB)
  set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
  set(CPACK_DEBIAN_PACKAGE_SECTION libdevel)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  include(CPack)
endif()

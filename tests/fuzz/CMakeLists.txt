# SPDX-License-Identifier: MIT
# libFuzzer targets for libmss (tests/fuzz/README.md). A project of its own,
# built with clang, so the main build keeps its compiler:
#   CC=clang cmake -S tests/fuzz -B build-fuzz -G Ninja && cmake --build build-fuzz
# libmss itself is compiled with the fuzzer's coverage instrumentation and
# AddressSanitizer + UndefinedBehaviorSanitizer (every UB report aborts).
cmake_minimum_required(VERSION 3.22)
project(mss_fuzz C)

if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with CC=clang")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(MSS_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
add_compile_options(${MSS_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
add_link_options(-fsanitize=address,undefined)
set(MSS_WARNINGS -Wall -Wextra -pedantic -Werror)
set(MSS_BUILD_PYTHON ON) # only the static library: no shared library, no install rules
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../libmss ${CMAKE_CURRENT_BINARY_DIR}/libmss)

foreach(target fuzz_scene_load fuzz_api)
  add_executable(${target} ${target}.c)
  target_link_libraries(${target} PRIVATE mss::mss)
  target_compile_options(${target} PRIVATE ${MSS_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
endforeach()

# SPDX-License-Identifier: MIT
# The SIMD and scalar force loops agree bit for bit (see test_simd.c).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA_SIMD REQUIRED IMPORTED_TARGET cmocka)
add_executable(test_simd test_simd.c)
target_link_libraries(test_simd PRIVATE mss::mss PkgConfig::CMOCKA_SIMD)
target_compile_options(test_simd PRIVATE ${MSS_WARNINGS} -fno-math-errno -ffp-contract=off)
set_target_properties(test_simd PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_include_directories(test_simd PRIVATE ${PROJECT_SOURCE_DIR}/libmss/include)
add_test(NAME c_simd COMMAND test_simd)

# The whole step on every kernel target against the scalar one: step_hash
# checks that every target gives the scalar target's hash of a cloth after
# every integrator, on one and two threads, and prints the hashes; built
# against the library and against mss_nosimd (the scalar kernels only), the
# two must print the same.
foreach(variant mss mss_nosimd)
  add_executable(step_hash_${variant} step_hash.c)
  target_link_libraries(step_hash_${variant} PRIVATE ${variant})
  target_compile_options(step_hash_${variant} PRIVATE ${MSS_WARNINGS})
  set_target_properties(step_hash_${variant} PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
endforeach()
string(REPLACE ";" " " MSS_EMULATOR "${CMAKE_CROSSCOMPILING_EMULATOR}")
add_test(NAME c_simd_step COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:step_hash_mss>
         -DB=$<TARGET_FILE:step_hash_mss_nosimd> "-DEMU=${MSS_EMULATOR}"
         -P ${CMAKE_CURRENT_SOURCE_DIR}/same_output.cmake)

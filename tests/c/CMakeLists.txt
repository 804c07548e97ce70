# SPDX-License-Identifier: MIT
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

foreach(name physics editing errors determinism stability scene_file history fuzz_api_replay fuzz_scene_replay threads remove messages rollout copy contacts embedding)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.c)
    add_executable(test_${name} test_${name}.c)
    target_link_libraries(test_${name} PRIVATE mss::mss PkgConfig::CMOCKA)
    target_compile_options(test_${name} PRIVATE ${MSS_WARNINGS})
    set_target_properties(test_${name} PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
    target_compile_definitions(test_${name} PRIVATE _DEFAULT_SOURCE)
    add_test(NAME c_${name} COMMAND test_${name})
  endif()
endforeach()

find_package(Threads REQUIRED)
target_link_libraries(test_threads PRIVATE Threads::Threads)
target_link_libraries(test_embedding PRIVATE Threads::Threads)

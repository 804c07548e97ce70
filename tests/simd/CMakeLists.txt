# The SIMD and scalar force loops agree bit for bit (see test_simd.c).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA_SIMD REQUIRED IMPORTED_TARGET cmocka)
add_executable(test_simd test_simd.c forces_scalar.c)
target_link_libraries(test_simd PRIVATE mss::mss PkgConfig::CMOCKA_SIMD)
target_compile_options(test_simd PRIVATE ${MSS_WARNINGS} -fno-math-errno)
set_target_properties(test_simd PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_include_directories(test_simd PRIVATE ${PROJECT_SOURCE_DIR}/libmss/include)
add_test(NAME c_simd COMMAND test_simd)

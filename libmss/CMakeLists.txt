# SPDX-License-Identifier: MIT
set(MSS_SOURCES
  src/names.c
  src/errors.c
  src/alloc.c
  src/settings.c
  src/scene.c
  src/world.c
  src/particle.c
  src/spring.c
  src/pair_set.c
  src/step.c
  src/state_check.c
  src/guard.c
  src/semi_implicit.c
  src/integrators.c
  src/fp_modes.c
  src/forces.c
  src/kernels_dispatch.c
  src/plan.c
  src/pool.c
  src/parallel.c
  src/walls.c
  src/contacts.c
  src/obstacles.c
  src/obstacle_grid.c
  src/implicit.c
  src/stability.c
  src/edit.c
  src/remove.c
  src/snapshot.c
  src/world_copy.c
  src/observe.c
  src/default_scene.c
  src/atomic_file.c
  src/scene_write.c
  src/scene_read.c
  src/history.c
  src/rollout.c
)
set(MSS_PUBLIC_HEADERS
  include/mss/base.h
  include/mss/types.h
  include/mss/mss.h
)

# The hot kernels (src/kernels.c over src/simd.h) are compiled once per
# target, as an object library each: the scalar one and the emulated wide
# vectors everywhere, SSE2, AVX2 and AVX-512 on x86-64, NEON on arm64
# (GCC and Clang). src/kernels_dispatch.c picks one at run time.
set(MSS_KERNEL_TARGETS scalar emu4 emu8)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    list(APPEND MSS_KERNEL_TARGETS sse2 avx2 avx512)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
    list(APPEND MSS_KERNEL_TARGETS neon)
  endif()
endif()
set(MSS_KERNEL_ID_scalar 1)
set(MSS_KERNEL_ID_sse2 2)
set(MSS_KERNEL_ID_avx2 3)
set(MSS_KERNEL_ID_avx512 4)
set(MSS_KERNEL_ID_neon 5)
set(MSS_KERNEL_ID_emu4 6)
set(MSS_KERNEL_ID_emu8 7)
set(MSS_KERNEL_FLAGS_avx2 -mavx2)
set(MSS_KERNEL_FLAGS_avx512 -mavx512f)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # no fused multiply-add anywhere: every target rounds each operation
  set(MSS_FP_FLAGS -ffp-contract=off -fno-math-errno)
endif()
foreach(t ${MSS_KERNEL_TARGETS})
  add_library(mss_kernels_${t} OBJECT src/kernels.c src/kernels.h src/simd.h)
  target_include_directories(mss_kernels_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_definitions(mss_kernels_${t} PRIVATE MSS_BUILDING MSS__SIMD_TARGET=${MSS_KERNEL_ID_${t}}
                             MSS__SIMD_SUFFIX=${t})
  # optimised in every build: the emulated targets' plain arrays take minutes
  # of the sanitizer builds' tests at -O0
  target_compile_options(mss_kernels_${t} PRIVATE ${MSS_WARNINGS} ${MSS_FP_FLAGS} ${MSS_KERNEL_FLAGS_${t}}
                         $<$<CONFIG:Debug>:-O2>)
  set_target_properties(mss_kernels_${t} PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
endforeach()

# libm by name where the C library keeps it apart (glibc), checked with the
# compiler in use, so a cross build links the target's libm, not the host's
include(CheckLibraryExists)
check_library_exists(m hypot "" MSS_HAVE_LIBM)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

# tgt's kernels: the objects of `targets`
function(mss_configure_target tgt targets)
  foreach(t ${targets})
    target_sources(${tgt} PRIVATE $<TARGET_OBJECTS:mss_kernels_${t}>)
    string(TOUPPER ${t} T)
    target_compile_definitions(${tgt} PRIVATE MSS__KERNELS_${T})
  endforeach()
  target_include_directories(${tgt} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${tgt} PRIVATE ${MSS_WARNINGS})
  # sqrt() never sets errno here, so the compiler may inline it and
  # vectorise around it (the library never reads errno); nothing fused
  target_compile_options(${tgt} PRIVATE ${MSS_FP_FLAGS})
  target_compile_definitions(${tgt} PRIVATE MSS_BUILDING)
  set_target_properties(${tgt} PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON
    OUTPUT_NAME mss VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  if(MSS_HAVE_LIBM)
    target_link_libraries(${tgt} PUBLIC m)
  endif()
  target_link_libraries(${tgt} PUBLIC Threads::Threads)
endfunction()

include(GNUInstallDirs)

add_library(mss STATIC ${MSS_SOURCES} ${MSS_PUBLIC_HEADERS})
mss_configure_target(mss "${MSS_KERNEL_TARGETS}")
add_library(mss::mss ALIAS mss)

if(MSS_BUILD_TESTS)
  # the same library with the scalar kernels only, for tests/simd (never installed)
  add_library(mss_nosimd STATIC EXCLUDE_FROM_ALL ${MSS_SOURCES} ${MSS_PUBLIC_HEADERS})
  mss_configure_target(mss_nosimd scalar)
  target_compile_definitions(mss_nosimd PRIVATE MSS_NO_SIMD)
  set_target_properties(mss_nosimd PROPERTIES OUTPUT_NAME mss_nosimd)
endif()

if(NOT MSS_BUILD_PYTHON)
  add_library(mss_shared SHARED ${MSS_SOURCES} ${MSS_PUBLIC_HEADERS})
  mss_configure_target(mss_shared "${MSS_KERNEL_TARGETS}")
  target_compile_definitions(mss_shared PUBLIC MSS_SHARED)
  add_library(mss::mss_shared ALIAS mss_shared)

  include(CMakePackageConfigHelpers)
  install(TARGETS mss mss_shared EXPORT mssTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${MSS_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mss)
  install(EXPORT mssTargets NAMESPACE mss:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mss)
  configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/mssConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/mssConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mss)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mssConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mssConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mssConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mss)
  # mss.pc finds the prefix from where it lies: as many ".." as LIBDIR/pkgconfig has parts
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(MSS_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  else()
    string(REGEX REPLACE "[^/]+" ".." MSS_PC_UP "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
    set(MSS_PC_PREFIX "\${pcfiledir}/${MSS_PC_UP}")
  endif()
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/mss.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mss.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mss.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

set(MSS_SOURCES
  src/names.c
  src/errors.c
  src/settings.c
  src/scene.c
  src/world.c
  src/particle.c
  src/spring.c
  src/pair_set.c
  src/step.c
  src/fp_modes.c
  src/forces.c
  src/plan.c
  src/pool.c
  src/parallel.c
  src/walls.c
  src/implicit.c
  src/stability.c
  src/edit.c
  src/remove.c
  src/snapshot.c
  src/observe.c
  src/default_scene.c
  src/scene_write.c
  src/scene_read.c
  src/history.c
)
set(MSS_PUBLIC_HEADERS
  include/mss/base.h
  include/mss/types.h
  include/mss/mss.h
)

find_library(MSS_LIBM m)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

function(mss_configure_target tgt)
  target_include_directories(${tgt} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${tgt} PRIVATE ${MSS_WARNINGS})
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    # sqrt() never sets errno here, so the compiler may inline it and
    # vectorise around it; the library never reads errno
    target_compile_options(${tgt} PRIVATE -fno-math-errno)
  endif()
  target_compile_definitions(${tgt} PRIVATE MSS_BUILDING)
  set_target_properties(${tgt} PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON
    OUTPUT_NAME mss VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  if(MSS_LIBM)
    target_link_libraries(${tgt} PUBLIC ${MSS_LIBM})
  endif()
  target_link_libraries(${tgt} PUBLIC Threads::Threads)
endfunction()

include(GNUInstallDirs)

add_library(mss STATIC ${MSS_SOURCES} ${MSS_PUBLIC_HEADERS})
mss_configure_target(mss)
add_library(mss::mss ALIAS mss)

if(MSS_BUILD_TESTS)
  # the same library with the scalar loops only, for tests/simd (never installed)
  add_library(mss_nosimd STATIC EXCLUDE_FROM_ALL ${MSS_SOURCES} ${MSS_PUBLIC_HEADERS})
  mss_configure_target(mss_nosimd)
  target_compile_definitions(mss_nosimd PRIVATE MSS_NO_SIMD)
  set_target_properties(mss_nosimd PROPERTIES OUTPUT_NAME mss_nosimd)
endif()

if(NOT MSS_BUILD_PYTHON)
  add_library(mss_shared SHARED ${MSS_SOURCES} ${MSS_PUBLIC_HEADERS})
  mss_configure_target(mss_shared)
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

add_executable(mss-bench-grid grid.c)
target_link_libraries(mss-bench-grid PRIVATE mss::mss)
target_compile_options(mss-bench-grid PRIVATE ${MSS_WARNINGS})
set_target_properties(mss-bench-grid PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)

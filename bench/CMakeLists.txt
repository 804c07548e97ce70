# SPDX-License-Identifier: MIT
# The C side of the benchmark suite; bench/run.py drives them (./run.sh bench).
add_executable(mss-bench-grid grid.c)
target_link_libraries(mss-bench-grid PRIVATE mss::mss)
target_compile_options(mss-bench-grid PRIVATE ${MSS_WARNINGS})
set_target_properties(mss-bench-grid PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)

# The machine's memory bandwidth (a STREAM-like triad); no libmss in it.
add_executable(mss-bench-triad triad.c)
target_compile_options(mss-bench-triad PRIVATE ${MSS_WARNINGS})
set_target_properties(mss-bench-triad PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)

# The spring loop's floor: a float64 square root and division per spring; no libmss in it.
add_executable(mss-bench-divider divider.c)
target_compile_options(mss-bench-divider PRIVATE ${MSS_WARNINGS} -fno-math-errno)
set_target_properties(mss-bench-divider PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)

# What the edit history costs a cloth built by single calls (on against off).
add_executable(mss-bench-history history.c)
target_link_libraries(mss-bench-history PRIVATE mss::mss)
target_compile_options(mss-bench-history PRIVATE ${MSS_WARNINGS})
set_target_properties(mss-bench-history PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)

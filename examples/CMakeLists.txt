# SPDX-License-Identifier: MIT
# Builds the example against an installed libmss: cmake -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.22)
project(mss_example LANGUAGES C)
find_package(mss CONFIG REQUIRED)
add_executable(hanging_chain hanging_chain.c)
target_link_libraries(hanging_chain PRIVATE mss::mss)

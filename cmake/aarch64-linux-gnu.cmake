# SPDX-License-Identifier: MIT
# Cross-compiling for arm64 Linux with Debian's cross toolchain
# (gcc-aarch64-linux-gnu, libc6-dev-arm64-cross; cmocka from the arm64
# architecture for the tests: scripts/setup.sh test installs them), running
# the programs under qemu-user:
#   cmake -S . -B build-arm64 --toolchain cmake/aarch64-linux-gnu.cmake
# tests/cross/run.sh builds with it and runs the C tests under qemu.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /usr/lib/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# the arm64 packages' pkg-config files (Debian's multiarch layout), not the host's
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
# the arm64 C library of the multiarch packages (libc6:arm64, which cmocka
# brings) serves the programs: qemu-aarch64 finds it in /lib; with -L
# /usr/aarch64-linux-gnu instead, threads hung under qemu 7.2 here
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)

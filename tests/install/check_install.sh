#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs libmss into a temporary prefix and builds examples/hanging_chain.c
# against the installed package twice: with CMake's find_package(mss CONFIG)
# and with pkg-config. Each build must run and print a stable report.
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# the README's commands: configure with the defaults (no prefix), choose the
# prefix when installing
cmake -S "$top" -B "$work/build" -G Ninja -DMSS_BUILD_TESTS=OFF -DMSS_BUILD_BENCH=OFF >/dev/null
cmake --build "$work/build" >/dev/null
cmake --install "$work/build" --prefix "$work/prefix" >/dev/null

# 1. CMake package
cmake -S "$top/examples" -B "$work/example" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/example" >/dev/null
"$work/example/hanging_chain" | tee "$work/cmake.txt" | tail -n 1
grep -q ': stable$' "$work/cmake.txt"

# 2. pkg-config (shared library, found at run time through LD_LIBRARY_PATH)
libdir=$(find "$work/prefix" -name mss.pc -printf '%h\n' | head -n 1)
export PKG_CONFIG_PATH="$libdir"
case "$(pkg-config --cflags mss)" in
  *"$work/prefix"*|*"$(cd "$libdir/../.." && pwd)"*) ;;
  *) echo "install check: pkg-config points elsewhere: $(pkg-config --cflags --libs mss)" >&2; exit 1 ;;
esac
cc -std=c99 -Wall -Wextra -pedantic -Werror "$top/examples/hanging_chain.c" \
  $(pkg-config --cflags --libs mss) -lm -o "$work/hanging_chain_pc"
LD_LIBRARY_PATH="$libdir/.." "$work/hanging_chain_pc" | tee "$work/pc.txt" | tail -n 1
grep -q ': stable$' "$work/pc.txt"
cmp "$work/cmake.txt" "$work/pc.txt"
echo "install check: CMake and pkg-config builds agree"

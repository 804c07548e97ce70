#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The same bits on every supported compiler and CPU. Builds the library, its
# C tests and benchmarks for arm64 (cmake/aarch64-linux-gnu.cmake: Debian's
# cross GCC) and runs the C tests under qemu-user, where the kernels run on
# NEON, the scalar target and the emulated 4- and 8-lane vectors; builds
# the hash program with clang on x86-64; then compares the state hash of
# the test cloth after every integrator, both wall rules, on one and two
# threads, and with contacts (tests/simd/step_hash.c, which itself checks every kernel target
# against the scalar one) from x86-64 GCC, x86-64 clang and arm64 GCC: every
# line must be the same.
#   tests/cross/run.sh [X86_BUILD_DIR]   (default build: the Release build
#                                         of ./run.sh test, with its tests)
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
ref=${1:-$top/build}
cd "$top"
qemu=(qemu-aarch64)

echo "== cross: arm64 (aarch64-linux-gnu-gcc), the C tests under qemu-user"
cmake -S . -B build-arm64 -G Ninja -DMSS_WERROR=ON --toolchain cmake/aarch64-linux-gnu.cmake >/dev/null
cmake --build build-arm64 >/dev/null
(cd build-arm64 && ctest --output-on-failure)
"${qemu[@]}" build-arm64/bench/mss-bench-divider --runs 1 >/dev/null

echo "== cross: x86-64 clang"
CC=clang cmake -S . -B build-clang -G Ninja -DMSS_WERROR=ON -DMSS_BUILD_BENCH=OFF >/dev/null
cmake --build build-clang --target step_hash_mss >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$ref/tests/simd/step_hash_mss" >"$work/x86-gcc.txt"
build-clang/tests/simd/step_hash_mss >"$work/x86-clang.txt"
"${qemu[@]}" build-arm64/tests/simd/step_hash_mss >"$work/arm64-gcc.txt"
status=0
for other in x86-clang arm64-gcc; do
  if ! diff "$work/x86-gcc.txt" "$work/$other.txt" >"$work/diff.txt"; then
    echo "cross: $other differs from x86-gcc:" >&2
    cat "$work/diff.txt" >&2
    status=1
  fi
done
if [ $status -eq 0 ]; then
  echo "cross: the same $(wc -l <"$work/x86-gcc.txt") state hashes from x86-64 GCC, x86-64 clang and arm64 GCC"
fi
exit $status

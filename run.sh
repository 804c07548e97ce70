#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The project's commands. Each sets the machine up first (scripts/setup.sh).
#   ./run.sh main    the viewer on the default scene; with no display it runs
#                    the demo of the specification's nine items headless and
#                    writes screenshots and state dumps to out/
#   ./run.sh test    every test: C (plain, ASan+UBSan, TSan), C on arm64 under
#                    qemu and the same bits from GCC, clang and arm64, install, Python,
#                    Box2D reference, viewer, a short fuzz run, the wheel, the
#                    sdist and the Debian package
#   ./run.sh bench   the benchmark suite (minutes): writes docs/benchmarks.md
#                    and docs/img/bench-*.png (bench/run.py; --quick for a smoke run)
set -euo pipefail
top=$(cd "$(dirname "$0")" && pwd)
cd "$top"
cmd=${1:-main}

build_c() { # build dir, extra cmake args...
  local dir=$1
  shift
  cmake -S . -B "$dir" -G Ninja -DMSS_WERROR=ON "$@" >/dev/null
  cmake --build "$dir"
}

case "$cmd" in
  main)
    # only what the viewer needs: no tests, no benchmarks, no Python
    scripts/setup.sh main
    build_c build-viewer -DMSS_BUILD_VIEWER=ON -DMSS_BUILD_TESTS=OFF -DMSS_BUILD_BENCH=OFF
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      exec build-viewer/viewer/mss-viewer "${@:2}"
    fi
    mkdir -p out
    echo "main: no display: running the demo script headless (SDL_VIDEODRIVER=dummy)"
    SDL_VIDEODRIVER=dummy build-viewer/viewer/mss-viewer --script viewer/scripts/demo.txt --out-dir out "${@:2}"
    # what each file shows: the demo script's own comments, one per output
    echo "main: screenshots in out/ (each NN_name.png has its state dump NN_name.json beside it):"
    sed -n 's/^screenshot \([^ ]*\) *# *\(.*\)$/  out\/\1: \2/p' viewer/scripts/demo.txt
    ;;
  test)
    scripts/setup.sh test
    echo "== C tests (Release, -Werror)"
    build_c build -DMSS_BUILD_VIEWER=ON
    (cd build && ctest --output-on-failure)
    echo "== C tests under AddressSanitizer and UndefinedBehaviorSanitizer"
    build_c build-asan -DMSS_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug -DMSS_BUILD_BENCH=OFF
    (cd build-asan && ctest --output-on-failure)
    echo "== C: the functions taking a const world, on four threads at once, under ThreadSanitizer"
    build_c build-tsan -DMSS_SANITIZE=thread -DCMAKE_BUILD_TYPE=Debug -DMSS_BUILD_BENCH=OFF
    (cd build-tsan && ctest --output-on-failure -R c_threads)
    echo "== C on arm64 under qemu-user, and the same bits from x86-64 GCC, x86-64 clang and arm64"
    tests/cross/run.sh build
    echo "== install: the example against the installed package (CMake and pkg-config)"
    tests/install/check_install.sh
    echo "== fuzz: scene loader and API sequences, 20 s each (clang, ASan+UBSan; tests/fuzz/README.md)"
    tests/fuzz/run.sh 20
    echo "== Python package, Box2D reference, viewer and benchmark smoke tests"
    .venv/bin/python -m pip install -q .
    MSS_VIEWER="$top/build/viewer/mss-viewer" SDL_VIDEODRIVER=dummy \
      .venv/bin/python -m pytest -q tests/python tests/reference tests/viewer tests/bench
    echo "== wheel and sdist: the manylinux wheel in a fresh venv with no compiler on PATH, and the sdist"
    MSS_VIEWER="$top/build/viewer/mss-viewer" tests/install/check_wheel.sh
    echo "== Debian package: cpack -G DEB and the example against it"
    tests/install/check_deb.sh
    ;;
  bench)
    scripts/setup.sh bench
    build_c build
    .venv/bin/python -m pip install -q .
    .venv/bin/python bench/run.py --bin build/bench "${@:2}"
    ;;
  *)
    echo "usage: ./run.sh main|test|bench" >&2
    exit 2
    ;;
esac

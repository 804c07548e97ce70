#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The project's commands. Each sets the machine up first (scripts/setup.sh).
#   ./run.sh main    the viewer on the default scene; with no display it runs
#                    the demo of the specification's nine items, the editor's
#                    additions and the contacts headless and writes screenshots
#                    and state dumps to out/
#   ./run.sh test    every test: C (plain, ASan+UBSan, TSan), C on arm64 under
#                    qemu and the same bits from GCC, clang and arm64, install, Python,
#                    Box2D reference, viewer, a short fuzz run, the wheel, the
#                    sdist and the Debian package
#   ./run.sh bench   the benchmark suite (minutes): writes docs/benchmarks.md
#                    and docs/img/bench-*.png (bench/run.py; --quick for a smoke run)
#   ./run.sh python  the Python package and its [plot] extra in .venv (a build
#                    from source, about two minutes; skipped when the
#                    sources did not change since the last one)
#   ./run.sh wheel   the manylinux wheel into dist/ (scripts/wheel.sh)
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
    echo "== C: the functions taking a const world, on four threads at once, the rollouts' threads and a game's job system's, under ThreadSanitizer"
    build_c build-tsan -DMSS_SANITIZE=thread -DCMAKE_BUILD_TYPE=Debug -DMSS_BUILD_BENCH=OFF
    (cd build-tsan && ctest --output-on-failure -R "c_threads|c_rollout|c_embedding")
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
  python)
    # the package for a Python user: .venv with libmss and matplotlib,
    # Pillow and tqdm (the [plot] extra); nothing for the tests or the viewer
    scripts/setup.sh python
    if [ ! -x .venv/bin/python ]; then
      echo "python: creating the venv .venv"
      python3 -m venv .venv
    fi
    # the sources the package is built from: unchanged since the last
    # install (the stamp in .venv), nothing is rebuilt
    sources=$( (git ls-files -z libmss bindings CMakeLists.txt pyproject.toml LICENSE 2>/dev/null || true) |
      xargs -0 -r sha256sum | sha256sum | cut -d' ' -f1)
    stamp=.venv/.libmss-sources
    if [ -n "$(git ls-files libmss 2>/dev/null)" ] && cmp -s <(echo "$sources") "$stamp" &&
      .venv/bin/python -c 'import libmss, matplotlib, PIL, tqdm' 2>/dev/null; then
      echo "python: libmss $(.venv/bin/python -c 'import libmss; print(libmss.__version__)') is installed and its sources did not change"
    else
      echo "python: building and installing libmss[plot] into .venv (pip install '.[plot]', about two minutes)"
      start=$SECONDS
      .venv/bin/python -m pip install -q ".[plot]"
      echo "$sources" >"$stamp"
      echo "python: built and installed in $((SECONDS - start)) s"
    fi
    .venv/bin/python -m libmss
    echo "python: ready: .venv/bin/python, then 'import libmss' (README.md, From Python)"
    ;;
  wheel)
    # the manylinux wheel, for pip install elsewhere (no compiler needed there)
    scripts/setup.sh python
    if [ ! -x .venv/bin/python ]; then python3 -m venv .venv; fi
    if ! .venv/bin/python -m auditwheel --version >/dev/null 2>&1 || [ ! -x .venv/bin/patchelf ]; then
      .venv/bin/python -m pip install -q -c requirements-dev.txt auditwheel patchelf
    fi
    wheel=$(scripts/wheel.sh dist .venv/bin/python | tail -n 1)
    echo "wheel: $wheel (pip install $wheel)"
    ;;
  *)
    echo "usage: ./run.sh main|test|bench|python|wheel" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Sets up a Debian 12 machine for libmss. Safe to run again: it installs
# only what is missing.
#   scripts/setup.sh main   what the viewer builds and runs with (Debian packages)
#   scripts/setup.sh test   and what the tests need: cmocka, clang for the
#                           sanitizers and the fuzzers, the arm64 cross
#                           toolchain and qemu-user (with Debian's arm64
#                           architecture added for cmocka), and a Python venv
#                           (.venv) with the test and benchmark packages (the default)
#   scripts/setup.sh bench  the same as test
#   scripts/setup.sh python what the Python package builds with (a compiler,
#                           CMake, Python's venv and headers; no viewer
#                           packages, no venv: ./run.sh python makes it)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
profile=${1:-test}

# the build tools; the viewer: SDL2, its TTF and image add-ons, Dear ImGui
# for the panel, a font, and ffmpeg for --record
build=(build-essential cmake ninja-build pkg-config git)
packages=(
  "${build[@]}"
  libsdl2-dev libsdl2-ttf-dev libsdl2-image-dev libimgui-dev fonts-dejavu-core ffmpeg
)
case "$profile" in
  main) ;;
  python) packages=("${build[@]}" python3 python3-venv python3-dev) ;;
  # the tests: cmocka, clang for the sanitizers and the fuzzers, Python;
  # file and dpkg-dev for cpack's Debian package (its shared-library depends);
  # the arm64 build of the C tests under qemu (tests/cross/run.sh)
  test | bench)
    packages+=(python3 python3-venv python3-dev libcmocka-dev clang libclang-rt-14-dev file dpkg-dev
      gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user libcmocka-dev:arm64)
    ;;
  *)
    echo "usage: scripts/setup.sh [main|test|bench|python]" >&2
    exit 2
    ;;
esac
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  # cmocka for arm64 comes from Debian's arm64 architecture (multiarch)
  if printf '%s\n' "${missing[@]}" | grep -q ':arm64$' && ! dpkg --print-foreign-architectures | grep -qx arm64; then
    $sudo dpkg --add-architecture arm64
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ "$profile" = main ] || [ "$profile" = python ]; then exit 0; fi

# The venv is rebuilt when the requirements change.
stamp=.venv/.requirements
if [ ! -x .venv/bin/python ] || ! cmp -s requirements-dev.txt "$stamp"; then
  echo "setup: creating the Python venv in .venv"
  python3 -m venv .venv
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -r requirements-dev.txt
  cp requirements-dev.txt "$stamp"
fi

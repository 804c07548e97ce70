#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the manylinux wheel of the Python package into a directory:
# `pip wheel .` (a Release build of the C library and the bindings, about two
# minutes on two cores) and `auditwheel repair`, which checks libstdc++ and
# the rest against the manylinux policy and tags the wheel. The tools
# (auditwheel, patchelf) must be installed in the Python given.
#   scripts/wheel.sh OUT_DIR [PYTHON]   prints the wheel's path last
# Used by `./run.sh wheel` (into dist/) and tests/install/check_wheel.sh.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
out=$1
py=${2:-$top/.venv/bin/python}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "wheel: pip wheel" >&2
"$py" -m pip wheel -q --no-deps -w "$work/raw" "$top"
echo "wheel: auditwheel repair" >&2
mkdir -p "$out"
# auditwheel runs patchelf, installed beside it
PATH="$(dirname "$py"):$PATH" "$py" -m auditwheel repair -w "$work/wheel" "$work"/raw/libmss-*.whl >"$work/repair.txt" 2>&1 ||
  { cat "$work/repair.txt" >&2; exit 1; }
wheel=$(ls "$work"/wheel/libmss-*manylinux*.whl)
# the same name again (a second run) replaces the old file
mv -f "$wheel" "$out/"
echo "$out/$(basename "$wheel")"

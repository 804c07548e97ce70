#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The Python package as a user gets it, from a wheel and from an sdist:
#  1. `pip wheel .` builds the wheel and `auditwheel repair` makes it a
#     manylinux wheel (libstdc++ and the like checked against the policy;
#     scripts/wheel.sh, which ./run.sh wheel runs too), whose METADATA says
#     License-Expression: MIT and which holds LICENSE;
#  2. the repaired wheel installs in a fresh virtual environment whose PATH
#     holds no C or C++ compiler (and CC / CXX point nowhere), binary
#     packages only, and the Python tests run against it (not the `install`
#     marker, which builds from source; the viewer tests only when
#     MSS_VIEWER names a built viewer);
#  3. `python -m build --sdist` makes the sdist, which installs (a build from
#     source, in a second fresh environment) and runs the error-message and
#     API tests.
# The tools (build, auditwheel, patchelf) come from requirements-dev.txt, in
# the Python given as PYTHON (default: the project's .venv); the fresh
# environments get numpy, pytest and the extras' packages at the versions
# requirements-dev.txt pins. About five minutes, most of it two builds.
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
py=${PYTHON:-$top/.venv/bin/python}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pins="$top/requirements-dev.txt"

echo "wheel check: pip wheel and auditwheel repair (scripts/wheel.sh, as ./run.sh wheel)"
wheel=$("$top/scripts/wheel.sh" "$work/wheel" "$py" | tail -n 1)
echo "wheel check: $(basename "$wheel")"
# the licence in the wheel's metadata (PEP 639), as pyproject.toml declares it
"$py" - "$wheel" "$top/LICENSE" <<'PY'
import sys, zipfile
wheel, licence = zipfile.ZipFile(sys.argv[1]), open(sys.argv[2]).read()
names = wheel.namelist()
meta = wheel.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode().splitlines()
held = [n for n in names if n.endswith(".dist-info/licenses/LICENSE")]
if "License-Expression: MIT" not in meta or len(held) != 1 or wheel.read(held[0]).decode() != licence:
    sys.exit("wheel check: the wheel's METADATA says no MIT licence, or it does not hold LICENSE")
print("wheel check: METADATA says License-Expression: MIT; the wheel holds LICENSE")
PY

# a PATH with nothing that compiles: the fresh environment's bin and a few
# shell tools (ffmpeg for the animation tests where there is one)
mkdir -p "$work/tools"
for tool in sh bash env ffmpeg; do
  if command -v "$tool" >/dev/null; then ln -s "$(command -v "$tool")" "$work/tools/$tool"; fi
done
"$py" -m venv "$work/venv"
nocc="$work/venv/bin:$work/tools"
for compiler in cc gcc c++ g++ clang clang++; do
  if PATH="$nocc" command -v "$compiler" >/dev/null; then
    echo "wheel check: $compiler is on the test PATH" >&2
    exit 1
  fi
done
PATH="$nocc" CC=/nonexistent CXX=/nonexistent "$work/venv/bin/python" -m pip install -q --only-binary=:all: \
  -c "$pins" "$wheel[test,plot,box2d,dask,dataset]"
where=$(cd "$work" && PATH="$nocc" "$work/venv/bin/python" -c 'import libmss; print(libmss.__file__)')
case "$where" in
  "$work/venv/"*) ;;
  *) echo "wheel check: libmss imported from $where, not the wheel" >&2; exit 1 ;;
esac
viewer=(--ignore=tests/python/test_python_scene_file_viewer.py)
if [ -n "${MSS_VIEWER:-}" ]; then viewer=(); fi
echo "wheel check: the Python tests against the wheel, no compiler on PATH"
(cd "$top" && PATH="$nocc" CC=/nonexistent CXX=/nonexistent SDL_VIDEODRIVER=dummy \
  "$work/venv/bin/python" -m pytest -q -p no:cacheprovider -m "not install" "${viewer[@]}" tests/python)

echo "wheel check: python -m build --sdist"
"$py" -m build -q --sdist -o "$work/sdist" "$top" >"$work/sdist.txt" 2>&1 || { cat "$work/sdist.txt" >&2; exit 1; }
sdist=$(ls "$work"/sdist/libmss-*.tar.gz)
if tar -tzf "$sdist" | grep -E '^[^/]+/(viewer|tests|bench|\.venv)/' >/dev/null; then
  echo "wheel check: the sdist holds what sdist.exclude leaves out" >&2
  exit 1
fi
"$py" -m venv "$work/venv-sdist"
"$work/venv-sdist/bin/python" -m pip install -q -c "$pins" "$sdist" pytest
(cd "$top" && "$work/venv-sdist/bin/python" -m pytest -q -p no:cacheprovider \
  tests/python/test_python_messages.py tests/python/test_python_api.py)
echo "wheel check: the wheel and the sdist install and pass"

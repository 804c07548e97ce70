#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The Debian package for C users: builds the library alone (no tests, no
# benchmarks), packs it with `cpack -G DEB` (the CPack settings of the top
# CMakeLists.txt), checks what the package holds (the copyright file: the
# MIT licence of LICENSE), and builds
# examples/hanging_chain.c against it with CMake's find_package(mss) and with
# pkg-config; both builds must print the same stable report.
#   tests/install/check_deb.sh            unpack the package into a temporary
#                                         root (dpkg-deb -x): nothing on this
#                                         machine changes
#   tests/install/check_deb.sh --install  install it with apt-get (a fresh
#                                         machine only, as root), build against /usr
# On a new Debian 12 (the tools first; the package itself needs only libc):
#   apt-get update -qq && apt-get install -y -qq cmake ninja-build gcc libc6-dev pkg-config dpkg-dev file && tests/install/check_deb.sh --install
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
mode=${1:-unpack}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake -S "$top" -B "$work/build" -G Ninja -DMSS_BUILD_TESTS=OFF -DMSS_BUILD_BENCH=OFF >/dev/null
cmake --build "$work/build" >/dev/null
(cd "$work/build" && cpack -G DEB >/dev/null)
deb=$(ls "$work"/build/libmss-dev_*.deb)
echo "deb check: $(basename "$deb")"
dpkg-deb -f "$deb" Package Version Architecture Depends Section
# the package's version is the header's, where the version is written once
header_version=$(sed -n 's/^#define MSS_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\)$/\2/p' \
  "$top/libmss/include/mss/base.h" | paste -sd.)
if [ "$(dpkg-deb -f "$deb" Version)" != "$header_version" ]; then
  echo "deb check: version $(dpkg-deb -f "$deb" Version), libmss/include/mss/base.h says $header_version" >&2
  exit 1
fi

# what it holds: headers, static and shared library, CMake package, pkg-config
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/files.txt"
for want in '/usr/include/mss/mss.h' '/usr/include/mss/base.h' '/usr/include/mss/types.h' \
  '/usr/lib/.*libmss\.a' '/usr/lib/.*libmss\.so$' '/usr/lib/.*libmss\.so\.0' \
  '/usr/lib/.*cmake/mss/mssConfig\.cmake' '/usr/lib/.*pkgconfig/mss\.pc' \
  '/usr/share/doc/libmss-dev/copyright$'; do
  if ! grep -Eq "^$want" "$work/files.txt"; then
    echo "deb check: the package holds no $want" >&2
    cat "$work/files.txt" >&2
    exit 1
  fi
done

# the copyright file (Debian's copyright-format 1.0) says MIT and holds
# LICENSE word for word, each line indented by one space, a blank one as " ."
dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/share/doc/libmss-dev/copyright >"$work/copyright"
if ! grep -qx 'License: MIT' "$work/copyright" ||
  ! sed -n '/^License: MIT$/,$p' "$work/copyright" | tail -n +2 | sed 's/^ //; s/^\.$//' | cmp -s - "$top/LICENSE"; then
  echo "deb check: share/doc/libmss-dev/copyright does not give LICENSE as the MIT licence:" >&2
  cat "$work/copyright" >&2
  exit 1
fi
echo "deb check: $(grep '^Copyright:' "$work/copyright"), License: MIT"

if [ "$mode" = --install ]; then
  apt-get install -y -qq "$deb" >/dev/null
  root=/
  usr=/usr
else
  root=$work/root
  dpkg-deb -x "$deb" "$root"
  usr=$root/usr
fi

# 1. CMake package
cmake -S "$top/examples" -B "$work/example" -G Ninja -DCMAKE_PREFIX_PATH="$usr" >/dev/null
cmake --build "$work/example" >/dev/null
"$work/example/hanging_chain" | tee "$work/cmake.txt" | tail -n 1
grep -q ': stable$' "$work/cmake.txt"

# 2. pkg-config, the shared library (found through the loader's path when
# installed, through LD_LIBRARY_PATH when only unpacked)
pc=$(find "$usr/lib" -name mss.pc | head -n 1)
export PKG_CONFIG_PATH
PKG_CONFIG_PATH=$(dirname "$pc")
cc -std=c99 -Wall -Wextra -pedantic -Werror "$top/examples/hanging_chain.c" \
  $(pkg-config --cflags --libs mss) -lm -o "$work/hanging_chain_pc"
libdir=$(dirname "$(dirname "$pc")")
if [ "$mode" = --install ]; then
  "$work/hanging_chain_pc" >"$work/pc.txt"
else
  LD_LIBRARY_PATH="$libdir" "$work/hanging_chain_pc" >"$work/pc.txt"
fi
grep -q ': stable$' "$work/pc.txt"
cmp "$work/cmake.txt" "$work/pc.txt"
echo "deb check: the example builds against the package with CMake and pkg-config, and they agree"

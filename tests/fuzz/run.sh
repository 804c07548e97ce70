#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each one for
# SECONDS (default 20) on a copy of its seed corpus, so the corpus in the repo
# only changes by hand. Exits non-zero on the first crash, leak or broken
# invariant; the input that did it is left as crash-* in the work directory.
#   tests/fuzz/run.sh [SECONDS] [BUILD_DIR]
# The longer run for a maintainer is in tests/fuzz/README.md.
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-20}
build=${2:-$top/build-fuzz}
CC=${FUZZ_CC:-clang} cmake -S "$top/tests/fuzz" -B "$build" -G Ninja >/dev/null
cmake --build "$build"
work=$(mktemp -d "${TMPDIR:-/tmp}/mss-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
status=0
for target in fuzz_scene_load:scene fuzz_api:api; do
  name=${target%%:*}
  corpus=${target##*:}
  mkdir -p "$work/$corpus"
  cp "$top/tests/fuzz/corpus/$corpus/"* "$work/$corpus/"
  dict=()
  if [ "$corpus" = scene ]; then dict=(-dict="$top/tests/fuzz/scene.dict"); fi
  echo "== fuzz: $name for ${seconds} s (seed corpus tests/fuzz/corpus/$corpus)"
  if ! (cd "$work" && "$build/$name" "${dict[@]}" -max_total_time="$seconds" -print_final_stats=1 \
        -rss_limit_mb=2048 "$work/$corpus" >"$work/$name.log" 2>&1); then
    status=1
    grep -E "invariant broken|ERROR|SUMMARY|runtime error" "$work/$name.log" | head -20 || true
    mkdir -p "$top/build-fuzz-crashes"
    cp "$work"/crash-* "$work"/leak-* "$work"/oom-* "$work"/timeout-* "$top/build-fuzz-crashes/" 2>/dev/null || true
    echo "fuzz: $name failed; inputs copied to build-fuzz-crashes/ (log: tail of $name.log above)"
  fi
  grep -E "DONE +cov" "$work/$name.log" | tail -1 || true
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$name.log" || true
done
exit $status

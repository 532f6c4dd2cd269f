#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang (ASan + UBSan) and runs each for SECONDS
# (default 60) on a copy of its seed corpus with its dictionary. Exits 1 if any harness finds a
# crash, a leak, a timeout or an out-of-memory; the input is in build-fuzz/artifacts/<harness>/ -
# add it to tests/fuzz/corpus/<harness>/ as a regression input once fixed.
#   scripts/fuzz.sh [SECONDS]        e.g. scripts/fuzz.sh 600
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
build=build-fuzz
scripts/install-deps.sh --fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOCSIM_FUZZ=ON \
  -DTOCSIM_BUILD_TESTS=OFF -DTOCSIM_BUILD_BENCHMARKS=OFF > /dev/null
harnesses=(world_reader urdf_reader trace_reader sweep_reader)
cmake --build "$build" -j2 --target "${harnesses[@]/#/fuzz_}"

declare -A corpus=([world_reader]=world [urdf_reader]=urdf [trace_reader]=trace [sweep_reader]=sweep)
failed=0
for h in "${harnesses[@]}"; do
  c="${corpus[$h]}"
  work="$build/corpus/$h" artifacts="$build/artifacts/$h"
  mkdir -p "$work" "$artifacts"
  cp -n tests/fuzz/corpus/"$c"/* "$work"/ 2> /dev/null || true
  echo "== fuzz_$h for ${seconds} s"
  # halt on the first finding; leaks count; 10 s per input is a hang; 2 GB is a memory blow-up
  if ! ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$build/tests/fuzz/fuzz_$h" "$work" tests/fuzz/corpus/"$c" -dict=tests/fuzz/"$c".dict \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$artifacts/" -print_final_stats=1 2> "$build/$h.log"; then
    failed=1
    echo "fuzz_$h FOUND SOMETHING: see $build/$h.log and $artifacts/" >&2
  fi
  grep -E "stat::number_of_executed_units|stat::new_units_added|stat::peak_rss_mb" "$build/$h.log" || true
done
exit "$failed"

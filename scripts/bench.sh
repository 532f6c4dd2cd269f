#!/usr/bin/env bash
# The speed figures of issue 8: builds the benchmarks, runs them, and writes
# renders/bench/results.md (figure, value, same-run baseline, ratio, machine). Every figure is a
# ratio against a baseline measured in the same run, because the machine may be shared.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
out=renders/bench
mkdir -p "$out"
for b in bullet ideal render; do
  echo "== tocsim_${b}_bench" >&2
  "build/bench/tocsim_${b}_bench" --benchmark_format=json --benchmark_out="$out/$b.json" \
    --benchmark_out_format=json > /dev/null
done
/usr/bin/python3 scripts/bench_table.py "$out" > "$out/results.md.tmp"
mv "$out/results.md.tmp" "$out/results.md"
cat "$out/results.md"

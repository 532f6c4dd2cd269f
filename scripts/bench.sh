#!/usr/bin/env bash
# The speed figures of builds the benchmarks, runs them, and writes
# renders/bench/results.md (figure, value, same-run baseline, ratio, machine). Every figure is a
# ratio against a baseline measured in the same run, because the machine may be shared.
# Usage: scripts/bench.sh [PART ...]   PART: bullet ideal render trace plugin (default: all five; a part
# left out keeps its JSON from the last run, and the table says when each part ran and at what load)
set -euo pipefail
cd "$(dirname "$0")/.."
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(bullet ideal render trace plugin)
scripts/build.sh
out=renders/bench
mkdir -p "$out"
for p in "${parts[@]}"; do
  case $p in
    bullet) exe=bullet filter=-BM_Trace ;;
    # the trace writer against the Bullet tick it is a share of, in one run
    trace) exe=bullet filter='BM_Trace|BM_Bullet/100/200/[12]/1000/0/' ;;
    ideal | render | plugin) exe=$p filter=. ;;
    *)
      echo "bench.sh: unknown part '$p' (bullet, ideal, render, trace, plugin)" >&2
      exit 2
      ;;
  esac
  echo "== $p (tocsim_${exe}_bench)" >&2
  # the load other work puts on the machine while this part runs
  echo "$(date -u +%FT%TZ) $(uptime)" > "$out/$p.load"
  "build/bench/tocsim_${exe}_bench" --benchmark_filter="$filter" --benchmark_format=json \
    --benchmark_out="$out/$p.json" --benchmark_out_format=json > /dev/null
done
/usr/bin/python3 scripts/bench_table.py "$out" > "$out/results.md.tmp"
mv "$out/results.md.tmp" "$out/results.md"
cat "$out/results.md"

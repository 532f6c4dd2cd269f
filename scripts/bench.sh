#!/usr/bin/env bash
# The speed figures of builds the benchmarks, runs them, and writes
# renders/bench/results.md (figure, value, same-run baseline, ratio, machine). Every figure is a
# ratio against a baseline measured in the same run, because the machine may be shared.
# Usage: scripts/bench.sh [PART ...]   PART: bullet ideal render trace plugin start (default: all; a
# part left out keeps its output from the last run, and the table says when each part ran and at
# what load). `start` (process start and sweep throughput, bench/sweep_start.sh) compares the
# build's tocsim with the binary TOCSIM_BASELINE names (a build of the commit before the change);
# without it the part is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(bullet ideal render trace plugin start)
scripts/build.sh
out=renders/bench
mkdir -p "$out"
for p in "${parts[@]}"; do
  if [ "$p" = start ]; then
    if [ -z "${TOCSIM_BASELINE:-}" ]; then
      echo "== start: skipped (set TOCSIM_BASELINE to the tocsim binary to compare with)" >&2
      continue
    fi
    echo "== start (bench/sweep_start.sh)" >&2
    bench/sweep_start.sh -j 2 -r 5 "$TOCSIM_BASELINE" build/tocsim > "$out/start.md.tmp"
    mv "$out/start.md.tmp" "$out/start.md"
    continue
  fi
  case $p in
    bullet) exe=bullet filter=-BM_Trace ;;
    # the trace writer against the Bullet tick it is a share of, in one run
    trace) exe=bullet filter='BM_Trace|BM_Bullet/100/200/[12]/1000/0/' ;;
    ideal | render | plugin) exe=$p filter=. ;;
    *)
      echo "bench.sh: unknown part '$p' (bullet, ideal, render, trace, plugin, start)" >&2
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

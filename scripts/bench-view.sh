#!/usr/bin/env bash
# The cost of `tocsim view` on a 100-robot, 60 s Bullet run (the README's viewer figures):
#   scripts/bench-view.sh [WORK_DIR] [SECONDS]
# WORK_DIR (default /tmp/tocsim-bench-view) keeps the runs (the 100-robot trace is about 2 GB; a
# run already there is reused) and the pages. Prints, with the machine's load:
# - `tocsim view`'s wall and CPU time and peak memory, and as a same-run baseline the time to read
#   the trace file once (cat > /dev/null);
# - the frame times of both pages played at 1x for SECONDS (default 20) in the browser tests'
#   headless chromium (tests/view/view_test.cjs measure), the six-robot page as the same-run
#   baseline of what the browser and the machine cost without the team.
# Nothing is asserted: speed is measured here, never in the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/tocsim-bench-view}
seconds=${2:-20}
tocsim=build/tocsim
modules=build/src/view/web/node_modules
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ ! -x "$tocsim" ] || [ ! -d "$modules" ] || [ -z "$chromium" ]; then
  echo "bench-view: needs build/tocsim with the viewer (scripts/build.sh) and chromium" \
    "(scripts/install-deps.sh --view)" >&2
  exit 1
fi
mkdir -p "$work"
team='robots={count: 100, columns: 10, spacing: 0.6, v: [0, 0.2], omega: [-1, 1]}'
load() { echo "load: $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) on $(nproc) cores"; }

# the runs: 100 and 6 burgers on Bullet for 60 s, every tick logged
for name in bullet100 bullet6; do
  [ -f "$work/$name/summary.json" ] && continue
  echo "== running $name (60 simulated seconds; about real time for 100 robots on 2 idle cores)"
  extra=()
  [ $name = bullet100 ] && extra=(--set "$team")
  "$tocsim" run worlds/six_robots.yaml --engine bullet --duration 60 "${extra[@]}" \
    --out "$work/$name" -q > /dev/null
done

echo "== tocsim view $work/bullet100 ($(du -h "$work/bullet100/trace.csv" | cut -f1) trace.csv)"
load
start=$(date +%s.%N)
cat "$work/bullet100/trace.csv" > /dev/null
echo "baseline, reading trace.csv once: $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }') s"
/usr/bin/time -f "tocsim view: %e s wall, %U s user, %S s system, %M kB peak memory" \
  "$tocsim" view "$work/bullet100" --out "$work/bullet100.html"
"$tocsim" view "$work/bullet6" --out "$work/bullet6.html" > /dev/null

for name in bullet6 bullet100; do
  echo "== the $name page, played at 1x for $seconds s"
  load
  node tests/view/view_test.cjs measure --modules "$modules" --chromium "$chromium" \
    --page "$work/$name.html" --seconds "$seconds" | grep -v '^{'
done
load

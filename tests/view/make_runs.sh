#!/usr/bin/env bash
# The run folders the browser tests open, and their pages:
#   make_runs.sh TOCSIM RUNS_DIR
# bullet/ (six burgers on Bullet, 1 s: slip and pitch columns), formation/ (the wedge, 4 s),
# compare/ (tocsim compare, 0.4 s), sweep/ (tiny.sweep.yaml, two runs, every page with --all),
# wheelie/ (a pioneer at 7 N m towards 400 m/s: stopped by a wheelie, exit 1, its folder written),
# team/ (100 burgers on the ideal engine, 20 s, every 20th tick: the page the frame times are
# measured on in the suite; scripts/bench-view.sh measures a 60 s Bullet run's).
set -euo pipefail
tocsim=$1
runs=$2
here=$(cd "$(dirname "$0")" && pwd)
worlds=$here/../../worlds
rm -rf "$runs"
mkdir -p "$runs"
"$tocsim" run "$worlds/six_robots.yaml" --engine bullet --duration 1 --out "$runs/bullet" -q --view
"$tocsim" run "$worlds/formation/wedge_figure8.yaml" --duration 4 --out "$runs/formation" -q
"$tocsim" view "$runs/formation"
"$tocsim" compare "$worlds/six_robots.yaml" --duration 0.4 --out "$runs/compare" >/dev/null
"$tocsim" view "$runs/compare"
"$tocsim" sweep "$here/tiny.sweep.yaml" --out "$runs/sweep" -q >/dev/null
"$tocsim" view "$runs/sweep" --all
if "$tocsim" run "$worlds/pioneer_slip.yaml" --set tau_max=7 --set 'reference={v: 400, omega: 0}' \
    --set controller.law=timeopt --duration 1.5 --out "$runs/wheelie" -q >/dev/null 2>&1; then
  echo "make_runs: the wheelie run did not stop" >&2
  exit 1
fi
"$tocsim" view "$runs/wheelie"
"$tocsim" run "$worlds/six_robots.yaml" --engine ideal --duration 20 --log-every 20 \
    --set 'robots={count: 100, columns: 10, spacing: 0.6, v: [0, 0.2], omega: [-1, 1]}' \
    --out "$runs/team" -q --view >/dev/null
"$tocsim" run "$worlds/six_robots_meshes.yaml" --duration 0.5 --out "$runs/mesh" -q --view

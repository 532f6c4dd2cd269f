#!/usr/bin/env bash
# Runs per second of `tocsim sweep -j J --no-plots` over 200 small ideal runs (six robots, 0.6 s,
# every 100th tick logged), and the wall time of one such run and of `tocsim --help` (process start), for each
# given tocsim binary, alternated round by round in one invocation so a shared machine loads them
# alike; the best of ROUNDS is reported. Usage: bench/sweep_start.sh [-j J] [-r ROUNDS] TOCSIM...
# Prints a markdown table (figure, binary, best, median) and the load before and after.
set -euo pipefail
jobs=2 rounds=5
while getopts "j:r:" o; do
  case $o in
    j) jobs=$OPTARG ;;
    r) rounds=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "usage: $0 [-j J] [-r ROUNDS] TOCSIM..." >&2; exit 2; }
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# 20 torque limits x 2 laws x 5 noise seeds = 200 runs
taus=$(python3 -c "print(', '.join(f'{0.01 + 0.002 * k:.3f}' for k in range(20)))")
cat > "$tmp/start.sweep.yaml" <<YAML
name: start
world: $src/worlds/six_robots.yaml
axes:
  tau_max: [$taus]
  controller.law: [timeopt, timeopt-local]
  duration: [0.6]
  noise.speed_std: [0.02]
  log_every: [100]
seeds: 5
YAML
now() { date +%s.%N; }
declare -A sweep_s run_s help_s
echo "load before: $(uptime)"
for ((r = 0; r < rounds; ++r)); do
  for ((b = 1; b <= $#; ++b)); do
    exe=${!b}
    rm -rf "$tmp/out"
    t0=$(now)
    "$exe" sweep "$tmp/start.sweep.yaml" --out "$tmp/out" -j "$jobs" --no-plots -q > /dev/null
    t1=$(now)
    rm -rf "$tmp/one"
    "$exe" run "$src/worlds/six_robots.yaml" --duration 0.6 -q --out "$tmp/one" > /dev/null
    t2=$(now)
    "$exe" --help > /dev/null
    t3=$(now)
    sweep_s[$b]+="$(echo "$t1 - $t0" | bc) "
    run_s[$b]+="$(echo "$t2 - $t1" | bc) "
    help_s[$b]+="$(echo "$t3 - $t2" | bc) "
  done
done
echo "load after: $(uptime)"
echo
echo "| figure | binary | best | median |"
echo "|---|---|---|---|"
stat() {  # best and median of a list: "kind values"
  python3 -c "
import sys, statistics
kind, v = sys.argv[1], sorted(float(x) for x in sys.argv[2].split())
if kind == 'rate':
    print(f'{200 / v[0]:.1f} runs/s | {200 / statistics.median(v):.1f} runs/s')
else:
    print(f'{1000 * v[0]:.1f} ms | {1000 * statistics.median(v):.1f} ms')" "$1" "$2"
}
for ((b = 1; b <= $#; ++b)); do
  echo "| sweep, 200 small ideal runs, -j $jobs | ${!b} | $(stat rate "${sweep_s[$b]}") |"
done
for ((b = 1; b <= $#; ++b)); do
  echo "| one small ideal run (process included) | ${!b} | $(stat ms "${run_s[$b]}") |"
done
for ((b = 1; b <= $#; ++b)); do
  echo "| tocsim --help (process start) | ${!b} | $(stat ms "${help_s[$b]}") |"
done

#!/usr/bin/env bash
# `tocsim view` on a corrupt or truncated folder: exit 2, a message naming the file (and its line
# where there is one), and nothing written: no page, no temporary file.
#   bad_folders.sh TOCSIM RUNS_DIR   (RUNS_DIR from make_runs.sh)
set -uo pipefail
tocsim=$1
runs=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

# expect_refusal NAME DIR PATTERN [FLAGS...]: exit 2, stderr matches PATTERN, DIR unchanged
expect_refusal() {
  local name=$1 dir=$2 pattern=$3
  shift 3
  local before after code
  before=$(cd "$dir" && find . -type f | sort | xargs -d '\n' md5sum)
  "$tocsim" view "$dir" "$@" >"$work/out" 2>"$work/err"
  code=$?
  after=$(cd "$dir" && find . -type f | sort | xargs -d '\n' md5sum)
  if [ "$code" -eq 2 ] && grep -Eq -- "$pattern" "$work/err" && [ "$before" = "$after" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name: exit $code (want 2), stderr: $(cat "$work/err")"
    [ "$before" = "$after" ] || echo "  and the folder changed: $(diff <(echo "$before") <(echo "$after"))"
  fi
}

# a fresh copy of the Bullet run without its page
fresh() {
  rm -rf "$work/$1"
  cp -r "$runs/bullet" "$work/$1"
  rm -f "$work/$1/view.html"
  echo "$work/$1"
}

d=$(fresh cut_mid_row)
size=$(stat -c %s "$d/trace.csv")
truncate -s $((size - 40)) "$d/trace.csv"
expect_refusal "trace cut inside a row" "$d" "trace\.csv:[0-9]+: error: row has [0-9]+ fields"

d=$(fresh cut_row)
head -n -1 "$d/trace.csv" >"$d/t" && mv "$d/t" "$d/trace.csv"
expect_refusal "trace without its last row" "$d" "trace\.csv:[0-9]+: error: .*do not make whole ticks"

d=$(fresh cut_tick)
head -n -6 "$d/trace.csv" >"$d/t" && mv "$d/t" "$d/trace.csv"
expect_refusal "trace without its last tick" "$d" "trace\.csv:[0-9]+: error: the trace ends at t = .* \(truncated\?\)"

d=$(fresh bad_number)
sed -i -E '5s/^([^,]*,[^,]*,)[^,]*/\1abc/' "$d/trace.csv"
expect_refusal "a field that is not a number" "$d" "trace\.csv:5: error: column [a-z]+: .*is not a number"

d=$(fresh empty_trace)
: >"$d/trace.csv"
expect_refusal "an empty trace" "$d" "trace\.csv.*error: .*empty"

d=$(fresh cut_summary)
size=$(stat -c %s "$d/summary.json")
truncate -s $((size / 2)) "$d/summary.json"
expect_refusal "summary cut in half" "$d" "summary\.json:[0-9]+: error: not valid JSON"

d=$(fresh no_robots)
sed -i '/"n_robots"/d' "$d/summary.json"
expect_refusal "summary without n_robots" "$d" "summary\.json: error: n_robots: missing"

d=$(fresh more_robots)
sed -i 's/"n_robots": 6/"n_robots": 7/' "$d/summary.json"
expect_refusal "summary with more robots than the trace" "$d" "trace\.csv:[0-9]+: error: .*(whole ticks|expected robot)"

d=$(fresh no_urdf)
rm "$d/robot.urdf"
expect_refusal "no robot.urdf" "$d" "robot\.urdf.*error"

d=$(fresh no_trace)
rm "$d/trace.csv"
expect_refusal "no trace" "$d" "trace\.csv: error: missing"

d=$(fresh budget)
expect_refusal "a budget below the viewer's own size" "$d" "error: the page would be .* MB \(the viewer alone takes .* raise --max-mb" --max-mb 0.01
expect_refusal "over the size budget" "$d" "error: the page would be .* MB .*--max-mb 1; pass --fps [0-9.]+ or less" --max-mb 1
# the --fps the message suggests fits the budget
fps=$(sed -E 's/.*pass --fps ([0-9.]+) or less.*/\1/' "$work/err")
if "$tocsim" view "$d" --max-mb 1 --fps "$fps" -q && [ "$(stat -c %s "$d/view.html")" -le 1000000 ]; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL: the suggested --fps $fps does not fit the budget"
fi

mkdir -p "$work/empty"
expect_refusal "an empty folder" "$work/empty" "empty: error: not a run folder"

rm -rf "$work/compare" && cp -r "$runs/compare" "$work/compare" && rm -f "$work/compare/view.html"
truncate -s 100 "$work/compare/bullet/trace.csv"
expect_refusal "a compare folder with a truncated run" "$work/compare" "compare/bullet/trace\.csv:[0-9]+: error"

rm -rf "$work/sweep" && cp -r "$runs/sweep" "$work/sweep" && rm -f "$work/sweep/view.html"
sed -i '2s/,[^,]*$//' "$work/sweep/sweep.csv"
expect_refusal "a sweep.csv row without its last field" "$work/sweep" "sweep\.csv:2: error: row has"

"$tocsim" view "$work/nowhere" >/dev/null 2>"$work/err"
if [ $? -eq 2 ] && grep -q "nowhere: error: no such folder" "$work/err"; then passed=$((passed + 1)); else
  failed=$((failed + 1)); echo "FAIL: a folder that does not exist: $(cat "$work/err")"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

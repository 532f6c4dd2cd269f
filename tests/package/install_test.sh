#!/usr/bin/env bash
# The installed package as a user meets it: `cmake --install` into a prefix that is then moved
# elsewhere; from an empty folder, with no source tree, build tree or LD_LIBRARY_PATH in sight,
# run an installed world, render it, plot it, run the installed example plugin by its bare name,
# copy the example plugin's sources, build them against the installed <tocsim/tocsim_plugin.h>
# and run them through $TOCSIM_PLUGIN_PATH, and use the Python package's own default world.
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/first" >/dev/null
mv "$tmp/first" "$tmp/moved"
p=$tmp/moved
share=$p/share/tocsim
for d in models/burger worlds/paper examples/plugins/timeopt_local_c examples/python; do
  [ -d "$share/$d" ] || fail "no share/tocsim/$d in the installed tree"
done
for f in copyright LICENSE CITATION.cff; do
  [ -f "$p/share/doc/tocsim/$f" ] || fail "no share/doc/tocsim/$f"
done
plugins=$(find "$p" -path '*/tocsim/plugins/libtimeopt_local_c.so')
[ -n "$plugins" ] || fail "the example plugins are not installed under LIBDIR/tocsim/plugins"

mkdir "$tmp/empty"
cd "$tmp/empty"
unset LD_LIBRARY_PATH TOCSIM_PLUGIN_PATH PYTHONPATH
tocsim=$p/bin/tocsim

# a world, its video and its plots
"$tocsim" run "$share/worlds/six_robots.yaml" --out run -q --duration 0.5 >/dev/null
[ -s run/trace.csv ] && [ -s run/summary.json ] || fail "the installed world did not run"
"$tocsim" render run --out run.mp4 -q --width 160 --height 120 >/dev/null
[ -s run.mp4 ] || fail "render wrote no video"
"$tocsim" plot run >/dev/null
ls run/plots/*.png >/dev/null 2>&1 || fail "plot wrote no PNG into run/plots/"

# the installed plugin found by its bare name (worlds/plugin_example.yaml), from the moved prefix
"$tocsim" run "$share/worlds/plugin_example.yaml" --out plugin_run -q --duration 0.2 >/dev/null
grep -q '"law": "timeopt-local-c"' plugin_run/summary.json ||
  fail "plugin_example.yaml did not run the installed plugin: $(grep law plugin_run/summary.json)"
# and the lookup names the installed folder (not only the build tree's)
sed -e 's|plugin: timeopt_local_c|plugin: no_such_plugin|' "$share/worlds/plugin_example.yaml" \
  -e "s|^robot: ../models|robot: $share/models|" >nope.yaml
if "$tocsim" run nope.yaml --out nope -q >/dev/null 2>nope.err; then fail "a missing plugin ran"; fi
grep -q "$p/lib.*/tocsim/plugins/libno_such_plugin.so" nope.err ||
  fail "the plugin search does not look in the installed prefix: $(cat nope.err)"

# the example plugin copied out of the package and built against the installed header only
cp -r "$share/examples/plugins/timeopt_local_c" mylaw
cmake -S mylaw -B mylaw/build -DCMAKE_PREFIX_PATH="$p" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build mylaw/build >/dev/null
built=$(find mylaw/build -name 'libtimeopt_local_c.so')
[ -n "$built" ] || fail "the copied example plugin did not build"
mkdir own_plugins
cp "$built" own_plugins/libmy_copy.so
sed -e 's|plugin: timeopt_local_c|plugin: my_copy|' -e "s|^robot: ../models|robot: $share/models|" \
  "$share/worlds/plugin_example.yaml" >mine.yaml
TOCSIM_PLUGIN_PATH=/nonexistent:$PWD/own_plugins "$tocsim" run mine.yaml --out mine -q --duration 0.2 >/dev/null
cmp <(cut -d, -f1-12 mine/trace.csv) <(cut -d, -f1-12 plugin_run/trace.csv) ||
  fail "the rebuilt plugin's trace differs from the installed one's"

# Python from the moved tree: the default world comes from the package's share/tocsim
pydir=$(find "$p" -type d -path '*/dist-packages' | head -1)
if [ -n "$pydir" ]; then
  PYTHONPATH=$pydir /usr/bin/python3 -c "
import tocsim, sys
e = tocsim.ConsensusEnv(set={'duration': 0.01})
assert str(tocsim.data_dir()).startswith('$p/'), tocsim.data_dir()
assert tocsim._tocsim.__file__.startswith('$p/')
" || fail "the installed Python package does not find its data"
  # a venv made with --system-site-packages from the same interpreter (numpy from the system)
  if /usr/bin/python3 -m venv --system-site-packages "$tmp/venv" >/dev/null 2>&1; then
    PYTHONPATH=$pydir "$tmp/venv/bin/python" -c "
import numpy, tocsim
w = tocsim.load_world(tocsim.find_world('six_robots'), set={'duration': 0.05})
assert tocsim.run(w).trace['wR'].shape == (51, 6)
" || fail "the Python package does not run in a --system-site-packages venv"
  fi
fi
echo "install_test: ok"

#!/usr/bin/env bash
# The installed package from the outside: installs the build into a prefix, moves the prefix (the
# package must be relocatable), builds tests/package/consumer against it with find_package and
# with pkg-config, runs a world through the C++ API and the consumer's plugin through the
# installed `tocsim`. Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "consumer_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/first" >/dev/null
mv "$tmp/first" "$tmp/prefix"
prefix=$tmp/prefix
[ -x "$prefix/bin/tocsim" ] || fail "no bin/tocsim in the installed tree"
[ -f "$prefix/include/tocsim/tocsim.h" ] && [ -f "$prefix/include/tocsim/tocsim_plugin.h" ] ||
  fail "the public headers are not under include/tocsim/"
# only the public headers are installed
extra=$(find "$prefix/include" -type f ! -name tocsim.h ! -name tocsim_plugin.h)
[ -z "$extra" ] || fail "private headers installed: $extra"

# the README's C++ example, built with the consumer
/usr/bin/python3 - "$src/README.md" "$tmp/readme_example.cpp" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
section = text.split("## In your own CMake project", 1)[1].split("\n## ", 1)[0]
open(sys.argv[2], "w").write(re.search(r"```cpp\n(.*?)```", section, re.S).group(1))
PY

# find_package(tocsim) from the moved prefix
cmake -S "$src/tests/package/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release -DTOCSIM_README_EXAMPLE="$tmp/readme_example.cpp" >/dev/null
cmake --build "$tmp/consumer" -j2 >/dev/null
[ "$(cat "$tmp/consumer/tocsim_executable.txt")" = "$prefix/bin/tocsim" ] ||
  fail "TOCSIM_EXECUTABLE is $(cat "$tmp/consumer/tocsim_executable.txt"), not $prefix/bin/tocsim"

(cd "$src" && "$tmp/consumer/readme_example" >"$tmp/readme_out.txt") ||
  fail "the README's C++ example failed"
grep -q '"law": "custom"' "$tmp/readme_out.txt" || fail "the README example printed no summary"

# the C++ API's run equals the installed program's run of the same world, byte for byte
world=$tmp/six.yaml
sed -e "s|^tau_max:.*|tau_max: 0.05|" -e "s|^robot: ../models|robot: $src/models|" \
  "$src/worlds/six_robots.yaml" >"$world"
"$tmp/consumer/run_world" "$src/worlds/six_robots.yaml" 0.05 >"$tmp/api_summary.json"
"$prefix/bin/tocsim" run "$world" --out "$tmp/run" -q
cmp "$tmp/api_summary.json" "$tmp/run/summary.json" ||
  fail "the C++ API's summary differs from tocsim run's"

# the consumer's plugin, run by the installed program, is the built-in baseline law
sed -e "s|^controller:.*|controller: {plugin: $tmp/consumer/libsaturated_consensus.so, gain: auto}|" \
  "$world" >"$tmp/plugin.yaml"
sed -e "s|^controller:.*|controller: {law: consensus, gain: auto}|" "$world" >"$tmp/builtin.yaml"
"$prefix/bin/tocsim" run "$tmp/plugin.yaml" --out "$tmp/plugin_run" -q
"$prefix/bin/tocsim" run "$tmp/builtin.yaml" --out "$tmp/builtin_run" -q
/usr/bin/python3 - "$tmp/plugin_run/summary.json" "$tmp/builtin_run/summary.json" <<'PY'
import json, sys
plugin, builtin = (json.load(open(p)) for p in sys.argv[1:3])
assert plugin["law"] == "saturated-consensus", plugin["law"]
# the same law in another compilation unit: the same convergence time within one tick
assert plugin["convergence_time"] is not None, "the plugin's run did not converge"
assert abs(plugin["convergence_time"] - builtin["convergence_time"]) <= plugin["dt"] * 1.0001, \
    (plugin["convergence_time"], builtin["convergence_time"])
assert plugin["max_abs_torque"] <= plugin["tau_max"]
PY

# pkg-config from the moved prefix
export PKG_CONFIG_PATH=$(dirname "$(find "$prefix" -name tocsim.pc)")
[ "$(pkg-config --modversion tocsim)" = "$(sed -n 's/^project(tocsim VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")" ] ||
  fail "pkg-config --modversion tocsim says $(pkg-config --modversion tocsim)"
libdir=$(pkg-config --variable=libdir tocsim)
c++ -std=c++20 "$src/tests/package/consumer/run_world.cpp" -o "$tmp/run_world_pc" \
  $(pkg-config --cflags --libs tocsim) -Wl,-rpath,"$libdir"
"$tmp/run_world_pc" "$src/worlds/six_robots.yaml" 0.05 | cmp - "$tmp/run/summary.json" ||
  fail "the pkg-config build's summary differs"
echo "consumer_test: ok"

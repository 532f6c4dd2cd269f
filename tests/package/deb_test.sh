#!/usr/bin/env bash
# The Debian package: `cpack -G DEB` makes tocsim_<version>_amd64.deb whose Depends come from
# dpkg-shlibdeps; unpacked into a temporary root (dpkg -x), its tocsim runs.
# Usage: deb_test.sh BUILD_DIR VERSION
set -euo pipefail
build=$(realpath "$1")
version=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "deb_test: $*" >&2; exit 1; }

(cd "$tmp" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/out" >/dev/null)
deb=$tmp/out/tocsim_${version}_amd64.deb
[ -f "$deb" ] || fail "no $deb; made: $(ls "$tmp/out")"
depends=$(dpkg-deb -f "$deb" Depends)
# libraries the program links dynamically must be named, with versions
for lib in libc6 libstdc++6 libyaml-cpp liburdfdom-model libosmesa6 python3-numpy ffmpeg gnuplot; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib: $depends"
done
grep -q "(>= " <<<"$depends" || fail "Depends has no versions: $depends"
dpkg -x "$deb" "$tmp/root"
help=$("$tmp/root/usr/bin/tocsim" --help)
grep -q "run" <<<"$help" || fail "tocsim --help from the package failed"
[ -f "$tmp/root/usr/include/tocsim/tocsim.h" ] || fail "the package has no include/tocsim/tocsim.h"
# Debian's copyright file, in its machine-readable format, naming the licence
copyright=$tmp/root/usr/share/doc/tocsim/copyright
[ -f "$copyright" ] || fail "the package has no usr/share/doc/tocsim/copyright"
grep -q "^Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/" "$copyright" &&
  grep -q "^License: Apache-2.0" "$copyright" || fail "the copyright file is not DEP-5 Apache-2.0"
[ -f "$tmp/root/usr/share/tocsim/worlds/six_robots.yaml" ] || fail "the package has no worlds"
# the Python module from the unpacked tree finds the package's libtocsim, not the build's
module=$(find "$tmp/root/usr/lib/python3/dist-packages/tocsim" -name '_tocsim*.so')
[ -n "$module" ] || fail "the package has no Python module"
PYTHONPATH=$tmp/root/usr/lib/python3/dist-packages /usr/bin/python3 -c "
import tocsim, sys
sys.exit(0 if tocsim._tocsim.__file__.startswith('$tmp/root/') else 1)" ||
  fail "the packaged Python module does not import"
# ldd's whole output first: grep -q closing the pipe early would kill ldd with SIGPIPE (pipefail)
libs=$(ldd "$module")
grep -q "$tmp/root/usr/lib/.*/libtocsim.so.0" <<<"$libs" ||
  fail "the packaged module does not use the packaged libtocsim: $(ldd "$module" | grep tocsim)"
echo "deb_test: ok ($depends)"

#!/usr/bin/env bash
# The licence and the citation: LICENSE is the Apache-2.0 text, CITATION.cff parses, names the
# package's version and licence and cites the paper; the files a user copies carry SPDX lines.
# Usage: licence_test.sh SOURCE_DIR VERSION
set -euo pipefail
src=$(realpath "$1")
version=$2
fail() { echo "licence_test: $*" >&2; exit 1; }
grep -q "Apache License" "$src/LICENSE" && grep -q "Version 2.0, January 2004" "$src/LICENSE" &&
  grep -q "END OF TERMS AND CONDITIONS" "$src/LICENSE" || fail "LICENSE is not the Apache-2.0 text"
/usr/bin/python3 - "$src/CITATION.cff" "$version" <<'PY' || fail "CITATION.cff"
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))
assert c["cff-version"] == "1.2.0", c["cff-version"]
assert str(c["version"]) == sys.argv[2], (c["version"], sys.argv[2])
assert c["license"] == "Apache-2.0"
ref = c["references"][0]
assert [a["family-names"] for a in ref["authors"]] == ["Fahham", "Zaraki", "Tucker", "Spong"]
assert (ref["journal"], ref["volume"], ref["issue"], ref["start"], ref["year"]) == \
    ("Sensors", 21, 23, 7997, 2021), ref
PY
for f in include/tocsim/tocsim.h src/control/tocsim_plugin.h python/tocsim/__init__.py \
         python/tocsim/env.py examples/plugins/timeopt_local_c/timeopt_local_c.c \
         examples/plugins/formation_timeopt_local/formation_timeopt_local.c; do
  head -3 "$src/$f" | grep -q "SPDX-License-Identifier: Apache-2.0" || fail "$f has no SPDX line"
done
echo "licence_test: ok"

#!/usr/bin/env bash
# Rewrites README.md's world key table (between the world-keys markers) from the schema table in
# src/io/world_schema.cpp, through the built binary: `tocsim schema --markdown`.
# Usage: scripts/world-keys.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
tocsim="${1:-build}/tocsim"
[[ -x "$tocsim" ]] || { echo "world-keys.sh: $tocsim not built (cmake --build build --target tocsim)" >&2; exit 2; }
table="$("$tocsim" schema --markdown)"
TABLE="$table" /usr/bin/python3 - <<'PY'
import os, sys
begin = "<!-- world-keys:begin (scripts/world-keys.sh writes this) -->\n"
end = "<!-- world-keys:end -->"
text = open("README.md", encoding="utf-8").read()
b, e = text.find(begin), text.find(end)
if b < 0 or e < b:
    sys.exit("world-keys.sh: README.md lacks the world-keys markers")
new = text[: b + len(begin)] + os.environ["TABLE"] + "\n" + text[e:]
tmp = "README.md.tmp"
open(tmp, "w", encoding="utf-8").write(new)
os.replace(tmp, "README.md")
PY

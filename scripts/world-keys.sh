#!/usr/bin/env bash
# Rewrites README.md's generated tables through the built binary: the world key table (between the
# world-keys markers) from src/io/world_schema.cpp (`tocsim schema --markdown`), and the
# summary.json field table (summary-fields markers) from src/io/run_folder.cpp
# (`tocsim schema --summary --markdown`).
# Usage: scripts/world-keys.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
tocsim="${1:-build}/tocsim"
[[ -x "$tocsim" ]] || { echo "world-keys.sh: $tocsim not built (cmake --build build --target tocsim)" >&2; exit 2; }
WORLD_TABLE="$("$tocsim" schema --markdown)" SUMMARY_TABLE="$("$tocsim" schema --summary --markdown)" \
  /usr/bin/python3 - <<'PY'
import os, sys
text = open("README.md", encoding="utf-8").read()
for name, table in (("world-keys", "WORLD_TABLE"), ("summary-fields", "SUMMARY_TABLE")):
    begin = "<!-- " + name + ":begin (scripts/world-keys.sh writes this) -->\n"
    end = "<!-- " + name + ":end -->"
    b, e = text.find(begin), text.find(end)
    if b < 0 or e < b:
        sys.exit("world-keys.sh: README.md lacks the " + name + " markers")
    text = text[: b + len(begin)] + os.environ[table] + "\n" + text[e:]
new = text
tmp = "README.md.tmp"
open(tmp, "w", encoding="utf-8").write(new)
os.replace(tmp, "README.md")
PY

#!/usr/bin/env bash
# The main job: builds, then runs the paper's experiments under every law and prints the result table.
set -euo pipefail
cd "$(dirname "$0")/.."
# the build's lines go to stderr: stdout is the table alone (scripts/paper.sh > table.txt)
scripts/build.sh >&2
build/tocsim paper "$@"

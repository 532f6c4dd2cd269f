#!/usr/bin/env bash
# The main job: builds, then runs the paper's experiments under every law and prints the result table.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
build/tocsim paper "$@"

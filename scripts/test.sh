#!/usr/bin/env bash
# The test command: installs missing packages, builds, and runs every test through ctest except
# the Slurm cluster tests (label `slurm`: scripts/test-slurm.sh). The browser tests of `tocsim
# view` (label view) need chromium: --view installs it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --view
scripts/build.sh
ctest --test-dir build --output-on-failure -j2 --timeout 300 -LE slurm

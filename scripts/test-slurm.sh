#!/usr/bin/env bash
# The Slurm tests (ctest label `slurm`): installs slurm-wlm and munge if missing, builds, and runs
# them against a one-node cluster that the ctest fixture starts in build/slurm-cluster and always
# stops; the trap stops it too if ctest itself is killed.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --slurm
scripts/build.sh
trap 'scripts/slurm-local.sh stop build/slurm-cluster >/dev/null 2>&1 || true' EXIT
ctest --test-dir build --output-on-failure -L slurm --timeout 300

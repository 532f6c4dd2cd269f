#!/usr/bin/env bash
# Installs missing packages, then configures and builds tocsim into build/ (Release).
# TOCSIM_WERROR=ON (CI) turns compiler warnings into errors; TOCSIM_JOBS sets the parallel jobs
# (default: the machine's cores, nproc). Everything it prints goes to stderr, so a script's
# stdout carries only its own result (scripts/paper.sh's table).
set -euo pipefail
cd "$(dirname "$0")/.."
exec 3>&1 1>&2
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTOCSIM_WARNINGS_AS_ERRORS="${TOCSIM_WERROR:-OFF}" >/dev/null
cmake --build build -j"${TOCSIM_JOBS:-$(nproc)}"

#!/usr/bin/env bash
# Installs missing packages, then configures and builds tocsim into build/ (Release).
# TOCSIM_WERROR=ON (CI) turns compiler warnings into errors.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTOCSIM_WARNINGS_AS_ERRORS="${TOCSIM_WERROR:-OFF}" >/dev/null
cmake --build build -j2

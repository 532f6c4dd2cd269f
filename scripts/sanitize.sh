#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer, stopping at the first
# finding (halt_on_error=1; UBSan reports are fatal via -fno-sanitize-recover). Leaks count, except
# the third-party ones named in tests/sanitize/lsan.supp (OSMesa, urdfdom) with their reasons.
#   scripts/sanitize.sh [CTEST ARGS...]     e.g. scripts/sanitize.sh -R io_test
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=build-sanitize
# Python is left out: the interpreter is not built with ASan, so the ASan runtime cannot come first
# in its process (the Python tests run in the plain suite). The package tests are left out too:
# they install and repackage the build, which says nothing more about memory errors.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTOCSIM_SANITIZE=ON \
  -DTOCSIM_BUILD_BENCHMARKS=OFF -DTOCSIM_BUILD_PYTHON=OFF > /dev/null
cmake --build "$build" -j2
# handle_segv=0: a test's deliberately crashing plugin must die by SIGSEGV as in a plain build
# (a real segfault in tocsim still fails its test)
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:handle_segv=0:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=1"
# sanitized code runs several times slower: a longer per-test timeout; Slurm tests have their own job
ctest --test-dir "$build" -j2 --output-on-failure --timeout 1800 -LE 'slurm|package' "$@"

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
# intercept_tls_get_addr=0: GCC 12's sanitizer runtime (and LLVM's before 17) takes a dynamic TLS
# block whose address is 16 bytes past a page boundary for one with glibc < 2.25's header and reads
# the two words before it as a block's bounds. Blocks of the libraries the renderer dlopens (libOSMesa,
# libLLVM) land there when malloc happens to put them there, and LeakSanitizer's exit scan then
# segfaults in its tracer ("Tracer caught signal 11", a failed test that passed; CI saw it once on
# Renderer.AMeshOfTheBoxDrawsAsTheBox). Off, LSan does not treat dynamically loaded libraries' TLS as
# roots: only Mesa's and LLVM's, whose leaks are suppressed anyway.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:handle_segv=0:strict_string_checks=1:intercept_tls_get_addr=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=1"
# sanitized code runs several times slower: a longer per-test timeout; Slurm tests have their own job
ctest --test-dir "$build" -j2 --output-on-failure --timeout 1800 -LE 'slurm|package' "$@"

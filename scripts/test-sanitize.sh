#!/usr/bin/env bash
# Builds helicam and its tests with AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/ and runs the
# whole suite there but for label e2e (below): any memory error, leak or undefined behaviour aborts the test that
# triggers it.
# Usage: scripts/test-sanitize.sh [extra ctest arguments, e.g. -R cli]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHELICAM_WERROR=ON -DHELICAM_SANITIZE=ON \
  -DHELICAM_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Label e2e (the bundled samples end to end, about a minute each in build/, many times that under the
# sanitizers) runs in scripts/test.sh only: the same code paths run here through the smaller jobs of cli_tests
# and cli_hardening_tests (tests/data/run-small.toml, kill-small.toml).
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -LE e2e "$@"

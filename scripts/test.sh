#!/usr/bin/env bash
# Sets up the dependencies, builds helicam and its tests, and runs the whole suite through ctest.
# Usage: scripts/test.sh [extra ctest arguments, e.g. -R drive]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHELICAM_WERROR=ON >/dev/null
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"

#!/usr/bin/env bash
# Sets up the dependencies, builds the helicam program and runs it on the bundled sample job (design D2):
# the design report, then the finishing operations into out/d2.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$(nproc)" --target helicam
./build/helicam design samples/d2.toml
./build/helicam run samples/d2.toml --out out/d2

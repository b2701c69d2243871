#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang (AddressSanitizer, UndefinedBehaviorSanitizer) in
# build-fuzz/ and fuzzes each reader of user files for a bounded time, starting from the seed corpus
# tests/fuzz/corpus/<target>/. A crash, sanitizer report, leak, or an input slower than 30 s fails the script;
# the input is left in build-fuzz/crashes/<target>/ (add it to tests/fuzz/regressions/<target>/ with the fix).
# Usage: scripts/fuzz.sh [seconds per target, default 60]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
seconds=${1:-60}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHELICAM_FUZZ=ON -DHELICAM_BUILD_TESTS=OFF -DHELICAM_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_job_file fuzz_machine_file fuzz_toolpath_file
for target in job machine toolpath; do
  work=build-fuzz/corpus/$target  # grows with what the fuzzer finds; the seeds stay in tests/fuzz/corpus/
  mkdir -p "$work" "build-fuzz/crashes/$target"
  echo "fuzz: $target file reader, $seconds s"
  log="build-fuzz/fuzz-$target.log"
  rc=0
  "build-fuzz/fuzz_${target}_file" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 \
    -dict="tests/fuzz/$target.dict" -artifact_prefix="build-fuzz/crashes/$target/" -print_final_stats=1 \
    "$work" "tests/fuzz/corpus/$target" >"$log" 2>&1 || rc=$?
  grep -E "^(#[0-9]+[[:space:]]+DONE|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb)" "$log" || true
  if [[ $rc -ne 0 ]]; then
    tail -n 60 "$log"
    echo "fuzz: $target: failed (exit $rc); the input is in build-fuzz/crashes/$target/"
    exit 1
  fi
done
echo "fuzz: 3 passed, 0 failed"

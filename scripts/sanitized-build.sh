#!/usr/bin/env bash
# Builds the given targets in ./build-asan with clang-14, AddressSanitizer and
# UndefinedBehaviorSanitizer (every report fatal) and libFuzzer's coverage instrumentation:
# one instrumented build serves both scripts/sanitize.sh (the unit tests) and scripts/fuzz.sh
# (fuzz/fuzz_scene). Installs what is missing first.
#   scripts/sanitized-build.sh test_polymer fuzz_scene
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh clang-14 libclang-rt-14-dev libomp-14-dev

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DQFLOW_FUZZ=ON -DQFLOW_BUILD_BENCHMARKS=OFF -DQFLOW_MPI=OFF \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" >/dev/null
cmake --build build-asan -j"$(nproc)" --target "$@"

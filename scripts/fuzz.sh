#!/usr/bin/env bash
# Fuzzes scene input (fuzz/fuzz_scene.cpp: TOML text and --set overrides through parse_scene)
# for SECONDS seconds (default 60): installs what is missing, builds the target with clang-14,
# libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer in ./build-fuzz, and runs it from
# a corpus seeded with scenes/*.toml. A crash, a sanitizer report, a leak or an exception
# other than SceneError fails the script and leaves the input in build-fuzz/artifacts/.
#   scripts/fuzz.sh 60
#   build-fuzz/fuzz/fuzz_scene build-fuzz/artifacts/crash-...   # replay one input
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"

scripts/install-deps.sh clang-14 libclang-rt-14-dev libomp-14-dev

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DQFLOW_FUZZ=ON -DQFLOW_BUILD_TESTS=OFF \
  -DQFLOW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_scene

# The seed corpus is the built-in scenes; what the fuzzer adds stays in build-fuzz/corpus.
mkdir -p build-fuzz/corpus build-fuzz/artifacts
cp scenes/*.toml build-fuzz/corpus/
build-fuzz/fuzz/fuzz_scene -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/ build-fuzz/corpus

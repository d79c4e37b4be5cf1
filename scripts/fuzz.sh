#!/usr/bin/env bash
# Fuzzes scene input (fuzz/fuzz_scene.cpp: TOML text and --set overrides through parse_scene)
# for SECONDS seconds (default 60): builds the target with libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer in ./build-asan (scripts/sanitized-build.sh, the build the
# sanitized unit tests share), and runs it from a corpus seeded with scenes/*.toml. A crash, a
# sanitizer report, a leak or an exception other than SceneError fails the script and leaves
# the input in build-asan/artifacts/.
#   scripts/fuzz.sh 60
#   build-asan/fuzz/fuzz_scene build-asan/artifacts/crash-...   # replay one input
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"

scripts/sanitized-build.sh fuzz_scene

# The seed corpus is the built-in scenes; what the fuzzer adds stays in build-asan/corpus.
mkdir -p build-asan/corpus build-asan/artifacts
cp scenes/*.toml build-asan/corpus/
build-asan/fuzz/fuzz_scene -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix=build-asan/artifacts/ build-asan/corpus

#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer (-O2, every
# report fatal) in ./build-asan and runs it with ctest, leaving out the validation runs of
# minutes (label "long"), which are the same code paths as the unit tests but take ten times
# as long under the sanitizers. Extra arguments go to ctest.
#   scripts/sanitize.sh
#   scripts/sanitize.sh -R Cli     # one suite
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

sanitizers="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="$sanitizers" -DCMAKE_CXX_FLAGS="$sanitizers" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DQFLOW_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"

export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The unit-labelled tests; the statistical validation runs (labels physics, tutorial, long, and
# the large-ensemble NewtonianFluid and StepperBias suites) take the same code paths at larger
# sizes and are left to the Release run, for time.
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -L unit -E '^(NewtonianFluid|StepperBias)[.]' "$@"

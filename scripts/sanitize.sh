#!/usr/bin/env bash
# Runs the unit tests built with AddressSanitizer and UndefinedBehaviorSanitizer
# (scripts/sanitized-build.sh, clang-14, -O1, every report fatal) with ctest. The statistical
# validation runs (labels physics, tutorial, long, and the unit-labelled suites that sample
# large ensembles or long particle runs: NewtonianFluid, StepperBias, Fene, HookeanEquilibrium,
# EnsembleSizes, SteadyShear, the long AR(1) series of Autocorrelation.IntegratedTime, the sph
# runs of MethodTimeSteps.HomogeneousShearDrawsSphOnTheSharedCharts...) take
# the same code paths as the unit tests at larger sizes, and
# ten times as long under the sanitizers: they are left to the Release run. Extra arguments go
# to ctest.
#   scripts/sanitize.sh
#   scripts/sanitize.sh -R Cli     # one suite
set -euo pipefail
cd "$(dirname "$0")/.."
# The executables of the unit-labelled tests (tests/CMakeLists.txt), and qflow, which the CLI
# tests run.
scripts/sanitized-build.sh qflow test_ranks test_polymer test_grid_methods test_compare test_particles

export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -L unit \
  -E '^(NewtonianFluid|StepperBias|Fene|HookeanEquilibrium)[.]|^Autocorrelation[.]IntegratedTime|^(EnsembleSizes|WeissenbergNumbers)/(EstimatorVariance|SteadyShear)[.]|^MethodTimeSteps[.]HomogeneousShearDraws' "$@"

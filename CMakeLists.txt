cmake_minimum_required(VERSION 3.25)
project(qflow VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: qflow is a simulation code, and its benchmarks are part of correctness.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(QFLOW_NATIVE "Compile for the build machine's processor (-march=native)" ON)
option(QFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QFLOW_BUILD_BENCHMARKS "Build the benchmarks under bench/" ON)
option(QFLOW_MPI "Use MPI where it is found (Debian: libopenmpi-dev): comparisons over ranks, ensembles split over ranks" ON)
option(QFLOW_FUZZ "Build the libFuzzer target fuzz/fuzz_scene (clang; everything instrumented, with ASan and UBSan: scripts/sanitized-build.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# No floating-point contraction: a vectorised loop and its scalar remainder then round
# identically (GCC contracts a*b+c into an FMA by default even in ISO mode). FMAs are written
# out (std::fma) where they are wanted.
add_compile_options(-ffp-contract=off)
# GCC 12 reports false "may be used uninitialized" warnings inside its own AVX-512 intrinsics
# headers when Eigen uses them; they bury real warnings.
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(QFLOW_NATIVE)
  add_compile_options(-march=native)
endif()

if(QFLOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "qflow: QFLOW_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)

add_subdirectory(ranks)
add_subdirectory(polymer)
add_subdirectory(particles)
add_subdirectory(continuum)
add_subdirectory(bcf)
add_subdirectory(compare)
if(QFLOW_FUZZ)
  add_subdirectory(fuzz)
endif()

if(QFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(QFLOW_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

#pragma once
// Throughput probes for the counter-based noise and the memory system, called by the
// project's benchmark program (and by bench_noise_main.cpp), which prints the results.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "polymer/noise.h"

namespace qflow::bench {

// Seconds elapsed since `start` on the steady clock.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Standard normals per second produced by polymer::noise::standard_normals filling two
// components for n indices per call (n = 10^6 is typical), the index range split into
// `threads` contiguous chunks, one per OpenMP thread, each thread calling standard_normals
// once on its chunk. Calls (with increasing step) are repeated for at least 0.5 s.
inline double normals_per_second(int threads, std::size_t n) {
  namespace noise = polymer::noise;
  constexpr int components = 2;
  std::vector<double> x(n), y(n);
  double* const out_all[components] = {x.data(), y.data()};
  const noise::Key key{20240601u, noise::Stream::dumbbell_increment};
  std::uint64_t step = 0;
  // Fills all n indices at step `step`, in parallel.
  const auto fill = [&](std::uint64_t s) {
#pragma omp parallel num_threads(threads)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto nt = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
      double* const out[components] = {out_all[0] + begin, out_all[1] + begin};
      noise::standard_normals(key, static_cast<std::uint32_t>(begin), 0, s, end - begin, components,
                              out);
    }
  };
  fill(step++);  // warm-up: threads started, pages touched
  std::size_t calls = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    fill(step++);
    ++calls;
    elapsed = seconds_since(start);
  } while (elapsed < 0.5);
  return static_cast<double>(calls) * static_cast<double>(n) * components / elapsed;
}

// STREAM triad bandwidth a[i] = b[i] + s c[i] over arrays of 2^25 doubles with `threads`
// OpenMP threads (static schedule, first-touch initialised in the same pattern), best of
// ten repetitions, counting 24 bytes per element (read b, c; write a), in GB/s (10^9 B/s).
inline double triad_bandwidth_gbs(int threads) {
  constexpr std::size_t n = std::size_t{1} << 25;
  constexpr int repetitions = 10;
  const auto a = std::make_unique_for_overwrite<double[]>(n);
  const auto b = std::make_unique_for_overwrite<double[]>(n);
  const auto c = std::make_unique_for_overwrite<double[]>(n);
  double* const pa = a.get();
  const double* const pb = b.get();
  const double* const pc = c.get();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  const double s = 3.0;
  double best = 1e300;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
#pragma omp parallel for simd schedule(static) num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    best = std::min(best, seconds_since(start));
  }
  return 3.0 * sizeof(double) * static_cast<double>(n) / best / 1e9;
}

}  // namespace qflow::bench

// Prints the throughput probes of bench_noise_core.h: standard normals per second on one
// and two threads, and the STREAM triad bandwidth.
#include <cstdio>

#include "bench/bench_noise_core.h"

int main() {
  constexpr std::size_t n = 1'000'000;
  for (int threads : {1, 2}) {
    std::printf("standard_normals, %d thread(s), n = %zu: %.1f M normals/s\n", threads, n,
                qflow::bench::normals_per_second(threads, n) / 1e6);
  }
  for (int threads : {1, 2}) {
    std::printf("triad, %d thread(s): %.1f GB/s\n", threads,
                qflow::bench::triad_bandwidth_gbs(threads));
  }
  return 0;
}

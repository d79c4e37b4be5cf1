// Throughput of the ensemble method (issue: foundation): dumbbell-steps per second for
// Hookean, FENE and Cohen springs in 2D and 3D, N = 10^6, on one and two threads, printed beside the
// two limits measured in the same run: the rate at which the noise module makes Gaussian
// increments, and the STREAM-triad memory bandwidth. Measures and prints; asserts nothing.
//
//   build/bench/bench_ensemble            (about 45 s)
#include <omp.h>

#include <chrono>
#include <cstdio>

#include "bench/bench_noise_core.h"
#include "polymer/ensemble.h"

namespace {

using namespace qflow::polymer;

// Dumbbell-steps per second of Ensemble::step() in simple shear at Wi = 1, repeated for at
// least `seconds` after one warm-up step.
double dumbbell_steps_per_second(int dimension, SpringLaw law, int threads, std::size_t n, double seconds) {
  omp_set_num_threads(threads);
  EnsembleParameters p;
  p.dimension = dimension;
  p.dumbbells = n;
  p.kappa(0, 1) = 1.0;
  p.dt = 0.01;
  p.spring = law == SpringLaw::hookean ? Spring::hookean() : Spring{law, 50.0};  // b = 50
  p.integrator = default_integrator(p.spring.law);
  auto ensemble = Ensemble::create(p);
  ensemble->step();
  std::size_t steps = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    ensemble->step();
    ++steps;
    elapsed = qflow::bench::seconds_since(start);
  } while (elapsed < seconds);
  return static_cast<double>(steps) * static_cast<double>(n) / elapsed;
}

}  // namespace

int main() {
  constexpr std::size_t n = 1'000'000;
  std::printf("limits measured in this run\n");
  for (int threads : {1, 2}) {
    std::printf("  noise: standard_normals (2 components), %d thread(s): %8.1f M normals/s\n", threads,
                qflow::bench::normals_per_second(threads, n) / 1e6);
  }
  for (int threads : {1, 2}) {
    std::printf("  memory: STREAM triad, %d thread(s):                   %8.1f GB/s\n", threads,
                qflow::bench::triad_bandwidth_gbs(threads));
  }
  std::printf("\nensemble step, N = %zu, simple shear Wi = 1\n", n);
  std::printf("  %-8s %-3s %-14s %18s %18s %8s\n", "spring", "D", "integrator", "1 thread [M/s]",
              "2 threads [M/s]", "speed-up");
  for (SpringLaw law : {SpringLaw::hookean, SpringLaw::fene, SpringLaw::cohen}) {
    for (int d : {2, 3}) {
      const double one = dumbbell_steps_per_second(d, law, 1, n, 1.5);
      const double two = dumbbell_steps_per_second(d, law, 2, n, 1.5);
      std::printf("  %-8s %-3d %-14s %18.1f %18.1f %8.2f\n", to_string(law), d, to_string(default_integrator(law)),
                  one / 1e6, two / 1e6, two / one);
    }
  }
  std::printf("(dumbbell-steps per second; the state is D doubles = %zu D bytes per dumbbell)\n",
              sizeof(double));
  return 0;
}

// Throughput of the grid methods on start-up Couette flow (bcf/, continuum/): for Brownian
// configuration fields, grid-point-field-steps per second (one field at one grid point
// advanced one step, with the velocity gradient, the stress average and the momentum solve
// included); for grid CONNFFESSIT, dumbbell-steps per second; on one and two threads, beside
// the ensemble method's dumbbell-steps per second (2D Hookean, the same stepper) measured in
// the same run. Measures and prints; asserts nothing.
//
// Also the memory: state bytes per field-point and the peak resident set.
//
//   build/bench/bench_grid            (about 20 s)
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>

#include "bcf/stochastic_couette.h"
#include "polymer/ensemble.h"

namespace {

using namespace qflow;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Repeats `step` for at least `seconds` after one warm-up call; steps per second.
template <class Step>
double steps_per_second(Step step, double seconds) {
  step();
  std::size_t steps = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    step();
    ++steps;
    elapsed = seconds_since(start);
  } while (elapsed < seconds);
  return static_cast<double>(steps) / elapsed;
}

double ensemble_rate(polymer::Spring spring, int threads, std::size_t n) {
  omp_set_num_threads(threads);
  polymer::EnsembleParameters p;
  p.dimension = 2;
  p.dumbbells = n;
  p.spring = spring;
  p.integrator = polymer::default_integrator(spring.law);
  p.kappa(0, 1) = 1.0;
  p.dt = 0.01;
  auto ensemble = polymer::Ensemble::create(p);
  return steps_per_second([&] { ensemble->step(); }, 1.5) * static_cast<double>(n);
}

// One realisation of the coupled start-up Couette run (beta = 1/9, Wi = 1, Re = 0.1).
double grid_rate(bcf::NoiseCorrelation correlation, polymer::Spring spring, int threads,
                 std::size_t cells, std::size_t n) {
  omp_set_num_threads(threads);
  continuum::CouetteParameters couette;
  couette.cells = cells;
  bcf::DumbbellGridParameters g;
  g.correlation = correlation;
  g.dumbbells = n;
  g.spring = spring;
  g.integrator = polymer::default_integrator(spring.law);
  g.dt = 0.002;
  bcf::StochasticCouette run(couette, g, 1);
  return steps_per_second([&] { run.step(); }, 1.5) * static_cast<double>(cells * n);
}

}  // namespace

int main() {
  constexpr std::size_t cells = 64, per_cell = 16384;  // 2^20 dumbbells (fields x points)
  double ensemble_one[2];
  std::printf("ensemble step, N = %zu, 2D, simple shear Wi = 1\n", cells * per_cell);
  for (bool fene : {false, true}) {
    const polymer::Spring spring = fene ? polymer::Spring::fene(50.0) : polymer::Spring::hookean();
    ensemble_one[fene] = ensemble_rate(spring, 1, cells * per_cell);
    const double two = ensemble_rate(spring, 2, cells * per_cell);
    std::printf("  %-8s 1 thread: %8.1f M dumbbell-steps/s;  2 threads: %8.1f M/s (%.1f M/s per core)\n",
                fene ? "fene" : "hookean", ensemble_one[fene] / 1e6, two / 1e6, two / 2e6);
  }
  std::printf("\n");
  std::printf("start-up Couette, %zu cells, %zu fields (bcf) or dumbbells per cell (connffessit), 2D,\n"
              "one realisation, coupled step (stepper + stress average + momentum solve)\n", cells, per_cell);
  std::printf("  %-12s %-8s %16s %16s %16s %14s\n", "method", "spring", "1 thread [M/s]", "2 threads [M/s]",
              "per core, 2 thr", "1 thr / ensemble");
  // The last column compares with the ensemble of the same spring on one thread.
  for (auto correlation : {bcf::NoiseCorrelation::configuration_fields, bcf::NoiseCorrelation::independent_cells}) {
    for (bool fene : {false, true}) {
      const polymer::Spring spring = fene ? polymer::Spring::fene(50.0) : polymer::Spring::hookean();
      const double one = grid_rate(correlation, spring, 1, cells, per_cell);
      const double two = grid_rate(correlation, spring, 2, cells, per_cell);
      std::printf("  %-12s %-8s %16.1f %16.1f %16.1f %14.2f\n",
                  correlation == bcf::NoiseCorrelation::configuration_fields ? "bcf" : "connffessit",
                  fene ? "fene" : "hookean", one / 1e6, two / 1e6, two / 2e6, one / ensemble_one[fene]);
    }
  }
  std::printf("(bcf: grid-point-field-steps/s; connffessit: dumbbell-steps/s)\n");
  // Memory: the state is D doubles per field and grid point (or dumbbell); the process's peak
  // resident set holds one such grid (or ensemble) of 2^20 at a time.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double peak_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;  // ru_maxrss in KiB
  std::printf("memory: state %zu bytes per field-point (2D); peak resident %.1f MB, %.1f bytes per "
              "field-point of the largest grid\n",
              2 * sizeof(double), peak_bytes / 1e6, peak_bytes / static_cast<double>(cells * per_cell));
  return 0;
}

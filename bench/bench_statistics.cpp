// The cost of the standard-error estimators (compare/statistics.h) on one observable's window:
// estimate_mean (FFT autocorrelation with Sokal's window, the blocking transformation and the
// fixed blocks together), in microseconds per series and samples per second, for window
// lengths from a short SPH run's to a long ensemble run's. A run calls it once per observable at
// its end; compare the figure with the run's CPU time (README, "How honest are the error bars").
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "compare/statistics.h"

namespace {

std::vector<double> correlated_series(std::size_t n) {
  std::vector<double> x(n);
  double value = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    value = 0.9 * value + std::sin(0.7 * static_cast<double>(k) * static_cast<double>(k % 13));  // deterministic, irregular
    x[k] = value;
  }
  return x;
}

void EstimateMean(benchmark::State& state) {
  const std::vector<double> x = correlated_series(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const auto e = qflow::compare::estimate_mean(x, qflow::compare::ErrorEstimator::autocorrelation, 20);
    benchmark::DoNotOptimize(e.standard_error);
  }
  state.SetItemsProcessed(state.range(0) * state.iterations());  // samples per second
}
BENCHMARK(EstimateMean)->Arg(1400)->Arg(10000)->Arg(20000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// Google Benchmark micro-benchmarks of the inner kernels shared by every method, one core:
// the noise generator and each dumbbell stepper on one block of 1024 dumbbells (L1-resident,
// so these are compute rates; bench_ensemble measures the whole step from memory).
//
//   build/bench/bench_kernels
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "polymer/noise.h"
#include "polymer/stepper.h"

namespace {

using namespace qflow::polymer;
constexpr std::size_t block = 1024;

void standard_normals(benchmark::State& state) {
  const int components = static_cast<int>(state.range(0));
  std::array<std::vector<double>, 4> out;
  std::array<double*, 4> rows{};
  for (int c = 0; c < 4; ++c) {
    out[c].resize(block);
    rows[c] = out[c].data();
  }
  const noise::Key key{1, noise::Stream::dumbbell_increment};
  std::uint64_t step = 0;
  for (auto _ : state) {
    noise::standard_normals(key, 0, 0, step++, block, components, rows.data());
    benchmark::DoNotOptimize(rows[0][0]);
  }
  state.SetItemsProcessed(state.iterations() * block * components);
  state.SetLabel("items = normals");
}
BENCHMARK(standard_normals)->Arg(2)->Arg(3);

// One stepper advancing a block of 2D dumbbells in shear at Wi = 1 (noise precomputed).
template <class Stepper>
void advance_block(benchmark::State& state, const Stepper& stepper) {
  std::array<std::vector<double>, 2> q, xi;
  std::array<double*, 2> xi_rows{};
  const noise::Key key{2, noise::Stream::dumbbell_increment};
  for (int a = 0; a < 2; ++a) {
    q[a].assign(block, 0.5);
    xi[a].resize(block);
    xi_rows[a] = xi[a].data();
  }
  noise::standard_normals(key, 0, 0, 0, block, 2, xi_rows.data());
  for (auto _ : state) {
    DumbbellBlock<2> b{{q[0].data(), q[1].data()}, block};
    benchmark::DoNotOptimize(stepper.advance(b, xi_rows.data()));
  }
  state.SetItemsProcessed(state.iterations() * block);
  state.SetLabel("items = dumbbell-steps");
}

Tensor<2> shear() {
  Tensor<2> kappa = Tensor<2>::Zero();
  kappa(0, 1) = 1.0;
  return kappa;
}

void exact_hookean_2d(benchmark::State& state) { advance_block(state, ExactLinear<2>(shear(), 0.01)); }
void euler_hookean_2d(benchmark::State& state) {
  advance_block(state, EulerMaruyama<2>(shear(), Spring::hookean(), 0.01));
}
void euler_fene_2d(benchmark::State& state) {
  advance_block(state, EulerMaruyama<2>(shear(), Spring::fene(50.0), 0.01));
}
void semi_implicit_fene_2d(benchmark::State& state) {
  advance_block(state, SemiImplicit<2>(shear(), Spring::fene(50.0), 0.01));
}
BENCHMARK(exact_hookean_2d);
BENCHMARK(euler_hookean_2d);
BENCHMARK(euler_fene_2d);
BENCHMARK(semi_implicit_fene_2d);

}  // namespace

BENCHMARK_MAIN();

// The collectives of one run over MPI ranks (DESIGN.md "One run over ranks"), microseconds per
// call on this job's ranks: the ensemble's per-step overstretched count (Team::sum), its
// observation's gather of block sums (N = 10^6 dumbbells in 2D: 977 blocks of 9 doubles), and
// the grid methods' per-step gather of cell averages (8 realisations x 32 cells of 10 doubles,
// the startup-couette scene). Measures and prints (on rank 0); asserts nothing.
//
//   mpirun -n 2 build/bench/bench_ranks            (a few seconds)
#include <chrono>
#include <cstdio>
#include <vector>

#include "polymer/ensemble.h"
#include "ranks/team.h"

namespace {

using qflow::ranks::Team;

// Microseconds per call of `collective`, over `calls` calls after as many to warm up.
template <class Collective>
double microseconds_per_call(Collective collective, int calls) {
  for (int k = 0; k < calls; ++k) collective();
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < calls; ++k) collective();
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / calls;
}

// All-gathers `items` items of `per_item` doubles, this rank holding its share.
double gather_microseconds(const Team& team, std::size_t items, std::size_t per_item, int calls) {
  const auto [first, last] = team.share(items);
  const std::vector<double> local((last - first) * per_item, 1.0);
  return microseconds_per_call([&] { return team.all_gather(local, items, per_item).size(); }, calls);
}

}  // namespace

int main(int argc, char** argv) {
  qflow::ranks::Session mpi(argc, argv);
  const Team team = Team::world();
  constexpr int calls = 2000;
  const std::size_t blocks = (1'000'000 + qflow::polymer::Ensemble::block_size - 1) / qflow::polymer::Ensemble::block_size;
  const double sum = microseconds_per_call([&] { return team.sum(1); }, calls);
  const double ensemble = gather_microseconds(team, blocks, qflow::polymer::moment_values(2), calls);
  const double grid = gather_microseconds(team, 8 * 32, qflow::polymer::moment_values(2) + 1, calls);
  if (!team.leader()) return 0;
  std::printf("collectives of one run over %d rank(s), microseconds per call\n", team.size());
  std::printf("  ensemble step: overstretched count (Team::sum, 8 bytes)          %8.2f\n", sum);
  std::printf("  ensemble observation: block sums, N = 1e6, 2D (%zu x 72 bytes)   %8.2f\n", blocks, ensemble);
  std::printf("  grid step: cell averages, 8 x 32 cells, 2D (256 x 80 bytes)      %8.2f\n", grid);
  return 0;
}

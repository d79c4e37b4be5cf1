// The SPH fluid decomposed over MPI ranks (particles/fluid/decomposition.h), at equal particles
// per core: `mpirun -n R bench_sph_ranks [steps_2d] [steps_3d]` runs, in one job, first the
// single-rank fluid on rank 0 alone (the other ranks wait), then the fluid of R times the
// particles decomposed over the R ranks, with the seed paper's parameters of bench_sph.cpp
// (about 50 neighbours inside r_c, Wi = 1, Lees–Edwards). Prints for each: particle-steps per
// second per core, the per-rank efficiency (decomposed per core over single per core), and
// each rank's share of the step in the halo (ghost fields and the rebuild decision, every
// step) and in the rebuilds' migration and ghost push. 2D: 40,000 per rank (200^2 alone,
// 283^2 = 80,089 on 2 ranks); 3D: 39,304 per rank (34^3 alone, 43^3 = 79,507 on 2). Measures
// and prints; asserts nothing. One thread per rank.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "particles/fluid.h"
#include "particles/time_step.h"
#include "particles/viscous.h"
#include "ranks/team.h"

using namespace qflow::particles;
namespace ranks = qflow::ranks;

namespace {

FluidParticleParameters parameters(int dimension, std::size_t per_side) {
  FluidParticleParameters p;
  p.dimension = dimension;
  p.particles_per_side = per_side;
  const double m = std::pow(static_cast<double>(per_side), dimension);
  p.cutoff = dimension == 2 ? std::sqrt(50.0 / (M_PI * m)) : std::cbrt(50.0 / (4.0 / 3.0 * M_PI * m));
  p.viscous = stated_viscous_coefficients(dimension, 0.01, 0.0);
  p.shear_rate = 1.0;
  p.dt = 0.9 * time_step_limits(p).limit();
  return p;
}

struct Measured {
  double per_core;  // particle-steps per second per rank
  double halo_share, rebuild_share;
  double steps_per_rebuild;
};

// `steps` steps after 10 of warm-up, timed between two agreements of the team.
Measured measure(const FluidParticleParameters& p, const ranks::Team& team, int steps) {
  auto f = FluidParticles::create(p, team);
  for (int n = 0; n < 10; ++n) f->step();
  team.max(0.0);
  const FluidParticles::DecompositionTimes before = f->decomposition_times();
  const std::uint64_t builds = f->list_builds();
  const auto start = std::chrono::steady_clock::now();
  for (int n = 0; n < steps; ++n) f->step();
  const double wall = team.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  const FluidParticles::DecompositionTimes after = f->decomposition_times();
  const double particles = static_cast<double>(p.particles());
  return {steps * particles / (wall * team.size()), (after.halo_s - before.halo_s) / wall,
          (after.rebuild_s - before.rebuild_s) / wall,
          steps / std::max(1.0, static_cast<double>(f->list_builds() - builds))};
}

void compare(int dimension, std::size_t alone_per_side, std::size_t split_per_side, int steps) {
  const ranks::Team world = ranks::Team::world();
  Measured alone{};
  if (world.leader()) alone = measure(parameters(dimension, alone_per_side), ranks::Team::alone(), steps);
  world.max(0.0);  // the others wait for rank 0's single run
  const FluidParticleParameters p = parameters(dimension, split_per_side);
  const Measured split = measure(p, world, steps);
  // Every rank's shares, on the leader.
  const std::vector<double> shares = world.gather({split.halo_share, split.rebuild_share});
  if (!world.leader()) return;
  std::printf("%dD, one rank alone:  M = %.0f, %.3g particle-steps/s per core (rebuild every %.1f steps)\n", dimension,
              std::pow(static_cast<double>(alone_per_side), dimension), alone.per_core, alone.steps_per_rebuild);
  std::printf("%dD, %d ranks:         M = %zu (%.0f per rank), %.3g particle-steps/s per core (rebuild every %.1f steps)\n",
              dimension, world.size(), p.particles(), static_cast<double>(p.particles()) / world.size(), split.per_core,
              split.steps_per_rebuild);
  std::printf("    per-rank efficiency %.3f\n", split.per_core / alone.per_core);
  for (int r = 0; r < world.size(); ++r)
    std::printf("    rank %d: halo %.1f%% of the step, migration and ghost push %.1f%%\n", r,
                100.0 * shares[static_cast<std::size_t>(2 * r)], 100.0 * shares[static_cast<std::size_t>(2 * r + 1)]);
}

}  // namespace

int main(int argc, char** argv) {
  ranks::Session session(argc, argv);
  omp_set_num_threads(1);
  const int steps_2d = argc > 1 ? std::atoi(argv[1]) : 200;
  const int steps_3d = argc > 2 ? std::atoi(argv[2]) : 40;
  const int r = ranks::Team::world().size();
  // Per side of R times the single rank's particles, to the nearest whole number.
  auto scaled = [r](std::size_t per_side, int d) {
    return static_cast<std::size_t>(std::lround(static_cast<double>(per_side) * std::pow(r, 1.0 / d)));
  };
  compare(2, 200, scaled(200, 2), steps_2d);
  compare(3, 34, scaled(34, 3), steps_3d);
}

// The SPH fluid decomposed over MPI ranks (particles/fluid/decomposition.h), at equal particles
// per core: `mpirun -n R bench_sph_ranks [steps_2d] [steps_3d]` runs, in one job, first the
// single-rank fluid on rank 0 alone (the other ranks wait), then the fluid of R times the
// particles decomposed over the R ranks, with the seed paper's parameters (bench/sph_case.h:
// about 50 neighbours inside r_c, Wi = 1, Lees–Edwards). Prints for each: particle-steps per
// second per core, the per-rank efficiency (decomposed per core over single per core), and
// each rank's share of the step in the halo (ghost fields and the rebuild decision, every
// step) and in the rebuilds' migration and ghost push. 2D: 40,000 per rank (200^2 alone,
// 283^2 = 80,089 on 2 ranks); 3D: 39,304 per rank (34^3 alone, 43^3 = 79,507 on 2). Measures
// and prints; asserts nothing. One thread per rank. Then the exchange between ranks 0 and 1 by
// itself (ranks::Team::exchange, both ways at once: the halo's pattern): its time for 1 value
// and for the halo's message. The last lines are one JSON object per case, the inputs of
// scripts/model-sph-ranks.py (README "SPH over ranks"). An observation's time (moments()
// after a step: on ranks the whole state gathered on the leader first) is printed too.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/sph_case.h"
#include "particles/fluid.h"
#include "particles/time_step.h"
#include "ranks/team.h"

using namespace qflow::particles;
namespace ranks = qflow::ranks;

namespace {

FluidParticleParameters parameters(int dimension, std::size_t per_side) {
  FluidParticleParameters p = seed_paper_case(dimension, per_side, 1);
  p.dt = 0.9 * time_step_limits(p).limit();  // as bench_sph.cpp
  return p;
}

struct Measured {
  double per_core;  // particle-steps per second per rank
  double halo_share, rebuild_share;
  double steps_per_rebuild;
  double wall_per_step;
  FluidParticles::Halo halo;
  double sample_s;  // one observation after a step: the whole state gathered on the leader, its moments
};

// `steps` steps after 10 of warm-up, timed between two agreements of the team.
Measured measure(const FluidParticleParameters& p, const ranks::Team& team, int steps) {
  auto f = FluidParticles::create(p, team);
  for (int n = 0; n < 10; ++n) f->step();
  team.max(0.0);
  const FluidParticles::Halo before = f->halo();
  const std::uint64_t builds = f->list_builds();
  const auto start = std::chrono::steady_clock::now();
  for (int n = 0; n < steps; ++n) f->step();
  const double wall = team.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  const FluidParticles::Halo after = f->halo();
  const double particles = static_cast<double>(p.particles());
  double sample = 1e30;
  for (int n = 0; n < 3; ++n) {
    f->step();
    team.max(0.0);
    const auto observed = std::chrono::steady_clock::now();
    f->moments();
    sample = std::min(sample, team.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - observed).count()));
  }
  return {steps * particles / (wall * team.size()), (after.halo_s - before.halo_s) / wall,
          (after.rebuild_s - before.rebuild_s) / wall,
          steps / std::max(1.0, static_cast<double>(f->list_builds() - builds)), wall / steps, after, sample};
}

// Seconds per exchange of `values` doubles between ranks 0 and 1, both ways at once (the
// others idle), the best of 5 bursts of 200.
double exchange_seconds(const ranks::Team& team, std::size_t values) {
  double best = 1e30;
  for (int burst = 0; burst < 5; ++burst) {
    team.max(0.0);
    const auto start = std::chrono::steady_clock::now();
    for (int n = 0; n < 200 && team.rank() < 2; ++n) {
      std::vector<ranks::Team::Parcel> sends{{1 - team.rank(), std::vector<double>(values, 1.0)}};
      std::vector<ranks::Team::Parcel> receives{{1 - team.rank(), std::vector<double>(values)}};
      team.exchange(sends, receives);
    }
    best = std::min(best, team.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) / 200);
  }
  return best;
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
  // The mean message of the halo (one of the two exchanges of a step), the same size on both sides.
  const auto message = static_cast<std::size_t>(world.max(static_cast<double>(
      split.halo.ghosts * split.halo.values_per_ghost / 2 / std::max<std::size_t>(1, split.halo.ranks))));
  const double latency = exchange_seconds(world, 1), message_time = exchange_seconds(world, message);
  if (!world.leader()) return;
  std::printf("%dD, one rank alone:  M = %.0f, %.3g particle-steps/s per core (rebuild every %.1f steps)\n", dimension,
              std::pow(static_cast<double>(alone_per_side), dimension), alone.per_core, alone.steps_per_rebuild);
  std::printf("%dD, %d ranks:         M = %zu (%.0f per rank), %.3g particle-steps/s per core (rebuild every %.1f steps)\n",
              dimension, world.size(), p.particles(), static_cast<double>(p.particles()) / world.size(), split.per_core,
              split.steps_per_rebuild);
  std::printf("    per-rank efficiency %.3f; an observation (moments) %.2f ms alone, %.2f ms on %d ranks (the state gathered on the leader)\n",
              split.per_core / alone.per_core, 1e3 * alone.sample_s, 1e3 * split.sample_s, world.size());
  for (int r = 0; r < world.size(); ++r)
    std::printf("    rank %d: halo %.1f%% of the step, migration and ghost push %.1f%%\n", r,
                100.0 * shares[static_cast<std::size_t>(2 * r)], 100.0 * shares[static_cast<std::size_t>(2 * r + 1)]);
  std::printf("    rank 0: %zu ghosts from %zu ranks, %zu values each a step; one exchange of 1 value %.2f us, "
              "of the halo's %zu values %.2f us\n",
              split.halo.ghosts, split.halo.ranks, split.halo.values_per_ghost, 1e6 * latency, message, 1e6 * message_time);
  const nlohmann::json inputs = {
      {"dimension", dimension},
      {"ranks", world.size()},
      {"alone", {{"particles", std::pow(static_cast<double>(alone_per_side), dimension)}, {"per_core", alone.per_core},
                 {"steps_per_rebuild", alone.steps_per_rebuild}, {"sample_s", alone.sample_s}}},
      {"split", {{"particles", p.particles()}, {"per_core", split.per_core}, {"wall_per_step", split.wall_per_step},
                 {"steps_per_rebuild", split.steps_per_rebuild}, {"halo_share", shares[0]}, {"rebuild_share", shares[1]},
                 {"ghosts", split.halo.ghosts}, {"halo_ranks", split.halo.ranks},
                 {"values_per_ghost", split.halo.values_per_ghost}, {"cutoff", p.cutoff}, {"list_radius", p.list_radius()},
                 {"sample_s", split.sample_s}}},
      {"exchange", {{"latency_s", latency}, {"message_values", message}, {"message_s", message_time}}}};
  std::printf("%s\n", inputs.dump().c_str());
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

// `mpirun -n R qflow run` of the sph method, decomposed into bricks of space (particles/bricks.h,
// particles/fluid/decomposition.h): on 2 and 3 ranks of 1 thread (and 3 of 2 in 2D and for the
// restart; oversubscribed),
// 2D and 3D Lees–Edwards shear, walls, the thermal model with all its terms, and Model A with
// the artificial stress, each gives the single process's result.h5 (series, final state) bit
// for bit and its summary's numbers; a checkpoint written on 2 ranks is the single process's
// file, and continues on 3 into the uninterrupted run; an unstable run stops at the same step
// with the same last good state; a rank count the box cannot be cut into is refused (exit
// status 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/runs_over_ranks.h"

namespace qflow::testing {
namespace {

class SphOverRanks : public RunsOverRanks {
 protected:
  void run_on_two_and_three_ranks_of_one_thread(const std::string& scene) {
    run_on_ranks(scene, 2, 1);
    run_on_ranks(scene, 3, 1);
  }
};

// 400 steps of the seed paper's 2500 particles sheared (list rebuilt every 4-6 steps, so
// particles migrate and the halo is rebuilt across the moving Lees–Edwards boundary about 80
// times), sampled every 20 steps, a checkpoint at step 200.
const std::string shear_2d =
    "sph-shear --set time.steps=400 --set statistics.discard=0.01 --set statistics.sample_every=20 "
    "--set output.series_every=20 --set output.checkpoint_every=200";

// With snapshots at steps 200 and 400: the leader writes the single process's files.
TEST_F(SphOverRanks, LeesEdwardsShearIn2DGivesTheSingleProcessBits) {
  const std::string scene = shear_2d + " --set output.snapshot_every=200";
  run_alone(scene, 1);
  EXPECT_EQ(expected_.at("state/position").size(), 2500u * 2);
  run_on_two_and_three_ranks(scene);
  for (const char* snapshot : {"snapshots/step-000000200.h5", "snapshots/step-000000400.h5"}) {
    const auto alone = datasets(cwd_ / "one" / snapshot);
    EXPECT_GE(alone.size(), 3u) << snapshot;  // positions, velocities, Q
    for (const char* out : {"ranks2", "ranks3"}) {
      const auto split = datasets(cwd_ / out / snapshot);
      ASSERT_EQ(split.size(), alone.size()) << out << " " << snapshot;
      for (const auto& [name, values] : alone)
        EXPECT_TRUE(split.count(name) && same_bits(split.at(name), values)) << out << " " << snapshot << " " << name;
    }
  }
}

// 2744 particles in 3D (14^3, 6 cells per side: bricks of 3 x 6 x 6 and 2 x 6 x 6 cells).
TEST_F(SphOverRanks, LeesEdwardsShearIn3DGivesTheSingleProcessBits) {
  const std::string scene =
      "sph-shear --set dimension=3 --set sph.particles=2744 --set sph.cutoff=0.1635 --set time.steps=200 "
      "--set statistics.discard=0.001 --set statistics.sample_every=10 --set output.series_every=10";
  run_alone(scene, 1);
  run_on_two_and_three_ranks_of_one_thread(scene);
}

// Walls of particles (the wall force summed per particle in id order on the leader), two
// realisations, each decomposed over the ranks.
TEST_F(SphOverRanks, WallsGiveTheSingleProcessBits) {
  const std::string scene =
      "startup-couette-sph --set time.steps=300 --set statistics.discard=0.01 --set output.series_every=20 "
      "--set couette.realisations=2";
  run_alone(scene, 1);
  run_on_two_and_three_ranks_of_one_thread(scene);
}

// The non-isothermal GENERIC model with every term: conduction, SDPD thermal noise (keyed by
// the pairs' global ids) and the dumbbell-number exchange.
TEST_F(SphOverRanks, TheThermalModelGivesTheSingleProcessBits) {
  const std::string scene =
      "heat-conduction --set time.steps=400 --set statistics.discard=0.01 --set output.series_every=20 "
      "--set sph.thermal_noise=true --set sph.polymer_diffusivity=0.02";
  run_alone(scene, 1);
  run_on_two_and_three_ranks_of_one_thread(scene);
}

// Model A (3 dumbbells a particle, their noise keyed by particle id) in a fluid under tension
// held by the artificial stress (a ghost field of its own).
TEST_F(SphOverRanks, ModelAWithTheArtificialStressGivesTheSingleProcessBits) {
  const std::string scene =
      "sph-shear --set time.steps=300 --set statistics.discard=0.01 --set statistics.sample_every=20 "
      "--set output.series_every=20 --set polymer.dumbbells=3 --set sph.pressure=relative "
      "--set sph.density=summed --set sph.background_pressure=-0.01 --set sph.artificial_stress=0.3";
  run_alone(scene, 1);
  run_on_two_and_three_ranks_of_one_thread(scene);
}

// Killed after its checkpoint on 2 ranks: the checkpoint is the single process's file (every
// dataset); restarted on 3 ranks of 2 threads: the uninterrupted single-process run.
TEST_F(SphOverRanks, ACheckpointFromTwoRanksContinuesOnThree) {
  const Outcome alone = run_qflow("run " + shear_2d + " --out killed-alone --quiet --threads 1", cwd_,
                                  passive + " QFLOW_KILL_AFTER_CHECKPOINT=200");
  ASSERT_NE(alone.status, 0) << alone.output;
  run_alone(shear_2d, 1);
  const Outcome killed = run_qflow_on_ranks(2, "run " + shear_2d + " --out ranks3 --quiet --threads 1", cwd_,
                                            passive + " QFLOW_KILL_AFTER_CHECKPOINT=200");
  ASSERT_NE(killed.status, 0) << killed.output;
  const auto written_alone = datasets(cwd_ / "killed-alone" / "checkpoint.h5");
  const auto written_on_ranks = datasets(cwd_ / "ranks3" / "checkpoint.h5");
  EXPECT_GT(written_alone.size(), 20u);
  ASSERT_EQ(written_on_ranks.size(), written_alone.size());
  for (const auto& [name, values] : written_alone) {
    ASSERT_TRUE(written_on_ranks.count(name)) << name;
    EXPECT_TRUE(same_bits(written_on_ranks.at(name), values)) << name << " differs in the checkpoint of 2 ranks";
  }
  const Outcome restarted = run_qflow_on_ranks(3, "restart ranks3 --quiet --threads 2", cwd_, passive);
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  expect_the_single_process_run("ranks3", 3);
}

// An observation poisoned at step 260 (fault_injection.h): every rank stops there (the
// leader's call), and result.h5 holds the last good state, rebuilt from the checkpoint of step
// 200 on every rank, as one process does.
TEST_F(SphOverRanks, AnUnstableRunStopsAtTheSameStepAndKeepsItsLastGoodState) {
  expected_status_ = 1;
  const std::string scene = shear_2d + " --set output.checkpoint_every=100";
  const Outcome alone = run_qflow("run " + scene + " --out one --quiet --threads 1", cwd_, passive + " QFLOW_POISON_AT_STEP=260");
  ASSERT_EQ(alone.status, 1) << alone.output;
  expected_ = datasets(cwd_ / "one" / "result.h5");
  const Outcome split = run_qflow_on_ranks(3, "run " + scene + " --out ranks3 --quiet --threads 1", cwd_,
                                           passive + " QFLOW_POISON_AT_STEP=260");
  ASSERT_EQ(split.status, 1) << split.output;
  expect_the_single_process_run("ranks3", 3);
  EXPECT_EQ(summary(cwd_ / "ranks3")["status"], "unstable");
}

// 400 particles with r_c = 0.3: 3 cells per side, so 5 ranks (a prime above 3) leave no brick a
// cell thick.
TEST_F(SphOverRanks, RanksThatCannotCutTheBoxAreRefused) {
  const Outcome refused = run_qflow_on_ranks(
      5, "run sph-shear --set sph.particles=400 --set sph.cutoff=0.3 --set time.steps=100 --set statistics.discard=0.001 "
         "--set statistics.sample_every=5 --out refused --quiet --threads 1", cwd_, passive);
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("5 ranks cannot cut the fluid's 3^2 neighbour-list cells into bricks"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(cwd_ / "refused"));
}

}  // namespace
}  // namespace qflow::testing

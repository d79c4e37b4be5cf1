// `mpirun -n R qflow run` of the methods whose cost is their ensemble (DESIGN.md "One run over
// ranks"): ensemble, bcf and connffessit on 2 and 3 ranks, oversubscribed, give the single
// process's result.h5 (every dataset: series, final state) bit for bit and its summary.json
// numbers, at other thread counts too, with cost.ranks the ranks; so do an unstable run and a
// run killed after a checkpoint and restarted on another number of ranks. The methods that
// do not split are refused (exit status 2); an error on one rank ends the job. (sph splits by
// space: test_sph_over_ranks.cpp.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/runs_over_ranks.h"

namespace qflow::testing {
namespace {

using EnsemblesOverRanks = RunsOverRanks;

// 4500 dumbbells: five blocks of 1024, the last one partial, shared 3 + 2 and 2 + 2 + 1; a
// checkpoint on the way gathers the dumbbells.
const std::string ensemble_scene =
    "homogeneous-shear --set polymer.dumbbells=4500 --set time.steps=500 --set statistics.discard=2 "
    "--set output.checkpoint_every=200";

TEST_F(EnsemblesOverRanks, EnsembleGivesTheSingleProcessBitsOnTwoAndThreeRanks) {
  run_alone(ensemble_scene, 2);
  EXPECT_EQ(expected_.at("state/q").size(), 4500u * 2);
  run_on_two_and_three_ranks(ensemble_scene);
}

// startup-couette through one grid method: 300 steps, a checkpoint every 100.
std::string couette_scene(const std::string& method, int dumbbells, int cells, int realisations) {
  return "startup-couette --set method=" + method + " --set polymer.dumbbells=" + std::to_string(dumbbells) +
         " --set couette.cells=" + std::to_string(cells) + " --set couette.realisations=" + std::to_string(realisations) +
         " --set time.steps=300 --set statistics.discard=1 --set output.checkpoint_every=100";
}

// 3 realisations of 10 cells: 30 cells shared 15 + 15 (realisation 1 split) and 10 + 10 + 10.
TEST_F(EnsemblesOverRanks, BcfGivesTheSingleProcessBitsOnTwoAndThreeRanks) {
  const std::string scene = couette_scene("bcf", 300, 10, 3);
  run_alone(scene, 2);
  EXPECT_EQ(expected_.at("state/velocity").size(), 3u * 11);
  run_on_two_and_three_ranks(scene);
}

// 2 realisations of 16 cells: 32 cells shared 16 + 16 and 11 + 11 + 10 (both split).
TEST_F(EnsemblesOverRanks, ConnffessitGivesTheSingleProcessBitsOnTwoAndThreeRanks) {
  const std::string scene = couette_scene("connffessit", 100, 16, 2);
  run_alone(scene, 2);
  run_on_two_and_three_ranks(scene);
}

// FENE dumbbells overstretch (the count is every rank's): every rank stops at the same step,
// and result.h5 holds the same last good state, rebuilt from the last checkpoint.
TEST_F(EnsemblesOverRanks, AnUnstableRunStopsAtTheSameStepOnEveryRank) {
  const std::string scene =
      "fene-euler --set polymer.dumbbells=3000 --set flow.shear_rate=20 --set time.dt=0.05 --set output.checkpoint_every=1";
  expected_status_ = 1;
  run_alone(scene, 1);
  run_on_ranks(scene, 3, 1);
  EXPECT_EQ(summary(cwd_ / "ranks3")["status"], "unstable");
}

// Killed after its checkpoint on 2 ranks, restarted on 3: the uninterrupted single-process run.
TEST_F(EnsemblesOverRanks, ARunKilledOnTwoRanksContinuesOnThree) {
  run_alone(ensemble_scene, 1);
  const Outcome killed = run_qflow_on_ranks(2, "run " + ensemble_scene + " --out ranks3 --quiet --threads 1", cwd_,
                                            passive + " QFLOW_KILL_AFTER_CHECKPOINT=200");
  ASSERT_NE(killed.status, 0) << killed.output;
  ASSERT_TRUE(fs::exists(cwd_ / "ranks3" / "checkpoint.h5"));
  ASSERT_FALSE(fs::exists(cwd_ / "ranks3" / "summary.json"));
  const Outcome restarted = run_qflow_on_ranks(3, "restart ranks3 --quiet --threads 1", cwd_, passive);
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  expect_the_single_process_run("ranks3", 3);
}

TEST_F(EnsemblesOverRanks, MethodsThatDoNotSplitAreRefused) {
  for (const std::string scene : {"startup-couette --set method=continuum", "homogeneous-shear --set method=continuum"}) {
    const Outcome refused = run_qflow_on_ranks(2, "run " + scene + " --out refused --quiet --threads 1", cwd_);
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_NE(refused.output.find("scene key 'method'"), std::string::npos) << refused.output;
    EXPECT_NE(refused.output.find("does not split over ranks"), std::string::npos) << refused.output;
    EXPECT_FALSE(fs::exists(cwd_ / "refused")) << scene;
  }
}

// The leader cannot create its folder (a file is in the way) once the others wait in the
// gather of the final state: the job ends, saying which rank failed, instead of hanging.
TEST_F(EnsemblesOverRanks, AnErrorOnOneRankEndsTheJob) {
  std::ofstream(cwd_ / "in-the-way") << "a file\n";
  const Outcome failed = run_qflow_on_ranks(2, "run " + ensemble_scene + " --out in-the-way/run --quiet --threads 1", cwd_);
  EXPECT_EQ(failed.status, 1) << failed.output;
  EXPECT_NE(failed.output.find("run failed on rank 0 of 2"), std::string::npos) << failed.output;
}

}  // namespace
}  // namespace qflow::testing

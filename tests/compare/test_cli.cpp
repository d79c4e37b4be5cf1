// The qflow command as scripts use it: exit statuses (0 ok, 1 run failed or unstable, 2 bad
// input), messages naming the key, and no output folder left behind by a refused scene.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <cstring>

#include <nlohmann/json.hpp>

#include "compare/hdf5.h"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status;
  std::string output;  // stdout and stderr
};

// Runs qflow with arguments in a fresh working directory, with extra environment variables.
// A qflow killed by a signal S shows as the shell's status 128 + S.
Outcome run_qflow(const std::string& arguments, const fs::path& cwd, const std::string& environment = "") {
  const std::string command =
      "cd '" + cwd.string() + "' && " + environment + " '" QFLOW_EXECUTABLE "' " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    cwd_ = fs::temp_directory_path() / ("qflow-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(cwd_);
    fs::create_directories(cwd_);
  }
  void TearDown() override { fs::remove_all(cwd_); }

  // A refused scene: exit 2, the message names `expected`, and nothing was written.
  void expect_refused(const std::string& arguments, const std::string& expected) {
    const Outcome outcome = run_qflow(arguments, cwd_);
    EXPECT_EQ(outcome.status, 2) << arguments << "\n" << outcome.output;
    EXPECT_NE(outcome.output.find(expected), std::string::npos) << arguments << "\n" << outcome.output;
    EXPECT_FALSE(fs::exists(cwd_ / "runs")) << arguments;
    EXPECT_FALSE(fs::exists(cwd_ / "out")) << arguments;
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(cwd_ / name) << text; }

  fs::path cwd_;
};

}  // namespace

TEST_F(Cli, BadScenesExitWithStatusTwoAndWriteNothing) {
  expect_refused("run homogeneous-shear --set polymer.dumbels=10", "polymer.dumbbells");
  expect_refused("run homogeneous-shear --set time.dt=fast", "time.dt");
  expect_refused("run homogeneous-shear --set fluid.viscosity=-1", "fluid.viscosity");
  expect_refused("run homogeneous-shear --set polymer.dumbbells=0 --out out", "polymer.dumbbells");
  expect_refused("run missing.toml", "does not exist");
  expect_refused("run no-such-scene", "homogeneous-shear");
  write("broken.toml", "method = \"ensemble\"\n[polymer\n");
  expect_refused("run broken.toml", "malformed TOML");
  expect_refused("compare homogeneous-shear --set compare.ensemble.dumbbells=[0]", "compare.ensemble.dumbbells");
  expect_refused("run homogeneous-shear --set polymer.dumbbells=4000000000 --set dimension=3",
                 "more than");  // the memory guard, before allocating
  expect_refused("frobnicate", "subcommand");
}

TEST_F(Cli, RunWritesSummaryAndExitsZero) {
  const Outcome outcome =
      run_qflow("run homogeneous-shear --set polymer.dumbbells=1000 --set time.steps=1000 --out out --quiet", cwd_);
  EXPECT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "summary.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "result.h5"));
}

TEST_F(Cli, UnstableRunExitsOneAndSaysWhy) {
  const Outcome outcome = run_qflow(
      "run fene-shear --set polymer.integrator=euler --set flow.shear_rate=50 --set polymer.dumbbells=1000 "
      "--out out --quiet", cwd_);
  EXPECT_EQ(outcome.status, 1) << outcome.output;
  EXPECT_NE(outcome.output.find("FENE extension exceeded"), std::string::npos) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "summary.json"));
}

TEST_F(Cli, ScenesAndShow) {
  const Outcome scenes = run_qflow("scenes", cwd_);
  EXPECT_EQ(scenes.status, 0);
  EXPECT_NE(scenes.output.find("homogeneous-shear"), std::string::npos);
  const Outcome show = run_qflow("show homogeneous-shear --set flow.shear_rate=2.5", cwd_);
  EXPECT_EQ(show.status, 0);
  EXPECT_NE(show.output.find("shear_rate = 2.5"), std::string::npos) << show.output;
  // What show prints is a scene that runs.
  write("shown.toml", show.output);
  EXPECT_EQ(run_qflow("show shown.toml", cwd_).output.find("shear_rate = 2.5") != std::string::npos, true);
}

TEST_F(Cli, CompareWritesComparisonAndReport) {
  const Outcome outcome = run_qflow(
      "compare homogeneous-shear --set compare.shear_rates=[0.5,2.0] --set compare.ensemble.dumbbells=[500,2000] "
      "--set time.steps=1000 --out cmp --quiet", cwd_);
  EXPECT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "comparison.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "report.html"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "ensemble-rate0.5-dumbbells500" / "summary.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "ensemble-rate2-dumbbells2000" / "result.h5"));
}

namespace {

// The final state and the observables of a run folder, for bit-for-bit comparisons.
struct RunResult {
  std::vector<double> state;
  std::string observables;
};

RunResult read_result(const fs::path& dir) {
  const qflow::compare::hdf5::File file((dir / "result.h5").string(), qflow::compare::hdf5::File::Mode::read);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  return {file.root().open("state").read_doubles("q"), summary["observables"].dump()};
}

const std::string checkpointed_run =
    "run homogeneous-shear --set polymer.dumbbells=3000 --set time.steps=1000 --set statistics.discard=5 "
    "--set output.checkpoint_every=250 --quiet --out ";

}  // namespace

TEST_F(Cli, KilledRunRestartsFromItsCheckpointBitForBit) {
  ASSERT_EQ(run_qflow(checkpointed_run + "whole", cwd_).status, 0);
  const Outcome killed = run_qflow(checkpointed_run + "killed", cwd_, "QFLOW_KILL_AFTER_CHECKPOINT=500");
  ASSERT_EQ(killed.status, 128 + 9) << "the run should have died of SIGKILL: " << killed.output;
  ASSERT_TRUE(fs::exists(cwd_ / "killed" / "checkpoint.h5"));
  ASSERT_FALSE(fs::exists(cwd_ / "killed" / "summary.json"));
  const Outcome restarted = run_qflow("restart killed --quiet", cwd_);
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  const RunResult whole = read_result(cwd_ / "whole"), continued = read_result(cwd_ / "killed");
  ASSERT_EQ(whole.state.size(), continued.state.size());
  EXPECT_EQ(std::memcmp(whole.state.data(), continued.state.data(), whole.state.size() * sizeof(double)), 0);
  EXPECT_EQ(whole.observables, continued.observables);
  EXPECT_FALSE(fs::exists(cwd_ / "killed" / "checkpoint.h5")) << "a finished run keeps no checkpoint";
}

TEST_F(Cli, KillDuringACheckpointWriteLeavesThePreviousOneUsable) {
  ASSERT_EQ(run_qflow(checkpointed_run + "whole", cwd_).status, 0);
  const Outcome killed = run_qflow(checkpointed_run + "killed", cwd_, "QFLOW_KILL_DURING_CHECKPOINT=750");
  ASSERT_EQ(killed.status, 128 + 9) << killed.output;
  ASSERT_TRUE(fs::exists(cwd_ / "killed" / "checkpoint.h5.partial")) << "the kill came mid-write";
  const Outcome restarted = run_qflow("restart killed --quiet", cwd_);  // from the step-500 checkpoint
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  const RunResult whole = read_result(cwd_ / "whole"), continued = read_result(cwd_ / "killed");
  EXPECT_EQ(std::memcmp(whole.state.data(), continued.state.data(), whole.state.size() * sizeof(double)), 0);
  EXPECT_EQ(whole.observables, continued.observables);
}

TEST_F(Cli, RestartWithoutACheckpointIsBadInput) {
  expect_refused("restart nowhere", "no checkpoint");
}

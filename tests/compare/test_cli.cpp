// The qflow command as scripts use it: exit statuses (0 ok, 1 run failed or unstable, 2 bad
// input), messages naming the key, and no output folder left behind by a refused scene.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status;
  std::string output;  // stdout and stderr
};

// Runs qflow with arguments in a fresh working directory.
Outcome qflow(const std::string& arguments, const fs::path& cwd) {
  const std::string command = "cd '" + cwd.string() + "' && '" QFLOW_EXECUTABLE "' " + arguments + " 2>&1";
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
    const Outcome outcome = qflow(arguments, cwd_);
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
      qflow("run homogeneous-shear --set polymer.dumbbells=1000 --set time.steps=1000 --out out --quiet", cwd_);
  EXPECT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "summary.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "result.h5"));
}

TEST_F(Cli, UnstableRunExitsOneAndSaysWhy) {
  const Outcome outcome = qflow(
      "run fene-shear --set polymer.integrator=euler --set flow.shear_rate=50 --set polymer.dumbbells=1000 "
      "--out out --quiet", cwd_);
  EXPECT_EQ(outcome.status, 1) << outcome.output;
  EXPECT_NE(outcome.output.find("FENE extension exceeded"), std::string::npos) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "summary.json"));
}

TEST_F(Cli, ScenesAndShow) {
  const Outcome scenes = qflow("scenes", cwd_);
  EXPECT_EQ(scenes.status, 0);
  EXPECT_NE(scenes.output.find("homogeneous-shear"), std::string::npos);
  const Outcome show = qflow("show homogeneous-shear --set flow.shear_rate=2.5", cwd_);
  EXPECT_EQ(show.status, 0);
  EXPECT_NE(show.output.find("shear_rate = 2.5"), std::string::npos) << show.output;
  // What show prints is a scene that runs.
  write("shown.toml", show.output);
  EXPECT_EQ(qflow("show shown.toml", cwd_).output.find("shear_rate = 2.5") != std::string::npos, true);
}

TEST_F(Cli, CompareWritesComparisonAndReport) {
  const Outcome outcome = qflow(
      "compare homogeneous-shear --set compare.shear_rates=[0.5,2.0] --set compare.ensemble.dumbbells=[500,2000] "
      "--set time.steps=1000 --out cmp --quiet", cwd_);
  EXPECT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "comparison.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "report.html"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "ensemble-rate0.5-dumbbells500" / "summary.json"));
  EXPECT_TRUE(fs::exists(cwd_ / "cmp" / "ensemble-rate2-dumbbells2000" / "result.h5"));
}

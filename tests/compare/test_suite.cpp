// Suites (compare/suite.h): the parsing of compare.cases, refusal of a bad case before any
// run, and a small suite end to end: one folder per case, suite.json, and the index page with
// every case's sections and charts.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "compare/scene.h"
#include "compare/suite.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;

class SuiteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() / ("qflow-suite-" + std::to_string(::getpid()));
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }
  // A suite file holding these cases.
  std::string suite(const std::string& cases) {
    const fs::path file = directory_ / "suite.toml";
    std::ofstream(file) << "description = \"a test suite\"\n[compare]\ncases = " << cases << "\n";
    return file.string();
  }
  static std::string read(const fs::path& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path directory_;
};

TEST_F(SuiteTest, CasesAreScenesWithTheirAssignments) {
  const auto cases = suite_cases(
      suite("['equilibrium; time.steps = 200 ;statistics.discard=2', 'equilibrium', 'homogeneous-shear']"), {});
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(cases[0].scene, "equilibrium");
  EXPECT_EQ(cases[0].overrides, (std::vector<std::string>{"time.steps=200", "statistics.discard=2"}));
  EXPECT_EQ(cases[0].folder, "equilibrium");
  EXPECT_EQ(cases[1].folder, "equilibrium-2");  // folders are unique
  EXPECT_TRUE(cases[1].overrides.empty());
}

TEST_F(SuiteTest, ABadCaseIsRefusedNamingItBeforeAnyRun) {
  for (const std::string cases : {"['equilibrium; time.stepz = 3']", "['no-such-scene']", "['; time.steps = 3']",
                                  "['default']"}) {
    try {
      suite_cases(suite(cases), {});
      ADD_FAILURE() << cases << " was accepted";
    } catch (const SceneError& error) {
      EXPECT_NE(std::string(error.what()).find("compare.cases"), std::string::npos) << error.what();
    }
  }
  EXPECT_FALSE(fs::exists(directory_ / "equilibrium"));
}

TEST_F(SuiteTest, RunsEveryCaseIntoItsFolderAndWritesTheIndex) {
  const std::string source = suite(
      "['equilibrium; time.steps = 200; statistics.discard = 2; polymer.dumbbells = 500', "
      "'startup-couette; time.steps = 100; statistics.discard = 0.5; statistics.blocks = 5; couette.realisations = 2; "
      "compare.continuum.cells = [16]; compare.bcf.fields = [20]; compare.connffessit.dumbbells = [20]; "
      "compare.sph.forms = [\"model-a\"]']");
  const SuiteResult result = run_suite(source, {}, {directory_ / "out", 1, true, 1, {}});
  ASSERT_EQ(result.comparisons.size(), 2u);
  EXPECT_EQ(result.comparisons[0].runs.size(), 1u);
  EXPECT_EQ(result.comparisons[1].runs.size(), 4u);  // continuum, bcf, connffessit, sph in one form
  for (const auto& comparison : result.comparisons)
    for (const auto& run : comparison.runs) EXPECT_EQ(run.status, "ok") << run.label;
  for (const char* folder : {"equilibrium", "startup-couette"}) {
    EXPECT_TRUE(fs::exists(directory_ / "out" / folder / "comparison.json")) << folder;
    EXPECT_TRUE(fs::exists(directory_ / "out" / folder / "report.html")) << folder;
  }
  const auto index = nlohmann::json::parse(read(directory_ / "out" / "suite.json"));
  ASSERT_EQ(index.at("cases").size(), 2u);
  EXPECT_EQ(index["cases"][1]["directory"], "startup-couette");
  EXPECT_EQ(index["cases"][1]["runs"], 4);
  const std::string page = read(directory_ / "out" / "report.html");
  EXPECT_NE(page.find("<h2 id=\"equilibrium\">"), std::string::npos);
  EXPECT_NE(page.find("<h2 id=\"startup-couette\">"), std::string::npos);
  EXPECT_NE(page.find("startup-couette/report.html"), std::string::npos);
  if (std::system("command -v gnuplot > /dev/null") == 0) {
    // The index draws the cases' charts from their folders.
    EXPECT_NE(page.find("src=\"startup-couette/charts/couette_mid_gap.png\""), std::string::npos);
    EXPECT_TRUE(fs::exists(directory_ / "out" / "startup-couette" / "charts" / "couette_mid_gap.png"));
  }
}

TEST_F(SuiteTest, RunRefusesASuite) {
  const std::string command = std::string(QFLOW_EXECUTABLE) + " run default > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace qflow::compare

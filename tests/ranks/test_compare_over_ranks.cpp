// `mpirun -n R qflow compare` (compare/rank_scheduler.h) on 2 and 3 ranks, oversubscribed:
// a small suite (replicas, a resolution ladder, a stability map, grid methods) gives the files
// of the single-process comparison byte for byte once the timing fields are dropped; a rank
// killed mid-comparison ends it within a bounded time, naming the rank and its run; --jobs is
// refused under mpirun.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "support/qflow_command.h"

namespace qflow::testing {
namespace {

namespace fs = std::filesystem;

// The cost and wall time of a run depend on where and beside what it ran; nothing else may.
void drop_timing(nlohmann::json& json) {
  if (json.is_object()) {
    for (const char* key : {"wall_s", "cpu_s", "peak_rss_mb", "threads", "ranks"}) json.erase(key);
    for (auto& [key, value] : json.items()) drop_timing(value);
  } else if (json.is_array()) {
    for (auto& value : json) drop_timing(value);
  }
}

// Every JSON file under `root` (relative path -> its content without timing fields).
std::map<std::string, std::string> json_files(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    nlohmann::json json = nlohmann::json::parse(in);
    drop_timing(json);
    files[fs::relative(entry.path(), root).string()] = json.dump(1);
  }
  return files;
}

class CompareOverRanks : public WorkingFolderTest {
 protected:
  // A suite of two cases: ensemble (4 replicas, a ladder, two rates) beside the continuum cell
  // in shear, and the grid methods in start-up Couette flow with a stability map.
  std::string suite() const {
    const fs::path file = cwd_ / "suite.toml";
    std::ofstream(file)
        << "description = \"ranks\"\n[compare]\ncases = ['homogeneous-shear; compare.shear_rates = [1, 5]; "
           "compare.ensemble.dumbbells = [300, 1200]; compare.replicas = 4; time.steps = 1500; "
           "compare.methods = [\"ensemble\", \"continuum\"]', "
           "'couette-stability; compare.methods = [\"bcf\", \"connffessit\", \"continuum\"]; polymer.dumbbells = 20; "
           "couette.realisations = 2; time.steps = 400; stability.time_steps = [0.01, 0.2]; stability.Wi = [1]; "
           "stability.duration = 2']\n";
    return file.string();
  }
};

TEST_F(CompareOverRanks, TwoAndThreeRanksWriteTheFilesOfOneProcess) {
  const std::string source = suite();
  const Outcome one = run_qflow("compare " + source + " --out one --jobs 1 --threads 1 --quiet", cwd_);
  ASSERT_EQ(one.status, 0) << one.output;
  const auto expected = json_files(cwd_ / "one");
  ASSERT_GT(expected.size(), 20u);  // suite.json, two comparison.json, every run's summary.json
  for (int ranks : {2, 3}) {
    const std::string out = "ranks" + std::to_string(ranks);
    const Outcome many = run_qflow_on_ranks(ranks, "compare " + source + " --out " + out + " --threads 1 --quiet", cwd_);
    ASSERT_EQ(many.status, 0) << many.output;
    auto found = json_files(cwd_ / out);
    ASSERT_EQ(found.size(), expected.size()) << ranks << " ranks";
    for (const auto& [path, content] : expected) {
      ASSERT_TRUE(found.count(path)) << path << " missing on " << ranks << " ranks";
      std::string relocated = found[path];
      // The folder names differ by the --out given; put the single run's back.
      for (std::size_t at; (at = relocated.find(out + "/")) != std::string::npos;) relocated.replace(at, out.size(), "one");
      EXPECT_EQ(relocated, content) << path << " on " << ranks << " ranks";
    }
  }
}

TEST_F(CompareOverRanks, ARankThatDiesEndsTheComparisonNamingTheRankAndItsRun) {
  const auto start = std::chrono::steady_clock::now();
  const Outcome killed = run_qflow_on_ranks(
      3, "compare " + suite() + " --out killed --threads 1", cwd_, "QFLOW_KILL_RANK=1");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(killed.status, 0) << killed.output;
  EXPECT_LT(seconds, 60.0) << "the comparison must end, not wait for the dead rank";
  // The launcher names the rank that died; rank 0 names the run it had in hand.
  EXPECT_NE(killed.output.find("rank 1 "), std::string::npos) << killed.output;
  const auto line = killed.output.find("  rank 1: ");
  ASSERT_NE(line, std::string::npos) << killed.output;
  EXPECT_NE(killed.output.find("(run ", line), std::string::npos) << killed.output;
  EXPECT_FALSE(fs::exists(cwd_ / "killed" / "suite.json")) << "no index for a suite that did not finish";
}

TEST_F(CompareOverRanks, JobsAreRefusedUnderMpirun) {
  const Outcome refused = run_qflow_on_ranks(2, "compare homogeneous-shear --jobs 2 --out x", cwd_);
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("--jobs"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(cwd_ / "x"));
}

}  // namespace
}  // namespace qflow::testing

// Runs of a comparison several at a time (compare/scheduler.h): each in a worker process of
// the qflow executable, its record carried back as JSON. The numbers do not depend on the
// number of jobs; a worker that dies is recorded as a failed run and the others go on.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

#include "compare/comparison.h"
#include "compare/record_json.h"
#include "compare/scheduler.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RecordJson, RoundTripsEveryFieldBitForBit) {
  RunRecord r;
  r.label = "ensemble-rate1";
  r.method = "ensemble";
  r.directory = "/tmp/x";
  r.parameters = {{"shear_rate", 0.1}, {"dumbbells", 1000}};
  r.status = "unstable";
  r.failure_reason = "FENE extension exceeded";
  r.failure_time = 1.0 / 3.0;
  r.observables = {{"eta_p", 0.1 + 0.2, 1e-17, std::nullopt}, {"q2", std::nan(""), 0.0, 2.0 / 3.0}};
  r.groups = {{"Wi", 1.0 / 7.0}};
  r.cost = {1.25, 2.5, 1234567890123ull, 2, 35.5, 3};
  r.series = {{"tau_xy", {0.0, 0.1}, {std::sqrt(2.0), -0.0}, {std::nan(""), 1e-300}}};
  r.profiles = {{"u", 0.25, {0.0, 0.5, 1.0}, {0.0, 0.3, 1.0}, {}}};
  const RunRecord back = record_from_json(nlohmann::json::parse(record_to_json(r).dump()));
  EXPECT_EQ(back.label, r.label);
  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.failure_reason, r.failure_reason);
  EXPECT_TRUE(same_bits(*back.failure_time, *r.failure_time));
  EXPECT_EQ(back.parameters, r.parameters);
  EXPECT_EQ(back.groups, r.groups);
  EXPECT_EQ(back.cost.steps, r.cost.steps);
  EXPECT_EQ(back.cost.threads, 2);
  EXPECT_EQ(back.cost.ranks, 3);
  ASSERT_EQ(back.observables.size(), 2u);
  EXPECT_TRUE(same_bits(back.observables[0].mean, 0.1 + 0.2));
  EXPECT_FALSE(back.observables[0].reference.has_value());
  EXPECT_TRUE(std::isnan(back.observables[1].mean));
  EXPECT_TRUE(same_bits(*back.observables[1].reference, 2.0 / 3.0));
  ASSERT_EQ(back.series.size(), 1u);
  EXPECT_TRUE(same_bits(back.series[0].value[0], std::sqrt(2.0)));
  EXPECT_TRUE(std::isnan(back.series[0].reference[0]));
  EXPECT_TRUE(same_bits(back.series[0].reference[1], 1e-300));
  ASSERT_EQ(back.profiles.size(), 1u);
  EXPECT_EQ(back.profiles[0].value, r.profiles[0].value);
  EXPECT_TRUE(back.profiles[0].reference.empty());
}

class SchedulerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() / ("qflow-jobs-" + std::to_string(::getpid()));
    fs::remove_all(directory_);
  }
  void TearDown() override {
    fs::remove_all(directory_);
    ::unsetenv("QFLOW_KILL_AFTER_CHECKPOINT");
  }
  ComparisonOptions options(const std::string& name, int jobs) const {
    return {directory_ / name, 2, true, jobs, QFLOW_EXECUTABLE};
  }
  fs::path directory_;
};

TEST_F(SchedulerTest, TwoJobsGiveTheNumbersOfOneBitForBit) {
  // Ensemble and continuum runs, and a stability map with a refused point.
  const std::vector<std::string> small = {
      "compare.shear_rates=[1, 5]", "compare.ensemble.dumbbells=[300, 1200]", "time.steps=1500",
      "compare.methods=[\"ensemble\", \"continuum\"]"};
  const Comparison one = run_comparison("homogeneous-shear", small, options("one", 1));
  const Comparison two = run_comparison("homogeneous-shear", small, options("two", 2));
  ASSERT_EQ(one.runs.size(), 6u);
  ASSERT_EQ(two.runs.size(), one.runs.size());
  for (std::size_t k = 0; k < one.runs.size(); ++k) {
    const RunRecord &a = one.runs[k], &b = two.runs[k];
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(b.status, "ok") << b.label;
    EXPECT_EQ(b.cost.threads, 1) << "two jobs share the two threads";
    ASSERT_EQ(a.observables.size(), b.observables.size());
    for (std::size_t i = 0; i < a.observables.size(); ++i) {
      EXPECT_TRUE(same_bits(a.observables[i].mean, b.observables[i].mean)) << a.label << " " << a.observables[i].name;
      EXPECT_TRUE(same_bits(a.observables[i].standard_error, b.observables[i].standard_error));
    }
    ASSERT_EQ(a.series.size(), b.series.size());
    for (std::size_t i = 0; i < a.series.size(); ++i) EXPECT_EQ(a.series[i].value, b.series[i].value);
    EXPECT_TRUE(fs::exists(directory_ / "two" / b.label / "summary.json"));
  }
  const std::vector<std::string> map = {"compare.methods=[\"bcf\"]", "polymer.dumbbells=20", "couette.realisations=2",
                    "time.steps=400", "stability.time_steps=[0.01, 0.2]", "stability.Wi=[1]",
                    "stability.duration=2"};
  const Comparison stability =
      run_comparison("couette-stability", map, options("map", 2));
  ASSERT_EQ(stability.stability.size(), 2u);
  EXPECT_EQ(stability.stability[1].classification, "refused");
  EXPECT_NE(stability.stability[0].classification, "refused");
}

TEST_F(SchedulerTest, AWorkerThatDiesIsAFailedRunAndTheComparisonGoesOn) {
  ::setenv("QFLOW_KILL_AFTER_CHECKPOINT", "100", 1);  // every worker kills itself at step 100
  const Comparison c = run_comparison(
      "homogeneous-shear",
      {"compare.methods=[\"ensemble\"]", "compare.shear_rates=[1, 5]", "compare.ensemble.dumbbells=[300]",
       "time.steps=1500", "output.checkpoint_every=100"},
      options("killed", 2));
  ASSERT_EQ(c.runs.size(), 2u);
  for (const auto& run : c.runs) {
    EXPECT_EQ(run.status, "failed");
    ASSERT_TRUE(run.failure_reason.has_value());
    EXPECT_NE(run.failure_reason->find("killed by signal 9"), std::string::npos) << *run.failure_reason;
  }
  EXPECT_TRUE(fs::exists(directory_ / "killed" / "report.html"));
}

// The scheduler starts the longest run first (longest_first, from MethodInfo::estimated_work).
// In startup-couette the sph run between walls (16 x 16 lattice sites with its walls, 8
// realisations, 16 dumbbells, 40,000 steps) measured 43-48 CPU-s against at most 4.6 for a
// grid run: its forms must come first (Model B, one Q, 24 CPU-s), which they did not while the
// estimate counted the gap's rows alone and no realisations.
TEST(LongestFirst, TheSphRunsBetweenWallsLeadStartupCouette) {
  const ComparisonPlan plan = plan_runs("startup-couette", {}, "unused");
  const std::vector<ScheduledRun> runs = scheduled_runs(plan);
  const std::vector<std::size_t> order = longest_first(runs);
  ASSERT_EQ(order.size(), 9u);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(runs[order[k]].planned.method, "sph") << k << ": " << runs[order[k]].planned.folder;
}

}  // namespace
}  // namespace qflow::compare

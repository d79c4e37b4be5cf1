// Replicas (compare.replicas): a comparison runs each variant R times with its own seeds and
// combines them (comparison.h combine_replicas); summary.json carries the window statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "compare/comparison.h"
#include "compare/runner.h"
#include "compare/scene.h"
#include "compare/suite.h"
#include "support/fresh_directory.h"

using namespace qflow::compare;
namespace fs = std::filesystem;

namespace {

using qflow::testing::fresh_directory;

RunRecord record_with(double mean, double error, const std::string& status = "ok") {
  RunRecord r;
  r.method = "ensemble";
  r.label = "ensemble";
  r.status = status;
  r.cost = {2.0, 1.0, 100, 1, 10.0};
  ObservableResult o{"eta_p", mean, error, 1.0};
  o.window = WindowStatistics{1.5, 100.0, true, error, error, error};
  r.observables.push_back(o);
  r.series.push_back({"eta_p", {0.0, 1.0}, {mean, 2.0 * mean}, {}});
  return r;
}

}  // namespace

TEST(Replicas, CombinationIsTheMeanWithTheScatterOfTheMeans) {
  // Means 1, 2, 3, 6: mean 3, sd sqrt(14/3), standard error sqrt(14/3)/2; within-run errors
  // 0.5 each: sqrt(4 x 0.25)/4 = 0.25.
  const RunRecord c = combine_replicas({record_with(1, 0.5), record_with(2, 0.5), record_with(3, 0.5), record_with(6, 0.5)}, "d");
  ASSERT_EQ(c.status, "ok");
  const ObservableResult& o = c.observables.front();
  EXPECT_DOUBLE_EQ(o.mean, 3.0);
  ASSERT_TRUE(o.replicas);
  EXPECT_EQ(o.replicas->count, 4u);
  EXPECT_DOUBLE_EQ(o.replicas->stderr_replicas, std::sqrt(14.0 / 3.0) / 2.0);
  EXPECT_DOUBLE_EQ(o.replicas->stderr_within, 0.25);
  EXPECT_DOUBLE_EQ(o.standard_error, o.replicas->stderr_replicas);  // R >= 4
  EXPECT_DOUBLE_EQ(o.replicas->calibration(), o.replicas->stderr_replicas / 0.25);
  EXPECT_EQ(o.replicas->means, (std::vector<double>{1, 2, 3, 6}));
  EXPECT_DOUBLE_EQ(o.window->effective_samples, 400.0);
  EXPECT_DOUBLE_EQ(c.cost.cpu_s, 4.0);
  EXPECT_EQ(c.cost.steps, 400u);
  EXPECT_EQ(c.series.front().value, (std::vector<double>{3.0, 6.0}));
  EXPECT_EQ(c.directory, "d");
  // Fewer than 4 replicas: the scatter of 3 means is too uncertain; the within-run error is kept.
  const RunRecord three = combine_replicas({record_with(1, 0.5), record_with(2, 0.5), record_with(3, 0.5)}, "d");
  EXPECT_DOUBLE_EQ(three.observables.front().standard_error, std::sqrt(3 * 0.25) / 3.0);
}

TEST(Replicas, AnUnstableReplicaMakesTheVariantUnstable) {
  RunRecord bad = record_with(NAN, NAN, "unstable");
  bad.failure_reason = "non-finite observable 'eta_p'";
  bad.failure_time = 2.5;
  const RunRecord c = combine_replicas({record_with(1, 0.5), bad, record_with(3, 0.5), record_with(4, 0.5)}, "d");
  EXPECT_EQ(c.status, "unstable");
  EXPECT_EQ(*c.failure_reason, "replica 2 of 4: non-finite observable 'eta_p'");
  EXPECT_EQ(*c.failure_time, 2.5);
  EXPECT_TRUE(std::isnan(c.observables.front().mean));
}

TEST(Replicas, ComparisonRunsEachVariantWithItsOwnSeedsAndWritesTheCombination) {
  const fs::path dir = fresh_directory("replicas");
  const std::vector<std::string> overrides = {"compare.methods=[\"ensemble\", \"continuum\"]", "compare.shear_rates=[1.0]",
                                              "compare.ensemble.dumbbells=[200]", "compare.replicas=4",
                                              "time.steps=1500", "time.dt=0.05"};
  const std::vector<PlannedRun> plan = plan_comparison("homogeneous-shear", overrides);
  ASSERT_EQ(plan.size(), 5u);  // four ensemble replicas, one continuum run (deterministic)
  std::set<std::string> seeds;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(plan[k].replica, k + 1);
    EXPECT_EQ(plan[k].folder, "ensemble-rate1-dumbbells200/replica-" + std::to_string(k + 1));
    seeds.insert(plan[k].overrides.back());
  }
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_EQ(plan[4].replica, 0u);
  EXPECT_EQ(plan[4].folder, "continuum-rate1");

  ComparisonOptions options;
  options.directory = dir;
  options.threads = 1;
  options.quiet = true;
  const Comparison comparison = run_comparison("homogeneous-shear", overrides, options);
  ASSERT_EQ(comparison.runs.size(), 2u);
  const ObservableResult* eta = comparison.runs[0].observable("eta_p");
  ASSERT_NE(eta, nullptr);
  ASSERT_TRUE(eta->replicas);
  EXPECT_EQ(eta->replicas->count, 4u);
  EXPECT_EQ(comparison.runs[0].label, "ensemble-rate1-dumbbells200 (4 replicas)");
  double sum = 0.0;
  for (std::size_t k = 1; k <= 4; ++k) {
    std::ifstream in(dir / "ensemble-rate1-dumbbells200" / ("replica-" + std::to_string(k)) / "summary.json");
    sum += nlohmann::json::parse(in)["observables"]["eta_p"]["mean"].get<double>();
  }
  EXPECT_NEAR(eta->mean, sum / 4.0, 1e-15);
  std::ifstream in(dir / "ensemble-rate1-dumbbells200" / "summary.json");
  const nlohmann::json combined = nlohmann::json::parse(in)["observables"]["eta_p"];
  EXPECT_EQ(combined["replicas"]["count"], 4);
  EXPECT_EQ(combined["stderr"].get<double>(), combined["replicas"]["stderr_replicas"].get<double>());
  for (const char* field : {"tau_int", "effective_samples", "converged", "stderr_autocorrelation", "stderr_blocking", "stderr_blocks"})
    EXPECT_TRUE(combined.contains(field)) << field;
  EXPECT_FALSE(comparison.runs[1].observable("eta_p")->replicas);  // the continuum ran once
  fs::remove_all(dir);
}

TEST(Replicas, SummaryOfAWindowAverageCarriesItsCorrelationTime) {
  const fs::path dir = fresh_directory("window");
  run_scene(load_scene("homogeneous-shear", {"polymer.dumbbells=500", "time.steps=3000", "time.dt=0.05"}), {dir, 1, true});
  std::ifstream in(dir / "summary.json");
  const nlohmann::json eta = nlohmann::json::parse(in)["observables"]["eta_p"];
  // The window is 140 lambda_H with tau_int of about 1.4 (the Hookean shear stress at Wi = 1).
  EXPECT_GT(eta["tau_int"].get<double>(), 0.5);
  EXPECT_LT(eta["tau_int"].get<double>(), 4.0);
  EXPECT_NEAR(eta["effective_samples"].get<double>(), 2800 * 0.05 / (2 * eta["tau_int"].get<double>()), 1e-6);
  EXPECT_EQ(eta["stderr"].get<double>(), eta["stderr_autocorrelation"].get<double>());
  fs::remove_all(dir);
}

TEST(Replicas, TheSeedPaperSuiteRunsItsSphSweepsWithAtLeastFourReplicas) {
  // Issue 17: the seed paper's SPH sweeps are judged by replica standard errors, which the
  // comparison uses from kReplicaStandardErrorMinimum replicas on; one sweep with the paper's
  // ideal-gas pressure, one with the relative pressure (scenes/sph-shear-reproduced.toml).
  std::size_t sweeps = 0, relative = 0;
  for (const SuiteCase& c : suite_cases("seed-paper", {})) {
    const Scene scene = load_scene(c.scene, c.overrides);
    if (scene.method != "sph" || scene.compare.shear_rates.size() < 7) continue;
    ++sweeps;
    if (scene.sph.pressure == SphPressure::relative) ++relative;
    EXPECT_GE(scene.compare.replicas, kReplicaStandardErrorMinimum);
    const std::vector<PlannedRun> plan = plan_comparison(c.scene, c.overrides);
    EXPECT_EQ(plan.size(), 7 * scene.compare.replicas);
  }
  EXPECT_EQ(sweeps, 2u);
  EXPECT_EQ(relative, 1u);
}

// The stability map of `qflow compare` (compare/stability.h): its plan, the classification of
// runs, and a small map run end to end, with runs forced unstable (Euler-Maruyama FENE far
// beyond its time-step limit) and refused (a start-up Couette time step beyond the explicit
// coupling's stability limit) next to stable ones that go on.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "compare/comparison.h"
#include "compare/stability.h"

namespace qflow::compare {
namespace {

const StabilityPoint* point_at(const Comparison& c, const std::string& method, double dt, double wi) {
  for (const auto& p : c.stability)
    if (p.method == method && p.dt == dt && p.weissenberg == wi) return &p;
  return nullptr;
}

TEST(StabilityMap, PlanCoversEveryMethodTimeStepAndWeissenbergNumber) {
  const auto plan = plan_stability("couette-stability", {"stability.time_steps=[0.01, 0.2]", "stability.Wi=[1, 4]",
                                                         "stability.duration=3"});
  ASSERT_EQ(plan.size(), 3u * 2u * 2u);
  EXPECT_EQ(plan[0].folder, "stability/continuum-Wi1-dt0.01");
  EXPECT_EQ(plan[0].parameters.at("dt"), 0.01);
  EXPECT_EQ(plan[0].parameters.at("Wi"), 1.0);
  const auto& o = plan[0].overrides;
  for (const char* expected : {"method=\"continuum\"", "time.dt=0.01", "time.steps=300", "couette.Wi=1",
                               "statistics.discard=1.5"})
    EXPECT_NE(std::find(o.begin(), o.end(), expected), o.end()) << expected;
  EXPECT_TRUE(plan_stability("startup-couette", {}).empty());  // no [stability] table: no map
}

TEST(StabilityMap, ClassifiesFromTheRunRecord) {
  RunRecord run;
  run.method = "ensemble";
  run.parameters = {{"dt", 0.1}, {"Wi", 2.0}};
  run.observables = {{"eta_p", 1.02, 0.001, 1.0}, {"q2", 3.0, 0.1, std::nullopt}};
  // 2% off, 0.4% of it noise: 1.6% beyond 4 standard errors.
  StabilityPoint p = classify_stability(run, false, 0.05);
  EXPECT_EQ(p.classification, "stable");
  EXPECT_NEAR(*p.relative_error, 0.016, 1e-12);
  p = classify_stability(run, false, 0.01);
  EXPECT_EQ(p.classification, "inaccurate");
  EXPECT_NE(p.reason->find("eta_p"), std::string::npos);
  run.observables = {{"q2", 3.0, 0.1, std::nullopt}};
  p = classify_stability(run, false, 0.01);
  EXPECT_EQ(p.classification, "stable");
  EXPECT_FALSE(p.relative_error.has_value());
  EXPECT_NE(p.reason->find("no exact value"), std::string::npos);
  run.status = "unstable";
  run.failure_reason = "FENE extension exceeded";
  run.failure_time = 0.3;
  p = classify_stability(run, false, 0.01);
  EXPECT_EQ(p.classification, "unstable");
  EXPECT_EQ(*p.time, 0.3);
  run.status = "failed";
  run.failure_reason = "scene key 'time.dt' = 0.2: beyond the stability limit";
  EXPECT_EQ(classify_stability(run, true, 0.01).classification, "refused");
}

class StabilityRun : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::temp_directory_path() / ("qflow-stability-" + std::to_string(::getpid()));
    std::filesystem::remove_all(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::filesystem::path directory_;
};

TEST_F(StabilityRun, ForcedInstabilityIsClassifiedWithItsReasonAndTheOthersGoOn) {
  // Euler-Maruyama FENE (b = 50): stable at dt = 0.001, Wi = 1; past Q0 at dt = 0.05, Wi = 50.
  const Comparison c = run_comparison(
      "fene-euler",
      {"polymer.dumbbells=300", "time.steps=1500", "stability.time_steps=[0.001, 0.05]", "stability.Wi=[1, 50]",
       "stability.duration=1"},
      {directory_, 1, true, 1, {}});
  ASSERT_EQ(c.stability.size(), 4u);
  const StabilityPoint* calm = point_at(c, "ensemble", 0.001, 1.0);
  const StabilityPoint* wild = point_at(c, "ensemble", 0.05, 50.0);
  ASSERT_TRUE(calm && wild);
  EXPECT_EQ(calm->classification, "stable");
  EXPECT_EQ(wild->classification, "unstable");
  ASSERT_TRUE(wild->reason.has_value());
  EXPECT_NE(wild->reason->find("FENE extension exceeded"), std::string::npos) << *wild->reason;
  EXPECT_TRUE(wild->time.has_value());
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(wild->directory) / "summary.json"));
  // comparison.json holds the map; the report draws it and concludes from it.
  std::ifstream file(directory_ / "comparison.json");
  const auto json = nlohmann::json::parse(file);
  ASSERT_EQ(json.at("stability").at("points").size(), 4u);
  std::ifstream page(directory_ / "report.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("ensemble stability map:"), std::string::npos);
  if (std::system("command -v gnuplot > /dev/null") == 0) {
    EXPECT_TRUE(std::filesystem::exists(directory_ / "charts" / "stability_ensemble.png"));
  }
}

TEST_F(StabilityRun, ATimeStepBeyondTheCouplingLimitIsRefusedBeforeRunning) {
  const Comparison c = run_comparison(
      "couette-stability",
      {"compare.methods=[\"bcf\"]", "polymer.dumbbells=20", "couette.realisations=2", "time.steps=400",
       "stability.time_steps=[0.01, 0.2]", "stability.Wi=[1]", "stability.duration=2"},
      {directory_, 1, true, 1, {}});
  ASSERT_EQ(c.stability.size(), 2u);
  EXPECT_EQ(point_at(c, "bcf", 0.2, 1.0)->classification, "refused");
  EXPECT_NE(point_at(c, "bcf", 0.2, 1.0)->reason->find("stability limit"), std::string::npos);
  EXPECT_NE(point_at(c, "bcf", 0.01, 1.0)->classification, "refused");
}

}  // namespace
}  // namespace qflow::compare

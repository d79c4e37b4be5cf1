// A method's own settings in a comparison (comparison.cpp): compare.<method>.dt
// (method_time_overrides), its own time step, with the step counts scaled so that every method
// covers the same physical times, refused before anything runs where it does not divide an
// interval; and compare.<method>.set (method_setting_overrides), assignments for its runs alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/scene.h"
#include "support/fresh_directory.h"
#include "support/plan_refusal.h"

using namespace qflow::compare;
namespace fs = std::filesystem;

namespace {

// A small sph-shear comparison of the ensemble (at time.dt = 0.004) and of sph at its own
// 1e-3: 400 particles, 100 ensemble steps (0.4 lambda_H).
const std::vector<std::string> small_pair = {
    "compare.methods=[\"ensemble\", \"sph\"]", "compare.shear_rates=[2.0]", "polymer.dumbbells=200",
    "compare.sph.particles=[400]", "sph.cutoff=0.2", "time.dt=0.004", "time.steps=100", "statistics.sample_every=1",
    "output.series_every=10", "statistics.discard=0.1", "statistics.blocks=5", "compare.sph.dt=1e-3"};

const PlannedRun& run_of(const std::vector<PlannedRun>& plan, const std::string& method) {
  return *std::find_if(plan.begin(), plan.end(), [&](const PlannedRun& r) { return r.method == method; });
}

using qflow::testing::plan_refusal;

}  // namespace

// The plan: the sph run gets dt = 1e-3 with 400 steps, samples every 4 steps and series points
// every 40 (time.dt / dt = 4); the ensemble keeps the scene's. Run: both series hold the same
// times, both runs end at t = 0.4, and each run's summary records its own steps.
TEST(MethodTimeSteps, EachMethodCoversTheSamePhysicalTimesWithItsOwnStep) {
  const std::vector<PlannedRun> plan = plan_comparison("sph-shear", small_pair);
  const Scene sph = load_scene("sph-shear", run_of(plan, "sph").overrides);
  const Scene ensemble = load_scene("sph-shear", run_of(plan, "ensemble").overrides);
  EXPECT_EQ(sph.time.dt, 1e-3);
  EXPECT_EQ(sph.time.steps, 400u);
  EXPECT_EQ(sph.statistics.sample_every, 4u);
  EXPECT_EQ(sph.output.series_every, 40u);
  EXPECT_EQ(ensemble.time.dt, 0.004);
  EXPECT_EQ(ensemble.time.steps, 100u);
  EXPECT_EQ(ensemble.output.series_every, 10u);

  const fs::path dir = qflow::testing::fresh_directory("method-time-steps");
  const Comparison comparison = run_comparison("sph-shear", small_pair, {dir, 1, true, 1, {}});
  ASSERT_EQ(comparison.runs.size(), 2u);
  const RunRecord& a = comparison.runs[0];
  const RunRecord& b = comparison.runs[1];
  ASSERT_EQ(a.status, "ok");
  ASSERT_EQ(b.status, "ok");
  EXPECT_EQ(a.cost.steps * 4, b.cost.steps) << a.method << " then " << b.method;
  const Series* ta = nullptr;
  const Series* tb = nullptr;
  for (const Series& s : a.series) if (s.name == "q2") ta = &s;
  for (const Series& s : b.series) if (s.name == "q2") tb = &s;
  ASSERT_NE(ta, nullptr);
  ASSERT_NE(tb, nullptr);
  ASSERT_EQ(ta->time.size(), tb->time.size());
  for (std::size_t k = 0; k < ta->time.size(); ++k) EXPECT_NEAR(ta->time[k], tb->time[k], 1e-12) << "point " << k;
  EXPECT_NEAR(ta->time.back(), 0.4, 1e-12);
  fs::remove_all(dir);
}

// Not a whole number of the method's steps (1.6e-3 makes the 100 steps 250, but one sample
// 2.5 steps; 3e-3 makes the run 133.3 steps), a key for a method the comparison does not run,
// a negative step: refused, naming the key and the interval.
TEST(MethodTimeSteps, AStepThatDoesNotDivideTheIntervalsIsRefused) {
  std::vector<std::string> odd = small_pair;
  odd.back() = "compare.sph.dt=1.6e-3";
  const std::string text = plan_refusal(odd);
  EXPECT_NE(text.find("compare.sph.dt"), std::string::npos) << text;
  EXPECT_NE(text.find("statistics.sample_every = 1 (steps of time.dt = 0.004) would be 2.5 steps"), std::string::npos) << text;
  odd.back() = "compare.sph.dt=3e-3";
  EXPECT_NE(plan_refusal(odd).find("time.steps = 100"), std::string::npos) << plan_refusal(odd);
  std::vector<std::string> unused = small_pair;
  unused.push_back("compare.bcf.dt=1e-3");
  EXPECT_NE(plan_refusal(unused).find("applies only when"), std::string::npos) << plan_refusal(unused);
  std::vector<std::string> negative = small_pair;
  negative.back() = "compare.sph.dt=-1e-3";
  EXPECT_NE(plan_refusal(negative).find("compare.sph.dt"), std::string::npos) << plan_refusal(negative);
  std::vector<std::string> unset = small_pair;
  unset.back() = "compare.sph.dt=0";
  EXPECT_EQ(load_scene("sph-shear", run_of(plan_comparison("sph-shear", unset), "sph").overrides).time.dt, 0.004);
}

// compare.<method>.set: startup-couette gives its sph runs 16 dumbbells per particle while the
// grid methods keep their ladders; a time key, the method, or text without '=' is refused.
TEST(MethodTimeSteps, AMethodsOwnAssignmentsReachItsRunsAlone) {
  const std::vector<PlannedRun> plan = plan_comparison("startup-couette", {});
  EXPECT_EQ(load_scene("startup-couette", run_of(plan, "sph").overrides).polymer.dumbbells, 16u);
  EXPECT_EQ(load_scene("startup-couette", run_of(plan, "sph").overrides).time.dt, 5e-4);
  EXPECT_EQ(load_scene("startup-couette", run_of(plan, "bcf").overrides).polymer.dumbbells, 100u);
  auto refused = [](const std::string& set) { return plan_refusal({"compare.sph.set=" + set}, "startup-couette"); };
  EXPECT_NE(refused("[\"time.dt=1e-4\"]").find("compare.sph.dt"), std::string::npos);
  EXPECT_NE(refused("[\"method=bcf\"]").find("the comparison's own key"), std::string::npos);
  EXPECT_NE(refused("[\"dumbbells\"]").find("expected key=value"), std::string::npos);
  EXPECT_NE(refused("[\"polymer.dumbbells=0.5\"]").find("polymer.dumbbells"), std::string::npos);
}

// homogeneous-shear runs sph beside the ensemble and the continuum: each run of the plan, at its
// method's own step, covers the same 200 lambda_H with samples, series points and the averaging
// window at the same times; sph runs the sweep up to compare.sph.max_shear_rate = 5.
TEST(MethodTimeSteps, HomogeneousShearRunsEveryMethodOverTheSamePhysicalTimes) {
  const std::vector<PlannedRun> plan = plan_comparison("homogeneous-shear", {});
  const Scene first = load_scene("homogeneous-shear", plan.front().overrides);
  auto seconds = [](const Scene& s, std::uint64_t steps) { return static_cast<double>(steps) * s.time.dt; };
  std::vector<double> sph_rates;
  for (const PlannedRun& run : plan) {
    const Scene s = load_scene("homogeneous-shear", run.overrides);
    EXPECT_NEAR(seconds(s, s.time.steps), 200.0, 1e-9) << run.folder;
    EXPECT_NEAR(seconds(s, s.statistics.sample_every), seconds(first, first.statistics.sample_every), 1e-12) << run.folder;
    EXPECT_NEAR(seconds(s, s.output.series_every), seconds(first, first.output.series_every), 1e-12) << run.folder;
    EXPECT_EQ(s.statistics.discard, first.statistics.discard) << run.folder;
    if (run.method == "sph") {
      EXPECT_EQ(s.time.dt, 5e-4) << run.folder;
      sph_rates.push_back(s.flow.shear_rate);
    }
  }
  EXPECT_EQ(sph_rates, (std::vector<double>{0.15625, 0.3125, 0.625, 1.25, 2.5, 5.0}));
  const std::vector<PlannedRun> every_rate = plan_comparison("homogeneous-shear", {"compare.sph.max_shear_rate=0"});
  EXPECT_EQ(std::count_if(every_rate.begin(), every_rate.end(), [](const PlannedRun& r) { return r.method == "sph"; }), 7);
}

// Run (2 lambda_H, two rates): sph's runs take their own step and land on the shared charts,
// the seed paper's Figs. 2-5, the speed-accuracy and the noise chart, beside the ensemble's.
TEST(MethodTimeSteps, HomogeneousShearDrawsSphOnTheSharedCharts) {
  const fs::path dir = qflow::testing::fresh_directory("homogeneous-shear-sph");
  const Comparison c = run_comparison(
      "homogeneous-shear",
      {"compare.shear_rates=[1.0, 2.0]", "compare.ensemble.dumbbells=[200, 800]", "compare.sph.particles=[400]",
       "sph.cutoff=0.2", "time.steps=100", "statistics.discard=1.0", "statistics.blocks=5"},
      {dir, 1, true, 1, {}});
  ASSERT_EQ(c.runs.size(), 8u);  // ensemble 2 x 2, continuum 2, sph 2
  for (const auto& run : c.runs) {
    EXPECT_EQ(run.status, "ok") << run.label;
    EXPECT_EQ(run.cost.steps, run.method == "sph" ? 4000u : 100u) << run.label;
  }
  for (const char* chart : {"fig2_tau_xy", "fig3_normal_stress", "fig4_eta_p_psi1", "fig5_q2", "speed_accuracy", "noise"}) {
    std::ifstream in(dir / "charts" / (std::string(chart) + ".dat"));
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* method : {"# ensemble", "# sph"})
      EXPECT_NE(data.find(method), std::string::npos) << chart << " lacks " << method;
  }
  fs::remove_all(dir);
}

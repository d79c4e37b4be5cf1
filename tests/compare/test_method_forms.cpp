// A method's forms in a comparison (compare.<method>.forms, comparison.cpp): the method's runs
// once per form with its assignments, in folders METHOD-NAME..., each form drawn and tabled in
// the report as a method of its own (report/runs.h method_name); refused before anything runs
// where a name is not a folder's or repeats, a form assigns a time key or the comparison's own
// keys, or the sweep or a ladder would set one of its keys to another value.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/report/runs.h"
#include "compare/scene.h"
#include "support/fresh_directory.h"
#include "support/plan_refusal.h"

using namespace qflow::compare;
namespace fs = std::filesystem;

namespace {

// Two forms of sph in a small sph-shear comparison beside the ensemble: one Q per particle
// and four dumbbells per particle, 400 particles, 0.2 lambda_H.
const std::vector<std::string> two_forms = {
    "compare.methods=[\"ensemble\", \"sph\"]", "compare.shear_rates=[2.0]", "compare.ensemble.dumbbells=[200]",
    "compare.sph.particles=[400]", "sph.cutoff=0.2", "time.dt=0.002", "time.steps=100", "statistics.sample_every=1",
    "output.series_every=10", "statistics.discard=0.1", "statistics.blocks=5", "compare.sph.dt=1e-3",
    "compare.sph.forms=[\"one-q; polymer.dumbbells=1\", \"four; polymer.dumbbells=4\"]"};

using qflow::testing::plan_refusal;

std::vector<std::string> with_forms(const std::string& forms) {
  std::vector<std::string> o = two_forms;
  o.back() = "compare.sph.forms=" + forms;
  return o;
}

}  // namespace

// The plan: the ensemble once, sph once per form, each form's assignment reaching its runs
// alone and its time step compare.sph.dt's.
TEST(MethodForms, EachFormRunsTheMethodWithItsAssignments) {
  const std::vector<PlannedRun> plan = plan_comparison("sph-shear", two_forms);
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[0].folder, "ensemble-rate2-dumbbells200");
  EXPECT_EQ(plan[0].form, "");
  EXPECT_EQ(plan[1].folder, "sph-one-q-rate2-particles400");
  EXPECT_EQ(plan[1].form, "one-q");
  EXPECT_EQ(plan[2].folder, "sph-four-rate2-particles400");
  EXPECT_EQ(plan[2].form, "four");
  EXPECT_EQ(load_scene("sph-shear", plan[1].overrides).polymer.dumbbells, 1u);
  EXPECT_EQ(load_scene("sph-shear", plan[2].overrides).polymer.dumbbells, 4u);
  EXPECT_EQ(load_scene("sph-shear", plan[2].overrides).time.dt, 1e-3);
  EXPECT_EQ(load_scene("sph-shear", plan[0].overrides).time.dt, 0.002);
}

TEST(MethodForms, RefusedBeforeAnythingRuns) {
  EXPECT_NE(plan_refusal(with_forms("[\"a b; polymer.dumbbells=2\"]")).find("letters, digits"), std::string::npos);
  EXPECT_NE(plan_refusal(with_forms("[\"a\", \"a\"]")).find("a second one named a"), std::string::npos);
  EXPECT_NE(plan_refusal(with_forms("[\"a; seed=3\"]")).find("comparison's own key"), std::string::npos);
  EXPECT_NE(plan_refusal(with_forms("[\"a; time.dt=1e-4\"]")).find("compare.sph.dt"), std::string::npos);
  EXPECT_NE(plan_refusal(with_forms("[\"a; output.series_every=3\"]")).find("compare.sph.dt"), std::string::npos);
  const std::string laddered = plan_refusal(with_forms("[\"a; sph.particles=900\"]"));
  EXPECT_NE(laddered.find("compare.sph.forms"), std::string::npos) << laddered;
  EXPECT_NE(laddered.find("sets to sph.particles=400"), std::string::npos) << laddered;
  EXPECT_NE(plan_refusal(with_forms("[\"a; polymer.dumbbells=0.5\"]")).find("polymer.dumbbells"), std::string::npos);
  // A key of the method's own: refused for a scene that does not compare it.
  EXPECT_NE(plan_refusal({"compare.methods=[\"bcf\"]", "compare.sph.forms=[\"a\"]"}, "startup-couette").find("compare.sph.forms"),
            std::string::npos);
}

// Run: every form its own record, with the same physical times as the ensemble's, and its own
// name in the report's tables and on its charts.
TEST(MethodForms, TheReportDrawsEachFormAsAMethod) {
  const fs::path dir = qflow::testing::fresh_directory("method-forms");
  const Comparison c = run_comparison("sph-shear", two_forms, {dir, 1, true, 1, {}});
  ASSERT_EQ(c.runs.size(), 3u);
  for (const auto& run : c.runs) ASSERT_EQ(run.status, "ok") << run.label;
  EXPECT_EQ(c.runs[1].form, "one-q");
  EXPECT_EQ(c.runs[2].form, "four");
  EXPECT_EQ(report::methods(c), (std::vector<std::string>{"ensemble", "sph one-q", "sph four"}));
  for (const auto& run : c.runs) EXPECT_EQ(run.cost.steps, run.method == "sph" ? 200u : 100u) << run.label;
  std::ifstream in(dir / "comparison.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"form\": \"four\""), std::string::npos);
  std::ifstream page(dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("sph one-q"), std::string::npos);
  EXPECT_NE(html.find("sph four"), std::string::npos);
  fs::remove_all(dir);
}

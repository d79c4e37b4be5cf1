// A comparison's variants (compare.variants, comparison.cpp): every run of its sweeps and
// ladders once per variant, with the variant's assignments, in the variant's folder, each its
// own seed; the ladder and the sweep are the variant's own scene's; refused before anything
// runs where a variant's name is no folder's, repeats, assigns the comparison's own keys or
// would be undone by a sweep or ladder.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/scene.h"
#include "support/fresh_directory.h"
#include "support/plan_refusal.h"

using namespace qflow::compare;
namespace fs = std::filesystem;

namespace {

// sph-shear at one rate, 400 particles in two variants (each relative-pressure background),
// two replicas each.
const std::vector<std::string> two_backgrounds = {
    "compare.shear_rates=[2.0]", "compare.sph.particles=[]", "sph.particles=400", "sph.cutoff=0.2",
    "time.dt=1e-3", "time.steps=100", "statistics.sample_every=5", "output.series_every=10",
    "statistics.discard=0.05", "statistics.blocks=5", "compare.replicas=2", "sph.density=\"summed\"",
    "sph.pressure=\"relative\"",
    "compare.variants=[\"none; sph.background_pressure = 0\", \"some; sph.background_pressure = 0.5\"]"};

// One job in this process, one thread, quiet.
ComparisonOptions in_process(const fs::path& directory) {
  ComparisonOptions options;
  options.directory = directory, options.threads = 1, options.quiet = true;
  return options;
}

using qflow::testing::plan_refusal;

}  // namespace

TEST(Variants, EveryRunOncePerVariantInItsFolderWithItsOwnSeed) {
  const std::vector<PlannedRun> plan = plan_comparison("sph-shear", two_backgrounds);
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(plan[0].folder, "none/sph-rate2-particles400/replica-1");
  EXPECT_EQ(plan[3].folder, "some/sph-rate2-particles400/replica-2");
  std::set<std::uint32_t> seeds;
  for (const PlannedRun& run : plan) {
    const Scene scene = load_scene("sph-shear", run.overrides);
    seeds.insert(scene.seed);
    EXPECT_EQ(scene.sph.background_pressure, run.folder.rfind("none/", 0) == 0 ? 0.0 : 0.5) << run.folder;
    EXPECT_EQ(run.parameters.at("variant"), run.folder.rfind("none/", 0) == 0 ? 1.0 : 2.0);
    EXPECT_EQ(scene.flow.shear_rate, 2.0);
  }
  EXPECT_EQ(seeds.size(), 4u);
  // Without variants the plan is the scene's as before: one folder per rate and resolution.
  std::vector<std::string> plain(two_backgrounds.begin(), two_backgrounds.end() - 1);
  const std::vector<PlannedRun> unvaried = plan_comparison("sph-shear", plain);
  ASSERT_EQ(unvaried.size(), 2u);
  EXPECT_EQ(unvaried[0].folder, "sph-rate2-particles400/replica-1");
  EXPECT_EQ(unvaried[0].parameters.count("variant"), 0u);
}

// The ladder is the variant's: with compare.sph.particles empty, a variant's sph.particles is
// its runs' resolution; with a ladder that sets another, the variant is refused.
TEST(Variants, AVariantSetsWhatNoLadderSets) {
  auto with = [](std::vector<std::string> o, const std::string& variants) {
    o.back() = "compare.variants=" + variants;
    return o;
  };
  const auto plan = plan_comparison(
      "sph-shear", with(two_backgrounds, "[\"coarse; sph.particles = 400\", \"fine; sph.particles = 900; sph.cutoff = 0.14\"]"));
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(plan[2].folder, "fine/sph-rate2-particles900/replica-1");
  EXPECT_EQ(load_scene("sph-shear", plan[2].overrides).sph.particles, 900u);

  std::vector<std::string> laddered = with(two_backgrounds, "[\"fine; sph.particles = 900; sph.cutoff = 0.14\"]");
  laddered[1] = "compare.sph.particles=[400]";
  EXPECT_NE(plan_refusal(laddered).find("sets to sph.particles=400"), std::string::npos) << plan_refusal(laddered);
  EXPECT_NE(plan_refusal(with(two_backgrounds, "[\"a; flow.shear_rate = 1\"]")).find("the sweep or a ladder"), std::string::npos);
}

TEST(Variants, RefusedBeforeAnythingRuns) {
  auto with = [](const std::string& variants) {
    std::vector<std::string> o = two_backgrounds;
    o.back() = "compare.variants=" + variants;
    return plan_refusal(o);
  };
  EXPECT_NE(with("[\"a b; sph.background_pressure = 0\"]").find("letters, digits"), std::string::npos);
  EXPECT_NE(with("[\"; sph.background_pressure = 0\"]").find("letters, digits"), std::string::npos);
  EXPECT_NE(with("[\"a\", \"a\"]").find("a second one named a"), std::string::npos);
  EXPECT_NE(with("[\"a; seed = 3\"]").find("comparison's own key"), std::string::npos);
  EXPECT_NE(with("[\"a; compare.replicas = 3\"]").find("comparison's own key"), std::string::npos);
  EXPECT_NE(with("[\"a; sph.background_pressure = 7\"]").find("sph.background_pressure"), std::string::npos);
}

// Run in this process: each variant's replicas combined into its own record.
TEST(Variants, ComparisonCombinesEachVariantsReplicas) {
  const fs::path dir = qflow::testing::fresh_directory("variants");
  const Comparison c = run_comparison("sph-shear", two_backgrounds, in_process(dir));
  ASSERT_EQ(c.runs.size(), 2u);
  EXPECT_EQ(c.runs[0].label, "none/sph-rate2-particles400 (2 replicas)");
  EXPECT_EQ(c.runs[1].groups.at("background_pressure"), 0.5);
  EXPECT_TRUE(fs::exists(dir / "some" / "sph-rate2-particles400" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "comparison.json"));
  fs::remove_all(dir);
}

// A variant whose replicas all fail before they write anything (refused when the method is built:
// eta_p needs a non-zero shear rate) is a failed record of the comparison, its combined
// summary.json written, while the other variants run.
TEST(Variants, AVariantRefusedAtBuildIsAFailedRecord) {
  std::vector<std::string> o = two_backgrounds;
  o.front() = "compare.shear_rates=[]";
  o.back() = "compare.variants=[\"still; flow.shear_rate = 0.0\", \"none; sph.background_pressure = 0\"]";
  const fs::path dir = qflow::testing::fresh_directory("variants-refused");
  const Comparison c = run_comparison("sph-shear", o, in_process(dir));
  ASSERT_EQ(c.runs.size(), 2u);
  EXPECT_EQ(c.runs[0].status, "failed");
  EXPECT_EQ(c.runs[1].status, "ok");
  EXPECT_TRUE(fs::exists(dir / "still" / "sph-particles400" / "summary.json"));
  fs::remove_all(dir);
}

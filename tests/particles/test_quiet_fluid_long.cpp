// The quiet fluid at the seed paper's parameters (README.md, "A quiet fluid"; particles/fluid.h
// PressureForm), label long:
// - the Newtonian goal: sph-shear's solvent (2D, 2500 particles, r_c = 0.08, C5 = 1386,
//   eta_s = 0.01) at gdot = 1.25 and dt = 2.5e-4 moves with v'_rms / (gdot L0) at or below
//   0.024 (LAMMPS's figure with the Tait pressure, zero at rho0, at dt = 2.5e-5) with the
//   relative pressure without a background, where the paper's ideal gas gives 0.18;
// - the polymer: scenes/sph-shear-reproduced.toml at gdot = 2.5 (where the ideal gas's eta_p
//   is 3.8 standard errors high and psi_1 80%), four replicas (seeds 20031 + k), eta_p, psi_1
//   and q2_ratio within 3 replica standard errors + 2% of the exact Hookean values averaged
//   over the same window: the runs start from equilibrium dumbbells, and the start-up's
//   psi_1 = 2 C3 [1 - (1 + t) e^-t] is still 13% below its steady value on average over a
//   window of 4 lambda_H after 2, this test's (3.5% over the scene's 7 after 3, which the
//   seed-paper suite runs at all seven rates: README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/method.h"
#include "compare/scene.h"
#include "particles_support.h"
#include "support/fresh_directory.h"

using namespace qflow::particles;
using namespace qflow::compare;
using namespace qflow::particles::testing;

TEST(QuietFluidLong, NewtonianShearMeetsTheTaitFigureAtTheSeedPapersStep) {
  const FluidParticleParameters p = with_relative_pressure(seed_paper_solvent(1.25, 2.5e-4), 0.0);
  const double v_rms = late_peculiar_velocity_rms(p, 8000, 40);  // 2 lambda_H, the second averaged
  EXPECT_LE(v_rms / p.shear_rate, 0.024) << "v'_rms = " << v_rms << " v0";
}

namespace {

// Four replicas (seeds 20031 + k) of sph-shear-reproduced with these overrides, averaged after
// `discard` lambda_H: eta_p, psi_1 and q2_ratio within 3 replica standard errors + 2% of the
// exact Hookean values averaged over the same window.
void expect_replicas_match_hookean(const std::vector<std::string>& overrides, double discard) {
  const std::vector<std::string> checked{"eta_p", "psi1", "q2_ratio"};
  constexpr int replicas = 4;
  std::vector<std::vector<double>> means(checked.size());
  std::vector<double> exact(checked.size());
  for (int k = 0; k < replicas; ++k) {
    std::vector<std::string> o = overrides;
    o.push_back("statistics.discard=" + std::to_string(discard));
    o.push_back("seed=" + std::to_string(20031 + k));
    const Scene scene = load_scene("sph-shear-reproduced", o);
    auto method = find_method("sph").build(scene);
    const std::vector<std::string>& names = method->observable_names();
    std::vector<std::size_t> index;
    for (const std::string& name : checked)
      index.push_back(static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()));
    for (std::size_t c = 0; c < checked.size(); ++c) ASSERT_LT(index[c], names.size()) << checked[c];
    std::vector<double> sum(checked.size(), 0.0), reference(checked.size(), 0.0), values;
    int samples = 0;
    const auto discarded = static_cast<std::uint64_t>(discard / scene.time.dt);
    for (std::uint64_t n = 1; n <= scene.time.steps; ++n) {
      method->step();
      ASSERT_FALSE(method->instability()) << "replica " << k << " at step " << n;
      if (n > discarded && n % scene.statistics.sample_every == 0) {
        method->observe(values);
        for (std::size_t c = 0; c < checked.size(); ++c) {
          sum[c] += values[index[c]];
          reference[c] += *method->reference_at(index[c], method->time());
        }
        ++samples;
      }
    }
    for (std::size_t c = 0; c < checked.size(); ++c) {
      means[c].push_back(sum[c] / samples);
      exact[c] = reference[c] / samples;  // the same for every replica
    }
  }
  for (std::size_t c = 0; c < checked.size(); ++c) {
    double mean = 0.0, scatter = 0.0;
    for (double m : means[c]) mean += m / replicas;
    for (double m : means[c]) scatter += (m - mean) * (m - mean) / (replicas - 1);
    const double stderr_replicas = std::sqrt(scatter / replicas);
    EXPECT_NEAR(mean, exact[c], 3.0 * stderr_replicas + 0.02 * std::abs(exact[c]))
        << checked[c] << ": replica SE " << stderr_replicas;
  }
}

}  // namespace

TEST(QuietFluidLong, ReproducedSweepMatchesHookeanAtShearRate2p5WithReplicas) {
  expect_replicas_match_hookean({"flow.shear_rate=2.5", "time.steps=24000"}, 2.0);
}

// The held-out 3D case (2744 particles, r_c = 0.1635, about 50 neighbours, gdot = 1), where the
// ideal gas gave q2_ratio 3.52 +- 0.20 against 1.667 and 1.72 +- 0.02 at twice the time step:
// with the reproduced settings the same 3 SE + 2% as in 2D, over 12 lambda_H averaged after 5
// (the 3D lattice's start-up transient lasts longer). About 11 CPU-minutes: it runs when
// QFLOW_STUDY_TESTS=1 is set and skips otherwise, saying so (CI leaves it).
TEST(QuietFluidLong, ThreeDimensionalHeldOutCaseMatchesHookeanWithReplicas) {
  if (std::getenv("QFLOW_STUDY_TESTS") == nullptr)
    GTEST_SKIP() << "the 3D case takes 11 CPU-minutes: set QFLOW_STUDY_TESTS=1 to run it";
  expect_replicas_match_hookean({"dimension=3", "sph.particles=2744", "sph.cutoff=0.1635", "flow.shear_rate=1",
                                 "time.steps=48000"},
                                5.0);
}

// The acceptance of the seed-paper sweep at every rate the quiet form reproduces: `qflow compare
// sph-shear-reproduced` without its gdot = 10 (where the dumbbells run away: README.md, "Why
// gdot = 10 runs away"), whose 24 runs take the seeds of the full comparison's first 24, so the
// README's table from 0.15625 to 5 is these numbers: every rate's eta_p, psi_1 and q2_ratio, the
// mean of four replicas, within 3 replica standard errors + 2% of the exact Hookean window
// average. About 45 CPU-minutes (two runs at once, the same bits as one): it runs when
// QFLOW_STUDY_TESTS=1 is set and skips otherwise.
TEST(QuietFluidLong, ReproducedSweepMatchesHookeanAtEveryRateUpTo5) {
  if (std::getenv("QFLOW_STUDY_TESTS") == nullptr)
    GTEST_SKIP() << "the reproduced sweep takes 45 CPU-minutes: set QFLOW_STUDY_TESTS=1 to run it";
  const auto directory = qflow::testing::fresh_directory("reproduced-sweep");
  ComparisonOptions options;
  options.directory = directory, options.threads = 1, options.quiet = true;
  options.jobs = 2, options.worker = QFLOW_EXECUTABLE;
  const Comparison c = run_comparison(
      "sph-shear-reproduced", {"compare.shear_rates=[0.15625, 0.3125, 0.625, 1.25, 2.5, 5.0]"}, options);
  ASSERT_EQ(c.runs.size(), 6u);  // each rate's four replicas combined
  for (const RunRecord& r : c.runs) {
    ASSERT_EQ(r.status, "ok") << r.label;
    for (const char* name : {"eta_p", "psi1", "q2_ratio"}) {
      const ObservableResult* o = r.observable(name);
      ASSERT_TRUE(o && o->replicas && judged_reference(*o)) << r.label << " " << name;
      const double exact = *judged_reference(*o);
      EXPECT_NEAR(o->mean, exact, 3.0 * o->replicas->stderr_replicas + 0.02 * std::abs(exact))
          << r.label << " " << name << ": replica SE " << o->replicas->stderr_replicas;
    }
  }
  std::filesystem::remove_all(directory);
}

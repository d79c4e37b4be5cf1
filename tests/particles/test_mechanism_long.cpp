// The mechanism study (README.md, "The mechanism: why sheared SPH particles move by
// themselves"; scenes/sph-mechanism.toml), label long: the scene's comparison as `qflow compare
// sph-mechanism` runs it (18 variants, four replicas each, about 35 CPU-minutes), every number
// of the README's table recomputed (support/stated_claims.h: each row `fluid.measure` states its
// value at p_b = 0, 1/7 and 1 of C5 rho0, with the replicas' standard error), and what the
// README draws from them, each by more than 4 standard errors: v' and the Eq. 28 spread rise
// with the background in every fluid, and the dumbbells' <Q^2> is high at the paper's
// background. 35 CPU-minutes, more than the whole rest of the suite: it runs when
// QFLOW_STUDY_TESTS=1 is set (`QFLOW_STUDY_TESTS=1 ctest --test-dir build -R MechanismLong`)
// and skips otherwise, saying so, so that CI (the README's test command, 20 minutes) leaves it.
#include <gtest/gtest.h>

#include <cstdlib>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "support/fresh_directory.h"
#include "support/stated_claims.h"
#include "support/variant_records.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;
using qflow::testing::expect_stated;
using qflow::testing::Measured;
using qflow::testing::percent_excess;
using qflow::testing::variant_of;

// The README's columns: the variants' suffixes of p_b = 0, 1/7, 1.
const std::vector<std::string> backgrounds = {"pb0", "pb1_7", "pb1"};

Measured scaled(const RunRecord& r, const std::string& name, double scale) {
  const ObservableResult* o = r.observable(name);
  EXPECT_NE(o, nullptr) << name;
  return o ? Measured{o->mean * scale, o->standard_error * scale} : Measured{NAN, NAN};
}

TEST(MechanismLong, ThePeculiarVelocityRisesWithTheBackgroundPressureInEveryFluid) {
  if (std::getenv("QFLOW_STUDY_TESTS") == nullptr)
    GTEST_SKIP() << "the mechanism study takes 35 CPU-minutes: set QFLOW_STUDY_TESTS=1 to run it";
  const auto page = qflow::testing::stated_claims(fs::path(QFLOW_SOURCE_DIR) / "README.md");
  const fs::path directory = qflow::testing::fresh_directory("mechanism");
  ComparisonOptions options;
  options.directory = directory, options.threads = 1, options.quiet = true;
  const Comparison c = run_comparison("sph-mechanism", {}, options);
  for (const auto& r : c.runs) EXPECT_EQ(r.status, "ok") << r.label;

  for (const std::string fluid : {"newtonian", "dumbbells", "particles900", "particles4900", "re12", "3d"}) {
    std::vector<Measured> velocity, spread;
    for (std::size_t column = 0; column < backgrounds.size(); ++column) {
      const RunRecord& r = variant_of(c, fluid + "-" + backgrounds[column]);
      const double rate = r.groups.at("Wi"), c3 = r.groups.at("C3");
      velocity.push_back(scaled(r, "peculiar_velocity_rms", 1.0 / rate));  // in gdot L0 (L0 = 1)
      spread.push_back(scaled(r, "shear_rate_spread", 1.0 / rate));
      expect_stated(page, fluid + ".velocity", velocity.back(), column);
      expect_stated(page, fluid + ".spread", spread.back(), column);
      if (fluid == "newtonian" || fluid == "3d") {
        // Q = 0: each particle's tau = -C3 I, so the polymer force per unit mass is C3 times
        // the zeroth-order error of the SPH gradient, sum_j (V_i^2 + V_j^2) grad W_ij / m.
        expect_stated(page, fluid + ".gradient_error", scaled(r, "polymer_force_rms", 1.0 / c3), column);
        expect_stated(page, fluid + ".box_modes", scaled(r, "box_mode_energy_fraction", 1.0), column);
        if (fluid == "newtonian")
          expect_stated(page, fluid + ".binned", scaled(r, "binned_energy_fraction", 1.0), column);
        // The box's shear wave: tau_int of its two amplitudes over the replicas (lambda_H).
        const Measured correlation = qflow::testing::over_seeds(qflow::testing::replica_tau_ints(
            directory, fluid + "-" + backgrounds[column], {"shear_wave_velocity_cos", "shear_wave_velocity_sin"}));
        expect_stated(page, fluid + ".shear_wave_correlation", correlation, column);
        EXPECT_GT(r.groups.at("shear_wave_viscous_time") - correlation.value, 4.0 * correlation.error)
            << fluid << ": the wave decorrelates faster than a free one decays";
      }
      if (fluid == "dumbbells")
        for (const char* o : {"eta_p", "psi1", "q2_ratio"})
          expect_stated(page, fluid + "." + o + "_excess", percent_excess(r, o), column);
    }
    for (std::size_t k = 1; k < backgrounds.size(); ++k) {
      EXPECT_GT(velocity[k].value - velocity[k - 1].value, 4.0 * std::hypot(velocity[k].error, velocity[k - 1].error))
          << fluid << ": v' at " << backgrounds[k] << " against " << backgrounds[k - 1];
      EXPECT_GT(spread[k].value - spread[0].value, 4.0 * std::hypot(spread[k].error, spread[0].error))
          << fluid << ": the Eq. 28 spread at " << backgrounds[k] << " against none";
    }
  }
  const Measured q2 = percent_excess(variant_of(c, "dumbbells-pb1"), "q2_ratio");
  EXPECT_GT(q2.value, 4.0 * q2.error);
  fs::remove_all(directory);
}

}  // namespace
}  // namespace qflow::compare

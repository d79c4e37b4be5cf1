// A sph run whose fluid breaks down stops as unstable (compare/methods/sph_method.cpp
// instability): a peculiar velocity beyond the sound speed is no longer the weakly compressible
// fluid, whatever finite numbers the particles still hold. The case: homogeneous-shear's quiet
// form at gdot = 10 on 400 particles, where the dumbbells run away (q2_ratio 10^4 by t = 5 against
// 101) and drive the particles (v'_rms 15.6 at t = 6.4, then 10^63 at 6.58 within 0.18 lambda_H);
// before this check the run went on to its end and called <Q^2> = 2e183 a result.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "compare/runner.h"
#include "compare/scene.h"
#include "support/fresh_directory.h"

using namespace qflow::compare;
namespace fs = std::filesystem;

TEST(SphBreakdown, AFluidPastItsSoundSpeedStopsTheRunAsUnstable) {
  const fs::path dir = qflow::testing::fresh_directory("sph-breakdown");
  const Scene scene = load_scene(
      "homogeneous-shear", {"method=\"sph\"", "compare.methods=[\"sph\"]", "flow.shear_rate=10", "sph.particles=400",
                            "sph.cutoff=0.2", "polymer.dumbbells=20", "time.dt=1e-3", "time.steps=20000",
                            "statistics.discard=5", "statistics.sample_every=20", "output.series_every=200"});
  const RunRecord r = run_scene(scene, {dir, 1, true});
  ASSERT_EQ(r.status, "unstable");
  ASSERT_TRUE(r.failure_reason && r.failure_time);
  EXPECT_NE(r.failure_reason->find("exceeds the sound speed"), std::string::npos) << *r.failure_reason;
  EXPECT_LT(*r.failure_time, 20.0);
  EXPECT_TRUE(fs::exists(dir / "result.h5"));
  fs::remove_all(dir);
}

// The `sph` method as the comparison driver sees it: built from the sph-shear scene, with the
// observables of DESIGN.md, and refusing what it cannot run before any work (SceneError
// naming the key, the value and what is allowed).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "compare/method.h"
#include "compare/scene.h"

using namespace qflow::compare;

namespace {

std::string refusal(const std::vector<std::string>& overrides) {
  try {
    find_method("sph").build(load_scene("sph-shear", overrides));
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(SphMethod, RefusesBadInputBeforeTheRun) {
  EXPECT_NE(refusal({"time.dt=0.01"}).find("scene key 'time.dt'"), std::string::npos);
  EXPECT_NE(refusal({"time.dt=0.01"}).find("sound speed"), std::string::npos);
  EXPECT_NE(refusal({"sph.particles=2501"}).find("must be a square"), std::string::npos);
  EXPECT_NE(refusal({"sph.cutoff=0.04", "time.dt=1.0e-4", "time.steps=100000"}).find("at least 20 are needed"), std::string::npos);
  EXPECT_NE(refusal({"polymer.spring=\"fene\"", "polymer.integrator=\"exact\""}).find("polymer.integrator"), std::string::npos);
  EXPECT_NE(refusal({"flow.type=\"elongation\"", "flow.elongation_rate=0.1"}).find("flow.type"), std::string::npos);
  EXPECT_NE(refusal({"sph.bulk_viscosity=3.0"}).find("sph.bulk_viscosity"), std::string::npos);
  EXPECT_THROW(load_scene("sph-shear", {"sph.cutoff=0.5"}), SceneError);   // above L0/3
  EXPECT_THROW(load_scene("sph-shear", {"sph.cutoff=-0.1"}), SceneError);  // negative
  EXPECT_THROW(load_scene("equilibrium", {"sph.cutoff=0.1"}), SceneError);  // no sph there
}

TEST(SphMethod, ObservesTheSharedNamesWithExactReferences) {
  auto method = find_method("sph").build(load_scene("sph-shear"));
  const auto& names = method->observable_names();
  const std::vector<std::string> expected{"tau_xy", "n1", "eta_p", "psi1", "q2", "q2_ratio",
                                          "momentum_x", "momentum_y", "kinetic_energy", "peculiar_velocity_rms",
                                          "shear_rate_spread", "binned_energy_fraction", "box_mode_energy_fraction",
                                          "shear_wave_energy_fraction", "shear_wave_velocity_cos",
                                          "shear_wave_velocity_sin", "transverse_gradient_spread", "kappa_xx", "kappa_xy", "kappa_yx", "kappa_yy",
                                          "mean_gradient_growth_rate"};
  ASSERT_EQ(names, expected);
  for (int n = 0; n < 5; ++n) method->step();
  std::vector<double> values;
  method->observe(values);
  EXPECT_FALSE(method->instability());
  EXPECT_NEAR(values[7], 0.0, 1e-13);                      // y-momentum
  EXPECT_NEAR(values[5], 1.0, 0.1);                        // q2_ratio at t = 5 dt: equilibrium
  EXPECT_NEAR(*method->steady_reference(2), 4.142e-3, 1e-6);  // eta_p = C3 (MODEL.md section 5)
  EXPECT_DOUBLE_EQ(*method->steady_reference(18), 1.0);    // kappa_xy: sph-shear's gdot
  EXPECT_DOUBLE_EQ(*method->steady_reference(21), -0.5);   // simple shear does not stretch without bound
  EXPECT_NEAR(values[18], 1.0, 0.02);                      // the lattice's Eq. 28 gradient, 1.003 gdot
  EXPECT_NEAR(values[21], -0.5, 0.05);
  EXPECT_DOUBLE_EQ(*method->steady_reference(5), 2.0);     // 1 + Wi^2 at Wi = 1 (2D)
  EXPECT_FALSE(method->steady_reference(6).has_value());   // momentum_x: no exact value
  const auto groups = method->groups();
  EXPECT_NEAR(groups.at("C5"), 1386.0, 1.0);
  EXPECT_NEAR(groups.at("neighbours"), 50.3, 0.1);
  EXPECT_DOUBLE_EQ(groups.at("viscous_paper_5_3"), 0.0);
  EXPECT_NEAR(groups.at("shear_viscosity"), 0.01, 1e-12);  // 3 C1 / 5
  EXPECT_DOUBLE_EQ(groups.at("background_pressure"), 1.0);  // the ideal gas: C5 rho0 at rho0
  EXPECT_DOUBLE_EQ(groups.at("particles"), 2500.0);
  EXPECT_NEAR(groups.at("shear_wave_viscous_time"), 1.0 / (0.01 * 4.0 * M_PI * M_PI), 1e-9);  // 1 / (nu k^2)
  // The shares of v'^2 in the spectrum (sph_velocity_spectrum.h): within the particles' own.
  for (int k : {11, 12, 13}) EXPECT_TRUE(values[k] >= 0.0 && values[k] <= 1.0) << names[k];
  EXPECT_LT(values[12], values[11]);  // the box's shell within the binned field
  EXPECT_LT(values[13], values[12]);  // the shear wave within the box's shell
}

// Cohen dumbbells in the sheared box (polymer/spring.h): drawn from their equilibrium, so after
// 5 steps q2_ratio = tr<QQ> / <Q^2>_eq (the quadrature's) is 1 within 4 standard errors, the
// single-dumbbell sd of Q^2/<Q^2>_eq being at most 1 (its Hookean value) over the particles'
// one Q each; in shear a finitely extensible law has no exact reference, and b is a group.
TEST(SphMethod, CarriesCohenDumbbellsInItsPeriodicBox) {
  const Scene scene = load_scene("sph-shear", {"polymer.spring=cohen", "polymer.cohen_b=20"});
  auto method = find_method("sph").build(scene);
  ASSERT_EQ(method->observable_names()[5], "q2_ratio");
  for (int n = 0; n < 5; ++n) method->step();
  std::vector<double> values;
  method->observe(values);
  EXPECT_FALSE(method->instability());
  EXPECT_NEAR(values[5], 1.0, 4.0 / std::sqrt(static_cast<double>(scene.sph.particles * scene.polymer.dumbbells)));
  EXPECT_FALSE(method->steady_reference(5).has_value());
  EXPECT_DOUBLE_EQ(method->groups().at("b"), 20.0);
}

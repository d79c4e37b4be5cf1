// Green-Kubo at rest through the methods (scenes/green-kubo-rest.toml, compare/green_kubo.h):
// Hookean dumbbells give G(t) = n kT e^(-t/lambda_H) = C3 e^(-t) in 2D and 3D, and eta_p =
// int G dt = C3.
//
// Tolerance 4 standard errors at every point, each from B = 40 blocks: (estimate - exact) / SE
// is a t variable with 39 degrees of freedom, P(|t| > 4) = 2.8e-4 per point. The ensemble test
// checks the L = 61 lags t = 0, 0.05, ..., 3 lambda_H; neighbouring lags are correlated over
// about lambda_H, so they are some 5-10 independent checks, and even counted as 61 independent
// ones (union bound) a correct method fails for a given seed with probability below 2%; with
// fixed seeds that is a one-off chance, not a flaky test. A wrong factor or relaxation time
// (G(t) = C3 e^(-t/2), say, is off by 0.24 C3 at t = 1, 25 standard errors) cannot pass.
// The 3D run draws the same x and y noise as the 2D one (the noise is keyed by component), so it
// repeats the 2D realisation to the bit: it checks that the prefactor does not depend on D, not
// a second sample. The ensemble runs 20,000 lambda_H (dt = 0.05, the exact stepper: no time-step bias), so its
// standard error is about 0.01 C3 per lag and 0.034 C3 for eta_p. The sph runs (one Q, and 8
// dumbbells per particle) are those of `qflow compare green-kubo`, 2000 lambda_H (SE of eta_p
// about 0.1 C3; some 40 and 50 CPU-seconds).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "compare/runner.h"
#include "compare/scene.h"

namespace qflow::compare {
namespace {

namespace fs = std::filesystem;

constexpr double kStandardErrors = 4.0;

RunRecord run(const std::vector<std::string>& overrides) {
  const fs::path directory = fs::temp_directory_path() / ("qflow-green-kubo-" + std::to_string(::getpid()));
  RunRecord record = run_scene(load_scene("green-kubo-rest", overrides), {directory, 1, true});  // one thread: same bits
  fs::remove_all(directory);
  return record;
}

// The long ensemble run of the header, in 2D or 3D.
RunRecord ensemble(int dimension) {
  return run({"method=\"ensemble\"", "dimension=" + std::to_string(dimension), "polymer.dumbbells=400",
              "time.dt=0.05", "time.steps=400100", "statistics.sample_every=1", "output.series_every=4000"});
}

void expect_modulus_matches_exact_up_to(const RunRecord& r, double max_lag) {
  ASSERT_EQ(r.status, "ok");
  ASSERT_TRUE(r.green_kubo);
  const GreenKuboCurves& c = *r.green_kubo;
  const double c3 = r.groups.at("C3");
  std::size_t tested = 0;
  for (std::size_t t = 0; t < c.lag.size() && c.lag[t] <= max_lag + 1e-9; ++t, ++tested) {
    EXPECT_DOUBLE_EQ(c.modulus_reference[t], c3 * std::exp(-c.lag[t]));
    EXPECT_LE(std::abs(c.modulus[t] - c.modulus_reference[t]), kStandardErrors * c.modulus_stderr[t])
        << "t = " << c.lag[t] << ": G = " << c.modulus[t] << " +- " << c.modulus_stderr[t] << ", exact "
        << c.modulus_reference[t];
  }
  EXPECT_EQ(tested, 61u);
}

void expect_viscosity_matches(const RunRecord& r) {
  ASSERT_EQ(r.status, "ok");
  const ObservableResult* eta = r.observable("eta_p_green_kubo");
  ASSERT_NE(eta, nullptr);
  ASSERT_TRUE(eta->reference);
  EXPECT_DOUBLE_EQ(*eta->reference, r.groups.at("C3"));  // n kT lambda_H
  EXPECT_GT(eta->standard_error, 0.0);
  EXPECT_LE(std::abs(eta->mean - *eta->reference), kStandardErrors * eta->standard_error)
      << r.method << ": eta_p = " << eta->mean << " +- " << eta->standard_error << ", exact " << *eta->reference;
}

TEST(GreenKuboPhysics, EnsembleModulusAndViscosityMatchHookeanIn2D) {
  const RunRecord r = ensemble(2);
  expect_modulus_matches_exact_up_to(r, 3.0);
  expect_viscosity_matches(r);
}

TEST(GreenKuboPhysics, EnsembleModulusAndViscosityMatchHookeanIn3D) {
  const RunRecord r = ensemble(3);
  expect_modulus_matches_exact_up_to(r, 3.0);
  expect_viscosity_matches(r);
}

// SPH particles at rest, one Q and 8 dumbbells per particle: the polymer part of the stress.
TEST(GreenKuboPhysics, SphViscosityMatchesHookean) {
  for (const char* dumbbells : {"polymer.dumbbells=1", "polymer.dumbbells=8"}) {
    expect_viscosity_matches(run({"method=\"sph\"", dumbbells}));
  }
}

TEST(GreenKuboPhysics, MethodsWithoutThermalStressFluctuationsAreRefused) {
  for (const char* method : {"method=\"continuum\"", "method=\"bcf\"", "method=\"connffessit\""}) {
    try {
      run({method});
      ADD_FAILURE() << method << " accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("Green-Kubo"), std::string::npos) << e.what();
    }
  }
  try {
    run({"method=\"sph\"", "sph.dumbbell_noise=\"shared\""});
    ADD_FAILURE() << "shared noise accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("independent"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qflow::compare

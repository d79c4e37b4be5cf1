// The finite-ensemble bias of the grid methods in steady Couette flow (startup-couette:
// beta = 1/9, Wi = 1, 32 cells; steady window 10 < t < 60 lambda_H, 10 blocks of 5 lambda_H;
// 32 realisations of CONNFFESSIT, 128 of BCF, whose wall stress is the noisier: N fields
// against N dumbbells in each of 32 cells). CONNFFESSIT's wall shear stress falls below the Oldroyd-B value by an
// amount proportional to 1/N: a cell whose N dumbbells happen to stretch carries more stress
// than its neighbours, the momentum balance lowers its own shear rate, and that pulls its
// dumbbells back (the feedback tutorials/step-4 measures on fluid particles). BCF's fields are
// the same in every cell, their stress uniform in y in the steady state: no feedback, no bias.
// Measured: CONNFFESSIT N x (1 - stress) = 2.74 +- 0.07, 2.72 +- 0.24 at N = 100, 400; BCF
// at N = 100: 1.0016 +- 0.0043 over 128 realisations, whose 4 standard errors are below
// CONNFFESSIT's deficit at that N.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "compare/runner.h"
#include "compare/scene.h"

namespace qflow::compare {
namespace {

struct Measured {
  double value, error;
};

Measured steady_wall_stress(const std::string& method, int dumbbells, int realisations) {
  const auto directory = std::filesystem::temp_directory_path() / ("qflow-bias-" + method);
  const RunRecord r = run_scene(load_scene("startup-couette", {"method=\"" + method + "\"",
                                                               "polymer.dumbbells=" + std::to_string(dumbbells),
                                                               "couette.realisations=" + std::to_string(realisations),
                                                               "time.steps=6000",
                                                               "statistics.blocks=10"}),
                                {directory, 0, true});
  std::filesystem::remove_all(directory);
  EXPECT_EQ(r.status, "ok");
  const ObservableResult* o = r.observable("wall_shear_stress");
  EXPECT_NE(o, nullptr);
  EXPECT_EQ(o->reference.value_or(NAN), 1.0);  // eta_0 U / h
  std::printf("%s N = %d: wall shear stress %.5f +- %.5f, N (1 - stress) = %.3f +- %.3f\n", method.c_str(),
              dumbbells, o->mean, o->standard_error, dumbbells * (1.0 - o->mean), dumbbells * o->standard_error);
  return {o->mean, o->standard_error};
}

TEST(FiniteEnsembleBias, ConnffessitWallStressFallsAsOneOverNAndBcfHasNone) {
  const Measured c100 = steady_wall_stress("connffessit", 100, 32);
  const Measured c400 = steady_wall_stress("connffessit", 400, 32);
  const Measured deficit100{100.0 * (1.0 - c100.value), 100.0 * c100.error};
  const Measured deficit400{400.0 * (1.0 - c400.value), 400.0 * c400.error};
  // A bias, beyond 4 standard errors, and N times it the same at both N (1/N) within 4.
  EXPECT_GT(deficit100.value, 4.0 * deficit100.error);
  EXPECT_GT(deficit400.value, 4.0 * deficit400.error);
  EXPECT_NEAR(deficit100.value, deficit400.value, 4.0 * std::hypot(deficit100.error, deficit400.error));
  const Measured bcf = steady_wall_stress("bcf", 100, 128);
  EXPECT_NEAR(bcf.value, 1.0, 4.0 * bcf.error);
  // ... and BCF's error bar resolves CONNFFESSIT's bias at the same N.
  EXPECT_LT(4.0 * bcf.error, 1.0 - c100.value);
}

}  // namespace
}  // namespace qflow::compare

// Green-Kubo estimator (compare/green_kubo.h) on series with known answers, and the scene keys
// that drive it.
//
// The synthetic series is AR(1), x_{k+1} = phi x_k + sqrt(1 - phi^2) xi_k with phi = e^(-h/tau)
// and unit variance: sampled at h it is an Ornstein-Uhlenbeck process with <x(t) x(0)> =
// e^(-t/tau), so with the factor f the estimator must find G(t) = f e^(-t/tau), eta = f tau and
// the Maxwell G', G'' with G0 = f. Tolerance 4 standard errors per point: the block standard
// error over B = 40 blocks makes (estimate - exact) / SE a t variable with 39 degrees of
// freedom, P(|t| > 4) = 2.8e-4 per point; over the 101 lags, 9 frequencies and eta (strongly
// correlated neighbours, some 15 independent ones) a correct estimator fails for a given seed
// with probability below 0.5%. A series with tau = 2 must miss the tau = 1 curve by far more.
// The cut-off at max_lag = 5 tau leaves out G0 e^-5 = 0.007 G0 of eta, G' and G'' (up to 0.6
// of a standard error at omega = 10), which the 4-SE bound absorbs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "compare/green_kubo.h"
#include "compare/record_json.h"
#include "compare/scene.h"
#include "compare/statistics.h"

namespace qflow::compare {
namespace {

// Unit-variance AR(1) with correlation time tau (in units of h's time), n samples, from a
// 64-bit Mersenne twister and Box-Muller (fixed seed).
std::vector<double> ornstein_uhlenbeck(std::size_t n, double h, double tau, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto uniform = [&] { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; };
  const double phi = std::exp(-h / tau), kick = std::sqrt(1.0 - phi * phi);
  std::vector<double> x(n);
  double value = 0.0, spare = 0.0;
  bool have_spare = false;
  for (std::size_t i = 0; i < n; ++i) {
    double xi;
    if (have_spare) {
      xi = spare;
    } else {
      const double r = std::sqrt(-2.0 * std::log(uniform())), angle = 2.0 * M_PI * uniform();
      xi = r * std::cos(angle);
      spare = r * std::sin(angle);
    }
    have_spare = !have_spare;
    value = i == 0 ? xi : phi * value + kick * xi;  // starts in equilibrium
    x[i] = value;
  }
  return x;
}

GreenKuboInput input_for(double factor) {
  GreenKuboInput in;
  in.sample_interval = 0.05;
  in.factor = factor;
  in.max_lag = 5.0;
  in.blocks = 40;
  in.modulus = factor;
  return in;
}

// The largest |estimate - exact| / SE over lags, frequencies and eta.
double largest_deviation(const GreenKuboCurves& c) {
  double worst = std::abs(c.viscosity - c.viscosity_reference) / c.viscosity_stderr;
  for (std::size_t t = 0; t < c.lag.size(); ++t)
    worst = std::max(worst, std::abs(c.modulus[t] - c.modulus_reference[t]) / c.modulus_stderr[t]);
  for (std::size_t w = 0; w < c.omega.size(); ++w) {
    worst = std::max(worst, std::abs(c.storage[w] - c.storage_reference[w]) / c.storage_stderr[w]);
    worst = std::max(worst, std::abs(c.loss[w] - c.loss_reference[w]) / c.loss_stderr[w]);
  }
  return worst;
}

TEST(GreenKubo, LaggedProductsMatchTheDirectSums) {
  const std::vector<double> x{0.3, -1.2, 2.0, 0.7, -0.4, 1.1, -2.5};
  const std::vector<double> s = lagged_products(x);
  ASSERT_EQ(s.size(), x.size());
  for (std::size_t t = 0; t < x.size(); ++t) {
    double direct = 0.0;
    for (std::size_t i = 0; i + t < x.size(); ++i) direct += x[i] * x[i + t];
    EXPECT_NEAR(s[t], direct, 1e-13 * (1.0 + std::abs(direct))) << "lag " << t;
  }
}

// Per block G_b(t) = f S_b(t) / (n_b - t) of the deviations from the window mean; the estimate
// is the mean over the blocks, eta the trapezoid: here by hand.
TEST(GreenKubo, BlocksAndNormalisationAsStated) {
  const std::vector<double> x{9.0, 1.0, 2.0, -1.0, 3.0, 0.0, 1.0, 2.0, -2.0};  // the first is dropped
  GreenKuboInput in;
  in.sample_interval = 0.5;
  in.factor = 2.0;
  in.max_lag = 0.5;  // lags 0 and 1
  in.blocks = 2;
  in.modulus = 1.0;
  const GreenKuboCurves c = green_kubo(x, in);
  const std::vector<double> d{1.0 - 0.75, 2.0 - 0.75, -1.0 - 0.75, 3.0 - 0.75, 0.0 - 0.75, 1.0 - 0.75, 2.0 - 0.75, -2.0 - 0.75};
  double g0[2], g1[2];
  for (int b = 0; b < 2; ++b) {
    const double* y = d.data() + 4 * b;
    g0[b] = 2.0 * (y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]) / 4.0;
    g1[b] = 2.0 * (y[0] * y[1] + y[1] * y[2] + y[2] * y[3]) / 3.0;
  }
  ASSERT_EQ(c.lag.size(), 2u);
  EXPECT_NEAR(c.modulus[0], 0.5 * (g0[0] + g0[1]), 1e-12);
  EXPECT_NEAR(c.modulus[1], 0.5 * (g1[0] + g1[1]), 1e-12);
  EXPECT_NEAR(c.modulus_stderr[0], std::abs(g0[0] - g0[1]) / 2.0, 1e-12);  // sd / sqrt(2) of two values
  EXPECT_NEAR(c.viscosity, 0.5 * 0.5 * (0.5 * (g0[0] + g1[0]) + 0.5 * (g0[1] + g1[1])), 1e-12);
  EXPECT_DOUBLE_EQ(c.cutoff, 0.5);
}

TEST(GreenKubo, OrnsteinUhlenbeckSeriesGivesTheExactModulusViscosityAndMaxwellModuli) {
  const double factor = 3.0;
  const GreenKuboCurves c = green_kubo(ornstein_uhlenbeck(400000, 0.05, 1.0, 2024), input_for(factor));
  ASSERT_EQ(c.lag.size(), 101u);
  EXPECT_DOUBLE_EQ(c.modulus_reference[0], factor);
  EXPECT_DOUBLE_EQ(c.viscosity_reference, factor);
  EXPECT_LT(largest_deviation(c), 4.0);
  // The error bars are the size the theory gives (they are not loose). Bartlett's formula for a
  // Gaussian process, Var C^(t) = (1/T) int [C(s)^2 + C(s+t) C(s-t)] ds, gives Var G(0) =
  // 2 G0^2 tau / T and, integrated twice, Var eta = (4 max_lag + 3) tau G0^2 tau / T, with T =
  // 20000 tau; 40 blocks estimate a standard error to 1/sqrt(78) = 11%, so within 35%.
  const double expected_g0 = factor * std::sqrt(2.0 / 20000.0), expected_eta = factor * std::sqrt(23.0 / 20000.0);
  EXPECT_NEAR(c.modulus_stderr[0], expected_g0, 0.35 * expected_g0);
  EXPECT_NEAR(c.viscosity_stderr, expected_eta, 0.35 * expected_eta);
}

TEST(GreenKubo, ASeriesWithAnotherRelaxationTimeFails) {
  const GreenKuboCurves c = green_kubo(ornstein_uhlenbeck(400000, 0.05, 2.0, 2024), input_for(3.0));
  EXPECT_GT(largest_deviation(c), 10.0);
}

TEST(GreenKubo, RefusesBlocksShorterThanTheLags) {
  GreenKuboInput in = input_for(1.0);
  EXPECT_THROW(green_kubo(std::vector<double>(3000, 0.0), in), std::invalid_argument);  // 75 samples a block
  in.blocks = 1;
  EXPECT_THROW(green_kubo(std::vector<double>(30000, 0.0), in), std::invalid_argument);
}

// The worker processes of `qflow compare --jobs` hand their records over as JSON: the curves
// must arrive whole.
TEST(GreenKubo, CurvesTravelThroughTheWorkersJson) {
  RunRecord record;
  record.green_kubo = green_kubo(ornstein_uhlenbeck(20000, 0.05, 1.0, 7), input_for(2.0));
  const RunRecord back = record_from_json(record_to_json(record));
  ASSERT_TRUE(back.green_kubo);
  const GreenKuboCurves &a = *record.green_kubo, &b = *back.green_kubo;
  EXPECT_EQ(a.lag, b.lag);
  EXPECT_EQ(a.modulus, b.modulus);
  EXPECT_EQ(a.modulus_stderr, b.modulus_stderr);
  EXPECT_EQ(a.modulus_reference, b.modulus_reference);
  EXPECT_EQ(a.storage, b.storage);
  EXPECT_EQ(a.loss_reference, b.loss_reference);
  EXPECT_EQ(a.viscosity, b.viscosity);
  EXPECT_EQ(a.viscosity_stderr, b.viscosity_stderr);
  EXPECT_EQ(a.blocks, b.blocks);
  EXPECT_FALSE(record_from_json(record_to_json(RunRecord{})).green_kubo);
}

TEST(GreenKuboScene, KeysApplyAtRestWithHookeanSpringsOnly) {
  EXPECT_NO_THROW(load_scene("green-kubo-rest"));
  EXPECT_THROW(load_scene("homogeneous-shear", {"green_kubo.max_lag=2.0"}), SceneError);
  EXPECT_THROW(load_scene("green-kubo-rest", {"polymer.spring=\"fene\""}), SceneError);
  EXPECT_THROW(load_scene("equilibrium", {"green_kubo.blocks=10"}), SceneError);  // max_lag = 0: off
  try {
    load_scene("green-kubo-rest", {"green_kubo.blocks=1000"});  // blocks of 2 lambda_H < 2 max_lag
    ADD_FAILURE() << "blocks shorter than twice the lag accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("green_kubo.max_lag"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qflow::compare

// Block averaging against series whose standard error of the mean is known exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "compare/statistics.h"
#include "polymer/noise.h"

using namespace qflow::compare;
namespace noise = qflow::polymer::noise;

namespace {

std::vector<double> ar1_series(std::size_t n, double phi, std::uint32_t seed) {
  // x_k = phi x_{k-1} + sqrt(1 - phi^2) xi_k: unit variance, correlation phi^|lag|.
  std::vector<double> x(n);
  double value = 0.0;
  const noise::Key key{seed, noise::Stream::dumbbell_increment};
  for (std::size_t k = 0; k < n; ++k) {
    value = phi * value + std::sqrt(1 - phi * phi) * noise::standard_normal(key, k, 0, 0, 0);
    x[k] = value;
  }
  return x;
}

}  // namespace

TEST(BlockAverage, StandardErrorOfCorrelatedSeriesMatchesTheory) {
  // For AR(1), Var(mean) -> (1 + phi) / ((1 - phi) n). The block estimate with B blocks has a
  // relative scatter of about 1/sqrt(2 (B - 1)); averaged over 40 independent series, the
  // mean estimate scatters by that over sqrt(40).
  const std::size_t n = 200000, blocks = 20, series = 40;
  const double phi = 0.9;
  const double exact = std::sqrt((1 + phi) / ((1 - phi) * n));
  double sum = 0.0;
  for (std::size_t s = 0; s < series; ++s) sum += block_average(ar1_series(n, phi, 100 + s), blocks).standard_error;
  const double mean_estimate = sum / series;
  const double scatter = exact / std::sqrt(2.0 * (blocks - 1)) / std::sqrt(double(series));
  EXPECT_NEAR(mean_estimate, exact, 4 * scatter + 0.01 * exact);
}

TEST(BlockAverage, MeanIsTheSampleMeanAndTooFewSamplesAreRefused) {
  std::vector<double> x{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const auto estimate = block_average(x, 5);
  EXPECT_DOUBLE_EQ(estimate.mean, 5.5);
  EXPECT_EQ(estimate.samples, 10u);
  EXPECT_THROW(block_average(x, 11), std::invalid_argument);
  EXPECT_THROW(block_average(x, 1), std::invalid_argument);
}

namespace {

// C(t) = (1/n) sum_{i < n - t} (x_i - mean)(x_{i+t} - mean), summed directly: O(n^2).
std::vector<double> direct_autocovariance(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  std::vector<double> c(x.size(), 0.0);
  for (std::size_t t = 0; t < x.size(); ++t) {
    for (std::size_t i = 0; i + t < x.size(); ++i) c[t] += (x[i] - mean) * (x[i + t] - mean);
    c[t] /= static_cast<double>(x.size());
  }
  return c;
}

double ar1_tau_int(double phi) { return (1 + phi) / (2 * (1 - phi)); }

}  // namespace

TEST(Autocorrelation, TheFftEqualsTheDirectSum) {
  for (std::size_t n : {2u, 3u, 17u, 1000u, 1024u, 1025u}) {
    const std::vector<double> x = ar1_series(n, 0.7, 7 + static_cast<std::uint32_t>(n));
    const std::vector<double> fft = autocovariance(x), direct = direct_autocovariance(x);
    ASSERT_EQ(fft.size(), n);
    for (std::size_t t = 0; t < n; ++t) EXPECT_NEAR(fft[t], direct[t], 1e-12 * direct[0]) << "n " << n << " t " << t;
    const std::vector<double> rho = autocorrelation(x);
    EXPECT_EQ(rho[0], 1.0);
    for (std::size_t t = 1; t < n; ++t) EXPECT_NEAR(rho[t], direct[t] / direct[0], 1e-12);
  }
}

TEST(Autocorrelation, IntegratedTimeOfAr1WithinTenPercent) {
  // Sokal's estimate scatters by sqrt(2 (2M + 1) / n) tau_int with M about 6 tau_int; each n is
  // chosen so that 10% is beyond 4 of those (4.5 at phi = 0.99), the truncation's bias being
  // 2 phi^(M+1) / (1 - phi^2) / (2 tau_int) < 0.5%.
  for (auto [phi, n] : {std::pair{0.5, std::size_t{1} << 16}, {0.9, std::size_t{1} << 18}, {0.99, std::size_t{1} << 22}}) {
    const std::vector<double> x = ar1_series(n, phi, 31);
    const AutocorrelationEstimate e = integrated_autocorrelation(x);
    const double exact = ar1_tau_int(phi);
    EXPECT_TRUE(e.window_found);
    EXPECT_NEAR(e.tau_int, exact, 0.10 * exact) << "phi " << phi;
    EXPECT_NEAR(e.tau_int, exact, 4.0 * std::sqrt(2.0 * (2.0 * e.window + 1.0) / n) * exact) << "phi " << phi;
    EXPECT_GE(static_cast<double>(e.window), 6.0 * e.tau_int);
    // The standard error of the mean: sqrt(Var 2 tau_int / n), Var = 1.
    EXPECT_NEAR(e.standard_error, std::sqrt(2.0 * exact / n), 0.06 * std::sqrt(2.0 * exact / n)) << "phi " << phi;
  }
}

TEST(Autocorrelation, ConstantAndShortSeries) {
  const AutocorrelationEstimate e = integrated_autocorrelation(std::vector<double>(100, 3.0));
  EXPECT_EQ(e.mean, 3.0);
  EXPECT_EQ(e.standard_error, 0.0);
  EXPECT_EQ(e.tau_int, 0.5);
  EXPECT_THROW(integrated_autocorrelation({1.0}), std::invalid_argument);
  EXPECT_THROW(blocking_transformation({1.0}), std::invalid_argument);
}

TEST(Blocking, PlateauOfAr1MatchesTheExactStandardError) {
  // The plateau's block size and value for phi = 0.9 (tau_int = 9.5): the standard error at the
  // chosen level scatters by about 1/sqrt(2 (n/B - 1)) of itself.
  const std::size_t n = std::size_t{1} << 18;
  const double exact = std::sqrt(2.0 * ar1_tau_int(0.9) / n);
  const BlockingEstimate e = blocking_transformation(ar1_series(n, 0.9, 41));
  EXPECT_TRUE(e.plateau);
  EXPECT_GE(e.block_size, 32u);  // well beyond 2 tau_int = 19
  const double scatter = 1.0 / std::sqrt(2.0 * (static_cast<double>(n / e.block_size) - 1.0));
  EXPECT_NEAR(e.standard_error, exact, 4.0 * scatter * exact + 0.02 * exact);
  EXPECT_LT(e.standard_error_by_level.front(), 0.35 * exact);  // independent samples: too small
  // Too short for the criterion: no plateau, the largest blocks' value.
  const BlockingEstimate short_series = blocking_transformation(ar1_series(64, 0.99, 43));
  EXPECT_FALSE(short_series.plateau);
  EXPECT_EQ(short_series.standard_error, short_series.standard_error_by_level.back());
}

TEST(MeanEstimate, ConvergedOnlyWhenTheWindowSpansFiftyCorrelationTimes) {
  const std::vector<double> long_series = ar1_series(20000, 0.9, 51), short_series = ar1_series(200, 0.95, 52);
  const MeanEstimate a = estimate_mean(long_series, ErrorEstimator::autocorrelation, 10);
  EXPECT_TRUE(a.converged);
  EXPECT_EQ(a.standard_error, a.standard_error_autocorrelation);
  EXPECT_NEAR(a.effective_samples, 20000 / (2 * a.tau_int), 1e-9);
  EXPECT_FALSE(estimate_mean(short_series, ErrorEstimator::autocorrelation, 10).converged);  // 200 < 50 x 19.5
  const MeanEstimate b = estimate_mean(long_series, ErrorEstimator::blocking, 10);
  EXPECT_EQ(b.standard_error, b.standard_error_blocking);
  const MeanEstimate c = estimate_mean(long_series, ErrorEstimator::blocks, 10);
  EXPECT_EQ(c.standard_error, block_average(long_series, 10).standard_error);
  EXPECT_EQ(c.mean, block_average(long_series, 10).mean);
}

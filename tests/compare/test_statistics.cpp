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

// The Lucy kernel (normalisation, F = -W'/r) and the neighbour lists through cell lists in
// periodic and Lees–Edwards boxes, against a brute-force search over every pair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "particles/kernel.h"
#include "particles/neighbours.h"
#include "polymer/noise.h"

using namespace qflow::particles;

template <int D>
double kernel_integral(double cutoff) {
  // Radial quadrature (midpoint, 20000 shells): surface 2 pi r (2D), 4 pi r^2 (3D).
  const LucyKernel<D> w(cutoff);
  const int shells = 20000;
  double sum = 0.0;
  for (int k = 0; k < shells; ++k) {
    const double r = (k + 0.5) * cutoff / shells;
    sum += w.value(r) * (D == 2 ? 2.0 * M_PI * r : 4.0 * M_PI * r * r) * cutoff / shells;
  }
  return sum;
}

TEST(LucyKernel, IsNormalisedIn2DAnd3D) {
  EXPECT_NEAR(kernel_integral<2>(0.08), 1.0, 1e-7);
  EXPECT_NEAR(kernel_integral<3>(0.3), 1.0, 1e-7);
}

template <int D>
void expect_gradient_factor_is_minus_derivative_over_r(double cutoff) {
  const LucyKernel<D> w(cutoff);
  for (double s : {0.05, 0.3, 0.5, 0.9}) {
    const double r = s * cutoff, h = 1e-6 * cutoff;
    const double derivative = (w.value(r + h) - w.value(r - h)) / (2 * h);
    EXPECT_NEAR(w.gradient_factor(r), -derivative / r, 1e-6 * w.gradient_factor(r)) << "s = " << s;
  }
  EXPECT_EQ(w.value(cutoff), 0.0);
  EXPECT_EQ(w.gradient_factor(cutoff), 0.0);
}

TEST(LucyKernel, GradientFactorIsMinusDerivativeOverR) {
  expect_gradient_factor_is_minus_derivative_over_r<2>(0.08);
  expect_gradient_factor_is_minus_derivative_over_r<3>(0.3);
}

template <int D>
Positions<D> random_positions(std::size_t count, std::uint32_t seed) {
  using namespace qflow::polymer::noise;
  Positions<D> r;
  for (int a = 0; a < D; ++a) {
    r[a].resize(count);
    for (std::size_t i = 0; i < count; ++i)
      r[a][i] = uniform_open01({seed, Stream::particle_placement}, static_cast<std::uint32_t>(i), 7, 0, a);
  }
  return r;
}

template <int D>
void expect_lists_match_brute_force(std::size_t count, double radius, Box box) {
  const Positions<D> r = random_positions<D>(count, 11);
  NeighbourList<D> list;
  list.build(r, box, radius);
  const auto reference = brute_force_neighbours<D>(r, box, radius);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<std::uint32_t> found(list.begin(i), list.begin(i) + list.size(i));
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, reference[i]) << "particle " << i << " (offset " << box.offset << ")";
    pairs += found.size();
  }
  EXPECT_GT(pairs, count * 10);  // the test is not vacuous
}

TEST(NeighbourList, MatchesBruteForceInAPeriodicBox) {
  expect_lists_match_brute_force<2>(2000, 0.1, Box{1.0, 0.0, 0.0});
  expect_lists_match_brute_force<3>(2000, 0.25, Box{1.0, 0.0, 0.0});
}

TEST(NeighbourList, SeesTheShiftedImagesOfALeesEdwardsBox) {
  for (double offset : {0.0, 0.013, 0.37, 0.5, 0.91}) {
    expect_lists_match_brute_force<2>(2000, 0.1, Box{1.0, 2.0, offset});
    expect_lists_match_brute_force<3>(2000, 0.25, Box{1.0, 2.0, offset});
  }
}

TEST(NeighbourList, RefusesARadiusAboveAThirdOfTheBox) {
  NeighbourList<2> list;
  EXPECT_THROW(list.build(random_positions<2>(10, 1), Box{1.0, 0.0, 0.0}, 0.34), std::invalid_argument);
}

TEST(Box, NearestImageIsAntisymmetricBitForBit) {
  const Box box{1.0, 3.0, 0.2731};
  for (double y : {0.95, 0.05, 0.4}) {
    double dr[2] = {0.3 - 0.71, y - (1.0 - y)}, back[2] = {0.71 - 0.3, (1.0 - y) - y};
    double dv = 0.1, dv_back = -0.1;
    box.nearest_image<2>(dr, dv);
    box.nearest_image<2>(back, dv_back);
    EXPECT_EQ(dr[0], -back[0]);
    EXPECT_EQ(dr[1], -back[1]);
    EXPECT_EQ(dv, -dv_back);
  }
}

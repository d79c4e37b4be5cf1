// The Lucy kernel (normalisation, F = -W'/r) and the neighbour lists through cell lists in
// periodic and Lees–Edwards boxes, against a brute-force search over every pair; the bricks of
// a fluid over ranks (bricks.h): their layouts, and that every list entry of a brick's particle
// is the brick's own or one of its ghosts; a row's compaction to its pairs inside r_c
// (in_range.h) against its definition.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "particles/bricks.h"
#include "particles/in_range.h"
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

TEST(Bricks, CutTheCellsWithTheLeastHaloAndRefuseWhatCannotBeCut) {
  const auto layout = [](int d, int cells, int ranks) { return Bricks(d, cells, ranks).per_axis(); };
  EXPECT_EQ(layout(2, 11, 2), (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(layout(2, 11, 4), (std::array<int, 3>{2, 2, 1}));
  EXPECT_EQ(layout(2, 11, 6), (std::array<int, 3>{3, 2, 1}));  // not 2 x 3: the cut along x first
  EXPECT_EQ(layout(2, 11, 11), (std::array<int, 3>{11, 1, 1}));
  EXPECT_EQ(layout(2, 3, 9), (std::array<int, 3>{3, 3, 1}));
  EXPECT_EQ(layout(3, 6, 3), (std::array<int, 3>{3, 1, 1}));
  EXPECT_EQ(layout(3, 6, 8), (std::array<int, 3>{2, 2, 2}));
  EXPECT_EQ(layout(3, 6, 12), (std::array<int, 3>{3, 2, 2}));
  for (const auto& [d, cells, ranks] : {std::array<int, 3>{2, 3, 5}, {2, 11, 13}, {3, 3, 28}, {2, 4, 17}}) {
    try {
      Bricks(d, cells, ranks);
      ADD_FAILURE() << ranks << " ranks over " << cells << " cells accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(ranks) + " ranks cannot cut"), std::string::npos) << e.what();
    }
  }
  const Bricks b(2, 11, 6);  // 3 x 2 bricks of 4, 4, 3 by 6, 5 cells, ranks x fastest
  EXPECT_EQ(b.rank_of({0, 0, 0}), 0);
  EXPECT_EQ(b.rank_of({3, 5, 0}), 0);
  EXPECT_EQ(b.rank_of({4, 5, 0}), 1);
  EXPECT_EQ(b.rank_of({10, 6, 0}), 5);
}

// Every entry j of the row of a particle i in another brick is one of that brick's ghosts:
// ghost_destinations of j's cell holds i's brick (or its halo would miss a neighbour and the
// row would not be the one-process row), at Lees–Edwards offsets across the box.
template <int D>
void expect_every_row_entry_in_the_halo(double radius, int ranks, Box box) {
  const Positions<D> r = random_positions<D>(3000, 5);
  NeighbourList<D> list;
  list.build(r, box, radius);
  const int cells = NeighbourList<D>::cells_per_side(box, radius);
  const double cell = box.length / cells;
  const Bricks bricks(D, cells, ranks);
  auto cell_of = [&](std::size_t i) {
    double x[D];
    for (int a = 0; a < D; ++a) x[a] = r[a][i];
    const auto c = NeighbourList<D>::cell_coordinates(x, cells, cell);
    return std::array<int, 3>{c[0], c[1], D == 3 ? c[D - 1] : 0};
  };
  std::size_t across = 0;
  for (std::size_t i = 0; i < 3000; ++i) {
    const int brick = bricks.rank_of(cell_of(i));
    for (std::size_t k = 0; k < list.size(i); ++k) {
      const std::array<int, 3> c = cell_of(list.begin(i)[k]);
      const int owner = bricks.rank_of(c);
      if (owner == brick) continue;
      ++across;
      const std::vector<int> to = bricks.ghost_destinations(c, box.shear_rate != 0.0, box.offset / cell, radius / cell, owner);
      ASSERT_TRUE(std::find(to.begin(), to.end(), brick) != to.end())
          << "particle " << i << " (brick " << brick << ") misses its neighbour " << list.begin(i)[k] << " of brick "
          << owner << " at offset " << box.offset << " with " << ranks << " ranks";
    }
  }
  EXPECT_GT(across, 1000u);  // pairs across bricks were met
}

TEST(Bricks, HoldEveryNeighbourOfTheirParticlesAsGhosts) {
  for (int ranks : {2, 3, 6}) {  // layouts 2 x 1, 3 x 1 (and 3 x 1 x 1), 3 x 2 (and 3 x 2 x 1)
    for (double offset : {0.0, 0.37, 0.91}) {
      expect_every_row_entry_in_the_halo<2>(0.1, ranks, Box{1.0, 2.0, offset});
      expect_every_row_entry_in_the_halo<3>(0.25, ranks, Box{1.0, 2.0, offset});
    }
    expect_every_row_entry_in_the_halo<2>(0.1, ranks, Box{1.0, 0.0, 0.0});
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

// Rows of 0 to 13 entries, each inside (F > 0) or not (F = 0, as beyond r_c) at random, in a
// longer buffer: both compactions keep exactly the entries with F > 0, in order, with their F,
// and leave the buffer beyond the row untouched (the next row belongs to another particle).
TEST(InRange, BothCompactionsKeepTheEntriesInsideInOrderAndWriteNothingBeyondTheRow) {
  std::mt19937 random(7);
  std::bernoulli_distribution inside(0.8);
  std::uniform_real_distribution<double> gradient(0.1, 2.0);
  const std::uint32_t guard = 0xdeadbeef;
  const double guard_gradient = -1.0;
  for (auto keep : {keep_inside, keep_inside_one_at_a_time}) {
    for (std::size_t count = 0; count <= 13; ++count) {
      for (int trial = 0; trial < 50; ++trial) {
        std::vector<std::uint32_t> neighbour(count + 8, guard), kept(count + 8, guard);
        std::vector<double> f(count + 8, guard_gradient);
        std::vector<std::uint32_t> expected_neighbour;
        std::vector<double> expected_f;
        for (std::size_t k = 0; k < count; ++k) {
          neighbour[k] = static_cast<std::uint32_t>(100 + k);
          f[k] = inside(random) ? gradient(random) : 0.0;
          if (f[k] > 0.0) {
            expected_neighbour.push_back(neighbour[k]);
            expected_f.push_back(f[k]);
          }
        }
        const std::size_t n = keep(neighbour.data(), f.data(), count, kept.data());
        ASSERT_EQ(n, expected_neighbour.size()) << "row of " << count;
        for (std::size_t k = 0; k < n; ++k) {
          EXPECT_EQ(kept[k], expected_neighbour[k]);
          EXPECT_EQ(f[k], expected_f[k]);
        }
        for (std::size_t k = count; k < count + 8; ++k) {
          EXPECT_EQ(kept[k], guard) << "written beyond a row of " << count;
          EXPECT_EQ(f[k], guard_gradient) << "written beyond a row of " << count;
        }
      }
    }
  }
}

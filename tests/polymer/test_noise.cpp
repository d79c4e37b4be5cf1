// Tests of the counter-based noise (polymer/noise.h): the Philox4x32-10 generator against
// Random123 and its published known-answer vectors, the bulk and scalar paths bit for bit,
// the key layout, the kernel's elementary functions against libm, and the moments of the
// normals with tolerances derived from the estimators' standard errors.
#include <Random123/philox.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "polymer/noise.h"

namespace qflow::polymer::noise::detail {
// Test hooks defined in polymer/noise.cpp (not part of the API in noise.h).
double kernel_log(double x);
double kernel_sqrt(double t);
void kernel_cos_sin_two_pi(std::uint32_t w, double* cos_value, double* sin_value);
}  // namespace qflow::polymer::noise::detail

namespace {

namespace noise = qflow::polymer::noise;
using noise::Key;
using noise::Stream;

constexpr std::uint64_t two_pow_32 = std::uint64_t{1} << 32;

// The Random123 reference block for key {k0, k1} and counter {c0, c1, c2, c3}.
r123::Philox4x32::ctr_type random123_block(std::uint32_t k0, std::uint32_t k1, std::uint32_t c0,
                                           std::uint32_t c1, std::uint32_t c2, std::uint32_t c3) {
  r123::Philox4x32 philox;
  const r123::Philox4x32::ctr_type counter = {{c0, c1, c2, c3}};
  const r123::Philox4x32::key_type key = {{k0, k1}};
  return philox(counter, key);
}

// Our block for key {k0, k1} and counter {c0, c1, c2, c3} (c2, c3 being the step's words).
noise::Block our_block(std::uint32_t k0, std::uint32_t k1, std::uint32_t c0, std::uint32_t c1,
                       std::uint32_t c2, std::uint32_t c3) {
  const std::uint64_t step = (std::uint64_t{c3} << 32) | c2;
  return noise::philox4x32_10(Key{k0, static_cast<Stream>(k1)}, c0, c1, step);
}

// SplitMix64 (Steele, Lea, Flood 2014): test inputs independent of the generator under test.
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15u);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  return z ^ (z >> 31);
}

// ---------------------------------------------------------------------------------------
// Philox4x32-10.

struct KnownAnswer {
  std::uint32_t counter[4];
  std::uint32_t key[2];
  std::uint32_t block[4];
};

// Random123's kat_vectors for philox4x32 with 10 rounds.
constexpr KnownAnswer known_answers[] = {
    {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
    {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff},
     {0xffffffff, 0xffffffff},
     {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
    {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
     {0xa4093822, 0x299f31d0},
     {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
};

TEST(Philox, KnownAnswerVectors) {
  for (const KnownAnswer& kat : known_answers) {
    const auto& c = kat.counter;
    const noise::Block ours = our_block(kat.key[0], kat.key[1], c[0], c[1], c[2], c[3]);
    const auto reference = random123_block(kat.key[0], kat.key[1], c[0], c[1], c[2], c[3]);
    for (int w = 0; w < 4; ++w) {
      EXPECT_EQ(ours.word[w], kat.block[w]) << "word " << w << " counter[0] " << c[0];
      EXPECT_EQ(reference.v[w], kat.block[w]) << "Random123 itself, word " << w;
    }
  }
}

TEST(Philox, EqualsRandom123) {
  std::uint64_t state = 12345;
  for (int trial = 0; trial < 10000; ++trial) {
    const auto a = splitmix64(state), b = splitmix64(state), c = splitmix64(state);
    const auto k0 = static_cast<std::uint32_t>(a), k1 = static_cast<std::uint32_t>(a >> 32);
    const auto c0 = static_cast<std::uint32_t>(b), c1 = static_cast<std::uint32_t>(b >> 32);
    const auto c2 = static_cast<std::uint32_t>(c), c3 = static_cast<std::uint32_t>(c >> 32);
    const noise::Block ours = our_block(k0, k1, c0, c1, c2, c3);
    const auto reference = random123_block(k0, k1, c0, c1, c2, c3);
    for (int w = 0; w < 4; ++w) {
      ASSERT_EQ(ours.word[w], reference.v[w]) << "trial " << trial << " word " << w;
    }
  }
}

TEST(Philox, CounterLayout) {
  // counter {index, sub_index, step mod 2^32, step div 2^32}, key {seed, stream}.
  const Key key{0xa4093822u, static_cast<Stream>(0x299f31d0u)};
  const noise::Block ours = noise::philox4x32_10(key, 0x243f6a88u, 0x85a308d3u,
                                                 (std::uint64_t{0x03707344u} << 32) | 0x13198a2eu);
  const std::uint32_t expected[4] = {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1};
  for (int w = 0; w < 4; ++w) EXPECT_EQ(ours.word[w], expected[w]) << "word " << w;
}

// ---------------------------------------------------------------------------------------
// Uniforms and the relation between the scalar functions.

TEST(Uniform, IsTheMappedWord) {
  const Key key{7, Stream::initial_rejection};
  for (std::uint32_t index = 0; index < 100; ++index) {
    const noise::Block block = noise::philox4x32_10(key, index, 3, 11);
    for (int c = 0; c < noise::max_components; ++c) {
      EXPECT_EQ(noise::uniform_open01(key, index, 3, 11, c),
                (static_cast<double>(block.word[c]) + 0.5) * 0x1p-32);
    }
  }
}

TEST(Uniform, OpenIntervalAndMean) {
  const Key key{99, Stream::initial_rejection};
  constexpr std::uint32_t indices = 1u << 20;
  double sum = 0.0, smallest = 1.0, largest = 0.0;
  for (std::uint32_t index = 0; index < indices; ++index) {
    for (int c = 0; c < noise::max_components; ++c) {
      const double u = noise::uniform_open01(key, index, 0, 5, c);
      sum += u;
      smallest = std::min(smallest, u);
      largest = std::max(largest, u);
    }
  }
  EXPECT_GT(smallest, 0.0);
  EXPECT_LT(largest, 1.0);
  const double n = 4.0 * indices;
  const double mean = sum / n;
  const double standard_error = std::sqrt(1.0 / 12.0 / n);
  EXPECT_LT(std::abs(mean - 0.5), 5 * standard_error)
      << "mean " << mean << ", standard error " << standard_error;
}

TEST(Normal, IsBoxMullerOfTheUniforms) {
  const Key key{3, Stream::dumbbell_increment};
  for (std::uint32_t index = 0; index < 1000; ++index) {
    for (int pair = 0; pair < 2; ++pair) {
      const double u0 = noise::uniform_open01(key, index, 1, 2, 2 * pair);
      const double u1 = noise::uniform_open01(key, index, 1, 2, 2 * pair + 1);
      const double radius = std::sqrt(-2.0 * std::log(u0));
      const double n0 = noise::standard_normal(key, index, 1, 2, 2 * pair);
      const double n1 = noise::standard_normal(key, index, 1, 2, 2 * pair + 1);
      const double tolerance = 1e-14 * (1.0 + radius);
      EXPECT_NEAR(n0, radius * std::cos(2 * std::numbers::pi * u1), tolerance);
      EXPECT_NEAR(n1, radius * std::sin(2 * std::numbers::pi * u1), tolerance);
    }
  }
}

TEST(Normal, RejectsBadComponents) {
  const Key key{1, Stream::dumbbell_increment};
  EXPECT_THROW(noise::standard_normal(key, 0, 0, 0, -1), std::invalid_argument);
  EXPECT_THROW(noise::standard_normal(key, 0, 0, 0, 4), std::invalid_argument);
  EXPECT_THROW(noise::uniform_open01(key, 0, 0, 0, 4), std::invalid_argument);
  double x[4];
  double* out[4] = {x, x, x, x};
  EXPECT_THROW(noise::standard_normals(key, 0, 0, 0, 1, 0, out), std::invalid_argument);
  EXPECT_THROW(noise::standard_normals(key, 0, 0, 0, 1, 5, out), std::invalid_argument);
  // Indices do not wrap: first_index + count must not exceed 2^32.
  EXPECT_THROW(noise::standard_normals(key, 0xffffffffu, 0, 0, 2, 1, out), std::invalid_argument);
  EXPECT_NO_THROW(noise::standard_normals(key, 0xffffffffu, 0, 0, 1, 1, out));
}

// ---------------------------------------------------------------------------------------
// Bulk == scalar, bit for bit.

// Checks standard_normals against standard_normal for one argument set; the output rows
// carry sentinels one element before and after, which must stay untouched.
void expect_bulk_equals_scalar(Key key, std::uint32_t first_index, std::uint32_t sub_index,
                               std::uint64_t step, std::size_t count, int components) {
  constexpr double sentinel = -12345.678;
  std::vector<std::vector<double>> rows(components, std::vector<double>(count + 2, sentinel));
  double* out[noise::max_components] = {};
  for (int c = 0; c < components; ++c) out[c] = rows[c].data() + 1;
  noise::standard_normals(key, first_index, sub_index, step, count, components, out);
  const std::string where = "first_index " + std::to_string(first_index) + " count " +
                            std::to_string(count) + " components " + std::to_string(components) +
                            " step " + std::to_string(step);
  for (int c = 0; c < components; ++c) {
    ASSERT_EQ(rows[c].front(), sentinel) << where;
    ASSERT_EQ(rows[c].back(), sentinel) << where;
    for (std::size_t i = 0; i < count; ++i) {
      const auto index = static_cast<std::uint32_t>(first_index + i);
      const double scalar = noise::standard_normal(key, index, sub_index, step, c);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(out[c][i]), std::bit_cast<std::uint64_t>(scalar))
          << where << " c " << c << " i " << i << ": " << out[c][i] << " vs " << scalar;
    }
  }
}

TEST(Bulk, EqualsScalarBitForBit) {
  const Key key{2024, Stream::dumbbell_increment};
  const std::size_t counts[] = {0, 1, 7, 8, 9, 15, 16, 17, 1000, 4097};
  const std::uint32_t first_indices[] = {0, 1, 123456789, 0xffffe000u};
  const std::uint64_t steps[] = {0, 17, (std::uint64_t{1} << 32) + 5, ~std::uint64_t{0}};
  for (int components = 1; components <= noise::max_components; ++components) {
    for (std::size_t count : counts) {
      for (std::uint32_t first_index : first_indices) {
        for (std::uint64_t step : steps) {
          expect_bulk_equals_scalar(key, first_index, 6, step, count, components);
        }
      }
    }
  }
}

TEST(Bulk, RangeEndingAtTheLastIndex) {
  const Key key{5, Stream::initial_configuration};
  for (std::size_t count : {std::size_t{1}, std::size_t{31}, std::size_t{4097}}) {
    const auto first_index = static_cast<std::uint32_t>(two_pow_32 - count);
    for (int components = 1; components <= noise::max_components; ++components) {
      expect_bulk_equals_scalar(key, first_index, 0, 9, count, components);
    }
  }
}

TEST(Bulk, NullOutputWithZeroCount) {
  const Key key{5, Stream::initial_configuration};
  EXPECT_NO_THROW(noise::standard_normals(key, 0, 0, 0, 0, 2, nullptr));
}

TEST(Bulk, NormalsCoverTheTails) {
  // Bulk and scalar agree over random keys, sub-indices and steps: 266400 more normals, a
  // wider sample of words (small u0, u1 near quadrant boundaries) than the fixed cases.
  std::uint64_t state = 777;
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint64_t a = splitmix64(state), b = splitmix64(state);
    const Key key{static_cast<std::uint32_t>(a), static_cast<Stream>(a >> 32)};
    expect_bulk_equals_scalar(key, static_cast<std::uint32_t>(b) >> 1,
                              static_cast<std::uint32_t>(b >> 32), splitmix64(state), 333, 4);
  }
}

// ---------------------------------------------------------------------------------------
// Purity and key separation.

TEST(Keying, PureFunction) {
  const Key key{42, Stream::thermal_fluctuation};
  for (int c = 0; c < noise::max_components; ++c) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(noise::standard_normal(key, 3, 4, 5, c)),
              std::bit_cast<std::uint64_t>(noise::standard_normal(key, 3, 4, 5, c)));
  }
}

TEST(Keying, EveryArgumentChangesTheBlock) {
  const Key key{42, Stream::dumbbell_increment};
  const std::uint32_t index = 1000, sub_index = 7;
  const std::uint64_t step = (std::uint64_t{3} << 32) | 99;
  // Normals of the base arguments and of arguments with one field changed.
  const auto normals = [](Key k, std::uint32_t i, std::uint32_t s, std::uint64_t t) {
    std::vector<double> n;
    for (int c = 0; c < noise::max_components; ++c)
      n.push_back(noise::standard_normal(k, i, s, t, c));
    return n;
  };
  const std::vector<double> base = normals(key, index, sub_index, step);
  const std::vector<std::pair<std::string, std::vector<double>>> changed = {
      {"seed", normals(Key{43, key.stream}, index, sub_index, step)},
      {"stream", normals(Key{key.seed, Stream::initial_configuration}, index, sub_index, step)},
      {"index", normals(key, index + 1, sub_index, step)},
      {"sub_index", normals(key, index, sub_index + 1, step)},
      {"step low word", normals(key, index, sub_index, step + 1)},
      {"step high word", normals(key, index, sub_index, step + (std::uint64_t{1} << 32))},
  };
  for (const auto& [field, values] : changed) {
    for (int c = 0; c < noise::max_components; ++c) {
      EXPECT_NE(values[c], base[c]) << "changing the " << field << " left component " << c;
    }
  }
}

TEST(Keying, StreamsAreSeparate) {
  // Swapping seed and stream, or index and sub_index, must not give the same numbers.
  const double a = noise::standard_normal(Key{1, static_cast<Stream>(2)}, 3, 4, 5, 0);
  const double b = noise::standard_normal(Key{2, static_cast<Stream>(1)}, 3, 4, 5, 0);
  const double c = noise::standard_normal(Key{1, static_cast<Stream>(2)}, 4, 3, 5, 0);
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
}

// ---------------------------------------------------------------------------------------
// The kernel's elementary functions against libm.

// |value - reference| in units of the last place of the double nearest the reference.
double ulp_error(double value, long double reference) {
  const double nearest = static_cast<double>(reference);
  const double ulp = std::nextafter(std::abs(nearest), std::numeric_limits<double>::infinity()) -
                     std::abs(nearest);
  return static_cast<double>(std::abs(static_cast<long double>(value) - reference) / ulp);
}

// The uniforms (w + 1/2) 2^-32 sampled densely: every `stride`-th word, plus the first and
// last 4096 words.
std::vector<std::uint32_t> dense_words(std::uint32_t stride) {
  std::vector<std::uint32_t> words;
  for (std::uint64_t w = 0; w < two_pow_32; w += stride)
    words.push_back(static_cast<std::uint32_t>(w));
  for (std::uint32_t w = 0; w < 4096; ++w) {
    words.push_back(w);
    words.push_back(0xffffffffu - w);
  }
  return words;
}

double uniform_of(std::uint32_t w) { return (static_cast<double>(w) + 0.5) * 0x1p-32; }

TEST(Kernel, LogWithinOneUlp) {
  double max_vs_long_double = 0.0, max_vs_std = 0.0;
  for (std::uint32_t w : dense_words(997)) {
    const double u = uniform_of(w);
    const double value = noise::detail::kernel_log(u);
    max_vs_long_double =
        std::max(max_vs_long_double, ulp_error(value, std::log(static_cast<long double>(u))));
    max_vs_std = std::max(max_vs_std, ulp_error(value, std::log(u)));
  }
  // Beyond (0, 1): arguments over many binades.
  std::uint64_t state = 1;
  for (int trial = 0; trial < 1000000; ++trial) {
    const double x = std::ldexp(1.0 + static_cast<double>(splitmix64(state) >> 11) * 0x1p-53,
                                static_cast<int>(splitmix64(state) % 200) - 100);
    max_vs_long_double =
        std::max(max_vs_long_double,
                 ulp_error(noise::detail::kernel_log(x), std::log(static_cast<long double>(x))));
  }
  std::printf("kernel log: max error %.3f ulp (vs long double), %.3f ulp (vs std::log)\n",
              max_vs_long_double, max_vs_std);
  EXPECT_LT(max_vs_long_double, 1.0);
  EXPECT_LT(max_vs_std, 2.0);  // both within 1 ulp of the true value
}

TEST(Kernel, SqrtWithinOneUlp) {
  double max_error = 0.0;
  std::uint64_t state = 2;
  for (int trial = 0; trial < 1000000; ++trial) {
    // The radii's range: -2 ln u for u in (2^-33, 1), about (2.3e-10, 45.8), and beyond.
    const double t = std::ldexp(1.0 + static_cast<double>(splitmix64(state) >> 11) * 0x1p-53,
                                static_cast<int>(splitmix64(state) % 80) - 40);
    max_error = std::max(max_error, ulp_error(noise::detail::kernel_sqrt(t),
                                              std::sqrt(static_cast<long double>(t))));
  }
  std::printf("kernel sqrt: max error %.3f ulp\n", max_error);
  EXPECT_LT(max_error, 1.0);
}

// (cos 2 pi u, sin 2 pi u) from (cos 2 pi r, sin 2 pi r), u = q/4 + r: rotation by q pi/2.
template <typename Real>
std::pair<Real, Real> rotate_quadrant(int q, Real c, Real s) {
  switch (q) {
    case 0:
      return {c, s};
    case 1:
      return {-s, c};
    case 2:
      return {-c, -s};
    default:
      return {s, -c};
  }
}

TEST(Kernel, CosSinWithinUlpAndAHalf) {
  // References: the same exact quadrant reduction u = q/4 + r, |r| <= 1/8, then the libm
  // functions of 2 pi r, in long double (accurate to ~2^-64) and in double (std::cos and
  // std::sin, whose argument 2 pi r is rounded). Without the reduction, the rounding of
  // 2 pi u alone would cost millions of ulp near the zeros of cos and sin.
  const long double two_pi = 2 * std::numbers::pi_v<long double>;
  double max_cos = 0.0, max_sin = 0.0, max_cos_std = 0.0, max_sin_std = 0.0;
  for (std::uint32_t w : dense_words(997)) {
    const double u = uniform_of(w);
    const double quarter_turns = std::nearbyint(4 * u);
    const double r = u - quarter_turns / 4;  // exact
    const int q = static_cast<int>(quarter_turns) % 4;
    const auto [cos_long, sin_long] =
        rotate_quadrant(q, std::cos(two_pi * r), std::sin(two_pi * r));
    const auto [cos_std, sin_std] =
        rotate_quadrant(q, std::cos(2 * std::numbers::pi * r), std::sin(2 * std::numbers::pi * r));
    double cos_value, sin_value;
    noise::detail::kernel_cos_sin_two_pi(w, &cos_value, &sin_value);
    max_cos = std::max(max_cos, ulp_error(cos_value, cos_long));
    max_sin = std::max(max_sin, ulp_error(sin_value, sin_long));
    max_cos_std = std::max(max_cos_std, ulp_error(cos_value, cos_std));
    max_sin_std = std::max(max_sin_std, ulp_error(sin_value, sin_std));
  }
  std::printf("kernel cos 2 pi u: max error %.3f ulp, sin: %.3f ulp (vs long double)\n", max_cos,
              max_sin);
  std::printf("  differences from std::cos, std::sin: %.3f, %.3f ulp\n", max_cos_std, max_sin_std);
  // The kernels' bound: 1/2 ulp for the final rounding plus the rounding of r^2 and of the
  // polynomial, about 0.6 ulp more at |r| = 1/8 (measured: 1.04 ulp).
  EXPECT_LT(max_cos, 1.5);
  EXPECT_LT(max_sin, 1.5);
  EXPECT_LT(max_cos_std, 2.5);
  EXPECT_LT(max_sin_std, 2.5);
}

// ---------------------------------------------------------------------------------------
// Statistics, tolerances from the estimators' standard errors (fixed seeds: deterministic).

// Expects |measured - expected| < 5 standard errors, printing both on failure.
void expect_within_five_standard_errors(const char* what, double measured, double expected,
                                        double standard_error) {
  EXPECT_LT(std::abs(measured - expected), 5 * standard_error)
      << what << ": measured " << measured << ", expected " << expected << ", standard error "
      << standard_error;
}

TEST(Statistics, MomentsAndCorrelations) {
  constexpr std::size_t count = std::size_t{1} << 22;  // 4 components: 1.7e7 normals
  const Key key{314159, Stream::dumbbell_increment};
  std::vector<std::vector<double>> rows(noise::max_components, std::vector<double>(count));
  double* out[noise::max_components];
  for (int c = 0; c < noise::max_components; ++c) out[c] = rows[c].data();
  noise::standard_normals(key, 0, 0, 12, count, noise::max_components, out);

  double m1 = 0.0, m2 = 0.0, m4 = 0.0;
  for (const auto& row : rows) {
    for (double x : row) {
      m1 += x;
      m2 += x * x;
      m4 += x * x * x * x;
    }
  }
  const double n = static_cast<double>(noise::max_components * count);
  expect_within_five_standard_errors("mean", m1 / n, 0.0, std::sqrt(1.0 / n));
  expect_within_five_standard_errors("variance", m2 / n, 1.0, std::sqrt(2.0 / n));
  expect_within_five_standard_errors("fourth moment", m4 / n, 3.0, std::sqrt(96.0 / n));

  // Mean product of two series over its length (both mean 0, variance 1).
  const auto correlation = [](const std::vector<double>& a, std::size_t a0,
                              const std::vector<double>& b, std::size_t b0, std::size_t length) {
    double sum = 0.0;
    for (std::size_t i = 0; i < length; ++i) sum += a[a0 + i] * b[b0 + i];
    return sum / static_cast<double>(length);
  };
  const double se = std::sqrt(1.0 / static_cast<double>(count));
  expect_within_five_standard_errors("correlation of components 0 and 1",
                                     correlation(rows[0], 0, rows[1], 0, count), 0.0, se);
  expect_within_five_standard_errors("correlation of components 2 and 3",
                                     correlation(rows[2], 0, rows[3], 0, count), 0.0, se);
  expect_within_five_standard_errors("correlation of components 0 and 2",
                                     correlation(rows[0], 0, rows[2], 0, count), 0.0, se);
  const double se_neighbour = std::sqrt(1.0 / static_cast<double>(count - 1));
  for (int c = 0; c < noise::max_components; ++c) {
    expect_within_five_standard_errors(
        ("correlation of neighbouring indices, component " + std::to_string(c)).c_str(),
        correlation(rows[c], 0, rows[c], 1, count - 1), 0.0, se_neighbour);
  }
}

TEST(Statistics, ConsecutiveStepsUncorrelated) {
  constexpr std::size_t count = std::size_t{1} << 22;
  const Key key{271828, Stream::dumbbell_increment};
  std::vector<double> now(count), next(count);
  double* out_now[1] = {now.data()};
  double* out_next[1] = {next.data()};
  const std::uint64_t step = (std::uint64_t{1} << 32) - 1;  // the next step carries a word
  noise::standard_normals(key, 0, 0, step, count, 1, out_now);
  noise::standard_normals(key, 0, 0, step + 1, count, 1, out_next);
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += now[i] * next[i];
  expect_within_five_standard_errors("correlation of consecutive steps",
                                     sum / static_cast<double>(count), 0.0,
                                     std::sqrt(1.0 / static_cast<double>(count)));
}

// ---------------------------------------------------------------------------------------
// Reproducibility across builds and machines.

TEST(Reproducibility, GoldenValues) {
  // Bits recorded with g++ 12 at -O3 -march=native (AVX-512) and reproduced at -O2 for
  // plain x86-64 (SSE2, fma from libm) and at -O0. A change here changes every stored run.
  struct Golden {
    std::uint32_t index;
    std::uint64_t step;
    int component;
    std::uint64_t bits;
  };
  const Golden golden[] = {
      {0u, 0x0u, 0, 0xbfc1d98e17bee5a6u},                   // -0.13945175322969056
      {0u, 0x0u, 1, 0xbff7cf5a7dc3ee03u},                   // -1.4881234085759167
      {0u, 0x0u, 2, 0x3ffa4cf626566750u},                   // 1.6437894342002046
      {0u, 0x0u, 3, 0x3feea9141cf7002du},                   // 0.95813947350689477
      {1u, 0x0u, 0, 0x3f8deb22a72b4d50u},                   // 0.014608641363713787
      {1u, 0x0u, 1, 0xbfda91a761b237a9u},                   // -0.4151400045456009
      {1u, 0x0u, 2, 0xbfa5b7ad09dc4ad2u},                   // -0.042416961148907043
      {1u, 0x0u, 3, 0xbfeed0b187aa12fcu},                   // -0.96297527787154946
      {4000000000u, 0x0u, 0, 0x3fde9fcad88c5569u},          // 0.47850295207293542
      {4000000000u, 0x0u, 1, 0xbfd95ac7946198cfu},          // -0.39616574755053774
      {4000000000u, 0x0u, 2, 0xbfeb304e2c55a354u},          // -0.84964665087782487
      {4000000000u, 0x0u, 3, 0x3fcb4b6029860806u},          // 0.21323778178708624
      {0u, 0x700000003u, 0, 0x3fd1aca90bcf3367u},           // 0.27616335061320857
      {0u, 0x700000003u, 1, 0xbff6065cfa2d5b6bu},           // -1.3765535137697167
      {0u, 0x700000003u, 2, 0xbfdfa6ddb5a8cbfcu},           // -0.49455969562694668
      {0u, 0x700000003u, 3, 0x40012515cd832573u},           // 2.1431079917571707
      {1u, 0x700000003u, 0, 0xbfd652b51cdf41eau},           // -0.34879806346455544
      {1u, 0x700000003u, 1, 0xbfe2a06954948b3au},           // -0.58208147544460265
      {1u, 0x700000003u, 2, 0x3fe739cb702a6896u},           // 0.72580501468043468
      {1u, 0x700000003u, 3, 0xbff9eee342b8e046u},           // -1.6208222013792848
      {4000000000u, 0x700000003u, 0, 0x3fd7492f349043acu},  // 0.36384182103307228
      {4000000000u, 0x700000003u, 1, 0xbffa566c8b89bb3au},  // -1.6460996103957783
      {4000000000u, 0x700000003u, 2, 0xc001c128d625b09cu},  // -2.2193161707164801
      {4000000000u, 0x700000003u, 3, 0xbfd7fc822055c6ffu},  // -0.37478688390466169
  };
  const Key key{1, Stream::dumbbell_increment};
  for (const Golden& g : golden) {
    const double x = noise::standard_normal(key, g.index, 2, g.step, g.component);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x), g.bits)
        << "index " << g.index << " step " << g.step << " component " << g.component << ": " << x
        << " vs " << std::bit_cast<double>(g.bits);
  }
}

TEST(Reproducibility, ConcurrentCallsOnDisjointChunks) {
  constexpr std::size_t count = 100000;
  constexpr int threads = 4;
  const Key key{8, Stream::dumbbell_increment};
  std::vector<double> serial0(count), serial1(count), parallel0(count), parallel1(count);
  double* serial[2] = {serial0.data(), serial1.data()};
  noise::standard_normals(key, 10, 0, 77, count, 2, serial);
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      const std::size_t begin = count * t / threads, end = count * (t + 1) / threads;
      double* chunk[2] = {parallel0.data() + begin, parallel1.data() + begin};
      noise::standard_normals(key, static_cast<std::uint32_t>(10 + begin), 0, 77, end - begin, 2,
                              chunk);
    });
  }
  for (std::thread& worker : workers) worker.join();
  EXPECT_EQ(serial0, parallel0);
  EXPECT_EQ(serial1, parallel1);
}

}  // namespace

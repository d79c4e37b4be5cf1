// Tests of the SDPD pair noise (particles/thermal_noise.h; docs/THERMAL_NOISE.md): the inline
// Philox against polymer::noise, the symmetric keying, the Box-Muller normals against long
// double, their moments, the covariance of the random force (and of the random-matrix force
// it stands for) against 2 k_B T_ij gamma (a I + b e e), the antisymmetry bit for bit and the
// energy balance of a pair. Statistical tolerances are 4.5 standard errors of the estimator
// (fixed seeds, so each check is deterministic; a correct generator fails one of them with
// probability below 1e-5).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "particles/thermal_noise.h"
#include "polymer/noise.h"

namespace {

namespace tn = qflow::particles::thermal_noise;
namespace noise = qflow::polymer::noise;

constexpr double z_tolerance = 4.5;  // standard errors

// SplitMix64 (Steele, Lea, Flood 2014): test inputs independent of the generator under test.
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15u);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  return z ^ (z >> 31);
}

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }
bool same_bits(float x, float y) { return std::memcmp(&x, &y, sizeof x) == 0; }

// ---- Generator and keying -------------------------------------------------------------------

TEST(ThermalNoise, PairBlockIsTheNoiseBlockOfTheSortedPair) {
  std::uint64_t state = 1;
  for (int n = 0; n < 20000; ++n) {
    const auto seed = static_cast<std::uint32_t>(splitmix64(state));
    const auto i = static_cast<std::uint32_t>(splitmix64(state));
    const auto j = static_cast<std::uint32_t>(splitmix64(state));
    const std::uint64_t step = n % 2 == 0 ? splitmix64(state) : splitmix64(state) % 100000;
    const tn::Words ours = tn::pair_block(seed, i, j, step);
    const noise::Block reference = noise::philox4x32_10(
        noise::Key{seed, noise::Stream::thermal_fluctuation}, std::min(i, j), std::max(i, j), step);
    ASSERT_EQ(ours.x0, reference.word[0]);
    ASSERT_EQ(ours.x1, reference.word[1]);
    ASSERT_EQ(ours.x2, reference.word[2]);
    ASSERT_EQ(ours.x3, reference.word[3]);
  }
}

// In the lane form the pair loop uses (8 list entries at a time, a loop GCC vectorises, the
// padding lanes past the list's end keyed (i, i)), the same bits as one pair at a time.
TEST(ThermalNoise, LaneFormIsScalarForm) {
  constexpr int lanes = 8;
  std::vector<std::uint32_t> list(45);
  for (std::size_t k = 0; k < list.size(); ++k) list[k] = static_cast<std::uint32_t>(7 * k + 3);
  for (std::uint32_t i = 0; i < 300; ++i) {
    for (std::size_t first = 0; first < list.size(); first += lanes) {
      tn::LaneNormals<3, lanes> lane;
      tn::draw_lane_normals<3, lanes>(lane, 9, i, list.data(), first, list.size(), 41);
      for (int l = 0; l < lanes; ++l) {
        const std::uint32_t j = first + l < list.size() ? list[first + l] : i;
        const tn::PairNormals<3> alone = tn::pair_normals<3>(9, i, j, 41);
        for (int a = 0; a < 3; ++a) ASSERT_TRUE(same_bits(lane.force[a][l], alone.force[a]));
        ASSERT_TRUE(same_bits(lane.heat[l], alone.heat));
      }
    }
  }
}

TEST(ThermalNoise, KeyedSymmetricallyPerPairAndStep) {
  const tn::PairNormals<3> ij = tn::pair_normals<3>(5, 17, 1234, 99);
  const tn::PairNormals<3> ji = tn::pair_normals<3>(5, 1234, 17, 99);
  for (int a = 0; a < 3; ++a) EXPECT_TRUE(same_bits(ij.force[a], ji.force[a]));
  EXPECT_TRUE(same_bits(ij.heat, ji.heat));
  // Another partner, step, step word or seed: other numbers.
  for (const tn::PairNormals<3>& other :
       {tn::pair_normals<3>(5, 17, 1235, 99), tn::pair_normals<3>(5, 18, 1234, 99),
        tn::pair_normals<3>(5, 17, 1234, 100), tn::pair_normals<3>(5, 17, 1234, 99 + (std::uint64_t{1} << 32)),
        tn::pair_normals<3>(6, 17, 1234, 99)}) {
    EXPECT_NE(other.force[0], ij.force[0]);
    EXPECT_NE(other.heat, ij.heat);
  }
  // The 2D normals are the first words of the same block: xi_0, xi_1 equal the 3D ones.
  const tn::PairNormals<2> plane = tn::pair_normals<2>(5, 17, 1234, 99);
  EXPECT_TRUE(same_bits(plane.force[0], ij.force[0]));
  EXPECT_TRUE(same_bits(plane.force[1], ij.force[1]));
}

// ---- Box-Muller -------------------------------------------------------------------------------

// Every normal within 3e-7 relative plus 2e-7 absolute of sqrt(-2 ln u_a) (cos, sin)(2 pi u_b)
// in long double: float's rounding of the uniforms, the reduced angle and a dozen operations
// (6e-8 each, relative), the fits' errors (6e-8 at most), and the angle's resolution 2 pi 2^-24
// times the radius (radii up to 6.7: the absolute part). The reference angle is reduced exactly
// as the kernel does (u_b = q/4 + r), so that the long double pi does not limit it near the
// zeros of sin and cos.
TEST(ThermalNoise, BoxMullerMatchesLongDouble) {
  std::uint64_t state = 3;
  double worst = 0.0;
  for (int n = 0; n < 1000000; ++n) {
    auto a = static_cast<std::uint32_t>(splitmix64(state)), b = static_cast<std::uint32_t>(splitmix64(state));
    if (n < 4) a = std::array<std::uint32_t, 4>{0, 1, 0xffffffffu, 0xfffffffeu}[n];  // the ends of (0, 1)
    const tn::NormalPair p = tn::box_muller(a, b);
    const long double radius = std::sqrt(-2.0L * std::log((static_cast<long double>(a) + 0.5L) * 0x1p-32L));
    const std::uint32_t shifted = b + (std::uint32_t{1} << 29);
    const long double r =
        (static_cast<long double>(static_cast<std::int64_t>(shifted & 0x3fffffffu) - (1 << 29)) + 0.5L) * 0x1p-32L;
    const long double angle = 2.0L * std::numbers::pi_v<long double> * r;
    const long double c = std::cos(angle), s = std::sin(angle);
    const long double rotated[4][2] = {{c, s}, {-s, c}, {-c, -s}, {s, -c}};
    const long double* expected = rotated[shifted >> 30];
    for (int k = 0; k < 2; ++k) {
      const long double reference = radius * expected[k];
      const double error = static_cast<double>(std::fabs((k == 0 ? p.first : p.second) - reference) /
                                               (3e-7L * std::fabs(reference) + 2e-7L));
      worst = std::max(worst, error);
    }
  }
  std::printf("largest error in units of the bound: %.3f\n", worst);
  EXPECT_LT(worst, 1.0);
}

// Means, variances, fourth moments and correlations of a pair's D + 1 normals over many pairs:
// mean 0 (standard error 1/sqrt(N)), E[x^2] = 1 (SE sqrt(2/N)), E[x^4] = 3 (SE sqrt(96/N)),
// E[x y] = 0 (SE 1/sqrt(N)).
TEST(ThermalNoise, PairNormalsAreIndependentStandardNormals) {
  constexpr int n = 1 << 20;
  double sum[4] = {}, square[4] = {}, fourth[4] = {}, cross[4][4] = {};
  for (int k = 0; k < n; ++k) {
    const tn::PairNormals<3> p = tn::pair_normals<3>(11, static_cast<std::uint32_t>(k / 64),
                                                     static_cast<std::uint32_t>(k % 64 + 5000), 7);
    const double x[4] = {p.force[0], p.force[1], p.force[2], p.heat};
    for (int a = 0; a < 4; ++a) {
      sum[a] += x[a];
      square[a] += x[a] * x[a];
      fourth[a] += x[a] * x[a] * x[a] * x[a];
      for (int b = a + 1; b < 4; ++b) cross[a][b] += x[a] * x[b];
    }
  }
  const double count = n;
  for (int a = 0; a < 4; ++a) {
    EXPECT_LT(std::abs(sum[a] / count), z_tolerance / std::sqrt(count)) << "component " << a;
    EXPECT_LT(std::abs(square[a] / count - 1.0), z_tolerance * std::sqrt(2.0 / count)) << "component " << a;
    EXPECT_LT(std::abs(fourth[a] / count - 3.0), z_tolerance * std::sqrt(96.0 / count)) << "component " << a;
    for (int b = a + 1; b < 4; ++b)
      EXPECT_LT(std::abs(cross[a][b] / count), z_tolerance / std::sqrt(count)) << a << ", " << b;
  }
}

// ---- Covariances of the random force and heat -------------------------------------------------

struct PairState {
  double boltzmann = 2e-3, conductivity = 0.7, dt = 1e-3, mass = 4e-4;
  double t_i = 1.3, t_j = 0.8, gamma = 2.5;
};

// Compares the sample second moments m = mean(f f^T) of N Gaussian vectors with covariance c:
// each entry within 4.5 SE, SE_ab = sqrt((c_aa c_bb + c_ab^2) / N) (Isserlis).
template <int D>
void expect_covariance(const double (&m)[D][D], const double (&c)[D][D], double count, const char* what) {
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) {
      const double error = std::sqrt((c[a][a] * c[b][b] + c[a][b] * c[a][b]) / count);
      EXPECT_LT(std::abs(m[a][b] - c[a][b]), z_tolerance * error) << what << " (" << a << ", " << b << ")";
    }
}

// 2 k_B T_ij gamma (a I + b e e) / dt, T_ij = 2 T_i T_j / (T_i + T_j).
template <int D>
void expected_force_covariance(const PairState& s, double a, double b, const double (&e)[D], double (&c)[D][D]) {
  const double t_ij = 2.0 * s.t_i * s.t_j / (s.t_i + s.t_j);
  for (int x = 0; x < D; ++x)
    for (int y = 0; y < D; ++y)
      c[x][y] = 2.0 * s.boltzmann * t_ij * s.gamma * ((x == y ? a : 0.0) + b * e[x] * e[y]) / s.dt;
}

template <int D>
void check_random_force(double a, double b) {
  const PairState s;
  const tn::Amplitudes amp = tn::amplitudes(s.boltzmann, 1.0, s.conductivity, a, b, s.dt, 21);
  const tn::PairTemperatures t = tn::pair_temperatures(s.t_i, s.t_j);
  double r[D] = {0.021, -0.013}, e[D];
  if constexpr (D == 3) r[2] = 0.008;
  double r2 = 0.0;
  for (int x = 0; x < D; ++x) r2 += r[x] * r[x];
  for (int x = 0; x < D; ++x) e[x] = r[x] / std::sqrt(r2);
  constexpr int n = 400000;
  double m[D][D] = {}, heat2 = 0.0, heat_force[D] = {};
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::uint32_t>(k / 100), j = static_cast<std::uint32_t>(100000 + k % 100);
    const tn::PairNormals<D> xi = tn::pair_normals<D>(amp.seed, i, j, 3);
    double f[D];
    const tn::PairRoots roots = tn::pair_roots(s.gamma, t);
    tn::random_force<D>(amp, i < j, roots, r, r2, xi.force, f);
    const double q = tn::random_heat(amp, i < j, roots, xi.heat);
    for (int x = 0; x < D; ++x) {
      for (int y = 0; y < D; ++y) m[x][y] += f[x] * f[y] / n;
      heat_force[x] += q * f[x] / n;
    }
    heat2 += q * q / n;
  }
  double c[D][D];
  expected_force_covariance<D>(s, a, b, e, c);
  expect_covariance<D>(m, c, n, "random force");
  // Heat: variance 4 k_B kappa_T gamma T_i T_j / dt (SE sqrt(2/N) of it), uncorrelated with f.
  const double heat_variance = 4.0 * s.boltzmann * s.conductivity * s.gamma * s.t_i * s.t_j / s.dt;
  EXPECT_LT(std::abs(heat2 / heat_variance - 1.0), z_tolerance * std::sqrt(2.0 / n));
  for (int x = 0; x < D; ++x)
    EXPECT_LT(std::abs(heat_force[x]), z_tolerance * std::sqrt(heat_variance * c[x][x] / n)) << x;
}

TEST(ThermalNoise, RandomForceCovarianceIsFluctuationDissipation2D) {
  check_random_force<2>(2.0 * 0.01, 0.0);              // stated 2D solvent: a = 2 eta, b = 0
  check_random_force<2>(5.0 / 3.0 * 0.01, 4.0 / 3.0 * 0.01);
}

TEST(ThermalNoise, RandomForceCovarianceIsFluctuationDissipation3D) {
  check_random_force<3>(5.0 / 3.0 * 0.01, 5.0 / 3.0 * 0.01);  // a = b = 5 eta / 3
  check_random_force<3>(0.03, 0.002);  // D b < (D - 2) a: no random-matrix force has it
}

// The random-matrix force of Espanol and Revenga, (alpha dW^S + beta tr(dW)/D I) . e with dW^S
// the traceless symmetric part of a D x D matrix of independent normals: covariance
// alpha^2 [I/2 + (1/2 - 1/D) e e] + beta^2 e e / D, so alpha^2 = 4 k_B T gamma a and
// beta^2 = 2 k_B T gamma (D b - (D - 2) a) give 2 k_B T gamma (a I + b e e): the law of the
// vector form above (docs/THERMAL_NOISE.md section 2). Sampled here with the standard library,
// independently of the generator under test.
template <int D>
void check_random_matrix_identity(double a, double b) {
  const double kt_gamma = 0.3;
  const double alpha = std::sqrt(4.0 * kt_gamma * a), beta = std::sqrt(2.0 * kt_gamma * (D * b - (D - 2) * a));
  double e[D] = {0.6, 0.8};
  if constexpr (D == 3) {
    e[0] = 2.0 / 7.0;
    e[1] = 3.0 / 7.0;
    e[2] = 6.0 / 7.0;
  }
  std::mt19937_64 engine(12345);
  std::normal_distribution<double> normal;
  constexpr int n = 400000;
  double m[D][D] = {};
  for (int k = 0; k < n; ++k) {
    double w[D][D], trace = 0.0;
    for (int x = 0; x < D; ++x)
      for (int y = 0; y < D; ++y) w[x][y] = normal(engine);
    for (int x = 0; x < D; ++x) trace += w[x][x];
    double f[D] = {};
    for (int x = 0; x < D; ++x)
      for (int y = 0; y < D; ++y) {
        const double traceless_symmetric = 0.5 * (w[x][y] + w[y][x]) - (x == y ? trace / D : 0.0);
        f[x] += (alpha * traceless_symmetric + (x == y ? beta * trace / D : 0.0)) * e[y];
      }
    for (int x = 0; x < D; ++x)
      for (int y = 0; y < D; ++y) m[x][y] += f[x] * f[y] / n;
  }
  double c[D][D];
  for (int x = 0; x < D; ++x)
    for (int y = 0; y < D; ++y) c[x][y] = 2.0 * kt_gamma * ((x == y ? a : 0.0) + b * e[x] * e[y]);
  expect_covariance<D>(m, c, n, "random-matrix force");
}

TEST(ThermalNoise, RandomMatrixForceHasTheSameCovariance) {
  check_random_matrix_identity<2>(0.02, 0.0);
  check_random_matrix_identity<2>(0.015, 0.012);
  check_random_matrix_identity<3>(5.0 / 3.0 * 0.01, 5.0 / 3.0 * 0.01);
}

// ---- Antisymmetry and the energy of a pair ---------------------------------------------------

// j computes minus i's force and heat bit for bit (from r_ji = -r_ij, v_ji = -v_ij and the same
// normals), the same work term, and the two energy rates balance the kinetic energy the
// impulse f dt gives the pair (equal masses, velocities changed by +-f dt / m alone) up to
// |f dt|^2 / m, the impulse's own kinetic energy, which the integrator's kick balance
// charges to the partners' solvents (fluid.cpp).
TEST(ThermalNoise, PairTermsAreAntisymmetricAndKeepEnergy) {
  const PairState s;
  const tn::Amplitudes amp = tn::amplitudes(s.boltzmann, 1.0, s.conductivity, 0.02, 0.013, s.dt, 4);
  std::uint64_t state = 8;
  const auto uniform = [&state](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(splitmix64(state) >> 11) * 0x1p-53;
  };
  for (int n = 0; n < 10000; ++n) {
    const auto i = static_cast<std::uint32_t>(splitmix64(state) % 5000), j = i + 1 + static_cast<std::uint32_t>(n % 50);
    const double t_i = uniform(0.5, 2.0), t_j = uniform(0.5, 2.0), gamma = uniform(0.0, 3.0);
    double r_ij[3], r_ji[3], v_i[3], v_j[3], v_ij[3], v_ji[3];
    for (int a = 0; a < 3; ++a) {
      r_ij[a] = uniform(-0.05, 0.05);
      r_ji[a] = -r_ij[a];
      v_i[a] = uniform(-1.0, 1.0);
      v_j[a] = uniform(-1.0, 1.0);
      v_ij[a] = v_i[a] - v_j[a];
      v_ji[a] = v_j[a] - v_i[a];
    }
    const double r2 = r_ij[0] * r_ij[0] + r_ij[1] * r_ij[1] + r_ij[2] * r_ij[2];
    const tn::PairNormals<3> xi_i = tn::pair_normals<3>(amp.seed, i, j, n), xi_j = tn::pair_normals<3>(amp.seed, j, i, n);
    const tn::PairRoots roots_ij = tn::pair_roots(gamma, tn::pair_temperatures(t_i, t_j));
    const tn::PairRoots roots_ji = tn::pair_roots(gamma, tn::pair_temperatures(t_j, t_i));
    ASSERT_TRUE(same_bits(roots_ij.force, roots_ji.force));
    ASSERT_TRUE(same_bits(roots_ij.heat, roots_ji.heat));
    double f_i[3], f_j[3];
    tn::random_force<3>(amp, i < j, roots_ij, r_ij, r2, xi_i.force, f_i);
    tn::random_force<3>(amp, j < i, roots_ji, r_ji, r2, xi_j.force, f_j);
    for (int a = 0; a < 3; ++a) ASSERT_TRUE(same_bits(f_i[a], -f_j[a])) << "component " << a;
    const double q_i = tn::random_heat(amp, i < j, roots_ij, xi_i.heat);
    const double q_j = tn::random_heat(amp, j < i, roots_ji, xi_j.heat);
    ASSERT_TRUE(same_bits(q_i, -q_j));
    ASSERT_TRUE(same_bits(tn::friction_factor(amp, tn::pair_temperatures(t_i, t_j)),
                          tn::friction_factor(amp, tn::pair_temperatures(t_j, t_i))));
    // The same work term for both partners.
    ASSERT_TRUE(same_bits(tn::noise_power<3>(v_ij, f_i, 0.0), tn::noise_power<3>(v_ji, f_j, 0.0)));
    const double power_i = tn::noise_power<3>(v_ij, f_i, q_i), power_j = tn::noise_power<3>(v_ji, f_j, q_j);
    double kinetic = 0.0, impulse = 0.0, magnitude = 0.0;  // change of sum m v^2 / 2 by +-f dt
    for (int a = 0; a < 3; ++a) {
      const double after_i = v_i[a] + f_i[a] * s.dt / s.mass, after_j = v_j[a] - f_i[a] * s.dt / s.mass;
      kinetic += 0.5 * s.mass * (after_i * after_i - v_i[a] * v_i[a] + after_j * after_j - v_j[a] * v_j[a]);
      impulse += f_i[a] * s.dt * f_i[a] * s.dt / s.mass;
      magnitude += 0.5 * s.mass * (after_i * after_i + v_i[a] * v_i[a] + after_j * after_j + v_j[a] * v_j[a]);
    }
    // Round-off: about 40 roundings of terms no larger than `magnitude`, each within half an ulp.
    ASSERT_LT(std::abs(kinetic + (power_i + power_j) * s.dt - impulse), 64 * 0x1p-52 * magnitude) << "pair " << n;
  }
}

// phi_ij = 1 - k_B (1/C_i + 1/C_j) T_i T_j / (T_i + T_j)^2: 1 - k_B / (2 C) at equal
// temperatures, 1 without fluctuations (k_B = 0).
TEST(ThermalNoise, FrictionFactorIsTheItoDrift) {
  const double boltzmann = 3e-3, heat_capacity = 0.25;
  const tn::Amplitudes amp = tn::amplitudes(boltzmann, heat_capacity, 0.0, 0.02, 0.0, 1e-3, 1);
  EXPECT_NEAR(tn::friction_factor(amp, tn::pair_temperatures(1.7, 1.7)), 1.0 - boltzmann / (2.0 * heat_capacity), 1e-15);
  EXPECT_NEAR(tn::friction_factor(amp, tn::pair_temperatures(1.0, 3.0)),
              1.0 - 2.0 * boltzmann / heat_capacity * 3.0 / 16.0, 1e-15);
  EXPECT_EQ(tn::friction_factor(tn::amplitudes(0.0, heat_capacity, 0.0, 0.02, 0.0, 1e-3, 1),
                                tn::pair_temperatures(1.0, 3.0)),
            1.0);
  EXPECT_EQ(amp.heat, 0.0);  // kappa_T = 0: no random heat
}

}  // namespace

#pragma once
// Thermal fluctuations of momentum and energy per pair: the SDPD noise of Espanol and Revenga
// (Phys. Rev. E 67, 026705, 2003) for the thermal model of fluid.h, in energy form
// (docs/THERMAL_NOISE.md derives every term; the section numbers below are that file's).
// Per pair (i, j) and step, with gamma = F_ij V_i V_j, A = a I + b e e, e = r_ij / |r_ij|,
// T_i = theta_i, C the heat capacity m c_v of a particle and s_ij = +1 for i < j, -1 else:
//
//   friction on i       -gamma phi_ij A . v_ij,  phi_ij = 1 - 2 (k_B/C) T_i T_j / (T_i + T_j)^2
//                                                                 (section 4, Ito drift)
//   random force on i   f_ij = s_ij sqrt(2 k_B T_ij gamma / dt) A^(1/2) . xi_ij,
//                       T_ij = 2 T_i T_j / (T_i + T_j)            (sections 2-3)
//   random heat into i  q_ij = s_ij sqrt(4 k_B kappa_T gamma T_i T_j / dt) eta_ij   (section 3)
//   energy rate of i    (gamma phi_ij / 2) v_ij . A . v_ij - 2 kappa_T gamma (T_i - T_j)
//                       - v_ij . f_ij / 2 + q_ij                                   (section 4)
//   and the Ito drift of the kinetic energy the impulses f dt inject, |f_i dt|^2 / (2 m) with
//   f_i = sum_j f_ij, which the integrator's kick balance (fluid/integrator.h, kick_balance) charges
//   to each particle's solvent exactly                                             (section 4)
//
// with xi_ij (D components) and eta_ij independent standard normals drawn once per pair and
// step from one Philox4x32-10 block keyed (seed, Stream::thermal_fluctuation, min(i, j),
// max(i, j), step): both partners compute the same numbers, and the force on j is minus the
// force on i bit for bit (every input enters symmetrically; s_ij flips the sign exactly).
// A^(1/2) = sqrt(a) I + (sqrt(a + b) - sqrt(a)) e e gives f the covariance
// (2 k_B T_ij gamma / dt) A of the random-matrix force (section 2) with D normals instead of
// D (D + 1) / 2.
//
// Everything is inline, branch-free and free of libm calls other than std::sqrt (vsqrtps and
// vsqrtpd under -fno-math-errno), so that the pair loop's lanes vectorise with it. Contraction is off
// project-wide (CMakeLists.txt), so a vector lane rounds exactly as scalar code: the same
// bits at any thread count and vector width, and the same bits as these functions called
// alone (tests/particles/test_thermal_noise.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <cstring>

#include "polymer/noise.h"
#include "polymer/philox.h"

namespace qflow::particles::thermal_noise {

#if defined(__GNUC__)
#define QFLOW_LANE inline __attribute__((always_inline))
#else
#define QFLOW_LANE inline
#endif

// ---- Philox4x32-10: polymer/philox.h, the generator of polymer/noise.h, per lane ----------

using polymer::noise::philox::Words;

// The block of pair (i, j) at `step`: key (seed, thermal_fluctuation), counter
// (min(i, j), max(i, j), step mod 2^32, step div 2^32): the same block for (i, j) and (j, i).
QFLOW_LANE Words pair_block(std::uint32_t seed, std::uint32_t i, std::uint32_t j, std::uint64_t step) {
  return polymer::noise::philox::block({std::min(i, j), std::max(i, j), step & 0xffffffffu, step >> 32}, seed,
                       static_cast<std::uint32_t>(polymer::noise::Stream::thermal_fluctuation));
}

// ---- Box-Muller (Box and Muller 1958) without libm, in single precision ---------------------
//
// The normals are computed in float: in the pair loop's 8-lane form the float arithmetic takes
// half the vector instructions of double (8 lanes to a 256-bit register, against 4), which
// makes the pass about 10% faster (docs/THERMAL_NOISE.md section 7); noise needs no more than
// float's 6e-8. The polynomials are Chebyshev fits (mpmath chebyfit, coefficients rounded to
// float) with relative errors of 1.7e-9 (ln), 3.5e-8 (sin), 6.0e-8 (cos) on their intervals; a
// normal is within 3e-7 relative (plus 2e-7 absolute, the angle's resolution) of
// sqrt(-2 ln u_a) (cos, sin)(2 pi u_b) in long double (tests/particles/test_thermal_noise.cpp).
// Cost per pair (2D, the 8-lane loop alone, one core; bench/bench_thermal_noise.cpp): Philox
// 3.2 ns, the two logarithms 0.8, the two square roots 0.1, sines and cosines 0.6: 5.9 ns (in
// double precision the same polynomials to 1e-11 took 7.2 ns).

// c0 + z (c1 + z (c2 + ...)), Horner's rule with explicit fmas.
QFLOW_LANE float horner(float, float c0) { return c0; }
template <typename... Higher>
QFLOW_LANE float horner(float z, float c0, float c1, Higher... higher) {
  return std::fma(horner(z, c1, higher...), z, c0);
}

QFLOW_LANE std::uint32_t bits_of(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

QFLOW_LANE float float_of(std::uint32_t b) {
  float x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// mask ? x : y for a mask of all ones or all zeros, in integer operations (a select on floats
// can keep GCC from if-converting the pair loop).
QFLOW_LANE float blend(std::uint32_t mask, float x, float y) {
  return float_of((bits_of(x) & mask) | (bits_of(y) & ~mask));
}

// ln u for the uniform u = (w + 1/2) 2^-32 of a word w. u = 2^k m with m in [sqrt(1/2),
// sqrt(2)) (the bits of sqrt(1/2) added to the exponent field carry mantissas >= sqrt(2) into
// k), and ln m = 2 atanh(s) = s P(s^2), s = (m - 1)/(m + 1), |s| <= 0.1716, P a degree-3 fit of
// 2 atanh(s)/s. For k = 0 (u >= sqrt(1/2)), m - 1 = -(1 - u) is taken from the complement word
// (~w + 1/2) 2^-32 rather than from the rounded u, so that ln u keeps its relative accuracy as
// u -> 1 (small radii).
QFLOW_LANE float log_uniform(std::uint32_t w) {
  constexpr std::uint32_t sqrt_half_bits = 0x3f3504f3u, one_bits = 0x3f800000u;
  const float u = std::fma(static_cast<float>(w), 0x1p-32f, 0x1p-33f);
  const std::uint32_t shifted = bits_of(u) + (one_bits - sqrt_half_bits);
  const std::uint32_t exponent = shifted >> 23;
  const float k = static_cast<float>(static_cast<std::int32_t>(exponent) - 127);
  const float m = float_of((shifted & 0x007fffffu) + sqrt_half_bits);
  const float complement = std::fma(static_cast<float>(~w), 0x1p-32f, 0x1p-33f);  // 1 - u
  const float m_minus_one = blend(std::uint32_t{0} - static_cast<std::uint32_t>(exponent == 127), -complement, m - 1.0f);
  const float s = m_minus_one / (m_minus_one + 2.0f);
  const float p = horner(s * s, 0x1.000000p+1f, 0x1.555588p-1f, 0x1.9957acp-2f, 0x1.326cfep-2f);
  return std::fma(k, 0x1.62e430p-1f, s * p);  // k ln 2 + ln m
}

struct CosSin {
  float cos, sin;
};

// (cos, sin)(2 pi u) for the uniform u = (w + 1/2) 2^-32 of a word w. Reduction in integers:
// u = q/4 + r, q = round(4 u) mod 4, r = (n + 1/2) 2^-32 with |r| < 1/8; then
// sin(2 pi r) = r S(r^2), cos(2 pi r) = C(r^2) (degree-3 fits in r^2 on [0, 1/64]), rotated by
// q pi/2 in bit operations: a swap for odd q, sign flips for q = 1, 2 (cos) and q = 2, 3 (sin).
QFLOW_LANE CosSin cos_sin_two_pi(std::uint32_t w) {
  const std::uint32_t shifted = w + (std::uint32_t{1} << 29);  // u + 1/8 mod 1
  const std::uint32_t quadrant = shifted >> 30;
  const float r = std::fma(static_cast<float>(static_cast<std::int32_t>(shifted & 0x3fffffffu) - (1 << 29)), 0x1p-32f,
                           0x1p-33f);
  const float z = r * r;
  const float c = horner(z, 0x1.000000p+0f, -0x1.3bd392p+4f, 0x1.03af58p+6f, -0x1.4e5e06p+6f);
  const float s = r * horner(z, 0x1.921fb6p+2f, -0x1.4abbbap+5f, 0x1.465ec4p+6f, -0x1.2d9b40p+6f);
  const std::uint32_t odd = std::uint32_t{0} - (quadrant & 1);  // all ones for odd q
  return {float_of(bits_of(blend(odd, s, c)) ^ (((quadrant + 1) & 2) << 30)),
          float_of(bits_of(blend(odd, c, s)) ^ ((quadrant & 2) << 30))};
}

struct NormalPair {
  float first, second;
};

// The Box-Muller pair of words (a, b): sqrt(-2 ln u_a) (cos 2 pi u_b, sin 2 pi u_b).
QFLOW_LANE NormalPair box_muller(std::uint32_t a, std::uint32_t b) {
  const float radius = std::sqrt(-2.0f * log_uniform(a));  // -2 ln u_a >= 0: u_a < 1
  const CosSin angle = cos_sin_two_pi(b);
  return {radius * angle.cos, radius * angle.sin};
}

// ---- The pair's standard normals -----------------------------------------------------------

// xi (the random force, D components) and eta (the random heat) of pair (i, j) at `step`, all
// from one Philox block: words (0, 1) give xi_0, xi_1; words (2, 3) give eta in 2D and
// (xi_2, eta) in 3D.
template <int D>
struct PairNormals {
  float force[D];
  float heat;
};

template <int D>
QFLOW_LANE PairNormals<D> pair_normals(std::uint32_t seed, std::uint32_t i, std::uint32_t j, std::uint64_t step) {
  static_assert(D == 2 || D == 3, "pair normals are defined in 2 and 3 dimensions");
  const Words x = pair_block(seed, i, j, step);
  const NormalPair first = box_muller(static_cast<std::uint32_t>(x.x0), static_cast<std::uint32_t>(x.x1));
  const NormalPair second = box_muller(static_cast<std::uint32_t>(x.x2), static_cast<std::uint32_t>(x.x3));
  PairNormals<D> n;
  n.force[0] = first.first;
  n.force[1] = first.second;
  if constexpr (D == 3) {
    n.force[2] = second.first;
    n.heat = second.second;
  } else {
    n.heat = second.first;
  }
  return n;
}

// The normals of `Lanes` consecutive entries [first, first + Lanes) of particle i's neighbour
// list, in a loop of their own (so that it vectorises over the lanes in single precision);
// entries past `count` take j = i, as the pair loop's padding lanes do (their amplitude is 0).
// i and the list's entries are the particles' global ids (over MPI ranks the pass maps its
// local indices to them first: particles/fluid/rates.h).
template <int D, int Lanes>
struct LaneNormals {
  float force[D][Lanes];
  float heat[Lanes];
};

template <int D, int Lanes>
QFLOW_LANE void draw_lane_normals(LaneNormals<D, Lanes>& n, std::uint32_t seed, std::uint32_t i, const std::uint32_t* list,
                                  std::size_t first, std::size_t count, std::uint64_t step) {
  for (int l = 0; l < Lanes; ++l) {
    const std::uint32_t j = first + l < count ? list[first + l] : i;
    const PairNormals<D> p = pair_normals<D>(seed, i, j, step);
    for (int a = 0; a < D; ++a) n.force[a][l] = p.force[a];
    n.heat[l] = p.heat;
  }
}

// ---- Amplitudes and terms (docs/THERMAL_NOISE.md) ----------------------------------------------

// The run's constants of the noise, set once: k_B = C5 m / molecules_per_particle, C = m c_v.
struct Amplitudes {
  double force = 0.0;         // sqrt(4 k_B / dt): f = force sqrt(gamma T_i T_j) / sqrt(T_i + T_j) ...
  double heat = 0.0;          // sqrt(4 k_B kappa_T / dt): q = heat sqrt(gamma T_i T_j) eta
  double sqrt_a = 0.0;        // sqrt(a)
  double longitudinal = 0.0;  // sqrt(a + b) - sqrt(a)
  double friction_drift = 0.0;  // 2 k_B / C: the Ito drift of the friction (section 4)
  std::uint32_t seed = 0;
};

inline Amplitudes amplitudes(double boltzmann, double heat_capacity, double conductivity, double a, double b,
                             double dt, std::uint32_t seed) {
  Amplitudes c;
  c.force = std::sqrt(4.0 * boltzmann / dt);
  c.heat = std::sqrt(4.0 * boltzmann * conductivity / dt);
  c.sqrt_a = std::sqrt(a);
  c.longitudinal = std::sqrt(a + b) - c.sqrt_a;
  c.friction_drift = 2.0 * boltzmann / heat_capacity;
  c.seed = seed;
  return c;
}

// T_i T_j and 1/(T_i + T_j) of a pair, symmetric in i and j bit for bit: the pair's one
// division (each term below uses these).
struct PairTemperatures {
  double product, inverse_sum;
};

QFLOW_LANE PairTemperatures pair_temperatures(double t_i, double t_j) { return {t_i * t_j, 1.0 / (t_i + t_j)}; }

// The square roots of the two amplitudes, gamma = F_ij V_i V_j: sqrt(gamma T_i T_j / (T_i + T_j))
// of the random force and sqrt(gamma T_i T_j) of the random heat. Taken in single precision:
// vsqrtps does eight lanes in one instruction where vsqrtpd does four (measured: about 5% of
// the step with noise, bench/bench_sph.cpp), and an amplitude needs no more than float's 6e-8;
// the friction and every energy balance stay in double (the same amplitude enters a force and
// its work).
// (Taking the heat's root as sqrt(F_ij) sqrt(V_i theta_i) sqrt(V_j theta_j), with per-particle
// roots and the Lucy kernel's polynomial sqrt(F), measured no faster: the extra gather costs
// what the root saves.)
struct PairRoots {
  double force, heat;
};

QFLOW_LANE PairRoots pair_roots(double gamma, PairTemperatures t) {
  const double gamma_product = gamma * t.product;
  return {std::sqrt(static_cast<float>(gamma_product * t.inverse_sum)), std::sqrt(static_cast<float>(gamma_product))};
}

// s_ij x, s_ij = +1 for i < j and -1 else: the sign that makes the random force and heat
// antisymmetric, exact. A flip of the sign bit: a select or a bool-to-double conversion
// (which GCC deems able to trap) kept the pair loop from vectorising.
QFLOW_LANE double with_pair_sign(bool i_first, double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits ^= static_cast<std::uint64_t>(!i_first) << 63;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// phi_ij = 1 - k_B (1/C_i + 1/C_j) T_i T_j / (T_i + T_j)^2: the factor on the friction (and
// its heating) that the Ito drift k_B div M of the momentum row adds (section 4).
QFLOW_LANE double friction_factor(const Amplitudes& c, PairTemperatures t) {
  return 1.0 - c.friction_drift * (t.product * (t.inverse_sum * t.inverse_sum));
}

// The random force on i, f_ij = s_ij sqrt(2 k_B T_ij gamma / dt) A^(1/2) . xi (sections 2-3),
// T_ij = 2 T_i T_j / (T_i + T_j): sqrt(2 k_B T_ij gamma / dt) = force sqrt(gamma T_i T_j /
// (T_i + T_j)) = force roots.force (pair_roots), gamma = F_ij V_i V_j; r = r_i - r_j,
// r2 = |r|^2 > 0. Written to out.
template <int D>
QFLOW_LANE void random_force(const Amplitudes& c, bool i_first, PairRoots roots, const double* r, double r2,
                             const float* xi, double* out) {
  const double size = c.force * roots.force;
  double rxi = 0.0;
  for (int a = 0; a < D; ++a) rxi += r[a] * xi[a];
  // (sqrt(a + b) - sqrt(a)) (e . xi) / |r|; b = 0 (the stated 2D solvent) skips the division:
  // the test is loop invariant, as in the viscous force.
  const double along = c.longitudinal != 0.0 ? c.longitudinal * rxi / r2 : 0.0;
  const double signed_size = with_pair_sign(i_first, size);
  for (int a = 0; a < D; ++a) out[a] = signed_size * (c.sqrt_a * xi[a] + along * r[a]);
}

// The random heat into i, q_ij = s_ij sqrt(4 k_B kappa_T gamma T_i T_j / dt) eta (section 3)
// = s_ij heat roots.heat eta (pair_roots).
QFLOW_LANE double random_heat(const Amplitudes& c, bool i_first, PairRoots roots, double eta) {
  return with_pair_sign(i_first, c.heat * roots.heat * eta);
}

// The energy rate of i from the pair's random force f (on i) and heat q (section 4): minus half
// the power v_ij . f that the force puts into the pair's kinetic energy at the pass's
// velocities, plus the heat, q - v_ij . f / 2; for j the same work term (v_ji = -v_ij,
// f_ji = -f) and -q. The kinetic energy of the impulses beyond v . f dt is the kick
// balance's (fluid/integrator.h).
template <int D>
QFLOW_LANE double noise_power(const double* v, const double* f, double q) {
  double vf = 0.0;
  for (int a = 0; a < D; ++a) vf += v[a] * f[a];
  return q - 0.5 * vf;
}

#undef QFLOW_LANE

}  // namespace qflow::particles::thermal_noise

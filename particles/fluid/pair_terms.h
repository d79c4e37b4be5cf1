#pragma once
// The fluid's pair terms (fluid.h), one physical term each, named after its equation:
// r = r_i - r_j, v = v_i - v_j (nearest image), f = F_ij of the Lucy kernel (kernel.h),
// f_over_didj = F_ij/(d_i d_j) = F_ij V_i V_j. The rates' pass (fluid/rates.h) and the wall
// terms (fluid/wall_terms.h) add them up; each is inlined into the vectorised lanes.
#include <utility>

#include <Eigen/Eigenvalues>

#include "particles/thermal_noise.h"
#include "particles/viscous.h"

namespace qflow::particles {

// Index of the symmetric-tensor component (a, b) in packed storage (xx, xy, [xz,] yy, [yz,] zz).
template <int D>
constexpr int packed(int a, int b) {
  if (a > b) std::swap(a, b);
  if constexpr (D == 2) return a == 0 ? b : 2;
  else return a == 0 ? b : (a == 1 ? 2 + b : 5);
}

template <int D>
constexpr int packed_size = D * (D + 1) / 2;

// Continuity, MODEL.md section 5: the contribution of j to d rho_i / dt is
// -rho_i (m / rho_j) F_ij (v_ij . r_ij).
template <int D>
inline double continuity_term(double f, double rho_i_over_rho_j_mass, const double* r, const double* v) {
  double rv = 0.0;
  for (int a = 0; a < D; ++a) rv += r[a] * v[a];
  return -rho_i_over_rho_j_mass * f * rv;
}

// Reversible force of Eq. 43 with the isothermal Pi of MODEL.md section 5:
// [Pi_i/d_i^2 + Pi_j/d_j^2] . omega_ij, s = Pi_i/d_i^2 + Pi_j/d_j^2 packed.
template <int D>
inline void pressure_force(double f, const double* s, const double* r, double* out) {
  for (int a = 0; a < D; ++a) {
    double sr = 0.0;
    for (int b = 0; b < D; ++b) sr += s[packed<D>(a, b)] * r[b];
    out[a] += f * sr;
  }
}

// Viscous force, MODEL.md section 9 (Eq. 43 with 5 eta/3 generalised to a, b):
// -F_ij/(d_i d_j) [a v_ij + b e_ij (e_ij . v_ij)].
template <int D>
inline void viscous_force(double f_over_didj, ViscousCoefficients c, double r2, const double* r,
                          const double* v, double* out) {
  double rv = 0.0;
  for (int a = 0; a < D; ++a) rv += r[a] * v[a];
  // b = 0 (the stated 2D solvent without bulk viscosity) skips the division by r^2: the
  // test is loop invariant, so it costs no misprediction, and the sum is the same bits.
  const double longitudinal = c.b != 0.0 ? c.b * rv / r2 : 0.0;
  for (int a = 0; a < D; ++a) out[a] -= f_over_didj * (c.a * v[a] + longitudinal * r[a]);
}

// Velocity gradient, Eq. 28: (grad v)_ab += F_ij r_a v_b (divided by d_i once summed).
template <int D>
inline void velocity_gradient_term(double f, const double* r, const double* v, double* g) {
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) g[a * D + b] += f * r[a] * v[b];
}

// Monaghan's artificial stress (J. Comput. Phys. 159, 290, 2000: an artificial pressure in a
// fluid; the tensor form of Gray, Monaghan and Swift, Comput. Methods Appl. Mech. Eng. 190,
// 6641, 2001). Where a particle's Pi is tensile, the pair's reversible force gains
//     f_ij^n (R_i + R_j) . omega_ij,   f_ij = W(r_ij) / W(dp),   n = 4,
// with dp the mean spacing: a term of s in pressure_force, with the weight of
// artificial_stress_weight. R_i, in Pi's sign (positive pushes apart), from Pi_i's principal
// axes e_k and values pi_k: R_i = eps sum_k max(0, -pi_k) e_k e_k / d_i^2, a repulsion between
// close pairs along each tensile axis (an isotropic Pi = P I with P < 0 gives eps |P| I / d_i^2,
// Monaghan's fluid form). It counters the clumping that tension drives (the tensile
// instability) with a force that is no part of the model: eps = 0 leaves it out (fluid.h).
// pi: Pi_i packed; inverse_d2 = 1/d_i^2; r_packed: R_i packed.
template <int D>
inline void artificial_stress_term(const double* pi, double epsilon, double inverse_d2, double* r_packed) {
  Eigen::Matrix<double, D, D> tensor;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) tensor(a, b) = pi[packed<D>(a, b)];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> principal;
  principal.computeDirect(tensor);
  const auto tension = (-principal.eigenvalues().array()).max(0.0).matrix();
  const Eigen::Matrix<double, D, D> r =
      epsilon * inverse_d2 * principal.eigenvectors() * tension.asDiagonal() * principal.eigenvectors().transpose();
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) r_packed[packed<D>(a, b)] = r(a, b);
}

// The pair's weight f_ij^4 of the artificial stress (artificial_stress_term), from the kernel
// ratio f_ij = W(r_ij) / W(dp): 0 beyond r_c, 1 at the mean spacing, 16 at half of it.
inline double artificial_stress_weight(double kernel_ratio) {
  const double square = kernel_ratio * kernel_ratio;
  return square * square;
}

// Viscous heating, Eq. 43 (the energy equation): the half of the viscous pair work that
// goes to i, (1/2) F_ij/(d_i d_j) [a v_ij^2 + b (e_ij . v_ij)^2] = -(1/2) v_ij . f_ij, with
// f_ij the viscous force of j on i.
template <int D>
inline double viscous_heating_term(const double* v, const double* viscous_force) {
  double work = 0.0;
  for (int a = 0; a < D; ++a) work += v[a] * viscous_force[a];
  return -0.5 * work;
}

// Heat conduction, Eq. 43: -2 kappa_T F_ij/(d_i d_j) (T_i - T_j).
inline double conduction_term(double f_over_didj, double conductivity, double theta_i_minus_j) {
  return -2.0 * conductivity * f_over_didj * theta_i_minus_j;
}

// Dumbbell exchange, MODEL.md section 4 (Eq. 53 with Appendix E corrected):
// -F_ij/(d_i d_j) D_p (theta_i n_i + theta_j n_j) (mu_i/(k_B T_i) - mu_j/(k_B T_j)).
inline double exchange_term(double f_over_didj, double diffusivity, double theta_n_sum, double potential_i_minus_j) {
  return -f_over_didj * diffusivity * theta_n_sum * potential_i_minus_j;
}

// Thermal fluctuations (docs/THERMAL_NOISE.md; particles/thermal_noise.h): the SDPD random
// force of pair (i, j), added to out, and the energy rate that it and the pair's random heat
// give i (the same numbers for j, the force and heat with the opposite sign), from the pair's
// normals xi (D) and eta and the amplitudes' roots (thermal_noise::pair_roots). Always inlined:
// a call would keep GCC from vectorising the pair loop's lanes.
template <int D>
[[gnu::always_inline]] inline double fluctuation_term(const thermal_noise::Amplitudes& c, bool i_first, const float* xi,
                                                      float eta, thermal_noise::PairRoots roots, const double* r,
                                                      double r2, const double* v, double* out) {
  double f[D];
  thermal_noise::random_force<D>(c, i_first, roots, r, r2, xi, f);
  for (int a = 0; a < D; ++a) out[a] += f[a];
  return thermal_noise::noise_power<D>(v, f, thermal_noise::random_heat(c, i_first, roots, eta));
}

}  // namespace qflow::particles

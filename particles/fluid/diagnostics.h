#pragma once
// The fluid's diagnostics (fluid.h): the box averages of FluidMoments, the pressure tensor,
// each particle's extra stress, the polymer part of the pair force and the velocity profile.
// Box sums run over fixed blocks in a fixed order: the same bits at any thread count.
#include <algorithm>
#include <array>
#include <cmath>

#include "particles/fluid/particles_of.h"

namespace qflow::particles {
namespace {

// The sums behind FluidMoments over a block of fluid particles, one slot each, so that the
// blocks reduce in one loop. 3 x 3 tensors at slot + 3 a + b (entries beyond D stay 0).
struct MomentSums {
  enum Slot : int {
    momentum = 0,                                 // sum_i m v_i (3)
    kinetic_energy = momentum + 3,                // sum_i m v_i^2 / 2
    peculiar_kinetic_energy,                      // sum_i m v'_i^2 / 2
    shear_gradient_squares,                       // sum_i (grad v)_yx^2
    transverse_gradient_squares,                  // sum_i (grad v)_xy^2
    density,                                      // sum_i rho_i
    velocity_gradient,                            // sum_i (grad v)_i (3 x 3)
    conformation = velocity_gradient + 9,         // sum_i,k Q Q (3 x 3)
    extra_stress = conformation + 9,              // sum_i tau_i (3 x 3)
    entropy = extra_stress + 9,                   // the thermal model's: sum_i S_i
    internal_energy,                              // sum_i E_i
    dumbbell_number,                              // sum_i N_i
    temperature,                                  // sum_i theta_i
    temperature_squares,                          // sum_i theta_i^2
    temperature_mode,                             // sum_i theta_i cos(k x_i)
    dumbbell_number_mode,                         // sum_i N_i cos(k x_i)
    cosines,                                      // sum_i cos(k x_i)
    count
  };
  std::array<double, count> sum{};

  double& operator[](int slot) { return sum[slot]; }
  double operator[](int slot) const { return sum[slot]; }
  Eigen::Matrix3d tensor(int slot) const {
    Eigen::Matrix3d t;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t(a, b) = sum[slot + 3 * a + b];
    return t;
  }

  // The box averages of FluidMoments from the sums over `fluid` particles with nd dumbbells
  // each (Thermal: the thermal model's; isothermal: theta = 1, N_i = 1).
  template <bool Thermal>
  FluidMoments averages(std::size_t fluid, std::size_t nd) const {
    const double m = static_cast<double>(fluid);
    FluidMoments moments;
    moments.momentum = Eigen::Vector3d(sum[momentum], sum[momentum + 1], sum[momentum + 2]);
    moments.kinetic_energy = sum[kinetic_energy];
    moments.peculiar_kinetic_energy = sum[peculiar_kinetic_energy];
    moments.mean_density = sum[density] / m;
    moments.extra_stress = tensor(extra_stress);
    moments.extra_stress /= m;
    moments.entropy = sum[entropy];
    moments.internal_energy = sum[internal_energy];
    moments.total_energy = moments.kinetic_energy + moments.internal_energy;
    if constexpr (Thermal) {
      moments.dumbbell_number = sum[dumbbell_number];
      moments.mean_temperature = sum[temperature] / m;
      moments.temperature_variance =
          std::max(0.0, sum[temperature_squares] / m - moments.mean_temperature * moments.mean_temperature);
      // (2/M) sum_i (theta_i - <theta>) cos(k x_i): the mean subtracted, since the particles of
      // an entropy mode are not uniform in x (sum_i cos(k x_i) is not 0).
      const double cosine_sum = sum[cosines];
      moments.temperature_mode = 2.0 / m * (sum[temperature_mode] - moments.mean_temperature * cosine_sum);
      moments.dumbbell_number_mode =
          2.0 / m * (sum[dumbbell_number_mode] - moments.dumbbell_number / m * cosine_sum);
      moments.temperature_mode_cosines = cosine_sum;
    } else {
      moments.mean_temperature = 1.0;
      moments.dumbbell_number = m;
    }
    moments.velocity_gradient = tensor(velocity_gradient);
    moments.velocity_gradient /= m;
    const double mean_shear = moments.velocity_gradient(1, 0);
    moments.shear_gradient_spread = std::sqrt(std::max(0.0, sum[shear_gradient_squares] / m - mean_shear * mean_shear));
    const double mean_transverse = moments.velocity_gradient(0, 1);
    moments.transverse_gradient_spread =
        std::sqrt(std::max(0.0, sum[transverse_gradient_squares] / m - mean_transverse * mean_transverse));
    moments.conformation = tensor(conformation);
    if (nd > 0) moments.conformation /= static_cast<double>(fluid * nd);
    moments.finite = moments.momentum.allFinite() && std::isfinite(moments.kinetic_energy) &&
                     moments.conformation.allFinite() && std::isfinite(moments.mean_density) &&
                     std::isfinite(moments.entropy) && std::isfinite(moments.internal_energy);
    return moments;
  }
};

// Over the fluid particles (the first `fluid`; walls.h); m is the stride of the Q arrays.
template <int D, class Terms>
inline FluidMoments FluidParticlesOf<D, Terms>::moments() const {
  using S = MomentSums;
  const std::size_t m = particles(), fluid = fluid_particles(), nd = parameters_.dumbbells;
  const std::size_t blocks = (fluid + block_size - 1) / block_size;
  std::vector<MomentSums> partial(blocks);
#pragma omp parallel for schedule(static)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    MomentSums sum;
    for (std::size_t i = blk * block_size; i < std::min(fluid, (blk + 1) * block_size); ++i) {
      double v2 = 0.0;
      for (int a = 0; a < D; ++a) {
        sum[S::momentum + a] += mass_ * v_[a][i];
        v2 += v_[a][i] * v_[a][i];
      }
      sum[S::kinetic_energy] += 0.5 * mass_ * v2;
      const double peculiar_x = v_[0][i] - streaming_velocity(r_[1][i]);
      sum[S::peculiar_kinetic_energy] += 0.5 * mass_ * (v2 - v_[0][i] * v_[0][i] + peculiar_x * peculiar_x);
      sum[S::shear_gradient_squares] += grad_[D][i] * grad_[D][i];  // d_y v_x
      sum[S::transverse_gradient_squares] += grad_[1][i] * grad_[1][i];  // d_x v_y
      sum[S::density] += rho_[i];
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) sum[S::velocity_gradient + 3 * a + b] += grad_[a * D + b][i];
      for (std::size_t k = 0; k < nd; ++k)
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) sum[S::conformation + 3 * a + b] += q_[a][k * m + i] * q_[b][k * m + i];
      const Eigen::Matrix3d tau = particle_polymer_stress(i);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) sum[S::extra_stress + 3 * a + b] += tau(a, b);
      if constexpr (Terms::thermal) {
        const double wave = std::cos(mode_wavenumber() * r_[0][i]);
        sum[S::entropy] += entropy(i);
        sum[S::internal_energy] += internal_energy(i);
        sum[S::dumbbell_number] += number_[i];
        sum[S::temperature] += temperature_[i];
        sum[S::temperature_squares] += temperature_[i] * temperature_[i];
        sum[S::temperature_mode] += temperature_[i] * wave;
        sum[S::dumbbell_number_mode] += number_[i] * wave;
        sum[S::cosines] += wave;
      }
    }
    partial[blk] = sum;
  }
  MomentSums total;
  for (const MomentSums& p : partial)  // fixed order: the same bits at any thread count
    for (int slot = 0; slot < S::count; ++slot) total[slot] += p[slot];
  return total.averages<Terms::thermal>(fluid, nd);
}

// Sum over i in [0, count) of term(i), a 3 x 3 tensor, in fixed blocks of block_size added in
// order: the same bits at any thread count, and (over ranks) on the leader from every rank's
// particles' terms (fluid/decomposed_fluid.h).
template <class Term>
Eigen::Matrix3d blocked_sum(std::size_t count, Term&& term) {
  const std::size_t block = FluidParticles::block_size, blocks = (count + block - 1) / block;
  std::vector<Eigen::Matrix3d> partial(blocks, Eigen::Matrix3d::Zero());
#pragma omp parallel for schedule(static)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (std::size_t i = blk * block; i < std::min(count, (blk + 1) * block); ++i) sum += term(i);
    partial[blk] = sum;
  }
  Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
  for (const auto& p : partial) total += p;
  return total;
}

template <int D, class Terms>
inline Eigen::Matrix3d FluidParticlesOf<D, Terms>::pressure_tensor() const {
  return blocked_sum(particles(), [&](std::size_t i) { return particle_pressure(i); });  // V = L0^D = 1
}

// Particle i's part of the pressure tensor: m v'_i v'_i + 1/2 sum_j r_ij (x) f_ij over its row.
template <int D, class Terms>
inline Eigen::Matrix3d FluidParticlesOf<D, Terms>::particle_pressure(std::size_t i) const {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  double peculiar[D];
  for (int a = 0; a < D; ++a) peculiar[a] = v_[a][i];
  peculiar[0] -= streaming_velocity(r_[1][i]);
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) sum(a, b) += mass_ * peculiar[a] * peculiar[b];
  const std::uint32_t* list = list_.begin(i);
  for (std::size_t k = 0; k < list_.size(i); ++k) {
    double r[D], v[D], f[D] = {};
    double r2;
    const double w = pair_geometry(i, list[k], r, v, r2);
    if (w == 0.0) continue;
    pair_force(i, list[k], w, r2, r, v, f);
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) sum(a, b) += 0.5 * r[a] * f[b];
  }
  return sum;
}

// Isothermal: tau_i = C3 (<f(Q) Q Q>_i - I); thermal: C3 rho_i N_i (<f(Q) Q Q>_i - theta_i I)
// (Pi_i = P_s I - tau_i; fluid.h).
template <int D, class Terms>
inline Eigen::Matrix3d FluidParticlesOf<D, Terms>::particle_polymer_stress(std::size_t i) const {
  Eigen::Matrix3d tau = Eigen::Matrix3d::Zero();
  const std::size_t m = owned(), nd = parameters_.dumbbells;
  if (nd == 0 || id(i) >= fluid_particles()) return tau;  // wall particles carry no polymer (walls.h)
  for (std::size_t k = 0; k < nd; ++k) {
    const double factor = spring_factor(i, k);
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) tau(a, b) += factor * q_[a][k * m + i] * q_[b][k * m + i];
  }
  tau /= static_cast<double>(nd);
  double scale = parameters_.polymer_stress_scale, kT = 1.0;
  if constexpr (Terms::thermal) {
    scale *= rho_[i] * number_[i];
    kT = temperature_[i];
  }
  for (int a = 0; a < D; ++a) tau(a, a) -= kT;
  return scale * tau;
}

template <int D, class Terms>
inline std::vector<Eigen::Vector3d> FluidParticlesOf<D, Terms>::polymer_forces() const {
  const std::size_t m = particles(), fluid = fluid_particles();
  std::vector<Eigen::Matrix3d> tau(m);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m; ++i) tau[i] = particle_polymer_stress(i);
  std::vector<Eigen::Vector3d> force(fluid);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < fluid; ++i) force[i] = particle_polymer_force(i, tau);
  return force;
}

// The polymer force on fluid particle i, f_i = -sum_j (tau_i V_i^2 + tau_j V_j^2) . omega_ij
// over its row, with tau[k] the extra stress of local particle k (particle_polymer_stress).
template <int D, class Terms>
inline Eigen::Vector3d FluidParticlesOf<D, Terms>::particle_polymer_force(std::size_t i, const std::vector<Eigen::Matrix3d>& tau) const {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  const std::uint32_t* list = list_.begin(i);
  for (std::size_t k = 0; k < list_.size(i); ++k) {
    const std::uint32_t j = list[k];
    double r[D], v[D], r2;
    const double f = pair_geometry(i, j, r, v, r2);
    // A wall particle carries its fluid partner's extra stress (particles/walls.h).
    const bool fluid_partner = id(j) < fluid_particles();
    const Eigen::Matrix3d s = tau[i] * (volume_[i] * volume_[i]) + (fluid_partner ? tau[j] : tau[i]) * (volume_[j] * volume_[j]);
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) force[a] -= s(a, b) * f * r[b];
  }
  return force;
}

template <int D, class Terms>
inline std::vector<double> FluidParticlesOf<D, Terms>::velocity_profile(std::size_t bins) const {
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  for (std::size_t i = 0; i < fluid_particles(); ++i) {
    const std::size_t bin = std::min(bins - 1, static_cast<std::size_t>(r_[1][i] * bins));
    sum[bin] += v_[0][i];
    count[bin] += 1.0;
  }
  for (std::size_t b = 0; b < bins; ++b) sum[b] = count[b] > 0 ? sum[b] / count[b] : NAN;
  return sum;
}

}  // namespace
}  // namespace qflow::particles

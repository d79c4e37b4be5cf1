#pragma once
// Each particle's dumbbells as the passes need them: the spring's f(Q)/Q (polymer/spring.h),
// the mean spring energy <V_d/kT0>, the velocity gradient that advects Q, and the power the
// flow puts into the springs (the thermal model's energy balance).
#include "particles/fluid/particles_of.h"

namespace qflow::particles {
namespace {

// f(Q)/Q of dumbbell k of particle i (polymer/spring.h; 1 for Hookean springs).
template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::spring_factor(std::size_t i, std::size_t k) const {
  const std::size_t m = owned();
  double q2 = 0.0;
  for (int a = 0; a < D; ++a) q2 += q_[a][k * m + i] * q_[a][k * m + i];
  return parameters_.spring.force_factor(q2);
}

// <V_d(Q)/kT0> over the dumbbells of particle i (polymer/spring.h).
template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::spring_energy(std::size_t i) const {
  const std::size_t m = owned(), nd = parameters_.dumbbells;
  double sum = 0.0;
  for (std::size_t k = 0; k < nd; ++k) {
    double q2 = 0.0;
    for (int a = 0; a < D; ++a) q2 += q_[a][k * m + i] * q_[a][k * m + i];
    sum += parameters_.spring.potential(q2);
  }
  return nd > 0 ? sum / static_cast<double>(nd) : 0.0;
}

// The velocity-gradient tensor kappa = (grad v)^T that advects the Q of particle i over the
// last pass (Eq. 28), or the imposed shear (DumbbellGradient::imposed).
template <int D, class Terms>
inline polymer::Tensor<D> FluidParticlesOf<D, Terms>::advecting_gradient(std::size_t i) const {
  polymer::Tensor<D> kappa = polymer::Tensor<D>::Zero();
  if (parameters_.dumbbell_gradient == DumbbellGradient::imposed) {
    kappa(0, 1) = box_.shear_rate;
    return kappa;
  }
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) kappa(a, b) = grad_[b * D + a][i];
  return kappa;
}

// The power eps_p N_i <f(Q) Q . kappa Q> the flow puts into the springs of particle i: the
// reversible work that the stepper's advection (FENE, Cohen) adds to E_i.
template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::spring_power(std::size_t i) const {
  const std::size_t m = owned(), nd = parameters_.dumbbells;
  const polymer::Tensor<D> kappa = advecting_gradient(i);
  double sum = 0.0;
  for (std::size_t k = 0; k < nd; ++k) {
    double q[D], kq = 0.0;
    for (int a = 0; a < D; ++a) q[a] = q_[a][k * m + i];
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) kq += q[a] * kappa(a, b) * q[b];
    sum += spring_factor(i, k) * kq;
  }
  return nd > 0 ? gas_.polymer_energy * number_[i] * sum / static_cast<double>(nd) : 0.0;
}

}  // namespace
}  // namespace qflow::particles

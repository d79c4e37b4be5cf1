#include "compare/methods/sph_observables.h"

#include <cmath>

#include "polymer/references.h"

namespace qflow::compare {

using particles::FluidMoments;
using particles::FluidParticles;

SphObservables::SphObservables(const Scene& scene, const particles::FluidParticleParameters& p,
                               const Eigen::Matrix3d& kappa)
    : scene_(scene), shear_(scene.flow.type == FlowType::shear),
      thermal_(p.thermal.energy == particles::EnergyEquation::ideal_gas), spring_(p.spring),
      q2_equilibrium_(p.spring.law == polymer::SpringLaw::hookean
                          ? static_cast<double>(scene.dimension)
                          : polymer::reference::fene_equilibrium_q2(scene.dimension, p.spring.b)),
      kappa_(kappa) {
  if (shear_ && scene.flow.shear_rate == 0.0) {
    throw SceneError("scene key 'flow.shear_rate' = 0: eta_p and psi1 need a non-zero shear rate "
                     "(use flow.type = \"rest\" for equilibrium)");
  }
  names_ = shear_ ? std::vector<std::string>{"tau_xy", "n1", "eta_p", "psi1", "q2", "q2_ratio"}
                  : std::vector<std::string>{"tau_xy", "n1", "q2", "q2_ratio"};
  polymer_count_ = names_.size();
  for (const char* name : {"momentum_x", "momentum_y", "kinetic_energy", "peculiar_velocity_rms", "shear_rate_spread"})
    names_.push_back(name);
  if (thermal_) {
    for (const char* name : {"temperature_mean", "temperature_variance", "temperature_mode", "entropy",
                             "internal_energy", "total_energy", "dumbbell_number", "dumbbell_number_mode",
                             "heating_rate"})
      names_.push_back(name);
  }
}

std::vector<double> SphObservables::values(const FluidParticles& fluid, const FluidMoments& m) const {
  std::vector<double> values =
      polymer_values(m.conformation, thermal_ ? thermal_kramers(fluid, m) : kramers_average(fluid, m.conformation));
  values.push_back(m.momentum[0]);
  values.push_back(m.momentum[1]);
  values.push_back(m.kinetic_energy);
  values.push_back(std::sqrt(2.0 * m.peculiar_kinetic_energy));  // total mass rho0 L0^D = 1
  values.push_back(m.shear_gradient_spread);
  if (thermal_) {
    values.insert(values.end(), {m.mean_temperature, m.temperature_variance, m.temperature_mode, m.entropy,
                                 m.internal_energy, m.total_energy, m.dumbbell_number, m.dumbbell_number_mode,
                                 heating_rate(fluid.time(), m.internal_energy)});
  }
  return values;
}

// Exact Hookean values (MODEL.md section 6): steady (t = nullopt) or start-up from
// equilibrium at time t; FENE springs have exact values only at rest; without Q noise every
// Q stays at its start Q = 0; y-momentum is conserved at its initial value 0.
std::optional<double> SphObservables::reference(std::size_t k, std::optional<double> t) const {
  const std::size_t polymer_count = polymer_count_;
  if (k == polymer_count + 1) return 0.0;
  if (k >= polymer_count) return std::nullopt;
  if (scene_.sph.dumbbell_noise == SphDumbbellNoise::none) {
    const Eigen::Matrix3d rest = Eigen::Matrix3d::Zero();  // Q = 0 at the start stays 0 (fluid.h)
    return polymer_values(rest, rest)[k];
  }
  if (spring_.law != polymer::SpringLaw::hookean) {
    if (shear_) return std::nullopt;
    // At rest the exact FENE equilibrium: <Q f(Q)> = I, <Q^2> = D b / (b + D + 2).
    const int d = scene_.dimension;
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), kramers = Eigen::Matrix3d::Zero();
    a.topLeftCorner(d, d) = Eigen::MatrixXd::Identity(d, d) * (q2_equilibrium_ / d);
    kramers.topLeftCorner(d, d) = Eigen::MatrixXd::Identity(d, d);
    return polymer_values(a, kramers)[k];
  }
  const Eigen::Matrix3d a = polymer::reference::hookean_conformation(scene_.dimension, kappa_, t);
  return polymer_values(a, a)[k];  // Hookean: <Q f(Q)> = <QQ>
}

// tau_xy, n1, [eta_p, psi1,] q2, q2_ratio from the conformation <QQ> and the Kramers average
// <Q f(Q)> (kT/H): tau = C3 (<Q f(Q)> - I), q2 = C2^2 tr <QQ>, q2_ratio = tr <QQ> / <Q^2>_eq.
std::vector<double> SphObservables::polymer_values(const Eigen::Matrix3d& conformation,
                                                   const Eigen::Matrix3d& kramers) const {
  const double c3 = scene_.reduced.c3, c2 = scene_.reduced.c2, rate = scene_.flow.shear_rate;
  const double tau_xy = c3 * kramers(0, 1);
  const double n1 = c3 * (kramers(0, 0) - kramers(1, 1));
  const double trace = conformation.trace();
  std::vector<double> values{tau_xy, n1};
  if (shear_) {
    values.push_back(tau_xy / rate);
    values.push_back(n1 / (rate * rate));
  }
  values.push_back(c2 * c2 * trace);
  values.push_back(trace / q2_equilibrium_);
  return values;
}

// The thermal model's extra stress, C3 rho_i N_i (<f(Q) QQ>_i - theta_i I) averaged over the
// particles (particles/fluid.h), as the <Q f(Q)> that gives it through tau = C3 (<Q f(Q)> - I).
Eigen::Matrix3d SphObservables::thermal_kramers(const FluidParticles& fluid, const FluidMoments& m) const {
  const double c3 = scene_.reduced.c3;
  if (c3 == 0.0) return kramers_average(fluid, m.conformation);
  return m.extra_stress / c3 + Eigen::Matrix3d::Identity();
}

// <Q f(Q)> over the fluid particles and their dumbbells (kT/H; MODEL.md section 2): the
// conformation itself for Hookean springs, the average of Q Q / (1 - Q^2/b) for FENE ones.
Eigen::Matrix3d SphObservables::kramers_average(const FluidParticles& fluid, const Eigen::Matrix3d& conformation) const {
  const polymer::Spring spring = fluid.parameters().spring;
  const std::size_t m = fluid.fluid_particles(), nd = fluid.parameters().dumbbells;
  if (spring.law == polymer::SpringLaw::hookean || m * nd == 0) return conformation;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < nd; ++k) {
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      for (int a = 0; a < scene_.dimension; ++a) q[a] = fluid.elongation(i, k, a);
      sum += spring.force_factor(q.squaredNorm()) * (q * q.transpose());
    }
  }
  return sum / static_cast<double>(m * nd);
}

// heating_rate: the change of the box's internal energy sum_i E_i since the previous
// observation over the time between them, per box volume L0^D = 1 (rho0 v0^2 / lambda_H). Its
// mean over equally spaced observations telescopes to (E_last - E_first) / (t_last - t_first).
// 0 at the first observation, which has none before it; a second observation at the same
// time repeats the last rate.
double SphObservables::heating_rate(double t, double internal_energy) const {
  if (heating_.observed && t > heating_.time) {
    heating_.rate = (internal_energy - heating_.internal_energy) / (t - heating_.time);
  }
  heating_.observed = true;
  heating_.time = t;
  heating_.internal_energy = internal_energy;
  return heating_.rate;
}

void SphObservables::write_checkpoint(const hdf5::Group& group) const {
  if (!thermal_) return;
  group.attribute("heating_observed", static_cast<std::int64_t>(heating_.observed ? 1 : 0));
  group.attribute("heating_time", heating_.time);
  group.attribute("heating_internal_energy", heating_.internal_energy);
  group.attribute("heating_rate", heating_.rate);
}

void SphObservables::restore_checkpoint(const hdf5::Group& group) {
  if (!thermal_) return;
  heating_.observed = group.read_int64_attribute("heating_observed") != 0;
  heating_.time = group.read_double_attribute("heating_time");
  heating_.internal_energy = group.read_double_attribute("heating_internal_energy");
  heating_.rate = group.read_double_attribute("heating_rate");
}

}  // namespace qflow::compare

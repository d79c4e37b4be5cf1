#include "compare/methods/sph_observables.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace qflow::compare {

using particles::FluidMoments;
using particles::FluidParticles;

namespace {

// Exact moments (MODEL.md section 6): the Hookean steady state (t = nullopt) or start-up from
// equilibrium at time t; finitely extensible springs have exact values only at rest
// (<Q f(Q)> = I, <Q^2>_eq of dumbbell_equilibrium_q2); without Q noise every Q stays at its
// start Q = 0 (particles/fluid.h).
ExactMoments exact_moments(const Scene& scene, const polymer::Spring& spring, const Eigen::Matrix3d& kappa,
                           double q2_equilibrium) {
  using Known = std::optional<PolymerMoments>;
  const int d = scene.dimension;
  if (scene.sph.dumbbell_noise == SphDumbbellNoise::none) return [](std::optional<double>) { return Known(PolymerMoments{}); };
  if (spring.finitely_extensible()) {
    if (scene.flow.type == FlowType::shear) return [](std::optional<double>) { return Known(); };
    const PolymerMoments rest = equilibrium_moments(d, q2_equilibrium / d);
    return [rest](std::optional<double>) { return Known(rest); };
  }
  return [d, kappa](std::optional<double> t) { return hookean_moments(d, kappa, t); };
}

// The growth rate of a Hookean dumbbell advected by a fixed gradient kappa (1/lambda_H): the
// deterministic part of its equation, dQ/dt = kappa Q - Q/2 (MODEL.md section 5), grows as
// exp[(max Re eig kappa - 1/2) t]. In simple shear kappa is nilpotent and the rate is -1/2; in
// [[a, gdot], [delta, -a]] it is sqrt(a^2 + gdot delta) - 1/2 (README.md, "A quiet fluid").
double hookean_growth_rate(const Eigen::Matrix3d& kappa, int dimension) {
  const Eigen::MatrixXd block = kappa.topLeftCorner(dimension, dimension);
  return Eigen::EigenSolver<Eigen::MatrixXd>(block, false).eigenvalues().real().maxCoeff() - 0.5;
}

}  // namespace

SphObservables::SphObservables(const Scene& scene, const particles::FluidParticleParameters& p,
                               const Eigen::Matrix3d& kappa)
    : c3_(scene.reduced.c3), dimension_(scene.dimension),
      thermal_(p.thermal.energy == particles::EnergyEquation::ideal_gas), imposed_kappa_(kappa) {
  const double q2_equilibrium = dumbbell_equilibrium_q2(scene.dimension, p.spring);
  homogeneous_observables(scene, q2_equilibrium)
      .register_on<SphSample>(list_, [](const SphSample& s) -> const PolymerMoments& { return s.polymer; },
                              exact_moments(scene, p.spring, kappa, q2_equilibrium));
  register_fluid_observables();
  register_spectrum_observables();
  register_gradient_observables();
}

// The box averages of FluidMoments after the polymer's observables: the total momentum (its
// y-component conserved at its initial value 0) and kinetic energy, the rms peculiar velocity,
// the spread of (grad v)_yx; with the thermal model the temperature, entropy, energies, dumbbell
// number and the heating rate.
void SphObservables::register_fluid_observables() {
  using S = const SphSample&;
  list_.add("momentum_x", [](S s) { return s.fluid.momentum[0]; });
  list_.add("momentum_y", [](S s) { return s.fluid.momentum[1]; },
            [](std::optional<double>) { return std::optional<double>(0.0); });
  list_.add("kinetic_energy", [](S s) { return s.fluid.kinetic_energy; });
  // sqrt(2 sum_i m v'_i^2 / 2): the total mass rho0 L0^D is 1.
  list_.add("peculiar_velocity_rms", [](S s) { return std::sqrt(2.0 * s.fluid.peculiar_kinetic_energy); });
  list_.add("shear_rate_spread", [](S s) { return s.fluid.shear_gradient_spread; });
  if (!thermal_) return;
  list_.add("temperature_mean", [](S s) { return s.fluid.mean_temperature; });
  list_.add("temperature_variance", [](S s) { return s.fluid.temperature_variance; });
  list_.add("temperature_mode", [](S s) { return s.fluid.temperature_mode; });
  list_.add("entropy", [](S s) { return s.fluid.entropy; });
  list_.add("internal_energy", [](S s) { return s.fluid.internal_energy; });
  list_.add("total_energy", [](S s) { return s.fluid.total_energy; });
  list_.add("dumbbell_number", [](S s) { return s.fluid.dumbbell_number; });
  list_.add("dumbbell_number_mode", [](S s) { return s.fluid.dumbbell_number_mode; });
  list_.add("heating_rate", [](S s) { return s.heating_rate; });
}

// The box mean of the gradient that Eq. 28 gives the dumbbells, kappa = <(grad v)_i>^T
// (kappa_ab = d_b v_a, 1/lambda_H; the imposed flow's kappa is the reference), and the growth
// rate of Hookean dumbbells in that mean gradient (hookean_growth_rate; reference -1/2 in
// shear). A positive mean growth rate stretches the dumbbells without bound by itself; a
// negative one does not rule out a runaway driven by the particles' own fluctuating gradients,
// of which the transverse d_x v_y is the one that turns shear into stretching
// (transverse_gradient_spread: its particle-to-particle standard deviation, 0 in the imposed
// shear; README.md, "A quiet fluid").
void SphObservables::register_gradient_observables() {
  using S = const SphSample&;
  list_.add("transverse_gradient_spread", [](S s) { return s.fluid.transverse_gradient_spread; });
  const char* axes = "xyz";
  for (int a = 0; a < 2; ++a) {  // the plane of the shear (3D: the z components are not listed)
    for (int b = 0; b < 2; ++b) {
      const double exact = imposed_kappa_(a, b);
      list_.add(std::string("kappa_") + axes[a] + axes[b], [a, b](S s) { return s.fluid.velocity_gradient(b, a); },
                [exact](std::optional<double>) { return std::optional<double>(exact); });
    }
  }
  const double exact = hookean_growth_rate(imposed_kappa_, dimension_);
  list_.add("mean_gradient_growth_rate",
            [d = dimension_](S s) { return hookean_growth_rate(s.fluid.velocity_gradient.transpose(), d); },
            [exact](std::optional<double>) { return std::optional<double>(exact); });
}

// The spectrum of v' (sph_velocity_spectrum.h), as shares of the particles' peculiar kinetic
// energy K' = sum_i m v'_i^2 / 2 (0 while v' is 0, at a lattice's start without jitter):
//   binned_energy_fraction      E / K', E = (1/2) <|u_c|^2> of the grid field: the share of v'^2
//                               at scales above two lattice spacings (the rest is finer)
//   box_mode_energy_fraction    E_1 / K', the shell |k| = 2 pi / L0
//   shear_wave_energy_fraction  (a^2 + b^2) / 4 / K', of u_x(y) = a cos(2 pi y/L0) + b sin(2 pi y/L0)
// and the wave's amplitudes a, b [v0] (mean 0 by the box's symmetry; their tau_int is the
// wave's correlation time, against the group shear_wave_viscous_time of a freely decaying one).
void SphObservables::register_spectrum_observables() {
  using S = const SphSample&;
  auto share = [](double part, S s) {
    return s.fluid.peculiar_kinetic_energy > 0.0 ? part / s.fluid.peculiar_kinetic_energy : 0.0;
  };
  list_.add("binned_energy_fraction", [share](S s) { return share(s.spectrum.binned_energy, s); });
  list_.add("box_mode_energy_fraction", [share](S s) { return share(s.spectrum.shell_energy.at(1), s); });
  list_.add("shear_wave_energy_fraction", [share](S s) {
    const auto [a, b] = s.spectrum.shear_wave;
    return share(0.25 * (a * a + b * b), s);
  });
  list_.add("shear_wave_velocity_cos", [](S s) { return s.spectrum.shear_wave[0]; });
  list_.add("shear_wave_velocity_sin", [](S s) { return s.spectrum.shear_wave[1]; });
}

std::vector<double> SphObservables::values(const FluidParticles& fluid, const FluidMoments& m,
                                           const PeculiarSpectrum& spectrum) const {
  SphSample sample;
  sample.spectrum = spectrum;
  sample.polymer.conformation = m.conformation;
  sample.polymer.kramers = thermal_ ? thermal_kramers(fluid, m) : kramers_average(fluid, m.conformation);
  sample.fluid = m;
  if (thermal_) sample.heating_rate = heating_rate(fluid.time(), m.internal_energy);
  return list_.values(sample);
}

// The thermal model's extra stress, C3 rho_i N_i (<f(Q) QQ>_i - theta_i I) averaged over the
// particles (particles/fluid.h), as the <Q f(Q)> that gives it through tau = C3 (<Q f(Q)> - I).
Eigen::Matrix3d SphObservables::thermal_kramers(const FluidParticles& fluid, const FluidMoments& m) const {
  if (c3_ == 0.0) return kramers_average(fluid, m.conformation);
  return m.extra_stress / c3_ + Eigen::Matrix3d::Identity();
}

// <Q f(Q)> over the fluid particles and their dumbbells (kT/H; MODEL.md section 2): the
// conformation itself for Hookean springs, the average of f(Q)/Q Q Q for the others.
Eigen::Matrix3d SphObservables::kramers_average(const FluidParticles& fluid, const Eigen::Matrix3d& conformation) const {
  const polymer::Spring spring = fluid.parameters().spring;
  const std::size_t m = fluid.fluid_particles(), nd = fluid.parameters().dumbbells;
  if (!spring.finitely_extensible() || m * nd == 0) return conformation;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < nd; ++k) {
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      for (int a = 0; a < dimension_; ++a) q[a] = fluid.elongation(i, k, a);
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

// Thermal fluctuations of the non-isothermal model (ThermalParameters::fluctuations; the SDPD
// noise of particles/thermal_noise.h, docs/THERMAL_NOISE.md) in equilibrium: a periodic box at
// rest whose particles hold few molecules, so that the fluctuations are large. The stationary
// distribution is exp(S/k_B) on the energy and momentum shell (docs/THERMAL_NOISE.md section
// 5): each velocity component is normal with variance k_B T/m, and each theta_i, for the
// ideal-gas solvent S_i = C ln theta_i + m R ln V_i + const and E_i = C theta_i, is
// Gamma-distributed with shape C/k_B and mean T: variance (k_B/C) T^2, skewness 2 sqrt(k_B/C).
// Per snapshot the box gives one estimate of each; the tolerance is 4 standard errors of their
// time average from block averages (Flyvbjerg and Petersen). Energy and momentum stay
// conserved with the noise on.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <memory>
#include <utility>
#include <vector>

#include "particles/fluid.h"
#include "particles_support.h"

namespace qflow::particles {
namespace {

constexpr double standard_errors = 4.0;

// 30 x 30 particles (10^3 in 3D; about 50 neighbours), Newtonian solvent, 100 molecules per particle:
// k_B/C = (gamma - 1)/100 = 1/150, a thermal speed sqrt(C5/100) = 3.7 against a sound speed
// of 48. Viscosity and conductivity are large enough for the velocities and temperatures of a
// particle to decorrelate within about 15 steps (velocity: m / sum_j 2 a gamma_ij = r_c^2 /
// (20 a); temperature: r_c^2 c_v / (20 kappa_T)).
FluidParticleParameters fluctuating_box(double dt_fraction, double molecules = 100.0, int dimension = 2) {
  FluidParticleParameters p = testing::small_system(dimension, dimension == 2 ? 30 : 10);
  p.dumbbells = 0;
  p.density = DensityForm::summed;
  p.viscous = stated_viscous_coefficients(dimension, 0.1, 0.0);
  p.thermal.energy = EnergyEquation::ideal_gas;
  p.thermal.conductivity = 250.0;
  p.thermal.fluctuations = true;
  p.thermal.molecules_per_particle = molecules;
  p.dt = dt_fraction * time_step_limits(p).limit();
  return p;
}

double boltzmann_over_mass(const FluidParticleParameters& p) {  // k_B / m = C5 / N_mol (fluid.h)
  return p.sound_speed_squared / p.thermal.molecules_per_particle;
}

double boltzmann_over_heat_capacity(const FluidParticleParameters& p) {  // k_B / (m c_v)
  return (p.thermal.heat_capacity_ratio - 1.0) / p.thermal.molecules_per_particle;
}

// Per snapshot: the velocity variance over particles and components in units of k_B <theta>/m,
// corrected by N/(N - 1) for the fixed total momentum; the variance of theta_i in units of
// (k_B/C) <theta>^2 and its skewness in units of 2 sqrt(k_B/C), both with the sample mean.
struct Snapshot {
  double velocity, temperature_variance, temperature_skewness, mean_temperature;
};

Snapshot snapshot(const FluidParticles& f) {
  const FluidParticleParameters& p = f.parameters();
  const std::size_t n = f.particles();
  const double count = static_cast<double>(n);
  double v2 = 0.0, mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < p.dimension; ++a) v2 += f.velocity(i, a) * f.velocity(i, a);
    mean += f.temperature(i);
  }
  mean /= count;
  double second = 0.0, third = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = f.temperature(i) - mean;
    second += d * d;
    third += d * d * d;
  }
  second /= count;
  third /= count;
  const double ratio = boltzmann_over_heat_capacity(p);
  Snapshot s;
  s.velocity = v2 / (p.dimension * (count - 1.0)) / (boltzmann_over_mass(p) * mean);
  s.temperature_variance = second * count / (count - 1.0) / (ratio * mean * mean);
  s.temperature_skewness = third / std::pow(second, 1.5) / (2.0 * std::sqrt(ratio));
  s.mean_temperature = mean;
  return s;
}

struct Measured {
  std::pair<double, double> velocity, temperature_variance, temperature_skewness;
};

// `warm_up` steps to equilibrium, then a snapshot every `every` steps for `samples` snapshots.
Measured equilibrium(const FluidParticleParameters& p, int warm_up, int samples, int every) {
  auto fluid = FluidParticles::create(p);
  for (int s = 0; s < warm_up; ++s) fluid->step();
  std::vector<double> velocity, variance, skewness;
  for (int k = 0; k < samples; ++k) {
    for (int s = 0; s < every; ++s) fluid->step();
    const Snapshot s = snapshot(*fluid);
    velocity.push_back(s.velocity);
    variance.push_back(s.temperature_variance);
    skewness.push_back(s.temperature_skewness);
  }
  constexpr std::size_t blocks = 20;
  return {testing::block_mean(velocity, blocks), testing::block_mean(variance, blocks),
          testing::block_mean(skewness, blocks)};
}

void expect_unity(const std::pair<double, double>& m, const char* what) {
  std::printf("%-24s %.4f +- %.4f\n", what, m.first, m.second);
  EXPECT_LT(std::abs(m.first - 1.0), standard_errors * m.second) << what;
}

TEST(ThermalFluctuations, EquilibriumIsTheEntropysDistribution) {
  for (double molecules : {100.0, 10.0}) {
    std::printf("%g molecules per particle\n", molecules);
    const Measured m = equilibrium(fluctuating_box(0.5, molecules), 1000, 400, 10);
    expect_unity(m.velocity, "velocity variance");
    expect_unity(m.temperature_variance, "temperature variance");
    expect_unity(m.temperature_skewness, "temperature skewness");
  }
}

// Three dimensions: 10^3 particles (about 50 neighbours), 100 molecules per particle.
TEST(ThermalFluctuations, ThreeDimensionalEquilibrium) {
  const FluidParticleParameters p = fluctuating_box(0.5, 100.0, 3);
  const Measured m = equilibrium(p, 3000, 200, 10);
  expect_unity(m.velocity, "velocity variance (3D)");
  expect_unity(m.temperature_variance, "temperature variance (3D)");
}

// The same bits on one thread and on two, and from a checkpoint.
TEST(ThermalFluctuations, SameBitsAtAnyThreadCountAndFromACheckpoint) {
  const FluidParticleParameters p = fluctuating_box(0.5);
  const int default_threads = omp_get_max_threads();
  std::vector<std::unique_ptr<FluidParticles>> runs;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    runs.push_back(FluidParticles::create(p));
    for (int s = 0; s < 60; ++s) runs.back()->step();
  }
  omp_set_num_threads(default_threads);
  auto restored = FluidParticles::create(p);
  {
    auto first = FluidParticles::create(p);
    for (int s = 0; s < 30; ++s) first->step();
    restored->restore(first->checkpoint());
  }
  for (int s = 0; s < 30; ++s) restored->step();
  for (const auto* other : {runs[1].get(), restored.get()})
    for (std::size_t i = 0; i < p.particles(); ++i) {
      ASSERT_EQ(other->velocity(i, 0), runs[0]->velocity(i, 0)) << i;
      ASSERT_EQ(other->velocity(i, 1), runs[0]->velocity(i, 1)) << i;
      ASSERT_EQ(other->temperature(i), runs[0]->temperature(i)) << i;
    }
}

// With the noise on, momentum stays zero to round-off (the pair forces are antisymmetric bit
// for bit), and the total energy is kept to the time step's accuracy: every non-conservative
// term, the random force and heat included, moves its energy between kinetic and internal
// energy exactly (the pair's work split in halves, the kick balance of fluid.cpp charging each
// particle the kinetic energy of its impulses, sum_i |f_i dt|^2 / (2 m): about 600 over this
// run, against a total energy of 2.1e3 and a kinetic energy K of about 14 built up from rest).
// What remains is the integrator's error, which the noise makes partly random: without noise
// velocity Verlet's error is bounded (dE = -2.5e-3 and -7.0e-4 at dt/dt_max = 1/2, 1/4), with
// it every step's O(dt^3) error has its own sign, and a single run's dE scatters (seeds 1-5 at
// dt/dt_max = 1/2: +0.15 to +0.29; at 1/4: +0.047 to +0.148; at 1/8: -0.014 to +0.031), so
// one run cannot show its order. The checks, over three seeds: the mean |dE| stays below 5% of
// K (a missing or halved charge of the impulses would give about 45 K or 22 K), and falls at
// least fourfold, the first order, when dt falls fourfold (measured: 0.235 -> 0.018, 13-fold).
// The small systematic gain that remains is discussed in docs/THERMAL_NOISE.md section 6.
TEST(ThermalFluctuations, EnergyAndMomentumAreConservedWithNoise) {
  constexpr std::uint32_t seeds[] = {1, 2, 3};
  std::vector<double> mean_error;
  for (double fraction : {0.5, 0.125}) {
    double error = 0.0;
    for (std::uint32_t seed : seeds) {
      FluidParticleParameters p = fluctuating_box(fraction);
      p.seed = seed;
      auto fluid = FluidParticles::create(p);
      const FluidMoments start = fluid->moments();
      const auto steps = static_cast<int>(std::lround(0.2 / fluid->parameters().dt));
      for (int s = 0; s < steps; ++s) fluid->step();
      const FluidMoments end = fluid->moments();
      double speed_scale = 0.0;  // sum_i m |v_i|: the size of the momentum's round-off
      for (std::size_t i = 0; i < fluid->particles(); ++i)
        speed_scale += std::hypot(fluid->velocity(i, 0), fluid->velocity(i, 1)) / static_cast<double>(fluid->particles());
      EXPECT_LT(end.momentum.norm(), 1e-12 * speed_scale) << "dt fraction " << fraction << ", seed " << seed;
      const double kinetic_gain = end.kinetic_energy - start.kinetic_energy;
      std::printf("dt fraction %.3f, seed %u: dE = %+.4e (total %.4e, kinetic energy gained %.3e), |P| = %.2e\n",
                  fraction, seed, end.total_energy - start.total_energy, end.total_energy, kinetic_gain,
                  end.momentum.norm());
      EXPECT_LT(std::abs(end.total_energy - start.total_energy), 0.05 * kinetic_gain)
          << "dt fraction " << fraction << ", seed " << seed;
      error += std::abs(end.total_energy - start.total_energy) / std::size(seeds);
    }
    mean_error.push_back(error);
  }
  std::printf("mean |dE|: %.4e at dt/dt_max = 1/2, %.4e at 1/8\n", mean_error[0], mean_error[1]);
  EXPECT_LT(mean_error[1], 0.25 * mean_error[0]);
}

}  // namespace
}  // namespace qflow::particles

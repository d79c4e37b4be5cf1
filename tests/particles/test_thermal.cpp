// The conservation laws and the second law of the non-isothermal GENERIC model (particles/
// fluid.h, ThermalParameters; MODEL.md sections 3, 4 and 8), noise off, in a periodic box with
// dumbbells: total energy sum_i (m v_i^2/2 + E_i) to the integrator's order, momentum and
// sum_i N_i to round-off, and the total entropy never decreasing, step by step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "particles/adiabatic.h"
#include "particles/fluid.h"
#include "particles_support.h"

namespace qflow::particles {
namespace {

// The adiabatic factor y^k of a step: the binomial series within 2 ulps of y^k in long double
// for |y - 1| <= 2^-8 and k in [0, 2] (half an ulp of truncation, the rest rounding), and
// std::pow's own value outside (larger steps, k > 2).
TEST(AdiabaticFactor, SeriesIsThePowerToTwoUlps) {
  for (int a = -64; a <= 64; ++a)
    for (double k : {0.0, 0.11, 0.2786, 0.4, 2.0 / 3.0, 1.0, 1.37, 2.0}) {
      const double y = 1.0 + a * 0x1p-14 + 0x1p-40;  // x up to 2^-8, off the binary grid
      const long double exact = std::pow(static_cast<long double>(y), static_cast<long double>(k));
      const double ulp = std::nextafter(static_cast<double>(exact), 2.0) - static_cast<double>(exact);
      EXPECT_LE(std::abs(static_cast<long double>(power_near_one(y, k)) - exact), 2.0L * ulp) << "y = " << y << ", k = " << k;
    }
  EXPECT_EQ(power_near_one(1.01, 0.4), std::pow(1.01, 0.4));
  EXPECT_EQ(power_near_one(1.001, 2.5), std::pow(1.001, 2.5));
}

// A 30 x 30 box (about 50 neighbours) out of equilibrium in every way the model can relax:
// a temperature mode with conduction, a dumbbell-number mode with exchange, the jitter of the
// lattice (sound, damped by viscosity: viscous heating) and stretched dumbbells whose extra
// stress varies in space (it drives flow, and relaxes into heat). C3 is a hundred times the
// seed paper's so that the polymer's share of the energy is not lost in the solvent's.
FluidParticleParameters out_of_equilibrium(double dt_fraction, bool diffusing) {
  FluidParticleParameters p = testing::small_system(2, 30);
  p.density = DensityForm::summed;
  p.thermal.energy = EnergyEquation::ideal_gas;
  p.thermal.heat_capacity_ratio = 1.4;
  p.thermal.conductivity = 100.0;  // kappa_T k^2 / (rho c_p) about 0.8 per lambda_H
  p.thermal.temperature_mode = 0.1;
  if (diffusing) {
    p.thermal.polymer_diffusivity = 0.025;  // D_p k^2 about 1 per lambda_H
    p.thermal.dumbbell_number_mode = 0.1;
  }
  p.dumbbell_noise = DumbbellNoise::none;
  p.polymer_stress_scale = 0.4142;
  p.dt = dt_fraction * time_step_limits(p).limit();
  return p;
}

// Q of particle i set to a smooth stretched field (the noise-free dumbbells start at rest).
void stretch_dumbbells(FluidParticles& fluid) {
  for (std::size_t i = 0; i < fluid.particles(); ++i) {
    const double x = fluid.position(i, 0), y = fluid.position(i, 1);
    fluid.set_elongation(i, 0, 0, 1.5 + 0.5 * std::cos(2.0 * M_PI * y));
    fluid.set_elongation(i, 0, 1, 0.5 * std::sin(2.0 * M_PI * x));
  }
  fluid.refresh();
}

std::unique_ptr<FluidParticles> prepared_fluid(double dt_fraction, bool diffusing, bool stretched = true) {
  auto fluid = FluidParticles::create(out_of_equilibrium(dt_fraction, diffusing));
  if (stretched) stretch_dumbbells(*fluid);
  return fluid;
}

// The order p of |E(t) - E(0)| ~ dt^p from the same time t = 0.1 lambda_H at dt, dt/2 and
// dt/4: both successive halvings.
std::vector<double> energy_orders(bool stretched) {
  std::vector<double> errors;
  for (double fraction : {0.5, 0.25, 0.125}) {
    auto fluid = prepared_fluid(fraction, true, stretched);
    const double start = fluid->moments().total_energy;
    const auto steps = static_cast<int>(std::lround(0.1 / fluid->parameters().dt));
    for (int s = 0; s < steps; ++s) fluid->step();
    errors.push_back(std::abs(fluid->moments().total_energy - start));
  }
  return {std::log2(errors[0] / errors[1]), std::log2(errors[1] / errors[2]), errors[2]};
}

// Velocity Verlet for the conservative part (with the summed density, E_i is a function of
// the positions at fixed S_i: a Hamiltonian system) is second order; every non-conservative
// term moves its energy between the kinetic and internal energy exactly (kick_balance in
// fluid.cpp). Without the balance the velocity-dependent terms (viscous force and Q
// advection see the half-step velocity) made the error first order: orders 1.35 and 1.27
// for the solvent, 1.38 and below 1.3 for the stretched dumbbells.
TEST(ThermalModel, EnergyErrorFallsAtSecondOrderInTheTimeStep) {
  for (bool stretched : {false, true}) {
    const auto orders = energy_orders(stretched);
    std::printf("%s: orders %.3f %.3f, |dE| at dt/4 %.3e\n", stretched ? "stretched dumbbells" : "solvent",
                orders[0], orders[1], orders[2]);
    EXPECT_NEAR(orders[0], 2.0, 0.35) << (stretched ? "stretched dumbbells" : "solvent");
    EXPECT_NEAR(orders[1], 2.0, 0.35) << (stretched ? "stretched dumbbells" : "solvent");
  }
}

TEST(ThermalModel, MomentumAndDumbbellNumberAreConservedToRoundOff) {
  auto fluid = prepared_fluid(0.5, true);
  const FluidMoments start = fluid->moments();
  double speed_scale = 0.0;  // sum_i m |v_i|: the size of the momentum's round-off
  for (int s = 0; s < 500; ++s) fluid->step();
  for (std::size_t i = 0; i < fluid->particles(); ++i)
    speed_scale += std::hypot(fluid->velocity(i, 0), fluid->velocity(i, 1)) / static_cast<double>(fluid->particles());
  const FluidMoments end = fluid->moments();
  EXPECT_LT((end.momentum - start.momentum).norm(), 1e-12 * speed_scale);
  EXPECT_NEAR(end.dumbbell_number, start.dumbbell_number, 1e-12 * start.dumbbell_number);
  double largest_change = 0.0;  // the exchange did act (diffusion and stress-induced migration)
  for (std::size_t i = 0; i < fluid->particles(); ++i)
    largest_change = std::max(largest_change, std::abs(fluid->dumbbell_number(i) - 1.0 - 0.1 * std::cos(2.0 * M_PI * fluid->position(i, 0))));
  EXPECT_GT(largest_change, 0.01);
}

// The steps among the next `steps` after which the total entropy is below its value before.
int entropy_decreases(FluidParticles& fluid, int steps) {
  double entropy = fluid.moments().entropy;
  int decreases = 0;
  for (int s = 0; s < steps; ++s) {
    fluid.step();
    const double next = fluid.moments().entropy;
    if (next < entropy) ++decreases;
    entropy = next;
  }
  return decreases;
}

// Every step: S(t + dt) >= S(t). The reversible part keeps each S_i (the drift moves theta
// by the exact adiabatic law), and each dissipative term adds a non-negative amount (fluid.h).
TEST(ThermalModel, TotalEntropyNeverDecreasesOverTwoThousandSteps) {
  for (bool diffusing : {false, true}) {
    auto fluid = prepared_fluid(0.5, diffusing);
    const double start = fluid->moments().entropy;
    EXPECT_EQ(entropy_decreases(*fluid, 2000), 0) << (diffusing ? "with" : "without") << " dumbbell exchange";
    EXPECT_GT(fluid->moments().entropy - start, 1.0);  // the relaxation did produce entropy
  }
}

// A checkpoint of the thermal model continues bit for bit.
TEST(ThermalModel, ContinuesBitForBitFromACheckpoint) {
  auto uninterrupted = prepared_fluid(0.5, true);
  for (int s = 0; s < 40; ++s) uninterrupted->step();
  const FluidCheckpoint saved = uninterrupted->checkpoint();
  for (int s = 0; s < 40; ++s) uninterrupted->step();
  auto restored = FluidParticles::create(uninterrupted->parameters());
  restored->restore(saved);
  for (int s = 0; s < 40; ++s) restored->step();
  for (std::size_t i = 0; i < restored->particles(); ++i) {
    ASSERT_EQ(restored->temperature(i), uninterrupted->temperature(i)) << i;
    ASSERT_EQ(restored->dumbbell_number(i), uninterrupted->dumbbell_number(i)) << i;
    ASSERT_EQ(restored->velocity(i, 0), uninterrupted->velocity(i, 0)) << i;
  }
}

// Three dimensions (10^3 particles, about 50 neighbours): momentum to round-off, the entropy
// step by step, and the energy error falling at second order (|dE| after 0.05 lambda_H at
// dt and dt/2; the jittered 3D lattice starts with far more sound than the 2D one).
FluidParticleParameters three_dimensional_box(double dt_fraction) {
  FluidParticleParameters p = testing::small_system(3, 10);
  p.density = DensityForm::summed;
  p.thermal.energy = EnergyEquation::ideal_gas;
  p.thermal.conductivity = 100.0;
  p.thermal.temperature_mode = 0.1;
  p.dumbbell_noise = DumbbellNoise::none;
  p.polymer_stress_scale = 0.4142;
  p.dt = dt_fraction * time_step_limits(p).limit();
  return p;
}

TEST(ThermalModel, ThreeDimensionalBoxConservesAndProducesEntropy) {
  auto fluid = FluidParticles::create(three_dimensional_box(0.5));
  stretch_dumbbells(*fluid);
  const FluidMoments start = fluid->moments();
  EXPECT_EQ(entropy_decreases(*fluid, 300), 0);
  const FluidMoments end = fluid->moments();
  EXPECT_GT(end.entropy, start.entropy);
  EXPECT_LT((end.momentum - start.momentum).norm(), 1e-13);

  std::vector<double> errors;
  for (double fraction : {0.5, 0.25}) {
    auto f = FluidParticles::create(three_dimensional_box(fraction));
    stretch_dumbbells(*f);
    const double energy = f->moments().total_energy;
    const auto steps = static_cast<int>(std::lround(0.05 / f->parameters().dt));
    for (int s = 0; s < steps; ++s) f->step();
    errors.push_back(std::abs(f->moments().total_energy - energy));
  }
  EXPECT_NEAR(std::log2(errors[0] / errors[1]), 2.0, 0.35) << errors[0] << " " << errors[1];
}

}  // namespace
}  // namespace qflow::particles

#pragma once
// Helpers of the particle tests: small systems of about 50 neighbours per particle, and the
// block-averaged standard error of a sampled series (Flyvbjerg and Petersen 1989).
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "particles/fluid.h"

namespace qflow::particles::testing {

// What validate(p) refuses p with, or "" when it accepts it.
inline std::string refusal_of(const FluidParticleParameters& p) {
  try {
    validate(p);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

// n^D particles with r_c chosen for about 50 neighbours inside the cut-off.
inline FluidParticleParameters small_system(int dimension, std::size_t per_side) {
  FluidParticleParameters p;
  p.dimension = dimension;
  p.particles_per_side = per_side;
  const double m = std::pow(static_cast<double>(per_side), dimension);
  p.cutoff = dimension == 2 ? std::sqrt(50.0 / (M_PI * m)) : std::cbrt(50.0 / (4.0 / 3.0 * M_PI * m));
  p.viscous = stated_viscous_coefficients(dimension, 0.01, 0.0);
  p.dt = 0.5 * time_step_limits(p).limit();
  return p;
}

// A Newtonian solvent (no dumbbells) whose stress is viscous rather than configurational:
// C5 = 25 and eta = 1, so that eta gdot dominates the stress of the particle structure
// (which scales with the pressure C5 rho; at the seed paper's C5 = 1386, eta = 0.01 it
// is about a hundred times the viscous stress at gdot = 1).
inline FluidParticleParameters viscous_system(int dimension, std::size_t per_side, double eta = 1.0,
                                              double zeta_b = 0.0) {
  FluidParticleParameters p = small_system(dimension, per_side);
  p.dumbbells = 0;
  p.sound_speed_squared = 25.0;
  p.viscous = stated_viscous_coefficients(dimension, eta, zeta_b);
  p.dt = 0.5 * time_step_limits(p).limit();
  return p;
}

// The seed paper's solvent as sph-shear has it (2D, 2500 particles, r_c = 0.08 L0, C5 = 1386,
// eta_s = 0.01), Newtonian, sheared at gdot with time step dt; the relative pressure with the
// summed density at the given background (PressureForm, fluid.h), or the ideal gas.
inline FluidParticleParameters seed_paper_solvent(double shear_rate, double dt) {
  FluidParticleParameters p;
  p.particles_per_side = 50;
  p.cutoff = 0.08;
  p.dumbbells = 0;
  p.shear_rate = shear_rate;
  p.dt = dt;
  p.viscous = stated_viscous_coefficients(2, 0.01, 0.0);
  return p;
}
inline FluidParticleParameters with_relative_pressure(FluidParticleParameters p, double background) {
  p.pressure = PressureForm::relative;
  p.background_pressure = background;
  p.density = DensityForm::summed;
  return p;
}

// The rms peculiar velocity sqrt(2 K'/M m) (total mass 1) over the second half of a run of
// `steps` steps, sampled every `every` steps: past the jittered lattice's start-up burst.
inline double late_peculiar_velocity_rms(const FluidParticleParameters& p, int steps, int every) {
  auto f = FluidParticles::create(p);
  double sum = 0.0;
  int samples = 0;
  for (int n = 1; n <= steps; ++n) {
    f->step();
    if (2 * n > steps && n % every == 0) {
      sum += 2.0 * f->moments().peculiar_kinetic_energy;
      ++samples;
    }
  }
  return std::sqrt(sum / samples);
}

// A small box of the sph-shear scene for the tests that run qflow (400 particles, r_c = 0.2:
// about 50 neighbours; 0.4 lambda_H at gdot = 2): seconds.
inline const std::string small_sheared_run =
    "run sph-shear --set sph.particles=400 --set sph.cutoff=0.2 --set time.dt=1.0e-3 --set time.steps=400 "
    "--set flow.shear_rate=2.0 --set statistics.discard=0.1 --set statistics.blocks=5 "
    "--set statistics.sample_every=10 --set output.series_every=20 --quiet ";

// Mean and block-averaged standard error of samples cut into `blocks` contiguous blocks.
inline std::pair<double, double> block_mean(const std::vector<double>& samples, std::size_t blocks) {
  const std::size_t per_block = samples.size() / blocks;
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < per_block; ++k) means[b] += samples[b * per_block + k];
    means[b] /= static_cast<double>(per_block);
  }
  double mean = 0.0;
  for (double x : means) mean += x;
  mean /= static_cast<double>(blocks);
  double variance = 0.0;
  for (double x : means) variance += (x - mean) * (x - mean);
  variance /= static_cast<double>(blocks - 1);
  return {mean, std::sqrt(variance / static_cast<double>(blocks))};
}

}  // namespace qflow::particles::testing

#pragma once
// The fluid's initial state (fluid.h, FluidParticles::create): the lattice with its jitter
// (walls.h: wall particles on the exact lattice), v_x = gdot (y - L0/2), Q from equilibrium,
// and the thermal model's initial modes.
#include <algorithm>
#include <array>
#include <cmath>

#include "particles/fluid/particles_of.h"
#include "polymer/ensemble.h"
#include "polymer/noise.h"

namespace qflow::particles {
namespace {

template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::place_on_lattice() {
  const std::size_t n = parameters_.particles_per_side, m = particles();
  const double spacing = box_.length / static_cast<double>(n);
  const polymer::noise::Key key{parameters_.seed, polymer::noise::Stream::particle_placement};
  for (std::size_t i = 0; i < m; ++i) {
    // Walls (walls.h): fluid slots first; wall particles on the exact lattice at their speed.
    const std::array<std::size_t, 3> lattice = walls_.lattice_site(i);
    const int wall = walls_.wall_of(i);
    const double disorder = wall < 0 ? parameters_.placement_disorder : 0.0;
    for (int a = 0; a < D; ++a) {
      const double site = (static_cast<double>(lattice[a]) + 0.5) * spacing;
      const double jitter = polymer::noise::uniform_open01(key, static_cast<std::uint32_t>(i), 0, 0, a) - 0.5;
      r_[a][i] = site + disorder * spacing * jitter;
    }
    if constexpr (Terms::thermal) r_[0][i] += entropy_mode_displacement(r_[0][i]);
    for (int a = 0; a < D; ++a) v_[a][i] = 0.0;
    v_[0][i] = wall < 0 ? streaming_velocity(r_[1][i]) : walls_.speed(wall);
  }
}

template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::mode_wavenumber() const {
  return 2.0 * M_PI * parameters_.thermal.mode_number / box_.length;
}

// The temperature mode theta = 1 + A cos(k x) starts at uniform pressure (the entropy mode,
// no sound): rho proportional to 1/theta = 1 - A cos(k x) + O(A^2), from a lattice site X
// moved to x = X + (A/k) sin(k X) (density 1/(1 + A cos(k X))).
template <int D, class Terms>
inline double FluidParticlesOf<D, Terms>::entropy_mode_displacement(double x) const {
  const double k = mode_wavenumber();
  return parameters_.thermal.temperature_mode / k * std::sin(k * x);
}

// theta_i and N_i of the initial modes (S_i and E_i follow from them at the summed density).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::set_initial_thermal_state() {
  const ThermalParameters& t = parameters_.thermal;
  const double k = mode_wavenumber();
  for (std::size_t i = 0; i < particles(); ++i) {
    const double wave = std::cos(k * r_[0][i]);
    temperature_[i] = 1.0 + t.temperature_mode * wave;
    number_[i] = 1.0 + t.dumbbell_number_mode * wave;
  }
}

template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::draw_equilibrium_dumbbells() {
  const std::size_t m = particles(), total = m * parameters_.dumbbells;
  if (parameters_.dumbbell_noise == DumbbellNoise::none) {  // at rest (fluid.h)
    for (auto& q : q_) std::fill(q.begin(), q.end(), 0.0);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t index = 0; index < total; ++index) {  // index = dumbbell * M + particle
    double q[D];
    // Shared noise: field k starts from one Q_k at every particle, keyed by k alone.
    const std::size_t key = parameters_.dumbbell_noise == DumbbellNoise::shared ? index / m : index;
    polymer::equilibrium_configuration(D, parameters_.spring, parameters_.seed,
                                       static_cast<std::uint32_t>(key), q);
    for (int a = 0; a < D; ++a) q_[a][index] = q[a];
  }
}

}  // namespace
}  // namespace qflow::particles

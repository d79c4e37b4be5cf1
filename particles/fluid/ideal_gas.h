#pragma once
// The thermal model's equation of state per particle: the ideal-gas solvent with dumbbells of
// fluid.h (ThermalParameters, Eq. 4/44):
//   S = m c_v ln theta + m R ln(V/V0) + eps_p N (1 - ln(N d/d0))   (exact form)
//   E = m c_v theta + eps_p N <V_d/kT0>.
#include <cmath>

#include "particles/fluid.h"

namespace qflow::particles {

struct IdealGasParticle {
  double heat_capacity = 0.0;   // m c_v
  double gas_constant = 0.0;    // m R = m C5
  double polymer_energy = 0.0;  // eps_p = C3 m
  double mean_density = 0.0;    // d0 = M

  // The constants of the fluid p, whose particles have mass m.
  static IdealGasParticle of(const FluidParticleParameters& p, double mass) {
    const double gamma = p.thermal.heat_capacity_ratio;
    IdealGasParticle gas;
    gas.heat_capacity = mass * p.sound_speed_squared / (gamma - 1.0);
    gas.gas_constant = mass * p.sound_speed_squared;
    gas.polymer_energy = p.dumbbells > 0 ? p.polymer_stress_scale * mass : 0.0;
    gas.mean_density = static_cast<double>(p.particles());
    return gas;
  }

  double mixing_entropy(double volume, double number) const {
    return number > 0.0 ? polymer_energy * number * (1.0 - std::log(number / (volume * mean_density))) : 0.0;
  }
  double entropy(double theta, double volume, double number) const {
    return heat_capacity * std::log(theta) + gas_constant * std::log(volume * mean_density) +
           mixing_entropy(volume, number);
  }
};

}  // namespace qflow::particles

#include "particles/time_step.h"

#include <algorithm>

#include "particles/fluid.h"
#include "particles/refusal.h"

namespace qflow::particles {

double TimeStepLimits::limit() const { return std::min({sound, viscous, flow, relaxation, conduction, diffusion}); }

std::string TimeStepLimits::binding() const {
  const double l = limit();
  if (l == sound) return "sound speed";
  if (l == viscous) return "viscous diffusion";
  if (l == flow) return "Q advection by the shear rate";
  if (l == conduction) return "heat conduction";
  if (l == diffusion) return "polymer diffusion";
  return "dumbbell relaxation";
}

TimeStepLimits time_step_limits(const FluidParticleParameters& p) {
  const double sound_speed = std::sqrt(p.sound_speed_squared);
  const double rate = std::abs(p.shear_rate);
  TimeStepLimits limits;
  limits.sound = 0.25 * p.cutoff / (sound_speed + rate * p.cutoff);
  const double viscosity = p.viscous.a + p.viscous.b;
  limits.viscous = viscosity > 0.0 ? p.cutoff * p.cutoff / (32.0 * viscosity) : INFINITY;
  limits.flow = rate > 0.0 ? 0.1 / rate : INFINITY;
  limits.relaxation = p.dumbbells > 0 ? 0.1 : INFINITY;
  if (p.thermal.energy == EnergyEquation::ideal_gas) {
    const double gamma = p.thermal.heat_capacity_ratio;
    const double adiabatic_sound_speed = std::sqrt(gamma * p.sound_speed_squared);
    limits.sound = 0.25 * p.cutoff / (adiabatic_sound_speed + rate * p.cutoff);
    const double heat_capacity = p.sound_speed_squared / (gamma - 1.0);  // c_v, rho0 = 1
    const double chi = p.thermal.conductivity / heat_capacity;
    limits.conduction = chi > 0.0 ? p.cutoff * p.cutoff / (32.0 * chi) : INFINITY;
    const double diffusivity = p.thermal.polymer_diffusivity;
    limits.diffusion = diffusivity > 0.0 ? p.cutoff * p.cutoff / (32.0 * diffusivity) : INFINITY;
  }
  return limits;
}

std::optional<std::string> time_step_refusal(const FluidParticleParameters& p) {
  using detail::number;
  const TimeStepLimits limits = time_step_limits(p);
  if (p.dt > 0.0 && p.dt <= limits.limit()) return std::nullopt;
  std::string message = "time step dt = " + number(p.dt) + " lambda_H: must be > 0 and at most " +
                        number(limits.limit()) + " lambda_H (limit set by the " + limits.binding() +
                        "; sound 0.25 r_c/(c_s + |gdot| r_c) = " + number(limits.sound) +
                        ", viscous r_c^2/(32 (a+b)) = " + number(limits.viscous) +
                        ", flow 0.1/|gdot| = " + number(limits.flow) +
                        ", relaxation 0.1 with dumbbells = " + number(limits.relaxation);
  if (p.thermal.energy == EnergyEquation::ideal_gas)
    message += ", conduction r_c^2 rho0 c_v/(32 kappa_T) = " + number(limits.conduction) +
               ", diffusion r_c^2/(32 D_p) = " + number(limits.diffusion);
  return message + ")";
}

}  // namespace qflow::particles

// The fluid's parameters: the counts they imply, and validate(), which refuses what the
// model cannot run (naming the parameter; particles/refusal.h).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "particles/fluid.h"
#include "particles/refusal.h"
#include "particles/time_step.h"

namespace qflow::particles {

std::size_t FluidParticleParameters::particles() const {
  std::size_t m = 1;
  for (int a = 0; a < dimension; ++a) m *= particles_per_side;
  return m;
}

std::size_t FluidParticleParameters::fluid_particles() const {
  return Walls(walls, particles_per_side, dimension, 1.0).fluid_count();
}

double FluidParticleParameters::list_radius() const {
  return std::min((1.0 + skin) * cutoff, 1.0 / 3.0);
}

namespace {

using detail::number;
using detail::refuse;

// The thermal model's parameters (ThermalParameters), and the isothermal system's refusal of
// them: a key of the thermal model set on an isothermal fluid would silently do nothing.
void validate_thermal(const FluidParticleParameters& p) {
  const ThermalParameters& t = p.thermal;
  if (t.energy == EnergyEquation::isothermal) {
    if (t.conductivity != 0.0 || t.polymer_diffusivity != 0.0 || t.fluctuations || t.temperature_mode != 0.0 ||
        t.dumbbell_number_mode != 0.0)
      refuse("conductivity, polymer diffusivity, thermal fluctuations and initial modes need the "
             "non-isothermal model (energy equation ideal_gas)");
    return;
  }
  if (p.density != DensityForm::summed)
    refuse("the non-isothermal model needs the summed density (Eq. 1) every step: its reversible part "
           "then conserves energy and keeps each particle's entropy (set density = summed)");
  if (p.walls.enabled()) refuse("walls are not available in the non-isothermal model (isothermal only)");
  if (!(t.heat_capacity_ratio > 1.0) || !std::isfinite(t.heat_capacity_ratio))
    refuse("heat capacity ratio gamma = c_p/c_v must be > 1, got " + number(t.heat_capacity_ratio));
  if (!(t.conductivity >= 0.0) || !std::isfinite(t.conductivity))
    refuse("conductivity kappa_T must be >= 0, got " + number(t.conductivity));
  if (!(t.polymer_diffusivity >= 0.0) || !std::isfinite(t.polymer_diffusivity))
    refuse("polymer diffusivity D_p must be >= 0, got " + number(t.polymer_diffusivity));
  if ((t.polymer_diffusivity > 0.0 || t.dumbbell_number_mode != 0.0) && p.dumbbells != 1)
    refuse("a varying dumbbell number (polymer diffusion, dumbbell-number mode) is Model B: one Q per "
           "particle (dumbbells = 1), got " + number(p.dumbbells));
  if (!(t.molecules_per_particle > 0.0) || !std::isfinite(t.molecules_per_particle))
    refuse("molecules per particle must be > 0, got " + number(t.molecules_per_particle));
  if (!(std::abs(t.temperature_mode) < 1.0) || !(std::abs(t.dumbbell_number_mode) < 1.0))
    refuse("mode amplitudes must lie in (-1, 1), got temperature " + number(t.temperature_mode) +
           ", dumbbell number " + number(t.dumbbell_number_mode));
  if (t.mode_number < 1) refuse("mode number must be >= 1, got " + number(t.mode_number));
}

}  // namespace

void validate(const FluidParticleParameters& p) {
  if (p.dimension != 2 && p.dimension != 3) refuse("dimension must be 2 or 3, got " + number(p.dimension));
  if (p.particles_per_side < 3) refuse("at least 3 particles per side are needed, got " + number(p.particles_per_side));
  if (static_cast<double>(p.particles()) * std::max<std::size_t>(p.dumbbells, 1) > 4294967295.0)
    refuse("particles x dumbbells must stay below 2^32 (the noise index)");
  if (!(p.cutoff > 0.0) || !(p.cutoff <= 1.0 / 3.0))
    refuse("cutoff r_c = " + number(p.cutoff) + " L0: must be > 0 and at most L0/3 (the nearest image "
           "and the cell stencil need r_c well below half the box)");
  const double ball = p.dimension == 2 ? M_PI * p.cutoff * p.cutoff
                                       : 4.0 / 3.0 * M_PI * p.cutoff * p.cutoff * p.cutoff;
  const double neighbours = ball * static_cast<double>(p.particles());
  if (neighbours < 20.0)
    refuse("cutoff r_c = " + number(p.cutoff) + " L0 holds " + number(neighbours) + " particles of " +
           number(p.particles()) + ": at least 20 are needed (raise the cutoff or the particle count)");
  if (!(p.skin >= 0.0) || !std::isfinite(p.skin)) refuse("skin must be >= 0, got " + number(p.skin));
  if (!(p.placement_disorder >= 0.0) || !(p.placement_disorder < 1.0))
    refuse("placement disorder must be in [0, 1) lattice spacings, got " + number(p.placement_disorder));
  if (!(p.sound_speed_squared > 0.0) || !std::isfinite(p.sound_speed_squared))
    refuse("C5 (squared sound speed) must be positive, got " + number(p.sound_speed_squared));
  if (!(p.background_pressure >= -1.0) || !(p.background_pressure <= 1.0))
    refuse("background pressure must be in [-1, 1] of C5 rho0 (negative: a fluid under tension), got " +
           number(p.background_pressure));
  if (p.pressure == PressureForm::relative && p.thermal.energy != EnergyEquation::isothermal)
    refuse("the relative pressure is for the isothermal model: the thermal model's pressure is its "
           "equation of state, (C5 + C3 N) rho theta (Eq. 50), and a background is not a choice there");
  if (p.pressure == PressureForm::relative && p.density != DensityForm::summed)
    refuse("the relative pressure needs the summed density (Eq. 1): with the evolved density its restoring "
           "force comes from the continuity density alone, stepped as forward Euler by the kicks, and "
           "nothing resists the particles' clumping");
  if (!(p.artificial_stress >= 0.0) || !std::isfinite(p.artificial_stress))
    refuse("artificial stress epsilon must be >= 0 (0: off), got " + number(p.artificial_stress));
  if (p.artificial_stress > 0.0 && p.thermal.energy != EnergyEquation::isothermal)
    refuse("the artificial stress is for the isothermal model: it is a numerical repulsion, not a GENERIC "
           "term, and the thermal model's energy balance has no heat for its work");
  if (p.dumbbell_stress == DumbbellStress::passive && p.thermal.energy != EnergyEquation::isothermal)
    refuse("passive dumbbells are for the isothermal model: the thermal model's springs exchange energy "
           "with the solvent through the stress's work");
  if (!(p.viscous.a >= 0.0) || !(p.viscous.b >= 0.0) || !std::isfinite(p.viscous.a + p.viscous.b))
    refuse("viscous coefficients must be >= 0, got a = " + number(p.viscous.a) + ", b = " + number(p.viscous.b) +
           " (a bulk viscosity above (D+2) eta / D makes a negative)");
  if (!(p.polymer_stress_scale >= 0.0) || !std::isfinite(p.polymer_stress_scale))
    refuse("C3 (polymer stress scale) must be >= 0, got " + number(p.polymer_stress_scale));
  if (!std::isfinite(p.shear_rate)) refuse("shear rate must be finite");
  validate_walls(p.walls, p.particles_per_side, p.cutoff, p.shear_rate, p.placement_disorder);
  validate_thermal(p);
  if (const std::optional<std::string> refusal = time_step_refusal(p)) refuse(*refusal);
}

}  // namespace qflow::particles

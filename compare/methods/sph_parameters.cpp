#include "compare/methods/sph_parameters.h"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "compare/methods/dumbbell_settings.h"
#include "particles/time_step.h"

namespace qflow::compare {
namespace {

using particles::FluidParticleParameters;

// The lattice side n with n^D = M, or 0 if M is not a perfect power.
std::size_t lattice_side(std::uint64_t particles, int dimension) {
  const double root = std::round(std::pow(static_cast<double>(particles), 1.0 / dimension));
  const auto n = static_cast<std::uint64_t>(root);
  std::uint64_t power = 1;
  for (int a = 0; a < dimension; ++a) power *= n;
  return power == particles ? n : 0;
}

// sph.scatter_times: increasing, and within the run (time.steps * time.dt).
void check_scatter_times(const Scene& scene) {
  const auto& times = scene.sph.scatter_times;
  const double end = static_cast<double>(scene.time.steps) * scene.time.dt;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (times[k] > end + 0.5 * scene.time.dt) {
      throw SceneError("scene key 'sph.scatter_times' holds " + std::to_string(times[k]) +
                       ": the run ends at t = time.steps * time.dt = " + std::to_string(end) + " lambda_H");
    }
    if (k > 0 && !(times[k] > times[k - 1])) {
      throw SceneError("scene key 'sph.scatter_times' must increase: " + std::to_string(times[k]) +
                       " follows " + std::to_string(times[k - 1]));
    }
  }
}

// sph.density and sph.dumbbell_noise as the fluid's (the periodic box and the walls alike).
particles::DensityForm density_form(const Scene& scene) {
  return scene.sph.density == SphDensity::evolved ? particles::DensityForm::evolved : particles::DensityForm::summed;
}

// sph.pressure and sph.background_pressure as the fluid's equation of state (PressureForm).
// With it sph.artificial_stress, the repulsion that the fluid adds where Pi is tensile.
void set_pressure(const Scene& scene, FluidParticleParameters& p) {
  const bool relative = scene.sph.pressure == SphPressure::relative;
  p.pressure = relative ? particles::PressureForm::relative : particles::PressureForm::ideal_gas;
  p.background_pressure = relative ? scene.sph.background_pressure : 1.0;
  p.artificial_stress = scene.sph.artificial_stress;
}

particles::DumbbellNoise dumbbell_noise(const Scene& scene) {
  switch (scene.sph.dumbbell_noise) {
    case SphDumbbellNoise::shared: return particles::DumbbellNoise::shared;
    case SphDumbbellNoise::none: return particles::DumbbellNoise::none;
    case SphDumbbellNoise::independent: break;
  }
  return particles::DumbbellNoise::independent;
}

// The sph.energy keys as the fluid's ThermalParameters (the keys are in its reduced units).
particles::ThermalParameters thermal_parameters(const Scene& scene) {
  particles::ThermalParameters t;
  if (scene.sph.energy == SphEnergy::isothermal) return t;
  t.energy = particles::EnergyEquation::ideal_gas;
  t.heat_capacity_ratio = scene.sph.heat_capacity_ratio;
  t.conductivity = scene.sph.conductivity;
  t.polymer_diffusivity = scene.sph.polymer_diffusivity;
  t.fluctuations = scene.sph.thermal_noise;
  t.molecules_per_particle = scene.sph.molecules_per_particle;
  t.temperature_mode = scene.sph.temperature_mode;
  t.dumbbell_number_mode = scene.sph.dumbbell_number_mode;
  t.mode_number = static_cast<int>(scene.sph.mode_number);
  return t;
}

// The dumbbells (polymer::DumbbellSettings, read from the scene by dumbbell_settings.h) in the
// fluid's parameters, which hold the same fields as members of their own.
void set_dumbbells(FluidParticleParameters& p, const polymer::DumbbellSettings& s) {
  p.dimension = s.dimension;
  p.dumbbells = s.dumbbells;
  p.spring = s.spring;
  p.integrator = s.integrator;  // the spring's default unless polymer.integrator says otherwise
  p.dt = s.dt;
  p.seed = s.seed;
}

}  // namespace

// The wavenumber k = 2 pi mode_number / L0 of the initial modes and their observables.
double sph_mode_wavenumber(int mode_number) { return 2.0 * M_PI * mode_number; }

// The scene turned into the fluid's parameters; SceneError for what the model cannot run.
FluidParticleParameters sph_fluid_parameters(const Scene& scene) {
  const int d = scene.dimension;
  FluidParticleParameters p;
  set_dumbbells(p, dumbbell_settings(scene));
  p.particles_per_side = lattice_side(scene.sph.particles, d);
  if (p.particles_per_side == 0) {
    throw SceneError("scene key 'sph.particles' = " + std::to_string(scene.sph.particles) +
                     ": the particles start on a lattice, so M must be a " +
                     (d == 2 ? "square (2500 = 50^2, 40000 = 200^2)" : "cube (32768 = 32^3)"));
  }
  if (scene.flow.type != FlowType::rest && scene.flow.type != FlowType::shear) {
    throw SceneError("scene key 'flow.type': the sph method runs \"rest\" (periodic box) or \"shear\" "
                     "(Lees–Edwards box), or \"startup-couette\" (between walls); elongation and general "
                     "gradients are not periodic flows");
  }
  p.placement_disorder = scene.sph.placement_disorder;
  p.cutoff = scene.sph.cutoff;
  p.dumbbell_gradient = scene.sph.dumbbell_gradient == SphDumbbellGradient::imposed
                            ? particles::DumbbellGradient::imposed
                            : particles::DumbbellGradient::local;
  p.dumbbell_stress = scene.sph.dumbbell_stress == SphDumbbellStress::passive ? particles::DumbbellStress::passive
                                                                              : particles::DumbbellStress::coupled;
  p.dumbbell_noise = dumbbell_noise(scene);
  p.density = density_form(scene);
  p.sound_speed_squared = scene.reduced.c5;
  set_pressure(scene, p);
  const double eta = 0.6 * scene.reduced.c1;  // C1 = 5 eta_s / (3 rho0 L0 v0)
  p.viscous = scene.sph.viscous == SphViscous::paper
                  ? particles::paper_viscous_coefficients(eta)
                  : particles::stated_viscous_coefficients(d, eta, scene.sph.bulk_viscosity * eta);
  if (p.viscous.a < 0.0) {
    throw SceneError("scene key 'sph.bulk_viscosity' = " + std::to_string(scene.sph.bulk_viscosity) +
                     ": at most (D+2)/D = " + std::to_string((d + 2.0) / d) +
                     " (the coefficient a = (D+2) eta/D - zeta_b must stay >= 0)");
  }
  p.polymer_stress_scale = scene.reduced.c3;
  p.thermal = thermal_parameters(scene);
  const bool ideal_gas = p.thermal.energy == particles::EnergyEquation::ideal_gas;
  if (ideal_gas && 2 * scene.sph.mode_number > p.particles_per_side) {
    throw SceneError("scene key 'sph.mode_number' = " + std::to_string(scene.sph.mode_number) +
                     ": the mode's wavelength L0 / mode_number must span at least two lattice spacings, so at "
                     "most " + std::to_string(p.particles_per_side / 2) + " for sph.particles = " +
                     std::to_string(scene.sph.particles));
  }
  p.shear_rate = scene.flow.type == FlowType::shear ? scene.flow.shear_rate : 0.0;

  if (const std::optional<std::string> refusal = particles::time_step_refusal(p))
    throw SceneError("scene key 'time.dt': " + *refusal);
  check_scatter_times(scene);
  try {
    particles::validate(p);
  } catch (const std::invalid_argument& error) {
    throw SceneError(std::string("sph method (keys sph.particles, sph.cutoff, polymer.dumbbells, time.dt") +
                     (ideal_gas ? ", the thermal keys of sph.energy = \"ideal-gas\"" : "") + "): " + error.what());
  }
  return p;
}

particles::StartupCouette sph_startup_couette(const Scene& scene) {
  if (scene.spring().finitely_extensible()) {
    throw SceneError("scene key 'polymer.spring' = \"" + std::string(polymer::to_string(scene.polymer.spring)) +
                     "\": the sph method between walls runs Hookean dumbbells (its references are Oldroyd-B); use "
                     "polymer.spring = \"hookean\", or " + polymer::display_name(scene.polymer.spring) +
                     " springs in the periodic box (flow.type = \"rest\" or \"shear\")");
  }
  // The bins about the nodes k h / J and the one about h/2 hold whole rows symmetrically: an
  // even number of rows per bin.
  if (scene.sph.gap_particles % (2 * scene.sph.bins) != 0) {
    throw SceneError("scene key 'sph.bins' = " + std::to_string(scene.sph.bins) + ": sph.gap_particles = " +
                     std::to_string(scene.sph.gap_particles) + " must be an even multiple of it (an even number "
                     "of lattice rows per bin, so that every bin is centred on its rows)");
  }
  const polymer::DumbbellSettings dumbbells = dumbbell_settings(scene);
  particles::StartupCouette c;
  c.dimension = dumbbells.dimension;
  c.gap_particles = scene.sph.gap_particles;
  c.cutoff_spacings = scene.sph.cutoff_spacings;
  c.weissenberg = scene.couette.weissenberg;
  c.reynolds = scene.couette.reynolds;
  c.beta = scene.couette.beta;
  c.mach = scene.sph.mach;
  c.dumbbells = dumbbells.dumbbells;
  c.seed = dumbbells.seed;
  return c;
}

FluidParticleParameters sph_wall_fluid_parameters(const Scene& scene, const particles::StartupCouette& realisation) {
  FluidParticleParameters p;
  try {
    p = particles::startup_couette_fluid(realisation);
  } catch (const std::invalid_argument& error) {
    throw SceneError(std::string("scene keys 'couette.beta', 'polymer.dumbbells': ") + error.what());
  }
  polymer::DumbbellSettings dumbbells = dumbbell_settings(scene);
  dumbbells.seed = realisation.seed;  // seed + r for realisation r
  set_dumbbells(p, dumbbells);
  if (const std::optional<std::string> refusal = particles::time_step_refusal(p))
    throw SceneError("scene key 'time.dt': the sph method between walls: " + *refusal +
                     "; the limit scales as Re / (beta Wi) times r_c^2 / h^2");
  p.density = density_form(scene);
  set_pressure(scene, p);
  p.dumbbell_noise = dumbbell_noise(scene);
  return p;
}

}  // namespace qflow::compare

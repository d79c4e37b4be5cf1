#include "compare/methods/sph_groups.h"

#include <cmath>

#include "compare/methods/sph_parameters.h"
#include "particles/time_step.h"
#include "particles/viscous.h"

namespace qflow::compare {
namespace {

// The thermal model's constants (reduced units, rho0 = 1): gamma, c_v = C5/(gamma - 1),
// c_p = gamma c_v, kappa_T, D_p, the thermal diffusivities kappa_T/(rho0 c_v) and
// kappa_T/(rho0 c_p), and at the wavenumber k of sph.mode_number the decay rates of the
// linearised modes: kappa_T k^2/(rho0 c_p) of the entropy mode at uniform pressure,
// kappa_T k^2/(rho0 c_v) of a temperature mode at fixed density, D_p k^2 of a dumbbell-number
// mode (MODEL.md section 4).
void add_thermal_groups(const particles::FluidParticles& fluid, std::map<std::string, double>& g) {
  const particles::ThermalParameters& t = fluid.parameters().thermal;
  const double gamma = t.heat_capacity_ratio;
  const double c_v = fluid.parameters().sound_speed_squared / (gamma - 1.0);
  const double c_p = gamma * c_v;
  const double k = sph_mode_wavenumber(t.mode_number);
  g["gamma"] = gamma;
  g["c_v"] = c_v;
  g["c_p"] = c_p;
  g["kappa_T"] = t.conductivity;
  g["D_p"] = t.polymer_diffusivity;
  g["thermal_diffusivity_cv"] = t.conductivity / c_v;
  g["thermal_diffusivity_cp"] = t.conductivity / c_p;
  g["mode_wavenumber"] = k;
  g["entropy_mode_rate"] = t.conductivity * k * k / c_p;
  g["temperature_mode_rate_cv"] = t.conductivity * k * k / c_v;
  g["dumbbell_number_mode_rate"] = t.polymer_diffusivity * k * k;
  g["thermal_noise"] = t.fluctuations ? 1.0 : 0.0;
}

// p_b / (C5 rho0), the pressure the solvent has at rho0: 1 for the seed paper's ideal gas
// P = C5 rho, sph.background_pressure for the relative form P = C5 (rho - rho0) + p_b.
double background_pressure(const particles::FluidParticleParameters& p) {
  return p.pressure == particles::PressureForm::relative ? p.background_pressure : 1.0;
}

// 1 / (nu k^2) at k = 2 pi / L: the decay time of a free shear wave u_x(y) of the box's size,
// nu = eta_s / rho0 (rho0 = 1), the time scale against which the correlation time of the
// observables shear_wave_velocity_cos and _sin compares.
double shear_wave_viscous_time(double eta, double length) {
  const double k = 2.0 * M_PI / length;
  return 1.0 / (eta * k * k);
}

}  // namespace

double sound_speed(const particles::FluidParticleParameters& p) {
  const bool thermal = p.thermal.energy == particles::EnergyEquation::ideal_gas;
  return std::sqrt(p.sound_speed_squared * (thermal ? p.thermal.heat_capacity_ratio : 1.0));
}

std::map<std::string, double> sph_groups(const Scene& scene, const particles::FluidParticles& fluid) {
  const auto& p = fluid.parameters();
  const bool thermal = p.thermal.energy == particles::EnergyEquation::ideal_gas;
  const int d = scene.dimension;
  const double eta = particles::shear_viscosity(d, p.viscous);
  const double rate = p.shear_rate;
  const double ball = d == 2 ? M_PI * p.cutoff * p.cutoff : 4.0 / 3.0 * M_PI * std::pow(p.cutoff, 3);
  std::map<std::string, double> g{
      {"Wi", scene.weissenberg()},
      {"C1", scene.reduced.c1}, {"C2", scene.reduced.c2}, {"C3", scene.reduced.c3},
      {"C4", scene.reduced.c4}, {"C5", scene.reduced.c5},
      {"dimension", static_cast<double>(d)},
      {"Reynolds", std::abs(rate) / eta},           // rho0 gdot L0^2 / eta (box)
      {"Mach", 0.5 * std::abs(rate) / sound_speed(p)},  // largest speed gdot L0/2 over c_s
      {"viscous_a", p.viscous.a}, {"viscous_b", p.viscous.b},
      {"shear_viscosity", eta}, {"bulk_viscosity", particles::bulk_viscosity(d, p.viscous)},
      {"viscous_paper_5_3", scene.sph.viscous == SphViscous::paper ? 1.0 : 0.0},
      {"dumbbell_gradient_imposed", scene.sph.dumbbell_gradient == SphDumbbellGradient::imposed ? 1.0 : 0.0},
      {"dumbbell_noise_shared", scene.sph.dumbbell_noise == SphDumbbellNoise::shared ? 1.0 : 0.0},
      {"dumbbell_noise_none", scene.sph.dumbbell_noise == SphDumbbellNoise::none ? 1.0 : 0.0},
      {"particles", static_cast<double>(fluid.fluid_particles())},
      {"background_pressure", background_pressure(p)},
      {"shear_wave_viscous_time", shear_wave_viscous_time(eta, fluid.box().length)},
      {"neighbours", ball * static_cast<double>(fluid.particles())},
      {"dt_limit", particles::time_step_limits(p).limit()},
      {"dumbbells_per_particle", static_cast<double>(p.dumbbells)}};
  if (p.spring.finitely_extensible()) g["b"] = p.spring.b;
  if (thermal) add_thermal_groups(fluid, g);
  return g;
}

}  // namespace qflow::compare

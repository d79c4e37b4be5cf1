// The `sph` method: the seed paper's fluid-particle model (MODEL.md section 5; particles/fluid.h)
// driven by a scene, isothermal or (sph.energy = "ideal-gas") the non-isothermal GENERIC model
// of MODEL.md sections 3-4, with Hookean or FENE dumbbells. Everything is in the reduced units
// of MODEL.md section 5: the solvent enters through C1 (eta_s = 3 C1 / 5 in rho0 L0 v0) and C5
// (P_s = C5 rho theta), the polymer through C3 (stress scale) and C2 (Q in L0 = C2 Q in
// sqrt(kT/H)); the thermal keys are reduced already (temperatures in T0).
// Observables carry the names of the ensemble method (extra stress, tension positive,
// tau = C3 (<Q f(Q)> - I) averaged over particles and dumbbells, <Q f(Q)> = <QQ> for Hookean
// springs; the thermal model's C3 rho_i N_i (<f(Q) QQ>_i - theta_i I)), plus the total
// momentum and kinetic energy of the particles, the rms peculiar velocity
// |v - gdot (y - L0/2) e_x| and the particle-to-particle spread of the shear rate
// (grad v)_yx of Eq. 28 that advects Q; with the thermal model also the box's temperature,
// entropy, energies and dumbbell number (FluidMoments) and the heating rate; the
// window-averaged v_x profile in y; snapshots for ParaView; exact checkpoints.
#include "compare/methods/sph_method.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "compare/methods/couette_methods.h"
#include "compare/resources.h"
#include "particles/fluid.h"
#include "polymer/references.h"

namespace qflow::compare {
namespace {

using particles::FluidParticles;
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

// The wavenumber k = 2 pi mode_number / L0 of the initial modes and their observables.
double mode_wavenumber(int mode_number) { return 2.0 * M_PI * mode_number; }

// The scene turned into the fluid's parameters; SceneError for what the model cannot run.
FluidParticleParameters fluid_parameters(const Scene& scene) {
  const int d = scene.dimension;
  FluidParticleParameters p;
  p.dimension = d;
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
  p.dumbbell_noise = dumbbell_noise(scene);
  p.density = density_form(scene);
  p.sound_speed_squared = scene.reduced.c5;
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
  p.spring = scene.spring();
  p.thermal = thermal_parameters(scene);
  const bool ideal_gas = p.thermal.energy == particles::EnergyEquation::ideal_gas;
  if (ideal_gas && 2 * scene.sph.mode_number > p.particles_per_side) {
    throw SceneError("scene key 'sph.mode_number' = " + std::to_string(scene.sph.mode_number) +
                     ": the mode's wavelength L0 / mode_number must span at least two lattice spacings, so at "
                     "most " + std::to_string(p.particles_per_side / 2) + " for sph.particles = " +
                     std::to_string(scene.sph.particles));
  }
  p.dumbbells = scene.polymer.dumbbells;
  p.integrator = scene.integrator();  // the spring's default unless polymer.integrator says otherwise
  p.shear_rate = scene.flow.type == FlowType::shear ? scene.flow.shear_rate : 0.0;
  p.dt = scene.time.dt;
  p.seed = scene.seed;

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

// A fluid's whole state (FluidCheckpoint) in a checkpoint group: its arrays under "arrays",
// the counters and the list bookkeeping as attributes; and the fluid restored from one.
void write_fluid_checkpoint(const hdf5::Group& group, const FluidParticles& fluid) {
  const particles::FluidCheckpoint c = fluid.checkpoint();
  const hdf5::Group arrays = group.group("arrays");
  for (const auto& [name, values] : c.arrays) arrays.write(name, values);
  group.attribute("step", static_cast<std::int64_t>(c.steps));
  group.attribute("list_builds", static_cast<std::int64_t>(c.list_builds));
  group.attribute("lees_edwards_offset", c.offset);
  group.attribute("time_since_list_build", c.time_since_build);
  group.attribute("list_radius", c.list_radius);
}

void restore_fluid_checkpoint(const hdf5::Group& group, FluidParticles& fluid) {
  particles::FluidCheckpoint c;
  const hdf5::Group arrays = group.open("arrays");
  for (const auto& [name, unused] : fluid.checkpoint().arrays) c.arrays[name] = arrays.read_doubles(name);
  c.steps = static_cast<std::uint64_t>(group.read_int64_attribute("step"));
  c.list_builds = static_cast<std::uint64_t>(group.read_int64_attribute("list_builds"));
  c.offset = group.read_double_attribute("lees_edwards_offset");
  c.time_since_build = group.read_double_attribute("time_since_list_build");
  c.list_radius = group.read_double_attribute("list_radius");
  fluid.restore(c);
}

class SphMethod final : public Method {
 public:
  SphMethod(const Scene& scene, const FluidParticleParameters& p)
      : scene_(scene), shear_(scene.flow.type == FlowType::shear),
        thermal_(p.thermal.energy == particles::EnergyEquation::ideal_gas),
        q2_equilibrium_(p.spring.law == polymer::SpringLaw::hookean
                            ? static_cast<double>(scene.dimension)
                            : polymer::reference::fene_equilibrium_q2(scene.dimension, p.spring.b)),
        fluid_(FluidParticles::create(p)) {
    if (shear_ && scene.flow.shear_rate == 0.0) {
      throw SceneError("scene key 'flow.shear_rate' = 0: eta_p and psi1 need a non-zero shear rate "
                       "(use flow.type = \"rest\" for equilibrium)");
    }
    names_ = shear_ ? std::vector<std::string>{"tau_xy", "n1", "eta_p", "psi1", "q2", "q2_ratio"}
                    : std::vector<std::string>{"tau_xy", "n1", "q2", "q2_ratio"};
    polymer_count_ = names_.size();
    for (const char* name : {"momentum_x", "momentum_y", "kinetic_energy", "peculiar_velocity_rms", "shear_rate_spread"})
      names_.push_back(name);
    if (thermal_) {
      for (const char* name : {"temperature_mean", "temperature_variance", "temperature_mode", "entropy",
                               "internal_energy", "total_energy", "dumbbell_number", "dumbbell_number_mode",
                               "heating_rate"})
        names_.push_back(name);
    }
    kappa_(0, 1) = shear_ ? scene.flow.shear_rate : 0.0;  // kappa = (grad v)^T, v_x = gdot y
    record_scatters();
  }

  void step() override {
    fluid_->step();
    accumulate_profile();
    record_scatters();
  }
  std::uint64_t steps_taken() const override { return fluid_->steps_taken(); }
  double time() const override { return fluid_->time(); }
  const std::vector<std::string>& observable_names() const override { return names_; }

  void observe(std::vector<double>& values) const override {
    const particles::FluidMoments m = fluid_->moments();
    finite_ = m.finite;
    values = polymer_values(m.conformation, thermal_ ? thermal_kramers(m) : kramers_average(m.conformation));
    values.push_back(m.momentum[0]);
    values.push_back(m.momentum[1]);
    values.push_back(m.kinetic_energy);
    values.push_back(std::sqrt(2.0 * m.peculiar_kinetic_energy));  // total mass rho0 L0^D = 1
    values.push_back(m.shear_gradient_spread);
    if (thermal_) {
      values.insert(values.end(), {m.mean_temperature, m.temperature_variance, m.temperature_mode, m.entropy,
                                   m.internal_energy, m.total_energy, m.dumbbell_number, m.dumbbell_number_mode,
                                   heating_rate(m.internal_energy)});
    }
  }

  std::optional<double> steady_reference(std::size_t k) const override { return reference(k, std::nullopt); }
  std::optional<double> reference_at(std::size_t k, double t) const override { return reference(k, t); }

  std::optional<std::string> instability() const override {
    if (!finite_) return std::string("non-finite particle state (NaN or overflow): time step too large?");
    return std::nullopt;
  }

  // M N_d independent dumbbells (each particle's own noise), tau_xy their mean C3 <Q_x Q_y>:
  // V / kT = M N_d / C3 (green_kubo.h). Shared noise correlates the particles' dumbbells, and
  // the thermal model weights them by rho_i N_i theta_i: no such factor.
  std::optional<double> stress_fluctuation_factor() const override {
    if (thermal_ || scene_.sph.dumbbell_noise != SphDumbbellNoise::independent) return std::nullopt;
    return static_cast<double>(fluid_->fluid_particles() * fluid_->parameters().dumbbells) / scene_.reduced.c3;
  }

  std::map<std::string, double> groups() const override {
    const auto& p = fluid_->parameters();
    const int d = scene_.dimension;
    const double eta = particles::shear_viscosity(d, p.viscous);
    // The isothermal sound speed sqrt(C5), the adiabatic sqrt(gamma C5) of the thermal model.
    const double sound_speed = std::sqrt(p.sound_speed_squared * (thermal_ ? p.thermal.heat_capacity_ratio : 1.0));
    const double rate = p.shear_rate;
    const double ball = d == 2 ? M_PI * p.cutoff * p.cutoff : 4.0 / 3.0 * M_PI * std::pow(p.cutoff, 3);
    std::map<std::string, double> g{
        {"Wi", scene_.weissenberg()},
        {"C1", scene_.reduced.c1}, {"C2", scene_.reduced.c2}, {"C3", scene_.reduced.c3},
        {"C4", scene_.reduced.c4}, {"C5", scene_.reduced.c5},
        {"dimension", static_cast<double>(d)},
        {"Reynolds", std::abs(rate) / eta},           // rho0 gdot L0^2 / eta (box)
        {"Mach", 0.5 * std::abs(rate) / sound_speed},  // largest speed gdot L0/2 over c_s
        {"viscous_a", p.viscous.a}, {"viscous_b", p.viscous.b},
        {"shear_viscosity", eta}, {"bulk_viscosity", particles::bulk_viscosity(d, p.viscous)},
        {"viscous_paper_5_3", scene_.sph.viscous == SphViscous::paper ? 1.0 : 0.0},
        {"dumbbell_gradient_imposed", scene_.sph.dumbbell_gradient == SphDumbbellGradient::imposed ? 1.0 : 0.0},
        {"dumbbell_noise_shared", scene_.sph.dumbbell_noise == SphDumbbellNoise::shared ? 1.0 : 0.0},
        {"neighbours", ball * static_cast<double>(fluid_->particles())},
        {"dt_limit", particles::time_step_limits(p).limit()},
        {"dumbbells_per_particle", static_cast<double>(p.dumbbells)}};
    if (p.spring.law == polymer::SpringLaw::fene) g["b"] = p.spring.b;
    if (thermal_) add_thermal_groups(g);
    return g;
  }

  // The thermal model's constants (reduced units, rho0 = 1): gamma, c_v = C5/(gamma - 1),
  // c_p = gamma c_v, kappa_T, D_p, the thermal diffusivities kappa_T/(rho0 c_v) and
  // kappa_T/(rho0 c_p), and at the wavenumber k of sph.mode_number the decay rates of the
  // linearised modes: kappa_T k^2/(rho0 c_p) of the entropy mode at uniform pressure,
  // kappa_T k^2/(rho0 c_v) of a temperature mode at fixed density, D_p k^2 of a dumbbell-number
  // mode (MODEL.md section 4).
  void add_thermal_groups(std::map<std::string, double>& g) const {
    const particles::ThermalParameters& t = fluid_->parameters().thermal;
    const double gamma = t.heat_capacity_ratio;
    const double c_v = fluid_->parameters().sound_speed_squared / (gamma - 1.0);
    const double c_p = gamma * c_v;
    const double k = mode_wavenumber(t.mode_number);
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

  // The particles and the window-averaged velocity profile (profile_y, profile_v_x and its
  // exact reference profile_v_x_reference, over profile_samples samples).
  void write_state(const hdf5::Group& group) const override {
    write_particles(group);
    const std::vector<Profile> profile = profiles();
    if (profile.empty()) return;
    group.write("profile_y", profile[0].position);
    group.write("profile_v_x", profile[0].value);
    group.write("profile_v_x_reference", profile[0].reference);
    group.attribute("profile_samples", static_cast<std::int64_t>(profile_samples_));
    write_scatters(group);
  }

  // The scatters recorded so far: group q_scatter with time (n) and q_x, q_y (n x points).
  void write_scatters(const hdf5::Group& group) const {
    if (scatters_.empty()) return;
    const hdf5::Group out = group.group("q_scatter");
    std::vector<double> time, qx, qy;
    for (const auto& s : scatters_) {
      time.push_back(s.time);
      qx.insert(qx.end(), s.x.begin(), s.x.end());
      qy.insert(qy.end(), s.y.begin(), s.y.end());
    }
    const std::size_t points = scatters_.front().x.size();
    out.write("time", time);
    out.write("q_x", qx, scatters_.size(), points);
    out.write("q_y", qy, scatters_.size(), points);
    out.attribute("units", std::string("Q in sqrt(kT/H), one row per time, one column per particle * dumbbells + "
                                       "dumbbell; multiply by C2 for L0"));
  }

  void write_particles(const hdf5::Group& group) const {
    const std::size_t m = fluid_->particles(), nd = fluid_->parameters().dumbbells;
    const int d = scene_.dimension;
    std::vector<double> r(m * d), v(m * d), rho(m), q(m * nd * d);
    for (std::size_t i = 0; i < m; ++i) {
      rho[i] = fluid_->density(i);
      for (int a = 0; a < d; ++a) {
        r[i * d + a] = fluid_->position(i, a);
        v[i * d + a] = fluid_->velocity(i, a);
      }
      for (std::size_t k = 0; k < nd; ++k)
        for (int a = 0; a < d; ++a) q[(i * nd + k) * d + a] = fluid_->elongation(i, k, a);
    }
    group.write("position", r, m, d);
    group.write("velocity", v, m, d);
    group.write("density", rho);
    group.write("q", q, m * nd, d);
    if (thermal_) write_thermal_fields(group);
    group.attribute("units", std::string("reduced: position in L0, velocity in L0/lambda_H, density in rho0"));
    group.attribute("q_units", std::string("sqrt(kT/H), row (particle * dumbbells + dumbbell); multiply by C2 for L0"));
    group.attribute("lees_edwards_offset", fluid_->box().offset);
    group.attribute("step", static_cast<std::int64_t>(fluid_->steps_taken()));
    group.attribute("time", fluid_->time());
  }

  // The thermal model's per-particle state (particles/fluid.h): theta_i in T0, S_i of Eq. 4/44
  // in rho0 v0^2 L0^D / T0, E_i in rho0 v0^2 L0^D, N_i relative to the mean.
  void write_thermal_fields(const hdf5::Group& group) const {
    const std::size_t m = fluid_->particles();
    std::vector<double> theta(m), entropy(m), energy(m), number(m);
    for (std::size_t i = 0; i < m; ++i) {
      theta[i] = fluid_->temperature(i);
      entropy[i] = fluid_->entropy(i);
      energy[i] = fluid_->internal_energy(i);
      number[i] = fluid_->dumbbell_number(i);
    }
    group.write("temperature", theta);
    group.write("entropy", entropy);
    group.write("internal_energy", energy);
    group.write("dumbbell_number", number);
  }

  // The window-averaged v_x in profile_bins slabs of y against the imposed gdot (y - L0/2).
  // Particle statistics of the final state, each with its standard error from the spread over
  // 8 slabs of y (0.125 L0 each, beyond the kernel's reach r_c, so nearly independent); only
  // with dumbbells:
  //   polymer_force_rms          rms over the fluid particles of the polymer part of the pair
  //                              force per unit mass, |f_i| / m (the discrete stress divergence,
  //                              particles/fluid.h)
  //   tau_xy_particle_variance   variance over the particles of tau_xy,i / C3, the average over
  //                              its N_d dumbbells; for independent dumbbells of conformation A
  //                              it is Var(Q_x Q_y) / N_d = (A_xx A_yy + A_xy^2) / N_d (MODEL.md
  //                              section 6), the reference at the imposed flow (independent noise)
  std::vector<ObservableResult> run_observables() const override {
    const std::size_t nd = fluid_->parameters().dumbbells;
    if (nd == 0) return {};
    const std::vector<Eigen::Vector3d> force = fluid_->polymer_forces();
    const double mass = 1.0 / static_cast<double>(fluid_->particles());
    std::vector<double> force2(force.size()), stress(force.size());
    for (std::size_t i = 0; i < force.size(); ++i) {
      force2[i] = force[i].squaredNorm() / (mass * mass);
      stress[i] = fluid_->particle_polymer_stress(i)(0, 1) / scene_.reduced.c3;
    }
    const auto [mean_force2, mean_force2_se] = slab_average(force2);
    const double mean_stress = slab_average(stress).first;
    for (double& x : stress) x = (x - mean_stress) * (x - mean_stress);
    const auto [variance, variance_se] = slab_average(stress);
    std::optional<double> variance_reference;
    if (scene_.sph.dumbbell_noise == SphDumbbellNoise::independent &&
        fluid_->parameters().spring.law == polymer::SpringLaw::hookean) {
      const Eigen::Matrix3d a = polymer::reference::hookean_conformation(scene_.dimension, kappa_, time());
      variance_reference = (a(0, 0) * a(1, 1) + a(0, 1) * a(0, 1)) / static_cast<double>(nd);
    }
    const double rms = std::sqrt(mean_force2);
    return {{"polymer_force_rms", rms, 0.5 * mean_force2_se / rms, std::nullopt},
            {"tau_xy_particle_variance", variance, variance_se, variance_reference}};
  }

  // Mean over the fluid particles of a per-particle quantity, and its standard error from the
  // means of 8 slabs of y.
  std::pair<double, double> slab_average(const std::vector<double>& per_particle) const {
    constexpr std::size_t slabs = 8;
    std::vector<double> sum(slabs, 0.0), count(slabs, 0.0);
    for (std::size_t i = 0; i < per_particle.size(); ++i) {
      const double y = fluid_->position(i, 1) / fluid_->box().length;
      const std::size_t slab = std::min(slabs - 1, static_cast<std::size_t>(y * slabs));
      sum[slab] += per_particle[i];
      count[slab] += 1.0;
    }
    double total = 0.0, means = 0.0, squares = 0.0;
    for (std::size_t s = 0; s < slabs; ++s) {
      const double mean = sum[s] / std::max(1.0, count[s]);
      total += sum[s], means += mean, squares += mean * mean;
    }
    const double spread2 = std::max(0.0, (squares - means * means / slabs) / (slabs - 1.0));
    return {total / static_cast<double>(per_particle.size()), std::sqrt(spread2 / slabs)};
  }

  std::vector<Profile> profiles() const override {
    if (profile_samples_ == 0) return {};
    Profile profile{"v_x", fluid_->time(), {}, {}, {}};
    for (std::size_t b = 0; b < profile_bins; ++b) {
      const double y = (static_cast<double>(b) + 0.5) / static_cast<double>(profile_bins);
      profile.position.push_back(y);
      profile.value.push_back(profile_sum_[b] / static_cast<double>(profile_samples_));
      profile.reference.push_back(fluid_->parameters().shear_rate * (y - 0.5));
    }
    return {profile};
  }

  std::vector<Scatter> scatters() const override { return scatters_; }

  // Positions, velocities and Q of every particle, as ParaView reads them (xdmf_grid: the
  // XDMF description of the datasets, with @FILE@ standing for the snapshot's file).
  bool has_snapshots() const override { return true; }
  void write_snapshot(const hdf5::Group& group) const override {
    write_particles(group);
    const std::size_t m = fluid_->particles(), nd = fluid_->parameters().dumbbells;
    const int d = scene_.dimension;
    const std::string points = std::to_string(m);
    auto item = [&](const std::string& name, int columns) {  // an m x columns dataset (m for 1)
      const std::string shape = points + (columns == 1 ? "" : " " + std::to_string(columns));
      return "<DataItem Dimensions=\"" + shape + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" +
             "@FILE@:@GROUP@/" + name + "</DataItem>";
    };
    auto attribute = [&](const std::string& name, const std::string& type, int columns) {
      return "<Attribute Name=\"" + name + "\" AttributeType=\"" + type + "\" Center=\"Node\">" +
             item(name, columns) + "</Attribute>";
    };
    std::string grid = "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + points +
                       "\" NodesPerElement=\"1\"/>" +
                       "<Geometry GeometryType=\"" + (d == 2 ? "XY" : "XYZ") + "\">" + item("position", d) +
                       "</Geometry>" + attribute("velocity", "Vector", d) + attribute("density", "Scalar", 1);
    if (nd == 1) grid += attribute("q", "Vector", d);  // one Q per particle (Model B)
    if (thermal_)
      for (const char* name : {"temperature", "entropy", "internal_energy", "dumbbell_number"})
        grid += attribute(name, "Scalar", 1);
    group.attribute("xdmf_grid", grid);
  }

  // Checkpoints: the fluid's whole state (FluidCheckpoint) and the profile accumulated so far.
  bool can_checkpoint() const override { return true; }
  void write_checkpoint(const hdf5::Group& group) const override {
    write_fluid_checkpoint(group, *fluid_);
    group.write("profile_sum", profile_sum_);
    group.attribute("profile_samples", static_cast<std::int64_t>(profile_samples_));
    group.attribute("scatters_recorded", static_cast<std::int64_t>(scatters_.size()));
    write_scatters(group);
    if (thermal_) {
      group.attribute("heating_observed", static_cast<std::int64_t>(heating_.observed ? 1 : 0));
      group.attribute("heating_time", heating_.time);
      group.attribute("heating_internal_energy", heating_.internal_energy);
      group.attribute("heating_rate", heating_.rate);
    }
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    restore_fluid_checkpoint(group, *fluid_);
    profile_sum_ = group.read_doubles("profile_sum");
    profile_samples_ = static_cast<std::uint64_t>(group.read_int64_attribute("profile_samples"));
    restore_scatters(group);
    if (thermal_) {
      heating_.observed = group.read_int64_attribute("heating_observed") != 0;
      heating_.time = group.read_double_attribute("heating_time");
      heating_.internal_energy = group.read_double_attribute("heating_internal_energy");
      heating_.rate = group.read_double_attribute("heating_rate");
    }
  }

 private:
  static constexpr std::size_t profile_bins = 20;

  // Adds the velocity profile at every sample of the averaging window (statistics.discard,
  // statistics.sample_every), the same instants the runner averages the observables at.
  void accumulate_profile() {
    if (fluid_->steps_taken() % scene_.statistics.sample_every != 0) return;
    if (fluid_->time() <= scene_.statistics.discard + 1e-12 * scene_.time.dt) return;
    const std::vector<double> profile = fluid_->velocity_profile(profile_bins);
    for (std::size_t b = 0; b < profile_bins; ++b) profile_sum_[b] += profile[b];
    ++profile_samples_;
  }

  // Q_x, Q_y of every particle (and dumbbell) at each of sph.scatter_times, at the step
  // nearest to it, with the exact Hookean start-up covariance then (MODEL.md section 6).
  void record_scatters() {
    const auto& times = scene_.sph.scatter_times;
    while (scatters_.size() < times.size() && fluid_->time() >= times[scatters_.size()] - 0.5 * scene_.time.dt) {
      const std::size_t m = fluid_->particles(), nd = fluid_->parameters().dumbbells;
      Scatter s{"q", fluid_->time(), {}, {}, exact_covariance(fluid_->time())};
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t k = 0; k < nd; ++k) {
          s.x.push_back(fluid_->elongation(i, k, 0));
          s.y.push_back(fluid_->elongation(i, k, 1));
        }
      scatters_.push_back(std::move(s));
    }
  }

  // (xx, xy, yy) of the exact Hookean <QQ>(t) in kT/H, started from equilibrium at t = 0 (0
  // without Q noise); none for FENE springs.
  std::vector<double> exact_covariance(double t) const {
    if (scene_.sph.dumbbell_noise == SphDumbbellNoise::none) return {0.0, 0.0, 0.0};
    if (fluid_->parameters().spring.law != polymer::SpringLaw::hookean) return {};
    const Eigen::Matrix3d a = polymer::reference::hookean_conformation(scene_.dimension, kappa_, t);
    return {a(0, 0), a(0, 1), a(1, 1)};
  }

  // The scatters of a checkpoint: the first scatters_recorded times, with their exact covariance.
  void restore_scatters(const hdf5::Group& group) {
    scatters_.clear();
    if (group.read_int64_attribute("scatters_recorded") == 0) return;
    const hdf5::Group in = group.open("q_scatter");
    const std::vector<double> time = in.read_doubles("time"), qx = in.read_doubles("q_x"), qy = in.read_doubles("q_y");
    const std::size_t points = qx.size() / time.size();
    for (std::size_t n = 0; n < time.size(); ++n) {
      const auto row = static_cast<std::ptrdiff_t>(n * points), end = row + static_cast<std::ptrdiff_t>(points);
      scatters_.push_back({"q", time[n], {qx.begin() + row, qx.begin() + end}, {qy.begin() + row, qy.begin() + end},
                           exact_covariance(time[n])});
    }
  }

  // tau_xy, n1, [eta_p, psi1,] q2, q2_ratio from the conformation <QQ> and the Kramers average
  // <Q f(Q)> (kT/H): tau = C3 (<Q f(Q)> - I), q2 = C2^2 tr <QQ>, q2_ratio = tr <QQ> / <Q^2>_eq.
  std::vector<double> polymer_values(const Eigen::Matrix3d& conformation, const Eigen::Matrix3d& kramers) const {
    const double c3 = scene_.reduced.c3, c2 = scene_.reduced.c2, rate = scene_.flow.shear_rate;
    const double tau_xy = c3 * kramers(0, 1);
    const double n1 = c3 * (kramers(0, 0) - kramers(1, 1));
    const double trace = conformation.trace();
    std::vector<double> values{tau_xy, n1};
    if (shear_) {
      values.push_back(tau_xy / rate);
      values.push_back(n1 / (rate * rate));
    }
    values.push_back(c2 * c2 * trace);
    values.push_back(trace / q2_equilibrium_);
    return values;
  }

  // The thermal model's extra stress, C3 rho_i N_i (<f(Q) QQ>_i - theta_i I) averaged over the
  // particles (particles/fluid.h), as the <Q f(Q)> that gives it through tau = C3 (<Q f(Q)> - I).
  Eigen::Matrix3d thermal_kramers(const particles::FluidMoments& m) const {
    const double c3 = scene_.reduced.c3;
    if (c3 == 0.0) return kramers_average(m.conformation);
    return m.extra_stress / c3 + Eigen::Matrix3d::Identity();
  }

  // <Q f(Q)> over the fluid particles and their dumbbells (kT/H; MODEL.md section 2): the
  // conformation itself for Hookean springs, the average of Q Q / (1 - Q^2/b) for FENE ones.
  Eigen::Matrix3d kramers_average(const Eigen::Matrix3d& conformation) const {
    const polymer::Spring spring = fluid_->parameters().spring;
    const std::size_t m = fluid_->fluid_particles(), nd = fluid_->parameters().dumbbells;
    if (spring.law == polymer::SpringLaw::hookean || m * nd == 0) return conformation;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t k = 0; k < nd; ++k) {
        Eigen::Vector3d q = Eigen::Vector3d::Zero();
        for (int a = 0; a < scene_.dimension; ++a) q[a] = fluid_->elongation(i, k, a);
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
  double heating_rate(double internal_energy) const {
    const double t = fluid_->time();
    if (heating_.observed && t > heating_.time) {
      heating_.rate = (internal_energy - heating_.internal_energy) / (t - heating_.time);
    }
    heating_.observed = true;
    heating_.time = t;
    heating_.internal_energy = internal_energy;
    return heating_.rate;
  }

  // Exact Hookean values (MODEL.md section 6): steady (t = nullopt) or start-up from
  // equilibrium at time t; FENE springs have exact values only at rest; without Q noise every
  // Q stays at its start Q = 0; y-momentum is conserved at its initial value 0.
  std::optional<double> reference(std::size_t k, std::optional<double> t) const {
    const std::size_t polymer_count = polymer_count_;
    if (k == polymer_count + 1) return 0.0;
    if (k >= polymer_count) return std::nullopt;
    if (scene_.sph.dumbbell_noise == SphDumbbellNoise::none) {
      const Eigen::Matrix3d rest = Eigen::Matrix3d::Zero();  // Q = 0 at the start stays 0 (fluid.h)
      return polymer_values(rest, rest)[k];
    }
    if (fluid_->parameters().spring.law != polymer::SpringLaw::hookean) {
      if (shear_) return std::nullopt;
      // At rest the exact FENE equilibrium: <Q f(Q)> = I, <Q^2> = D b / (b + D + 2).
      const int d = scene_.dimension;
      Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), kramers = Eigen::Matrix3d::Zero();
      a.topLeftCorner(d, d) = Eigen::MatrixXd::Identity(d, d) * (q2_equilibrium_ / d);
      kramers.topLeftCorner(d, d) = Eigen::MatrixXd::Identity(d, d);
      return polymer_values(a, kramers)[k];
    }
    const Eigen::Matrix3d a = polymer::reference::hookean_conformation(scene_.dimension, kappa_, t);
    return polymer_values(a, a)[k];  // Hookean: <Q f(Q)> = <QQ>
  }

  Scene scene_;
  bool shear_;
  bool thermal_;            // sph.energy = "ideal-gas"
  double q2_equilibrium_;   // <Q^2>_eq in kT/H: D (Hookean) or D b / (b + D + 2) (FENE)
  Eigen::Matrix3d kappa_ = Eigen::Matrix3d::Zero();
  std::vector<std::string> names_;
  std::size_t polymer_count_ = 0;  // observables before momentum_x
  std::unique_ptr<FluidParticles> fluid_;
  std::vector<double> profile_sum_ = std::vector<double>(profile_bins, 0.0);
  std::uint64_t profile_samples_ = 0;
  std::vector<Scatter> scatters_;  // one per sph.scatter_times reached so far
  mutable bool finite_ = true;
  struct Heating {          // the previous observation, for heating_rate
    bool observed = false;
    double time = 0.0, internal_energy = 0.0, rate = 0.0;
  };
  mutable Heating heating_;
};

// ---- Start-up Couette flow between walls (flow.type = "startup-couette"; particles/walls.h) ----
// The [couette] groups (Wi, Re, beta) with sph.gap_particles, sph.cutoff_spacings and sph.mach
// make the fluid (particles::startup_couette_fluid, whose comment gives the units; sph.density
// and sph.dumbbell_noise as in the periodic box, the stated viscous coefficients);
// couette.realisations independent fluids (seeds seed + r) are sampled in the flow's units
// (y in h, t in lambda_H, u in U, stresses in eta_0 U/h) on sph.bins bins across the gap and
// run through the grid methods' CouetteMethod (couette_methods.h): the same observables,
// exact references, run observables, profiles and records.

particles::StartupCouette couette_setup(const Scene& scene) {
  if (scene.polymer.spring != polymer::SpringLaw::hookean) {
    throw SceneError("scene key 'polymer.spring' = \"fene\": the sph method between walls runs Hookean dumbbells "
                     "(its references are Oldroyd-B); use polymer.spring = \"hookean\", or FENE in the periodic "
                     "box (flow.type = \"rest\" or \"shear\")");
  }
  // The bins about the nodes k h / J and the one about h/2 hold whole rows symmetrically: an
  // even number of rows per bin.
  if (scene.sph.gap_particles % (2 * scene.sph.bins) != 0) {
    throw SceneError("scene key 'sph.bins' = " + std::to_string(scene.sph.bins) + ": sph.gap_particles = " +
                     std::to_string(scene.sph.gap_particles) + " must be an even multiple of it (an even number "
                     "of lattice rows per bin, so that every bin is centred on its rows)");
  }
  particles::StartupCouette c;
  c.dimension = scene.dimension;
  c.gap_particles = scene.sph.gap_particles;
  c.cutoff_spacings = scene.sph.cutoff_spacings;
  c.weissenberg = scene.couette.weissenberg;
  c.reynolds = scene.couette.reynolds;
  c.beta = scene.couette.beta;
  c.mach = scene.sph.mach;
  c.dumbbells = scene.polymer.dumbbells;
  c.seed = scene.seed;
  return c;
}

class SphCouetteEngine final : public CouetteEngine {
 public:
  SphCouetteEngine(const Scene& scene, const particles::StartupCouette& c)
      : setup_(c), bins_(scene.sph.bins) {
    for (std::uint64_t r = 0; r < scene.couette.realisations; ++r) {
      particles::StartupCouette realisation = c;
      realisation.seed = scene.seed + static_cast<std::uint32_t>(r);
      FluidParticleParameters p;
      try {
        p = particles::startup_couette_fluid(realisation);
      } catch (const std::invalid_argument& error) {
        throw SceneError(std::string("scene keys 'couette.beta', 'polymer.dumbbells': ") + error.what());
      }
      p.dt = scene.time.dt;
      if (const std::optional<std::string> refusal = particles::time_step_refusal(p))
        throw SceneError("scene key 'time.dt': the sph method between walls: " + *refusal +
                         "; the limit scales as Re / (beta Wi) times r_c^2 / h^2");
      p.density = density_form(scene);
      p.dumbbell_noise = dumbbell_noise(scene);
      if (r == 0)
        require_memory(static_cast<double>(particles::estimated_state_bytes(p)) *
                           static_cast<double>(scene.couette.realisations),
                       "the SPH particles of " + std::to_string(scene.couette.realisations) + " realisations");
      try {
        fluids_.push_back(FluidParticles::create(p));
      } catch (const std::invalid_argument& error) {
        throw SceneError(std::string("sph method between walls (keys sph.gap_particles, sph.cutoff_spacings, "
                                     "sph.mach, [couette]): ") + error.what());
      }
    }
    wall_ = fluids_.front()->parameters().walls.thickness;
  }

  void step() override {
    for (auto& f : fluids_) f->step();
  }
  std::size_t realisations() const override { return fluids_.size(); }

  // u / U at the J + 1 nodes y_k = k h / J: the mean v_x of the fluid particles within half a bin
  // of the node; at the walls' nodes the wall speeds (as the grid methods impose them).
  std::vector<double> velocity(std::size_t r) const override {
    std::vector<double> sum(bins_ + 1, 0.0), count(bins_ + 1, 0.0);
    const FluidParticles& f = *fluids_[r];
    for (std::size_t i = 0; i < f.fluid_particles(); ++i) {
      const auto k = static_cast<std::size_t>(std::lround(std::clamp(height(f, i), 0.0, 1.0) * bins_));
      sum[k] += f.velocity(i, 0);
      count[k] += 1.0;
    }
    for (std::size_t k = 0; k <= bins_; ++k) sum[k] = count[k] > 0 ? sum[k] / (count[k] * setup_.wall_speed()) : NAN;
    sum.front() = 0.0;
    sum.back() = 1.0;
    return sum;
  }
  // N1 = tau_xx - tau_yy in eta_0 U / h, the mean over the fluid particles of each of J cells.
  std::vector<double> first_normal_stress(std::size_t r) const override {
    std::vector<double> sum(bins_, 0.0), count(bins_, 0.0);
    const FluidParticles& f = *fluids_[r];
    for (std::size_t i = 0; i < f.fluid_particles(); ++i) {
      const auto k = std::min(bins_ - 1, static_cast<std::size_t>(std::clamp(height(f, i), 0.0, 1.0) * bins_));
      const Eigen::Matrix3d tau = f.particle_polymer_stress(i);
      sum[k] += tau(0, 0) - tau(1, 1);
      count[k] += 1.0;
    }
    for (std::size_t k = 0; k < bins_; ++k) sum[k] = count[k] > 0 ? sum[k] / (count[k] * stress_unit()) : NAN;
    return sum;
  }
  // u(h/2) / U: the mean v_x of the fluid particles within half a bin of mid-gap.
  double mid_gap_velocity(std::size_t r) const override {
    const FluidParticles& f = *fluids_[r];
    double sum = 0.0, count = 0.0;
    for (std::size_t i = 0; i < f.fluid_particles(); ++i) {
      if (std::abs(height(f, i) - 0.5) * static_cast<double>(bins_) >= 0.5) continue;
      sum += f.velocity(i, 0);
      count += 1.0;
    }
    return sum / (count * setup_.wall_speed());
  }
  // The total shear stress on the still wall: minus the x-force of the bottom wall on the fluid
  // (it holds the fluid back) per wall length (area in 3D: L0^(D-1) = 1), in eta_0 U / h.
  double wall_shear_stress(std::size_t r) const override {
    return -fluids_[r]->wall_force(particles::Walls::bottom, 0) / stress_unit();
  }
  std::optional<std::string> failure() const override {
    for (const auto& f : fluids_) {
      if (!f->moments().finite) return std::string("non-finite particle state (NaN or overflow): time step too large?");
      for (std::size_t i = 0; i < f->fluid_particles(); ++i) {
        const double y = height(*f, i);
        if (!(y >= 0.0 && y <= 1.0))
          return "fluid particle " + std::to_string(i) + " entered a wall (y/h = " + std::to_string(y) + ")";
      }
    }
    return std::nullopt;
  }
  // Per realisation r: its fluid's whole state in group "realisation_r".
  void write_checkpoint(const hdf5::Group& group) const override {
    for (std::size_t r = 0; r < fluids_.size(); ++r)
      write_fluid_checkpoint(group.group("realisation_" + std::to_string(r)), *fluids_[r]);
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    for (std::size_t r = 0; r < fluids_.size(); ++r)
      restore_fluid_checkpoint(group.open("realisation_" + std::to_string(r)), *fluids_[r]);
  }

 private:
  double height(const FluidParticles& f, std::size_t i) const { return (f.position(i, 1) - wall_) / setup_.gap(); }
  double stress_unit() const { return setup_.viscosity() * setup_.wall_speed() / setup_.gap(); }  // eta_0 U / h

  particles::StartupCouette setup_;
  std::size_t bins_;
  double wall_ = 0.0;
  std::vector<std::unique_ptr<FluidParticles>> fluids_;
};

// The bins are the CouetteMethod's grid: its couette.cells is sph.bins here.
std::unique_ptr<Method> make_sph_couette_method(const Scene& scene) {
  const particles::StartupCouette c = couette_setup(scene);
  Scene binned = scene;
  binned.couette.cells = scene.sph.bins;
  return make_couette_method(binned, std::make_unique<SphCouetteEngine>(scene, c), scene.couette.realisations >= 2);
}

}  // namespace

std::unique_ptr<Method> make_sph_method(const Scene& scene) {
  if (scene.flow.type == FlowType::startup_couette && !scene.sph.scatter_times.empty()) {
    throw SceneError("scene key 'sph.scatter_times': the Q scatter is recorded in homogeneous flow "
                     "(flow.type = \"shear\" or \"rest\"), not between walls; remove it");
  }
  if (scene.flow.type == FlowType::startup_couette) return make_sph_couette_method(scene);
  const FluidParticleParameters p = fluid_parameters(scene);
  require_memory(static_cast<double>(particles::estimated_state_bytes(p)),
                 "the " + std::to_string(p.particles()) + " SPH particles");
  return std::make_unique<SphMethod>(scene, p);
}

}  // namespace qflow::compare

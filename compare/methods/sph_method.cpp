// The `sph` method: the seed paper's fluid-particle model (MODEL.md section 5; particles/fluid.h)
// driven by a scene, isothermal or (sph.energy = "ideal-gas") the non-isothermal GENERIC model
// of MODEL.md sections 3-4, with Hookean, FENE or Cohen dumbbells, in the reduced units of MODEL.md
// section 5. The adapter of compare/method.h over its parts: the scene read into the fluid's
// parameters (sph_parameters.h), the observables with their references (sph_observables.h),
// the particle statistics of the final state (sph_particle_statistics.h), the groups
// (sph_groups.h), the particles' output (sph_output.h) and checkpoints (sph_checkpoint.h), the
// spectrum of the peculiar velocity (sph_velocity_spectrum.h); here the window-averaged v_x
// profile in y and energy spectrum of v', and the Q scatters at sph.scatter_times. Between walls
// (flow.type = "startup-couette") the method is sph_couette.h's.
#include "compare/methods/sph_method.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "compare/methods/sph_checkpoint.h"
#include "compare/methods/sph_couette.h"
#include "compare/methods/sph_groups.h"
#include "compare/methods/sph_observables.h"
#include "compare/methods/sph_output.h"
#include "compare/methods/sph_parameters.h"
#include "compare/methods/sph_particle_statistics.h"
#include "compare/methods/sph_velocity_spectrum.h"
#include "compare/resources.h"
#include "particles/fluid.h"
#include "polymer/references.h"

namespace qflow::compare {
namespace {

using particles::FluidParticles;
using particles::FluidParticleParameters;

// kappa = (grad v)^T of the box's flow: v_x = gdot (y - L0/2) in shear, 0 at rest.
Eigen::Matrix3d shear_kappa(const Scene& scene) {
  Eigen::Matrix3d kappa = Eigen::Matrix3d::Zero();
  kappa(0, 1) = scene.flow.type == FlowType::shear ? scene.flow.shear_rate : 0.0;
  return kappa;
}

class SphMethod final : public Method {
 public:
  SphMethod(const Scene& scene, const FluidParticleParameters& p, std::unique_ptr<FluidParticles> fluid)
      : scene_(scene), thermal_(p.thermal.energy == particles::EnergyEquation::ideal_gas),
        kappa_(shear_kappa(scene)), observables_(scene, p, kappa_), fluid_(std::move(fluid)),
        spectrum_(p.dimension, spectrum_cells_per_side(p.fluid_particles(), p.dimension)),
        spectrum_sum_(spectrum_.shells(), 0.0) {
    record_scatters();
  }

  void step() override {
    fluid_->step();
    accumulate_profile();
    accumulate_spectrum();
    record_scatters();
  }
  std::uint64_t steps_taken() const override { return fluid_->steps_taken(); }
  double time() const override { return fluid_->time(); }
  const std::vector<std::string>& observable_names() const override { return observables_.names(); }

  void observe(std::vector<double>& values) const override {
    const particles::FluidMoments m = fluid_->moments();
    finite_ = m.finite;
    peculiar_velocity_rms_ = std::sqrt(2.0 * m.peculiar_kinetic_energy);  // the total mass is 1
    values = observables_.values(*fluid_, m, spectrum_(*fluid_));
  }

  std::optional<double> steady_reference(std::size_t k) const override {
    return observables_.reference(k, std::nullopt);
  }
  std::optional<double> reference_at(std::size_t k, double t) const override { return observables_.reference(k, t); }

  std::optional<std::string> instability() const override {
    if (!finite_) return std::string("non-finite particle state (NaN or overflow): time step too large?");
    // The weakly compressible fluid holds while its speeds are well below the sound speed; a
    // peculiar motion beyond it is a fluid that has broken down (its dumbbells run away, or
    // its time step is too large), whatever finite numbers it still gives.
    const double c = sound_speed(fluid_->parameters());
    if (peculiar_velocity_rms_ > c) {
      char reason[256];
      std::snprintf(reason, sizeof reason,
                    "the particles' peculiar velocity v'_rms = %.3g L0/lambda_H exceeds the sound speed %.3g: the "
                    "weakly compressible fluid has broken down (runaway dumbbells, or a time step too large?)",
                    peculiar_velocity_rms_, c);
      return std::string(reason);
    }
    return std::nullopt;
  }

  // M N_d independent dumbbells (each particle's own noise), tau_xy their mean C3 <Q_x Q_y>:
  // V / kT = M N_d / C3 (green_kubo.h). Shared noise correlates the particles' dumbbells, and
  // the thermal model weights them by rho_i N_i theta_i: no such factor.
  std::optional<double> stress_fluctuation_factor() const override {
    if (thermal_ || scene_.sph.dumbbell_noise != SphDumbbellNoise::independent) return std::nullopt;
    return static_cast<double>(fluid_->fluid_particles() * fluid_->parameters().dumbbells) / scene_.reduced.c3;
  }

  std::map<std::string, double> groups() const override { return sph_groups(scene_, *fluid_); }

  // The particles, the window-averaged velocity profile (profile_y, profile_v_x and its
  // exact reference profile_v_x_reference, over profile_samples samples) and the window-averaged
  // energy spectrum of v' (peculiar_spectrum_k, 2 pi n / L0 for the shells n = 1 .. cells/2,
  // and peculiar_spectrum_energy, E(k) = <E_n> / (2 pi / L0) in v0^2 L0, over
  // peculiar_spectrum_samples samples of a grid of peculiar_spectrum_cells per side).
  void write_state(const hdf5::Group& group) const override {
    write_particles(group, *fluid_);
    write_spectrum(group);
    const std::vector<Profile> profile = profiles();
    if (profile.empty()) return;
    group.write("profile_y", profile[0].position);
    group.write("profile_v_x", profile[0].value);
    group.write("profile_v_x_reference", profile[0].reference);
    group.attribute("profile_samples", static_cast<std::int64_t>(profile_samples_));
    write_scatters(group, scatters_);
  }

  std::vector<ObservableResult> run_observables() const override {
    return sph_particle_statistics(scene_, *fluid_, kappa_);
  }

  // The window-averaged v_x in profile_bins slabs of y against the imposed gdot (y - L0/2).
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

  // Positions, velocities and Q of every particle, as ParaView reads them.
  bool has_snapshots() const override { return true; }
  void write_snapshot(const hdf5::Group& group) const override { write_particle_snapshot(group, *fluid_); }

  // Checkpoints: the fluid's whole state (FluidCheckpoint), the profile and the scatters
  // recorded so far, and the heating rate's previous observation.
  bool can_checkpoint() const override { return true; }
  void write_checkpoint(const hdf5::Group& group) const override {
    write_fluid_checkpoint(group, *fluid_);
    group.write("profile_sum", profile_sum_);
    group.attribute("profile_samples", static_cast<std::int64_t>(profile_samples_));
    group.write("peculiar_spectrum_sum", spectrum_sum_);
    group.attribute("peculiar_spectrum_samples", static_cast<std::int64_t>(spectrum_samples_));
    group.attribute("scatters_recorded", static_cast<std::int64_t>(scatters_.size()));
    write_scatters(group, scatters_);
    observables_.write_checkpoint(group);
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    restore_fluid_checkpoint(group, *fluid_);
    profile_sum_ = group.read_doubles("profile_sum");
    profile_samples_ = static_cast<std::uint64_t>(group.read_int64_attribute("profile_samples"));
    spectrum_sum_ = group.read_doubles("peculiar_spectrum_sum");
    spectrum_samples_ = static_cast<std::uint64_t>(group.read_int64_attribute("peculiar_spectrum_samples"));
    scatters_.clear();
    if (group.read_int64_attribute("scatters_recorded") > 0)
      scatters_ = read_scatters(group, [this](double t) { return exact_covariance(t); });
    observables_.restore_checkpoint(group);
  }

 private:
  static constexpr std::size_t profile_bins = 20;

  // Whether this step is a sample of the averaging window (statistics.discard,
  // statistics.sample_every), the instants the runner averages the observables at.
  bool window_sample() const {
    return fluid_->steps_taken() % scene_.statistics.sample_every == 0 &&
           fluid_->time() > scene_.statistics.discard + 1e-12 * scene_.time.dt;
  }

  // Adds the velocity profile at every sample of the averaging window.
  void accumulate_profile() {
    if (!window_sample()) return;
    const std::vector<double> profile = fluid_->velocity_profile(profile_bins);
    for (std::size_t b = 0; b < profile_bins; ++b) profile_sum_[b] += profile[b];
    ++profile_samples_;
  }

  // Adds the shells' energies of v' at every sample of the averaging window.
  void accumulate_spectrum() {
    if (!window_sample()) return;
    const PeculiarSpectrum now = spectrum_(*fluid_);
    for (std::size_t n = 0; n < spectrum_sum_.size(); ++n) spectrum_sum_[n] += now.shell_energy[n];
    ++spectrum_samples_;
  }

  void write_spectrum(const hdf5::Group& group) const {
    if (spectrum_samples_ == 0) return;
    const double dk = 2.0 * M_PI / fluid_->box().length;
    std::vector<double> k, energy;
    for (std::size_t n = 1; n < spectrum_sum_.size(); ++n) {
      k.push_back(dk * static_cast<double>(n));
      energy.push_back(spectrum_sum_[n] / static_cast<double>(spectrum_samples_) / dk);
    }
    group.write("peculiar_spectrum_k", k);
    group.write("peculiar_spectrum_energy", energy);
    group.attribute("peculiar_spectrum_samples", static_cast<std::int64_t>(spectrum_samples_));
    group.attribute("peculiar_spectrum_cells", static_cast<std::int64_t>(spectrum_.cells_per_side()));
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
  // without Q noise); none for finitely extensible springs.
  std::vector<double> exact_covariance(double t) const {
    if (scene_.sph.dumbbell_noise == SphDumbbellNoise::none) return {0.0, 0.0, 0.0};
    if (fluid_->parameters().spring.finitely_extensible()) return {};
    const Eigen::Matrix3d a = polymer::reference::hookean_conformation(scene_.dimension, kappa_, t);
    return {a(0, 0), a(0, 1), a(1, 1)};
  }

  Scene scene_;
  bool thermal_;  // sph.energy = "ideal-gas"
  Eigen::Matrix3d kappa_;
  SphObservables observables_;
  std::unique_ptr<FluidParticles> fluid_;
  PeculiarVelocitySpectrum spectrum_;
  std::vector<double> spectrum_sum_;  // the window's sum of each shell's energy
  std::uint64_t spectrum_samples_ = 0;
  std::vector<double> profile_sum_ = std::vector<double>(profile_bins, 0.0);
  std::uint64_t profile_samples_ = 0;
  std::vector<Scatter> scatters_;  // one per sph.scatter_times reached so far
  mutable bool finite_ = true;
  mutable double peculiar_velocity_rms_ = 0.0;  // of the last observation
};

}  // namespace

// The fluid of parameters p over the ranks of `team` (one process: the whole fluid; several:
// decomposed into bricks, particles/fluid/decomposed_fluid.h); a layout the ranks cannot
// make is the scene's error.
std::unique_ptr<FluidParticles> sph_fluid(const FluidParticleParameters& p, const ranks::Team& team) {
  try {
    return FluidParticles::create(p, team);
  } catch (const std::invalid_argument& error) {
    throw SceneError("sph method over " + std::to_string(team.size()) + " ranks (keys sph.particles, sph.cutoff): " +
                     error.what());
  }
}

std::unique_ptr<Method> make_sph_method(const Scene& scene, const ranks::Team& team) {
  if (scene.flow.type == FlowType::startup_couette && !scene.sph.scatter_times.empty()) {
    throw SceneError("scene key 'sph.scatter_times': the Q scatter is recorded in homogeneous flow "
                     "(flow.type = \"shear\" or \"rest\"), not between walls; remove it");
  }
  if (scene.flow.type == FlowType::startup_couette) return make_sph_couette_method(scene, team);
  const FluidParticleParameters p = sph_fluid_parameters(scene);
  require_memory(static_cast<double>(particles::estimated_state_bytes(p)),
                 "the " + std::to_string(p.particles()) + " SPH particles");
  return std::make_unique<SphMethod>(scene, p, sph_fluid(p, team));
}

}  // namespace qflow::compare

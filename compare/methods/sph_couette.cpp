#include "compare/methods/sph_couette.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "compare/methods/couette_methods.h"
#include "compare/methods/sph_checkpoint.h"
#include "compare/methods/sph_parameters.h"
#include "compare/resources.h"
#include "particles/fluid.h"

namespace qflow::compare {
namespace {

using particles::FluidParticles;

class SphCouetteEngine final : public CouetteEngine {
 public:
  SphCouetteEngine(const Scene& scene, const particles::StartupCouette& c, const ranks::Team& team)
      : setup_(c), bins_(scene.sph.bins) {
    for (std::uint64_t r = 0; r < scene.couette.realisations; ++r) {
      particles::StartupCouette realisation = c;
      realisation.seed = scene.seed + static_cast<std::uint32_t>(r);
      const particles::FluidParticleParameters p = sph_wall_fluid_parameters(scene, realisation);
      if (r == 0)
        require_memory(static_cast<double>(particles::estimated_state_bytes(p)) *
                           static_cast<double>(scene.couette.realisations),
                       "the SPH particles of " + std::to_string(scene.couette.realisations) + " realisations");
      try {
        fluids_.push_back(FluidParticles::create(p, team));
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
  // Every realisation is looked at, also after the first failure: over ranks each look is a
  // collective call (particles/fluid/decomposed_fluid.h), and a particle's position is the
  // leader's alone, so the other ranks must make the same calls whatever they find.
  std::optional<std::string> failure() const override {
    std::optional<std::string> found;
    for (const auto& f : fluids_) {
      const bool finite = f->moments().finite;
      if (found) continue;
      if (!finite) found = std::string("non-finite particle state (NaN or overflow): time step too large?");
      for (std::size_t i = 0; i < f->fluid_particles() && !found; ++i) {
        const double y = height(*f, i);
        if (!(y >= 0.0 && y <= 1.0))
          found = "fluid particle " + std::to_string(i) + " entered a wall (y/h = " + std::to_string(y) + ")";
      }
    }
    return found;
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

}  // namespace

// The bins are the CouetteMethod's grid: its couette.cells is sph.bins here.
std::unique_ptr<Method> make_sph_couette_method(const Scene& scene, const ranks::Team& team) {
  const particles::StartupCouette c = sph_startup_couette(scene);
  Scene binned = scene;
  binned.couette.cells = scene.sph.bins;
  return make_couette_method(binned, std::make_unique<SphCouetteEngine>(scene, c, team), scene.couette.realisations >= 2);
}

}  // namespace qflow::compare

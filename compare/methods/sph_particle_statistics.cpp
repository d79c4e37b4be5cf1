#include "compare/methods/sph_particle_statistics.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "polymer/references.h"

namespace qflow::compare {
namespace {

// Mean over the fluid particles of a per-particle quantity, and its standard error from the
// means of 8 slabs of y.
std::pair<double, double> slab_average(const particles::FluidParticles& fluid, const std::vector<double>& per_particle) {
  constexpr std::size_t slabs = 8;
  std::vector<double> sum(slabs, 0.0), count(slabs, 0.0);
  for (std::size_t i = 0; i < per_particle.size(); ++i) {
    const double y = fluid.position(i, 1) / fluid.box().length;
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

}  // namespace

std::vector<ObservableResult> sph_particle_statistics(const Scene& scene, const particles::FluidParticles& fluid,
                                                      const Eigen::Matrix3d& kappa) {
  const std::size_t nd = fluid.parameters().dumbbells;
  if (nd == 0) return {};
  const std::vector<Eigen::Vector3d> force = fluid.polymer_forces();
  const double mass = 1.0 / static_cast<double>(fluid.particles());
  std::vector<double> force2(force.size()), stress(force.size());
  for (std::size_t i = 0; i < force.size(); ++i) {
    force2[i] = force[i].squaredNorm() / (mass * mass);
    stress[i] = fluid.particle_polymer_stress(i)(0, 1) / scene.reduced.c3;
  }
  const auto [mean_force2, mean_force2_se] = slab_average(fluid, force2);
  const double mean_stress = slab_average(fluid, stress).first;
  for (double& x : stress) x = (x - mean_stress) * (x - mean_stress);
  const auto [variance, variance_se] = slab_average(fluid, stress);
  std::optional<double> variance_reference;
  if (scene.sph.dumbbell_noise == SphDumbbellNoise::independent &&
      !fluid.parameters().spring.finitely_extensible()) {
    const Eigen::Matrix3d a = polymer::reference::hookean_conformation(scene.dimension, kappa, fluid.time());
    variance_reference = (a(0, 0) * a(1, 1) + a(0, 1) * a(0, 1)) / static_cast<double>(nd);
  }
  const double rms = std::sqrt(mean_force2);
  return {{"polymer_force_rms", rms, 0.5 * mean_force2_se / rms, std::nullopt},
          {"tau_xy_particle_variance", variance, variance_se, variance_reference}};
}

}  // namespace qflow::compare

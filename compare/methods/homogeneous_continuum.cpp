// The `continuum` method in an imposed homogeneous flow: one cell of the conformation-tensor
// solver, observed every time.dt through homogeneous_observables.h. References: the exact
// Hookean (Oldroyd-B) start-up and steady state (MODEL.md section 6); for FENE-P its own
// equilibrium and steady shear (the closure is exact for the model it defines, not for FENE
// dumbbells: the difference from the `ensemble` method is the closure's error).
#include "compare/methods/homogeneous_continuum.h"

#include <cmath>
#include <stdexcept>

#include "compare/methods/homogeneous_observables.h"
#include "continuum/homogeneous.h"
#include "polymer/references.h"

namespace qflow::compare {
namespace {

using polymer::SpringLaw;

// Exact moments: the Hookean (Oldroyd-B) start-up at t or the steady state (t = nullopt); for
// FENE-P its equilibrium (A = I/Z, Z A = I) and its steady simple shear (polymer/references.h).
ExactMoments exact_moments(const Scene& scene) {
  const int d = scene.dimension;
  if (scene.polymer.spring == SpringLaw::hookean) {
    return [d, kappa = scene_kappa(scene)](std::optional<double> t) { return hookean_moments(d, kappa, t); };
  }
  const double b = scene.polymer.fene_b;
  if (scene.flow.type == FlowType::rest || scene.weissenberg() == 0.0) {
    const PolymerMoments rest = equilibrium_moments(d, b / (b + d));
    return [rest](std::optional<double>) -> std::optional<PolymerMoments> { return rest; };
  }
  if (scene.flow.type != FlowType::shear) return [](std::optional<double>) { return std::optional<PolymerMoments>(); };
  const auto s = polymer::reference::fene_p_shear_steady(d, b, scene.flow.shear_rate);
  PolymerMoments steady;
  steady.conformation(0, 0) = s.conformation.xx;
  steady.conformation(0, 1) = steady.conformation(1, 0) = s.conformation.xy;
  steady.conformation(1, 1) = s.conformation.yy;
  if (d == 3) steady.conformation(2, 2) = s.conformation.yy;  // A_zz relaxes as A_yy: 1/Z
  steady.kramers = s.z * steady.conformation;
  return [steady](std::optional<double> t) -> std::optional<PolymerMoments> {
    if (t) return std::nullopt;  // the start-up has no closed form
    return steady;
  };
}

class HomogeneousContinuumMethod final : public Method {
 public:
  explicit HomogeneousContinuumMethod(const Scene& scene)
      : scene_(scene), q2_equilibrium_(equilibrium_q2(scene)), steady_state_(has_steady_state(scene)),
        cell_(scene_kappa(scene), options(scene)) {
    homogeneous_observables(scene, q2_equilibrium_).register_on(observables_, exact_moments(scene));
  }

  // With checkpoints the integration runs in segments that end at the checkpoint steps: the
  // integrator restarts there from the unknowns alone, in an uninterrupted run as in one
  // restored from a checkpoint, so both continue with the same numbers, bit for bit.
  void step() override {
    if (failure_) return;
    try {
      const double t = static_cast<double>(steps_ + 1) * scene_.time.dt;
      cell_.advance_to(t);
      ++steps_;
      const auto every = scene_.output.checkpoint_every;
      if (every > 0 && steps_ % every == 0) cell_.restart(cell_.unknowns(), t);
    } catch (const std::runtime_error& error) {
      failure_ = std::string("the conformation solver failed at t = ") + std::to_string(time()) +
                 " lambda_H: " + error.what() +
                 (fene() ? " (FENE-P: tr A reached b, or the flow is beyond the closure's range)" : "");
    }
  }
  std::uint64_t steps_taken() const override { return steps_; }
  double time() const override { return static_cast<double>(steps_) * scene_.time.dt; }
  const std::vector<std::string>& observable_names() const override { return observables_.names(); }

  void observe(std::vector<double>& values) const override {
    values = observables_.values({cell_.conformation(), cell_.kramers()});
  }

  std::optional<double> steady_reference(std::size_t k) const override {
    return observables_.reference(k, std::nullopt);
  }
  std::optional<double> reference_at(std::size_t k, double t) const override { return observables_.reference(k, t); }

  std::optional<std::string> instability() const override {
    if (failure_) return failure_;
    if (!cell_.conformation().allFinite()) return std::string("non-finite conformation tensor");
    if (auto reason = unbounded_stretching(steady_state_, cell_.conformation().trace() / q2_equilibrium_))
      return reason;
    return std::nullopt;
  }

  bool noise_free() const override { return true; }

  std::map<std::string, double> groups() const override {
    std::map<std::string, double> g{{"Wi", scene_.weissenberg()}, {"C2", scene_.reduced.c2},
                                    {"C3", scene_.reduced.c3}, {"C4", scene_.reduced.c4},
                                    {"dimension", static_cast<double>(scene_.dimension)}};
    if (fene()) g["b"] = scene_.polymer.fene_b;
    return g;
  }

  void write_state(const hdf5::Group& group) const override {
    const int d = scene_.dimension;
    const Eigen::Matrix3d a = cell_.conformation();
    std::vector<double> rows;
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) rows.push_back(a(i, j));
    group.write("conformation", rows, d, d);
    group.attribute("conformation_units", std::string("kT/H (<QQ>); multiply by C2^2 for L0^2"));
    group.attribute("closure", std::string(fene() ? "FENE-P" : "Oldroyd-B"));
    group.attribute("step", static_cast<std::int64_t>(steps_));
    group.attribute("time", time());
  }

  bool can_checkpoint() const override { return true; }
  void write_checkpoint(const hdf5::Group& group) const override {
    group.attribute("step", static_cast<std::int64_t>(steps_));
    group.write("unknowns", cell_.unknowns());
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    steps_ = static_cast<std::uint64_t>(group.read_int64_attribute("step"));
    cell_.restart(group.read_doubles("unknowns"), time());
  }

 private:
  bool fene() const { return scene_.polymer.spring == SpringLaw::fene; }

  static double equilibrium_q2(const Scene& scene) {
    return scene.polymer.spring == SpringLaw::hookean
               ? static_cast<double>(scene.dimension)
               : polymer::reference::fene_p_equilibrium_q2(scene.dimension, scene.polymer.fene_b);
  }

  static continuum::HomogeneousOptions options(const Scene& scene) {
    continuum::HomogeneousOptions o;
    o.dimension = scene.dimension;
    o.spring = scene.spring();
    return o;
  }

  Scene scene_;
  double q2_equilibrium_;  // <Q^2>_eq in kT/H: D (Oldroyd-B) or D b / (b + D) (FENE-P)
  ObservableList<PolymerMoments> observables_;
  bool steady_state_;
  continuum::HomogeneousConformation cell_;
  std::uint64_t steps_ = 0;
  std::optional<std::string> failure_;
};

}  // namespace

std::unique_ptr<Method> make_homogeneous_continuum_method(const Scene& scene) {
  return std::make_unique<HomogeneousContinuumMethod>(scene);
}

}  // namespace qflow::compare

// The `ensemble` method: independent dumbbells (polymer/ensemble.h) in the scene's imposed
// homogeneous flow, with the observables of homogeneous_observables.h.
#include "compare/methods/ensemble_method.h"

#include <cmath>

#include "compare/methods/dumbbell_settings.h"
#include "compare/methods/homogeneous_observables.h"
#include "compare/resources.h"
#include "polymer/ensemble.h"

namespace qflow::compare {
namespace {

// Exact moments (MODEL.md section 6): the Hookean steady state (t = nullopt) or start-up from
// equilibrium at time t; finitely extensible dumbbells have exact values only at rest:
// <Q f(Q)> = I (equipartition) and <Q^2>_eq (dumbbell_equilibrium_q2).
ExactMoments exact_moments(const Scene& scene, const Eigen::Matrix3d& kappa) {
  const int d = scene.dimension;
  if (scene.spring().finitely_extensible()) {
    const bool at_rest = scene.flow.type == FlowType::rest || scene.weissenberg() == 0.0;
    const PolymerMoments rest = equilibrium_moments(d, dumbbell_equilibrium_q2(d, scene.spring()) / d);
    return [at_rest, rest](std::optional<double>) -> std::optional<PolymerMoments> {
      if (!at_rest) return std::nullopt;
      return rest;
    };
  }
  return [d, kappa](std::optional<double> t) { return hookean_moments(d, kappa, t); };
}

// Over the ranks of a team the ensemble's moments and overstretched count are every rank's
// (polymer/ensemble.h), so every observation and instability below is the same on every rank;
// the final state and checkpoints gather the dumbbells on the leader.
class EnsembleMethod final : public Method {
 public:
  EnsembleMethod(const Scene& scene, const ranks::Team& team) : scene_(scene) {
    if (scene.flow.type == FlowType::startup_couette) {
      throw SceneError("scene key 'flow.type' = \"startup-couette\": the ensemble method needs an imposed "
                       "homogeneous flow (rest, shear, elongation, gradient); start-up Couette flow is "
                       "solved by the continuum, bcf and connffessit methods");
    }
    polymer::EnsembleParameters p;
    static_cast<polymer::DumbbellSettings&>(p) = dumbbell_settings(scene);
    p.kappa = scene_kappa(scene);
    q2_equilibrium_ = dumbbell_equilibrium_q2(scene.dimension, p.spring);
    homogeneous_observables(scene, q2_equilibrium_).register_on(observables_, exact_moments(scene, p.kappa));
    steady_state_ = has_steady_state(scene);
    ensemble_ = polymer::Ensemble::create(p, team);
  }

  void step() override { overstretched_ = ensemble_->step(); }
  std::uint64_t steps_taken() const override { return ensemble_->steps_taken(); }
  double time() const override { return ensemble_->time(); }
  const std::vector<std::string>& observable_names() const override { return observables_.names(); }

  void observe(std::vector<double>& values) const override {
    const polymer::EnsembleMoments m = ensemble_->moments();
    finite_ = m.conformation.allFinite() && m.kramers.allFinite();
    q2_ratio_ = m.conformation.trace() / q2_equilibrium_;
    values = observables_.values({m.conformation, m.kramers});
  }

  std::optional<double> steady_reference(std::size_t k) const override {
    return observables_.reference(k, std::nullopt);
  }
  std::optional<double> reference_at(std::size_t k, double t) const override { return observables_.reference(k, t); }

  std::optional<std::string> instability() const override {
    if (overstretched_ > 0) {
      return std::string(polymer::display_name(scene_.polymer.spring)) + " extension exceeded: " +
             std::to_string(overstretched_) +
             " dumbbells reached |Q| >= Q0 (use polymer.integrator = \"semi-implicit\" or a smaller time.dt)";
    }
    if (!finite_) return std::string("non-finite dumbbell configuration (NaN or overflow)");
    if (auto reason = unbounded_stretching(steady_state_, q2_ratio_)) return reason;
    return std::nullopt;
  }

  // N independent dumbbells, tau_xy = C3 <Q_x Q_y>: V / kT = N / (n kT) = N / C3 (green_kubo.h).
  std::optional<double> stress_fluctuation_factor() const override {
    return static_cast<double>(scene_.polymer.dumbbells) / scene_.reduced.c3;
  }

  std::map<std::string, double> groups() const override {
    std::map<std::string, double> g{{"Wi", scene_.weissenberg()}, {"C2", scene_.reduced.c2},
                                    {"C3", scene_.reduced.c3}, {"C4", scene_.reduced.c4},
                                    {"dimension", static_cast<double>(scene_.dimension)}};
    if (scene_.spring().finitely_extensible()) g["b"] = scene_.spring().b;
    return g;
  }

  // q: every dumbbell on the leader, none on the other ranks (whose files are not kept).
  void write_state(const hdf5::Group& group) const override {
    const auto rows = ensemble_->configurations();
    const auto d = static_cast<std::size_t>(scene_.dimension);
    group.write("q", rows, rows.size() / d, d);
    group.attribute("q_units", std::string("sqrt(kT/H); multiply by C2 for L0"));
    group.attribute("step", static_cast<std::int64_t>(ensemble_->steps_taken()));
    group.attribute("time", ensemble_->time());
  }

  bool can_checkpoint() const override { return true; }
  void write_checkpoint(const hdf5::Group& group) const override {
    write_state(group);
    group.attribute("overstretched", static_cast<std::int64_t>(overstretched_));
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    ensemble_->restore(group.read_doubles("q"), static_cast<std::uint64_t>(group.read_int64_attribute("step")));
    overstretched_ = static_cast<std::size_t>(group.read_int64_attribute("overstretched"));
  }

 private:
  Scene scene_;
  double q2_equilibrium_;  // <Q^2>_eq in kT/H (dumbbell_equilibrium_q2)
  ObservableList<PolymerMoments> observables_;
  std::unique_ptr<polymer::Ensemble> ensemble_;
  std::size_t overstretched_ = 0;
  mutable bool finite_ = true;
  mutable double q2_ratio_ = 1.0;  // of the last observation
  bool steady_state_ = true;
};

}  // namespace

std::unique_ptr<Method> make_ensemble_method(const Scene& scene, const ranks::Team& team) {
  // Q (D doubles) per dumbbell, plus the per-thread noise blocks.
  const double bytes = static_cast<double>(scene.polymer.dumbbells) * scene.dimension * sizeof(double);
  require_memory(bytes, "the ensemble of " + std::to_string(scene.polymer.dumbbells) + " dumbbells");
  return std::make_unique<EnsembleMethod>(scene, team);
}

}  // namespace qflow::compare

// The grid methods on start-up Couette flow: the scene's [couette] table turned into the
// modules' parameters (continuum::CouetteParameters, ConformationOptions,
// bcf::DumbbellGridParameters), observables in the flow's reduced units (y/h, t/lambda_H,
// u/U, stresses in eta_0 U/h; DESIGN.md), the exact Oldroyd-B curves as references.
//
// Observables along the run: u_mid = u(h/2, t) (the mean over realisations), the total
// wall_shear_stress at the still wall, and for the stochastic methods u_mid_std, the standard
// deviation of u(h/2, t) over the independent realisations. Whole-run observables: the peak
// of the mean u(h/2, t) curve (u_mid_peak, t_u_mid_peak) and its rms deviation from the exact
// curve (u_mid_rms_error), with jackknife standard errors over realisations; for the
// stochastic methods the noise of u(h/2) through the start-up (u_mid_std_startup), where the
// flow is inhomogeneous: in the steady linear profile BCF's fields are uniform in y and
// their stress has no divergence, so u_mid_std falls to round-off there.
#include "compare/methods/couette_methods.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "bcf/stochastic_couette.h"
#include "compare/methods/dumbbell_settings.h"
#include "compare/methods/homogeneous_continuum.h"
#include "compare/methods/observable_list.h"
#include "compare/resources.h"
#include "continuum/conformation.h"
#include "continuum/startup_reference.h"

namespace qflow::compare {
namespace {

using polymer::SpringLaw;

void require_startup_couette(const Scene& scene, const std::string& method) {
  if (scene.flow.type != FlowType::startup_couette) {
    throw SceneError("scene key 'flow.type': the " + method + " method solves start-up Couette flow "
                     "between walls; set flow.type = \"startup-couette\" (with its [couette] table)" +
                     std::string(scene.green_kubo.max_lag > 0.0
                                     ? ". Green-Kubo (green_kubo.max_lag) needs a homogeneous periodic cell at rest: "
                                       "the grid's walls drive and bound its flow, and at rest without walls each "
                                       "cell's dumbbells are the ensemble method's, which runs it"
                                     : ""));
  }
}

continuum::CouetteParameters couette_parameters(const Scene& scene) {
  continuum::CouetteParameters p;
  p.beta = scene.couette.beta;
  p.weissenberg = scene.couette.weissenberg;
  p.reynolds = scene.couette.reynolds;
  p.cells = scene.couette.cells;
  try {
    p.validate();
  } catch (const std::invalid_argument& error) {
    throw SceneError(std::string("scene table [couette]: ") + error.what());
  }
  return p;
}

class ContinuumEngine final : public CouetteEngine {
 public:
  ContinuumEngine(const Scene& scene, const continuum::CouetteParameters& p)
      : dt_(scene.time.dt), checkpoint_every_(scene.output.checkpoint_every), solver_(p, options(scene)) {}

  // With checkpoints, the integration runs in segments that end at the checkpoint steps: the
  // integrator restarts there from the unknowns alone, in an uninterrupted run as in one
  // restored from a checkpoint, so both continue with the same numbers, bit for bit.
  void step() override {
    if (failure_) return;
    try {
      const double t = static_cast<double>(++steps_) * dt_;
      solver_.advance_to(t);
      if (checkpoint_every_ > 0 && steps_ % checkpoint_every_ == 0) solver_.restart(solver_.unknowns(), t);
    } catch (const std::runtime_error& error) {
      failure_ = std::string("continuum time integration failed: ") + error.what();
    }
  }
  void write_checkpoint(const hdf5::Group& group) const override {
    group.attribute("steps", static_cast<std::int64_t>(steps_));
    group.write("unknowns", solver_.unknowns());
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    steps_ = static_cast<std::uint64_t>(group.read_int64_attribute("steps"));
    solver_.restart(group.read_doubles("unknowns"), static_cast<double>(steps_) * dt_);
  }
  std::size_t realisations() const override { return 1; }
  std::vector<double> velocity(std::size_t) const override { return solver_.velocity(); }
  std::vector<double> first_normal_stress(std::size_t) const override { return solver_.first_normal_stress(); }
  double mid_gap_velocity(std::size_t) const override { return solver_.mid_gap_velocity(); }
  double wall_shear_stress(std::size_t) const override { return solver_.wall_shear_stress(); }
  std::optional<std::string> failure() const override {
    if (failure_) return failure_;
    if (!std::isfinite(solver_.mid_gap_velocity())) return std::string("non-finite velocity");
    if (solver_.max_trace_fraction() >= 1.0) return std::string("FENE-P extension reached: tr A >= b");
    return std::nullopt;
  }

 private:
  static continuum::ConformationOptions options(const Scene& scene) {
    continuum::ConformationOptions o;
    o.dimension = scene.dimension;
    o.spring = scene.spring();
    o.relative_tolerance = scene.couette.tolerance;
    o.absolute_tolerance = 1e-2 * scene.couette.tolerance;
    return o;
  }
  double dt_;
  std::uint64_t checkpoint_every_;
  std::uint64_t steps_ = 0;
  continuum::ConformationCouette solver_;
  std::optional<std::string> failure_;
};

// The checkpoint dataset of one realisation's field: "velocity_3".
std::string realisation_key(const std::string& field, std::size_t r) { return field + '_' + std::to_string(r); }

// Over the ranks of a team each rank advances its share of the cells of every realisation
// (bcf/stochastic_couette.h) and holds every realisation's velocities, so every observable
// below is the same on every rank; only a checkpoint gathers the dumbbells, on the leader.
class StochasticEngine final : public CouetteEngine {
 public:
  StochasticEngine(const Scene& scene, const continuum::CouetteParameters& p, bcf::NoiseCorrelation correlation,
                   const ranks::Team& team)
      : run_(make(scene, p, correlation, team)) {}

  void step() override { run_->step(); }
  std::size_t realisations() const override { return run_->realisations(); }
  std::vector<double> velocity(std::size_t r) const override { return run_->flow(r).velocity(); }
  std::vector<double> first_normal_stress(std::size_t r) const override { return run_->flow(r).first_normal_stress(); }
  double mid_gap_velocity(std::size_t r) const override { return run_->flow(r).mid_gap_velocity(); }
  double wall_shear_stress(std::size_t r) const override { return run_->flow(r).wall_shear_stress(); }
  std::optional<std::string> failure() const override {
    if (const char* reason = run_->failure()) return std::string(reason);
    for (std::size_t r = 0; r < run_->realisations(); ++r)
      if (!std::isfinite(run_->flow(r).mid_gap_velocity())) return std::string("non-finite velocity");
    return std::nullopt;
  }
  // Per realisation r: its dumbbells (every cell in turn; gathered on the leader, none on the
  // other ranks), u^n and u^{n-1}; and n.
  void write_checkpoint(const hdf5::Group& group) const override {
    group.attribute("steps", static_cast<std::int64_t>(run_->flow(0).steps_taken()));
    const std::vector<std::vector<double>> dumbbells = run_->dumbbells();
    for (std::size_t r = 0; r < run_->realisations(); ++r) {
      group.write(realisation_key("dumbbells", r), dumbbells[r]);
      group.write(realisation_key("velocity", r), run_->flow(r).velocity());
      group.write(realisation_key("previous_velocity", r), run_->flow(r).previous_velocity());
    }
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    std::vector<bcf::StochasticCouette::RealisationState> states(run_->realisations());
    for (std::size_t r = 0; r < states.size(); ++r) {
      states[r] = {group.read_doubles(realisation_key("dumbbells", r)), group.read_doubles(realisation_key("velocity", r)),
                   group.read_doubles(realisation_key("previous_velocity", r))};
    }
    run_->restore(states, static_cast<std::size_t>(group.read_int64_attribute("steps")));
  }

 private:
  static std::unique_ptr<bcf::StochasticCouette> make(const Scene& scene, const continuum::CouetteParameters& p,
                                                      bcf::NoiseCorrelation correlation, const ranks::Team& team) {
    try {
      continuum::check_fixed_step(p, scene.time.dt);
    } catch (const std::invalid_argument& error) {
      std::ostringstream text;
      text << "scene key 'time.dt' = " << scene.time.dt << ": " << error.what();
      throw SceneError(text.str());
    }
    bcf::DumbbellGridParameters g;
    static_cast<polymer::DumbbellSettings&>(g) = dumbbell_settings(scene);
    g.correlation = correlation;
    const std::uint64_t indices = scene.polymer.dumbbells * scene.couette.realisations *
                                  (correlation == bcf::NoiseCorrelation::independent_cells ? scene.couette.cells : 1);
    if (indices > 0xffffffffull) {
      throw SceneError("scene keys 'polymer.dumbbells' x 'couette.realisations'" +
                       std::string(correlation == bcf::NoiseCorrelation::independent_cells ? " x 'couette.cells'" : "") +
                       " = " + std::to_string(indices) + ": the noise keys hold at most 2^32 - 1 dumbbell indices");
    }
    return std::make_unique<bcf::StochasticCouette>(p, g, scene.couette.realisations, team);
  }
  std::unique_ptr<bcf::StochasticCouette> run_;
};

// Jackknife over realisations of a statistic of the mean curve: the estimate from all R
// realisations and its standard error sqrt((R-1)/R sum (theta_(i) - theta_bar)^2), theta_(i)
// leaving realisation i out (Efron and Tibshirani 1993, ch. 11). R = 1: standard error 0.
std::pair<double, double> jackknife(const std::vector<std::vector<double>>& curves,
                                    const std::function<double(const std::vector<double>&)>& statistic) {
  const std::size_t r = curves.size(), n = curves.front().size();
  std::vector<double> total(n, 0.0);
  for (const auto& c : curves)
    for (std::size_t k = 0; k < n; ++k) total[k] += c[k];
  std::vector<double> mean(n);
  for (std::size_t k = 0; k < n; ++k) mean[k] = total[k] / static_cast<double>(r);
  const double estimate = statistic(mean);
  if (r < 2) return {estimate, 0.0};
  std::vector<double> leave_out(r);
  std::vector<double> partial(n);
  for (std::size_t i = 0; i < r; ++i) {
    for (std::size_t k = 0; k < n; ++k) partial[k] = (total[k] - curves[i][k]) / static_cast<double>(r - 1);
    leave_out[i] = statistic(partial);
  }
  double average = 0.0, squares = 0.0;
  for (double x : leave_out) average += x / static_cast<double>(r);
  for (double x : leave_out) squares += (x - average) * (x - average);
  return {estimate, std::sqrt(squares * static_cast<double>(r - 1) / static_cast<double>(r))};
}

// The largest value of a curve sampled every dt from t = 0, as (time, value): the vertex of
// the parabola through the largest sample and its two neighbours (error O(dt^3) in the value
// and O(dt^2) in the time for a smooth maximum), or the largest sample at either end.
std::pair<double, double> sampled_peak(const std::vector<double>& u, double dt) {
  const std::size_t n = static_cast<std::size_t>(std::max_element(u.begin(), u.end()) - u.begin());
  if (n == 0 || n + 1 == u.size()) return {static_cast<double>(n) * dt, u[n]};
  const double curvature = u[n - 1] - 2.0 * u[n] + u[n + 1];  // < 0 at a strict maximum
  if (!(curvature < 0.0)) return {static_cast<double>(n) * dt, u[n]};
  const double offset = 0.5 * (u[n - 1] - u[n + 1]) / curvature;  // in steps, |offset| <= 1/2
  return {(static_cast<double>(n) + offset) * dt, u[n] - 0.25 * (u[n - 1] - u[n + 1]) * offset};
}

// What the observables read at one observation: u(h/2) and the wall shear stress of every
// realisation.
struct CouetteSample {
  std::vector<double> mid_gap_velocity, wall_shear_stress;
};

// The mean over the realisations, and the sample standard deviation of u about it.
double realisation_mean(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  return mean;
}
double realisation_spread(const std::vector<double>& u) {
  const double mean = realisation_mean(u);
  double squares = 0.0;
  for (double v : u) squares += std::pow(v - mean, 2);
  return std::sqrt(squares / static_cast<double>(u.size() - 1));
}

class CouetteMethod final : public Method {
 public:
  CouetteMethod(const Scene& scene, std::unique_ptr<CouetteEngine> engine, bool stochastic)
      : scene_(scene), parameters_(couette_parameters(scene)), engine_(std::move(engine)),
        stochastic_(stochastic), hookean_(scene.polymer.spring == SpringLaw::hookean),
        exact_(parameters_.beta, parameters_.elasticity()),
        mid_gap_history_(engine_->realisations()) {
    register_observables();
    const double duration = scene.time.dt * static_cast<double>(scene.time.steps);
    // Velocity profiles through the start-up (the overshoot peaks near t = 0.25 lambda at the
    // default elasticity) and at the end of the run.
    for (double t : {0.05, 0.1, 0.25, 0.5, 1.0, duration})
      if (t <= duration) profile_steps_.push_back(std::max<std::uint64_t>(1, std::llround(t / scene.time.dt)));
    record_mid_gap();
  }

  void step() override {
    engine_->step();
    ++steps_;
    record_mid_gap();
    if (std::find(profile_steps_.begin(), profile_steps_.end(), steps_) != profile_steps_.end()) record_profile();
  }
  std::uint64_t steps_taken() const override { return steps_; }
  double time() const override { return static_cast<double>(steps_) * scene_.time.dt; }
  const std::vector<std::string>& observable_names() const override { return observables_.names(); }

  void observe(std::vector<double>& values) const override {
    CouetteSample sample;
    for (std::size_t k = 0; k < engine_->realisations(); ++k) {
      sample.mid_gap_velocity.push_back(engine_->mid_gap_velocity(k));
      sample.wall_shear_stress.push_back(engine_->wall_shear_stress(k));
    }
    values = observables_.values(sample);
  }

  std::optional<double> steady_reference(std::size_t k) const override {
    return observables_.reference(k, std::nullopt);
  }
  std::optional<double> reference_at(std::size_t k, double t) const override { return observables_.reference(k, t); }

  std::optional<std::string> instability() const override { return engine_->failure(); }

  bool noise_free() const override { return !stochastic_; }

  std::map<std::string, double> groups() const override {
    std::map<std::string, double> g{{"Wi", parameters_.weissenberg}, {"Re", parameters_.reynolds},
                                    {"beta", parameters_.beta}, {"E", parameters_.elasticity()},
                                    {"cells", static_cast<double>(parameters_.cells)},
                                    {"dimension", static_cast<double>(scene_.dimension)}};
    if (stochastic_) {
      g["realisations"] = static_cast<double>(engine_->realisations());
      g["dumbbells"] = static_cast<double>(scene_.polymer.dumbbells);
    }
    if (!hookean_) g["b"] = scene_.spring().b;
    return g;
  }

  std::vector<ObservableResult> run_observables() const override {
    const std::vector<double> times = step_times();
    const double dt = scene_.time.dt;
    const auto [u_peak, u_peak_se] = jackknife(mid_gap_history_, [&](const auto& u) { return sampled_peak(u, dt).second; });
    const auto [t_peak, t_peak_se] = jackknife(mid_gap_history_, [&](const auto& u) { return sampled_peak(u, dt).first; });
    std::vector<ObservableResult> out;
    std::optional<double> u_peak_exact, t_peak_exact;
    if (hookean_) {
      const auto peak = exact_.mid_gap_peak(times.back());
      t_peak_exact = peak.first;
      u_peak_exact = peak.second;
    }
    out.push_back({"u_mid_peak", u_peak, u_peak_se, u_peak_exact});
    out.push_back({"t_u_mid_peak", t_peak, t_peak_se, t_peak_exact});
    if (hookean_) {
      std::vector<double> exact(times.size());
      for (std::size_t n = 0; n < times.size(); ++n) exact[n] = exact_.velocity(0.5, times[n]);
      const auto [rms, rms_se] = jackknife(mid_gap_history_, [&](const auto& u) {
        double squares = 0.0;
        for (std::size_t n = 0; n < u.size(); ++n) squares += (u[n] - exact[n]) * (u[n] - exact[n]);
        return std::sqrt(squares / static_cast<double>(u.size()));
      });
      out.push_back({"u_mid_rms_error", rms, rms_se, 0.0});
    }
    if (stochastic_ && mid_gap_history_.size() >= 2) out.push_back(startup_noise(times));
    return out;
  }

  void write_state(const hdf5::Group& group) const override {
    const std::size_t cells = parameters_.cells;
    group.attribute("units", std::string("y in h, t in lambda_H, u in U, stresses in eta_0 U/h"));
    group.attribute("step", static_cast<std::int64_t>(steps_));
    group.attribute("time", time());
    std::vector<double> nodes(cells + 1), centres(cells);
    const continuum::StaggeredGrid grid(cells);
    for (std::size_t i = 0; i <= cells; ++i) nodes[i] = grid.node(i);
    for (std::size_t j = 0; j < cells; ++j) centres[j] = grid.centre(j);
    group.write("y_nodes", nodes);
    group.write("y_cells", centres);
    // Velocity profiles u(y, t), the mean over realisations (rows: profile_times).
    std::vector<double> times, profiles, exact;
    for (const auto& [t, u] : profiles_) {
      times.push_back(t);
      profiles.insert(profiles.end(), u.begin(), u.end());
      for (double y : nodes) exact.push_back(hookean_ ? exact_.velocity(y, t) : std::nan(""));
    }
    group.write("profile_times", times);
    if (!times.empty()) {
      group.write("velocity_profiles", profiles, times.size(), cells + 1);
      group.write("velocity_profiles_reference", exact, times.size(), cells + 1);
    }
    // The final state of every realisation: velocity at the nodes, N1 at the cell centres.
    const std::size_t r = engine_->realisations();
    std::vector<double> u, n1;
    for (std::size_t k = 0; k < r; ++k) {
      const auto uk = engine_->velocity(k), nk = engine_->first_normal_stress(k);
      u.insert(u.end(), uk.begin(), uk.end());
      n1.insert(n1.end(), nk.begin(), nk.end());
    }
    group.write("velocity", u, r, cells + 1);
    group.write("n1", n1, r, cells);
    // u(h/2, t) of every realisation at every step.
    std::vector<double> history;
    for (const auto& h : mid_gap_history_) history.insert(history.end(), h.begin(), h.end());
    group.write("u_mid_realisations", history, r, mid_gap_history_.front().size());
  }

  // Checkpoints: the step, u(h/2, t) of every realisation so far, the profiles recorded so
  // far, and the engine's state.
  bool can_checkpoint() const override { return true; }
  void write_checkpoint(const hdf5::Group& group) const override {
    group.attribute("step", static_cast<std::int64_t>(steps_));
    std::vector<double> history, times, profiles;
    for (const auto& h : mid_gap_history_) history.insert(history.end(), h.begin(), h.end());
    for (const auto& [t, u] : profiles_) {
      times.push_back(t);
      profiles.insert(profiles.end(), u.begin(), u.end());
    }
    group.write("u_mid_history", history);
    group.attribute("profiles", static_cast<std::int64_t>(times.size()));
    if (!times.empty()) {
      group.write("profile_times", times);
      group.write("profiles", profiles);
    }
    engine_->write_checkpoint(group.group("engine"));
  }
  void restore_checkpoint(const hdf5::Group& group) override {
    steps_ = static_cast<std::uint64_t>(group.read_int64_attribute("step"));
    const std::vector<double> history = group.read_doubles("u_mid_history");
    const std::size_t length = steps_ + 1;
    if (history.size() != mid_gap_history_.size() * length) {
      throw std::runtime_error("checkpoint: u_mid_history holds " + std::to_string(history.size()) +
                               " values, not " + std::to_string(mid_gap_history_.size() * length));
    }
    for (std::size_t r = 0; r < mid_gap_history_.size(); ++r)
      mid_gap_history_[r].assign(history.begin() + r * length, history.begin() + (r + 1) * length);
    profiles_.clear();
    if (group.read_int64_attribute("profiles") > 0) {
      const std::vector<double> times = group.read_doubles("profile_times"), profiles = group.read_doubles("profiles");
      const std::size_t nodes = parameters_.cells + 1;
      for (std::size_t k = 0; k < times.size(); ++k)
        profiles_.emplace_back(times[k], std::vector<double>(profiles.begin() + k * nodes, profiles.begin() + (k + 1) * nodes));
    }
    engine_->restore_checkpoint(group.open("engine"));
  }

  std::vector<Profile> profiles() const override {
    const continuum::StaggeredGrid grid(parameters_.cells);
    std::vector<Profile> out;
    for (const auto& [t, u] : profiles_) {
      Profile profile{"u", t, {}, u, {}};
      for (std::size_t i = 0; i <= parameters_.cells; ++i) {
        profile.position.push_back(grid.node(i));
        if (hookean_) profile.reference.push_back(exact_.velocity(grid.node(i), t));
      }
      out.push_back(std::move(profile));
    }
    return out;
  }

 private:
  // u_mid and wall_shear_stress, the means over the realisations, and u_mid_std. Steady Couette
  // flow is u = y for any fluid (u_mid = 1/2); the wall stress is eta_0 U/h (1 in these units)
  // for Oldroyd-B, lower for the shear-thinning FENE fluids; along the run the exact Oldroyd-B
  // curves.
  void register_observables() {
    const bool hookean = hookean_;
    const continuum::StartupCouetteReference exact = exact_;
    observables_.add("u_mid", [](const CouetteSample& s) { return realisation_mean(s.mid_gap_velocity); },
                     [hookean, exact](std::optional<double> t) -> std::optional<double> {
                       if (!t) return 0.5;
                       if (!hookean) return std::nullopt;
                       return exact.velocity(0.5, *t);
                     });
    observables_.add("wall_shear_stress", [](const CouetteSample& s) { return realisation_mean(s.wall_shear_stress); },
                     [hookean, exact](std::optional<double> t) -> std::optional<double> {
                       if (!hookean) return std::nullopt;
                       return t ? exact.shear_stress(0.0, *t) : 1.0;
                     });
    if (stochastic_) observables_.add("u_mid_std", [](const CouetteSample& s) { return realisation_spread(s.mid_gap_velocity); });
  }

  // u_mid_std_startup: the root mean square over the steps of the start-up, 0 < t <= 2
  // lambda_H, of the sample standard deviation of u(h/2, t) over the R realisations; its
  // standard error is that of one sample deviation of R Gaussian values, sigma/sqrt(2(R-1)),
  // an upper bound for the pooled one.
  ObservableResult startup_noise(const std::vector<double>& times) const {
    const double r = static_cast<double>(mid_gap_history_.size());
    double pooled = 0.0;
    std::size_t samples = 0;
    for (std::size_t n = 1; n < times.size() && times[n] <= 2.0 + 1e-9; ++n, ++samples) {
      double mean = 0.0, squares = 0.0;
      for (const auto& u : mid_gap_history_) mean += u[n] / r;
      for (const auto& u : mid_gap_history_) squares += (u[n] - mean) * (u[n] - mean);
      pooled += squares / (r - 1.0);
    }
    const double deviation = samples > 0 ? std::sqrt(pooled / static_cast<double>(samples)) : 0.0;
    return {"u_mid_std_startup", deviation, deviation / std::sqrt(2.0 * (r - 1.0)), std::nullopt};
  }

  void record_mid_gap() {
    for (std::size_t k = 0; k < engine_->realisations(); ++k)
      mid_gap_history_[k].push_back(engine_->mid_gap_velocity(k));
  }
  void record_profile() {
    const std::size_t r = engine_->realisations();
    std::vector<double> mean(parameters_.cells + 1, 0.0);
    for (std::size_t k = 0; k < r; ++k) {
      const auto u = engine_->velocity(k);
      for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += u[i] / static_cast<double>(r);
    }
    profiles_.emplace_back(time(), mean);
  }
  std::vector<double> step_times() const {
    std::vector<double> t(mid_gap_history_.front().size());
    for (std::size_t n = 0; n < t.size(); ++n) t[n] = static_cast<double>(n) * scene_.time.dt;
    return t;
  }

  Scene scene_;
  continuum::CouetteParameters parameters_;
  std::unique_ptr<CouetteEngine> engine_;
  bool stochastic_, hookean_;
  continuum::StartupCouetteReference exact_;
  ObservableList<CouetteSample> observables_;
  std::uint64_t steps_ = 0;
  std::vector<std::vector<double>> mid_gap_history_;  // [realisation][step]
  std::vector<std::uint64_t> profile_steps_;
  std::vector<std::pair<double, std::vector<double>>> profiles_;
};

std::unique_ptr<Method> make_stochastic(const Scene& scene, const std::string& name, bcf::NoiseCorrelation correlation,
                                        const ranks::Team& team) {
  require_startup_couette(scene, name);
  const auto p = couette_parameters(scene);
  const double per_realisation = static_cast<double>(scene.polymer.dumbbells) * scene.dimension * sizeof(double) *
                                 (correlation == bcf::NoiseCorrelation::independent_cells ? 2.0 * p.cells : p.cells);
  require_memory(per_realisation * static_cast<double>(scene.couette.realisations),
                 "the " + name + " dumbbells (" + std::to_string(scene.couette.realisations) + " realisations)");
  return std::make_unique<CouetteMethod>(scene, std::make_unique<StochasticEngine>(scene, p, correlation, team), true);
}

}  // namespace

std::unique_ptr<Method> make_couette_method(const Scene& scene, std::unique_ptr<CouetteEngine> engine, bool stochastic) {
  return std::make_unique<CouetteMethod>(scene, std::move(engine), stochastic);
}

std::unique_ptr<Method> make_continuum_method(const Scene& scene) {
  try {
    continuum::check_closure(scene.spring());
  } catch (const std::invalid_argument& error) {
    throw SceneError("scene key 'polymer.spring' = \"" + std::string(polymer::to_string(scene.polymer.spring)) +
                     "\": " + error.what() + ". The continuum method takes polymer.spring = \"hookean\" or "
                     "\"fene\"; the ensemble, sph (periodic box), bcf and connffessit methods run every spring law");
  }
  if (scene.flow.type != FlowType::startup_couette) return make_homogeneous_continuum_method(scene);
  const auto p = couette_parameters(scene);
  return std::make_unique<CouetteMethod>(scene, std::make_unique<ContinuumEngine>(scene, p), false);
}

std::unique_ptr<Method> make_bcf_method(const Scene& scene, const ranks::Team& team) {
  return make_stochastic(scene, "bcf", bcf::NoiseCorrelation::configuration_fields, team);
}

std::unique_ptr<Method> make_connffessit_method(const Scene& scene, const ranks::Team& team) {
  return make_stochastic(scene, "connffessit", bcf::NoiseCorrelation::independent_cells, team);
}

}  // namespace qflow::compare

#include "compare/summary.h"

#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "compare/record_json.h"

namespace qflow::compare {

namespace {

nlohmann::json number_or_null(std::optional<double> x) {
  if (!x || !std::isfinite(*x)) return nullptr;
  return *x;
}

// The window's correlation time and every estimator's standard error (null for whole-run
// observables and noise-free methods); `converged` false flags a window of fewer than 50
// correlation times, whose standard error is not to be trusted.
void add_window_statistics(nlohmann::json& entry, const std::optional<WindowStatistics>& w) {
  entry["tau_int"] = w ? number_or_null(w->tau_int) : nullptr;
  entry["effective_samples"] = w ? number_or_null(w->effective_samples) : nullptr;
  entry["converged"] = w ? nlohmann::json(w->converged) : nullptr;
  entry["stderr_autocorrelation"] = w ? number_or_null(w->stderr_autocorrelation) : nullptr;
  entry["stderr_blocking"] = w ? number_or_null(w->stderr_blocking) : nullptr;
  entry["stderr_blocks"] = w ? number_or_null(w->stderr_blocks) : nullptr;
}

// A combination of replicas: how many, the two standard errors and their ratio.
void add_replica_statistics(nlohmann::json& entry, const ReplicaStatistics& r) {
  nlohmann::json means = nlohmann::json::array();
  for (double m : r.means) means.push_back(number_or_null(m));
  entry["replicas"] = {{"count", r.count}, {"stderr_replicas", number_or_null(r.stderr_replicas)},
                       {"stderr_within", number_or_null(r.stderr_within)},
                       {"calibration", number_or_null(r.calibration())}, {"means", means}};
}

nlohmann::json run_json(const RunRecord& record) {
  nlohmann::json j;
  j["qflow_version"] = qflow_version;
  j["method"] = record.method;
  if (!record.form.empty()) j["form"] = record.form;
  j["label"] = record.label;
  j["directory"] = record.directory;
  j["parameters"] = record.parameters;
  j["status"] = record.status;
  j["failure"] = record.failure_reason
                     ? nlohmann::json{{"reason", *record.failure_reason},
                                      {"time", number_or_null(record.failure_time)}}
                     : nlohmann::json(nullptr);
  j["cost"] = {{"wall_s", record.cost.wall_s}, {"cpu_s", record.cost.cpu_s},
               {"steps", record.cost.steps}, {"threads", record.cost.threads},
               {"ranks", record.cost.ranks}, {"peak_rss_mb", record.cost.peak_rss_mb}};
  nlohmann::json observables = nlohmann::json::object();
  for (const auto& o : record.observables) {
    // Error measures against the exact value: the bias mean - exact, and the root-mean-square
    // error sqrt(bias^2 + stderr^2) of the estimate.
    std::optional<double> bias, rms_error;
    if (o.reference) {
      bias = o.mean - *o.reference;
      rms_error = std::hypot(*bias, o.standard_error);
    }
    nlohmann::json entry = {{"mean", number_or_null(o.mean)}, {"stderr", number_or_null(o.standard_error)},
                            {"reference", number_or_null(o.reference)}, {"bias", number_or_null(bias)},
                            {"rms_error", number_or_null(rms_error)}};
    entry["reference_window"] = number_or_null(o.window_reference);
    add_window_statistics(entry, o.window);
    if (o.replicas) add_replica_statistics(entry, *o.replicas);
    observables[o.name] = entry;
  }
  j["observables"] = observables;
  if (record.green_kubo) j["green_kubo"] = green_kubo_json(*record.green_kubo);
  j["groups"] = record.groups;
  j["units"] = "reduced: time lambda_H, length L0, mass density rho0; stresses are the polymer "
               "extra stress (tension positive) in rho0 L0^2 / lambda_H^2";
  return j;
}

}  // namespace

nlohmann::json scene_json(const Scene& scene) {
  const toml::table table = toml::parse(scene.to_toml());
  std::ostringstream text;
  text << toml::json_formatter{table};
  nlohmann::json j = nlohmann::json::parse(text.str());
  j["name"] = scene.name;
  return j;
}

nlohmann::json summary_json(const RunRecord& record, const Scene& scene) {
  nlohmann::json j = run_json(record);
  j["scene"] = scene_json(scene);
  return j;
}

nlohmann::json comparison_json(const Comparison& comparison, const Scene& scene) {
  nlohmann::json j;
  j["qflow_version"] = qflow_version;
  j["scene"] = scene_json(scene);
  j["wall_s"] = comparison.wall_s;
  j["runs"] = nlohmann::json::array();
  for (const auto& run : comparison.runs) j["runs"].push_back(run_json(run));
  if (!comparison.stability.empty()) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : comparison.stability) {
      points.push_back({{"method", p.method}, {"dt", p.dt}, {"Wi", p.weissenberg},
                        {"classification", p.classification},
                        {"reason", p.reason ? nlohmann::json(*p.reason) : nlohmann::json(nullptr)},
                        {"time", number_or_null(p.time)}, {"relative_error", number_or_null(p.relative_error)},
                        {"directory", p.directory}});
    }
    j["stability"] = {{"tolerance", comparison.stability_tolerance}, {"points", points}};
  }
  return j;
}

}  // namespace qflow::compare

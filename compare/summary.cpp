#include "compare/summary.h"

#include <cmath>
#include <sstream>
#include <toml++/toml.h>

namespace qflow::compare {

namespace {

nlohmann::json number_or_null(std::optional<double> x) {
  if (!x || !std::isfinite(*x)) return nullptr;
  return *x;
}

nlohmann::json run_json(const RunRecord& record) {
  nlohmann::json j;
  j["qflow_version"] = qflow_version;
  j["method"] = record.method;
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
               {"peak_rss_mb", record.cost.peak_rss_mb}};
  nlohmann::json observables = nlohmann::json::object();
  for (const auto& o : record.observables) {
    // Error measures against the exact value: the bias mean - exact, and the root-mean-square
    // error sqrt(bias^2 + stderr^2) of the estimate.
    std::optional<double> bias, rms_error;
    if (o.reference) {
      bias = o.mean - *o.reference;
      rms_error = std::hypot(*bias, o.standard_error);
    }
    observables[o.name] = {{"mean", number_or_null(o.mean)}, {"stderr", number_or_null(o.standard_error)},
                           {"reference", number_or_null(o.reference)}, {"bias", number_or_null(bias)},
                           {"rms_error", number_or_null(rms_error)}};
  }
  j["observables"] = observables;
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

#include "compare/record_json.h"

#include <cmath>
#include <limits>

namespace qflow::compare {
namespace {

using nlohmann::json;

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
double number(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

json numbers(const std::vector<double>& xs) {
  json out = json::array();
  for (double x : xs) out.push_back(number(x));
  return out;
}
std::vector<double> numbers(const json& j) {
  std::vector<double> out;
  for (const auto& x : j) out.push_back(number(x));
  return out;
}

template <class T>
json optional(const std::optional<T>& x) {
  return x ? json(*x) : json(nullptr);
}
template <class T>
std::optional<T> optional(const json& j) {
  return j.is_null() ? std::nullopt : std::optional<T>(j.get<T>());
}

// GreenKuboCurves field by field; `to` true writes j from c, false reads c from j.
void green_kubo_fields(json& j, GreenKuboCurves& c, bool to) {
  const std::pair<const char*, std::vector<double>*> curves[] = {
      {"lag", &c.lag}, {"G", &c.modulus}, {"G_stderr", &c.modulus_stderr}, {"G_reference", &c.modulus_reference},
      {"omega", &c.omega}, {"storage", &c.storage}, {"storage_stderr", &c.storage_stderr},
      {"storage_reference", &c.storage_reference}, {"loss", &c.loss}, {"loss_stderr", &c.loss_stderr},
      {"loss_reference", &c.loss_reference}};
  const std::pair<const char*, double*> scalars[] = {{"cutoff", &c.cutoff}, {"eta_p", &c.viscosity},
                                                     {"eta_p_stderr", &c.viscosity_stderr},
                                                     {"eta_p_reference", &c.viscosity_reference}};
  for (const auto& [name, values] : curves) {
    if (to) j[name] = numbers(*values);
    else *values = numbers(j.at(name));
  }
  for (const auto& [name, value] : scalars) {
    if (to) j[name] = number(*value);
    else *value = number(j.at(name));
  }
  if (to) j["blocks"] = c.blocks;
  else c.blocks = j.at("blocks");
}

}  // namespace

json green_kubo_json(const GreenKuboCurves& curves) {
  json j = json::object();
  GreenKuboCurves copy = curves;
  green_kubo_fields(j, copy, true);
  return j;
}

json record_to_json(const RunRecord& r) {
  json j = {{"label", r.label}, {"method", r.method}, {"form", r.form}, {"directory", r.directory},
            {"parameters", r.parameters}, {"status", r.status},
            {"failure_reason", optional(r.failure_reason)}, {"failure_time", optional(r.failure_time)},
            {"groups", r.groups},
            {"cost", {{"wall_s", r.cost.wall_s}, {"cpu_s", r.cost.cpu_s}, {"steps", r.cost.steps},
                      {"threads", r.cost.threads}, {"ranks", r.cost.ranks}, {"peak_rss_mb", r.cost.peak_rss_mb}}},
            {"observables", json::array()}, {"series", json::array()}, {"profiles", json::array()},
            {"scatters", json::array()}};
  for (const auto& o : r.observables) {
    json entry = {{"name", o.name}, {"mean", number(o.mean)}, {"stderr", number(o.standard_error)},
                  {"reference", optional(o.reference)}, {"window_reference", optional(o.window_reference)},
                  {"window", nullptr}};
    if (o.window) {
      const WindowStatistics& w = *o.window;
      entry["window"] = {{"tau_int", number(w.tau_int)}, {"effective_samples", number(w.effective_samples)},
                         {"converged", w.converged}, {"stderr_autocorrelation", number(w.stderr_autocorrelation)},
                         {"stderr_blocking", number(w.stderr_blocking)}, {"stderr_blocks", number(w.stderr_blocks)}};
    }
    j["observables"].push_back(entry);
  }
  for (const auto& s : r.series)
    j["series"].push_back({{"name", s.name}, {"time", numbers(s.time)}, {"value", numbers(s.value)},
                           {"reference", numbers(s.reference)}});
  for (const auto& p : r.profiles)
    j["profiles"].push_back({{"name", p.name}, {"time", p.time}, {"position", numbers(p.position)},
                             {"value", numbers(p.value)}, {"reference", numbers(p.reference)}});
  for (const auto& c : r.scatters)
    j["scatters"].push_back({{"name", c.name}, {"time", c.time}, {"x", numbers(c.x)}, {"y", numbers(c.y)},
                             {"reference_covariance", numbers(c.reference_covariance)}});
  j["green_kubo"] = r.green_kubo ? green_kubo_json(*r.green_kubo) : json(nullptr);
  return j;
}

RunRecord record_from_json(const json& j) {
  RunRecord r;
  r.label = j.at("label");
  r.method = j.at("method");
  r.form = j.at("form");
  r.directory = j.at("directory");
  r.parameters = j.at("parameters").get<std::map<std::string, double>>();
  r.status = j.at("status");
  r.failure_reason = optional<std::string>(j.at("failure_reason"));
  r.failure_time = optional<double>(j.at("failure_time"));
  r.groups = j.at("groups").get<std::map<std::string, double>>();
  const json& c = j.at("cost");
  r.cost = {c.at("wall_s"), c.at("cpu_s"), c.at("steps"), c.at("threads"), c.at("peak_rss_mb"), c.at("ranks")};
  for (const auto& o : j.at("observables")) {
    ObservableResult result{o.at("name"), number(o.at("mean")), number(o.at("stderr")),
                            optional<double>(o.at("reference"))};
    result.window_reference = optional<double>(o.at("window_reference"));
    if (const json& w = o.at("window"); !w.is_null()) {
      result.window = WindowStatistics{number(w.at("tau_int")), number(w.at("effective_samples")), w.at("converged"),
                                       number(w.at("stderr_autocorrelation")), number(w.at("stderr_blocking")),
                                       number(w.at("stderr_blocks"))};
    }
    r.observables.push_back(std::move(result));
  }
  for (const auto& s : j.at("series"))
    r.series.push_back({s.at("name"), numbers(s.at("time")), numbers(s.at("value")), numbers(s.at("reference"))});
  for (const auto& p : j.at("profiles"))
    r.profiles.push_back({p.at("name"), p.at("time"), numbers(p.at("position")), numbers(p.at("value")),
                          numbers(p.at("reference"))});
  for (const auto& c : j.at("scatters"))
    r.scatters.push_back({c.at("name"), c.at("time"), numbers(c.at("x")), numbers(c.at("y")),
                          numbers(c.at("reference_covariance"))});
  if (json g = j.at("green_kubo"); !g.is_null()) green_kubo_fields(g, r.green_kubo.emplace(), false);
  return r;
}

}  // namespace qflow::compare

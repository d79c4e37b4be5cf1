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

}  // namespace

json record_to_json(const RunRecord& r) {
  json j = {{"label", r.label}, {"method", r.method}, {"directory", r.directory},
            {"parameters", r.parameters}, {"status", r.status},
            {"failure_reason", optional(r.failure_reason)}, {"failure_time", optional(r.failure_time)},
            {"groups", r.groups},
            {"cost", {{"wall_s", r.cost.wall_s}, {"cpu_s", r.cost.cpu_s}, {"steps", r.cost.steps},
                      {"threads", r.cost.threads}, {"peak_rss_mb", r.cost.peak_rss_mb}}},
            {"observables", json::array()}, {"series", json::array()}, {"profiles", json::array()},
            {"scatters", json::array()}};
  for (const auto& o : r.observables)
    j["observables"].push_back({{"name", o.name}, {"mean", number(o.mean)},
                                {"stderr", number(o.standard_error)}, {"reference", optional(o.reference)}});
  for (const auto& s : r.series)
    j["series"].push_back({{"name", s.name}, {"time", numbers(s.time)}, {"value", numbers(s.value)},
                           {"reference", numbers(s.reference)}});
  for (const auto& p : r.profiles)
    j["profiles"].push_back({{"name", p.name}, {"time", p.time}, {"position", numbers(p.position)},
                             {"value", numbers(p.value)}, {"reference", numbers(p.reference)}});
  for (const auto& c : r.scatters)
    j["scatters"].push_back({{"name", c.name}, {"time", c.time}, {"x", numbers(c.x)}, {"y", numbers(c.y)},
                             {"reference_covariance", numbers(c.reference_covariance)}});
  return j;
}

RunRecord record_from_json(const json& j) {
  RunRecord r;
  r.label = j.at("label");
  r.method = j.at("method");
  r.directory = j.at("directory");
  r.parameters = j.at("parameters").get<std::map<std::string, double>>();
  r.status = j.at("status");
  r.failure_reason = optional<std::string>(j.at("failure_reason"));
  r.failure_time = optional<double>(j.at("failure_time"));
  r.groups = j.at("groups").get<std::map<std::string, double>>();
  const json& c = j.at("cost");
  r.cost = {c.at("wall_s"), c.at("cpu_s"), c.at("steps"), c.at("threads"), c.at("peak_rss_mb")};
  for (const auto& o : j.at("observables"))
    r.observables.push_back({o.at("name"), number(o.at("mean")), number(o.at("stderr")),
                             optional<double>(o.at("reference"))});
  for (const auto& s : j.at("series"))
    r.series.push_back({s.at("name"), numbers(s.at("time")), numbers(s.at("value")), numbers(s.at("reference"))});
  for (const auto& p : j.at("profiles"))
    r.profiles.push_back({p.at("name"), p.at("time"), numbers(p.at("position")), numbers(p.at("value")),
                          numbers(p.at("reference"))});
  for (const auto& c : j.at("scatters"))
    r.scatters.push_back({c.at("name"), c.at("time"), numbers(c.at("x")), numbers(c.at("y")),
                          numbers(c.at("reference_covariance"))});
  return r;
}

}  // namespace qflow::compare

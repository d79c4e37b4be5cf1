#include "compare/report/runs.h"

#include <algorithm>

#include "compare/report/accuracy.h"

namespace qflow::compare::report {

bool finished(const RunRecord& run) { return run.status == "ok"; }

std::optional<double> parameter(const RunRecord& run, const std::string& key) {
  const auto found = run.parameters.find(key);
  if (found == run.parameters.end()) return std::nullopt;
  return found->second;
}

std::map<std::string, double> resolution(const RunRecord& run) {
  std::map<std::string, double> out = run.parameters;
  out.erase("shear_rate");
  return out;
}

std::string method_name(const RunRecord& run) { return run.form.empty() ? run.method : run.method + " " + run.form; }

std::vector<std::string> methods(const Comparison& comparison) {
  std::vector<std::string> out;
  for (const auto& run : comparison.runs)
    if (std::find(out.begin(), out.end(), method_name(run)) == out.end()) out.push_back(method_name(run));
  return out;
}

std::vector<std::string> map_methods(const Comparison& comparison) {
  std::vector<std::string> out;
  for (const auto& p : comparison.stability)
    if (std::find(out.begin(), out.end(), p.method) == out.end()) out.push_back(p.method);
  return out;
}

std::vector<const RunRecord*> runs_of(const Comparison& comparison, const std::string& method) {
  std::vector<const RunRecord*> out;
  for (const auto& run : comparison.runs)
    if (method_name(run) == method) out.push_back(&run);
  return out;
}

std::vector<std::string> observable_names(const std::vector<const RunRecord*>& runs) {
  std::vector<std::string> out;
  for (const auto* run : runs)
    for (const auto& o : run->observables)
      if (std::find(out.begin(), out.end(), o.name) == out.end()) out.push_back(o.name);
  return out;
}

std::optional<std::string> headline_observable(const Comparison& comparison) {
  std::optional<std::string> first;
  for (const auto& run : comparison.runs) {
    if (!finished(run)) continue;
    for (const auto& o : run.observables) {
      if (!relative_error(o)) continue;
      if (o.name == "eta_p" || o.name == "u_mid_peak") return o.name;
      if (!first) first = o.name;
    }
  }
  return first;
}

}  // namespace qflow::compare::report

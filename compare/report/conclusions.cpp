// The report's "Conclusions" list (compare/report.h): sentences generated from the numbers
// alone, run by run and method by method.
#include <algorithm>
#include <cmath>
#include <utility>

#include "compare/report.h"
#include "compare/report/accuracy.h"
#include "compare/statistics.h"
#include "compare/report/charts.h"
#include "compare/report/format.h"
#include "compare/report/runs.h"

namespace qflow::compare::report {
namespace {

// "2 runs unstable: LABEL (reason, at t = 3.2); ..." for each status other than "ok", or
// "all 6 runs finished" when every run did.
std::vector<std::string> stability_sentences(const Comparison& comparison) {
  std::vector<std::pair<std::string, std::vector<const RunRecord*>>> by_status;
  for (const auto& run : comparison.runs) {
    if (finished(run)) continue;
    auto group = std::find_if(by_status.begin(), by_status.end(),
                              [&](const auto& g) { return g.first == run.status; });
    if (group == by_status.end()) group = by_status.insert(by_status.end(), {run.status, {}});
    group->second.push_back(&run);
  }
  if (by_status.empty())
    return {comparison.runs.size() == 1
                ? "the run finished"
                : "all " + count_of(comparison.runs.size(), "run") + " finished"};
  std::vector<std::string> out;
  for (const auto& [status, runs] : by_status) {
    std::string sentence = count_of(runs.size(), "run") + " " + status + ":";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunRecord& run = *runs[i];
      std::vector<std::string> details;
      if (run.failure_reason) details.push_back(*run.failure_reason);
      if (run.failure_time) details.push_back("at t = " + number(*run.failure_time));
      sentence += (i == 0 ? " " : "; ") + run.label;
      if (!details.empty())
        sentence += " (" + details[0] + (details.size() > 1 ? ", " + details[1] : "") + ")";
    }
    out.push_back(sentence);
  }
  return out;
}

// "ensemble: 14 of 14 observables within 4 standard errors of the exact value", counting every
// observable with an exact value over the method's finished runs.
std::string agreement_sentence(const std::string& method,
                               const std::vector<const RunRecord*>& runs) {
  std::size_t judged = 0, agreeing = 0, not_judged = 0;
  bool noise_free = false;
  for (const auto* run : runs) {
    if (!finished(*run)) continue;
    for (const auto& o : run->observables) {
      if (!o.reference) continue;
      if (unconverged(o)) {
        ++not_judged;
        continue;
      }
      ++judged;
      if (agrees(o)) ++agreeing;
      if (!(o.standard_error > 0.0)) noise_free = true;
    }
  }
  const std::string unjudged =
      not_judged == 0 ? ""
                      : "; " + count_of(not_judged, "value") + " not judged, their windows shorter than " +
                            number(compare::kConvergedCorrelationTimes) + " correlation times (unconverged)";
  if (judged == 0 && not_judged == 0) return method + ": no finished run has an observable with an exact value";
  return method + ": " + std::to_string(agreeing) + " of " + count_of(judged, "observable") +
         " within " + number(kAgreementStandardErrors) + " standard errors of the exact value" +
         (noise_free ? " (noise-free ones within " + percent(kNoiseFreeTolerance) + ")" : "") + unjudged;
}

// "ensemble: the largest deviation is eta_p at shear_rate=10 (2.1 standard errors above the
// exact value)", over the method's finished runs; nothing when no deviation is measurable.
std::optional<std::string> largest_deviation_sentence(const std::string& method,
                                                      const std::vector<const RunRecord*>& runs) {
  const RunRecord* worst_run = nullptr;
  const ObservableResult* worst = nullptr;
  double worst_z = 0.0;
  for (const auto* run : runs) {
    if (!finished(*run)) continue;
    for (const auto& o : run->observables) {
      const auto z = standard_errors_off(o);
      if (z && (worst == nullptr || std::abs(*z) > std::abs(worst_z))) {
        worst_run = run, worst = &o, worst_z = *z;
      }
    }
  }
  if (worst == nullptr) return std::nullopt;
  return method + ": the largest deviation is " + worst->name + " " + run_place(*worst_run) + " (" +
         standard_errors_text(std::abs(worst_z)) + " " + (worst_z >= 0.0 ? "above" : "below") +
         " the exact value)";
}

// "ensemble: reaching 1% error in eta_p took 0.8 CPU-s at dumbbells=10000": the cheapest
// finished run whose deviation and standard error are both within 1% of the exact value, or
// the closest run when none is; nothing when no run has an exact value of the observable.
std::optional<std::string> cost_sentence(const std::string& method,
                                         const std::vector<const RunRecord*>& runs,
                                         const std::string& headline) {
  const RunRecord* cheapest = nullptr;
  const RunRecord* closest = nullptr;
  double closest_bound = 0.0;
  for (const auto* run : runs) {
    const auto* o = run->observable(headline);
    if (!finished(*run) || o == nullptr) continue;
    const auto bound = error_bound(*o);
    if (!bound) continue;
    if (*bound <= kTargetRelativeError && (!cheapest || run->cost.cpu_s < cheapest->cost.cpu_s))
      cheapest = run;
    if (!closest || *bound < closest_bound) closest = run, closest_bound = *bound;
  }
  const std::string target = percent(kTargetRelativeError) + " error in " + headline;
  if (cheapest)
    return method + ": reaching " + target + " (deviation and standard error both below it) took " +
           number(cheapest->cost.cpu_s, 3) + " CPU-s " + run_place(*cheapest);
  if (closest)
    return method + ": no run reached " + target + " (closest: " + percent(closest_bound) + " in " +
           number(closest->cost.cpu_s, 3) + " CPU-s " + run_place(*closest) + ")";
  return std::nullopt;
}

}  // namespace
}  // namespace qflow::compare::report

namespace qflow::compare {

std::vector<std::string> conclusions(const Comparison& comparison) {
  using namespace report;
  if (comparison.runs.empty() && comparison.stability.empty()) return {"the comparison holds no runs"};
  std::vector<std::string> out = stability_sentences(comparison);
  const auto headline = headline_observable(comparison);
  for (const auto& method : methods(comparison)) {
    const auto runs = runs_of(comparison, method);
    out.push_back(agreement_sentence(method, runs));
    if (auto sentence = largest_deviation_sentence(method, runs)) out.push_back(*sentence);
    if (headline)
      if (auto sentence = cost_sentence(method, runs, *headline)) out.push_back(*sentence);
  }
  for (const auto& method : map_methods(comparison)) out.push_back(stability_map_sentence(comparison, method));
  return out;
}

}  // namespace qflow::compare

#include "compare/stability.h"

#include <algorithm>
#include <cmath>

#include "compare/scene.h"

namespace qflow::compare {
namespace {

// The scene key that sets the Weissenberg number of the scene's flow.
std::string weissenberg_key(const Scene& scene) {
  switch (scene.flow.type) {
    case FlowType::shear: return "flow.shear_rate";
    case FlowType::elongation: return "flow.elongation_rate";
    case FlowType::startup_couette: return "couette.Wi";
    default: return "";  // the schema refuses stability.Wi for other flows
  }
}

}  // namespace

std::vector<PlannedRun> plan_stability(const std::string& scene_source,
                                       const std::vector<std::string>& overrides) {
  const Scene scene = load_scene(scene_source, overrides);
  const StabilityParameters& map = scene.stability;
  std::vector<PlannedRun> plan;
  if (map.time_steps.empty()) return plan;
  std::vector<double> weissenberg = map.weissenberg;
  if (weissenberg.empty()) weissenberg = {scene.weissenberg()};
  for (const auto& method : scene.compare.methods) {
    for (double wi : weissenberg) {
      for (double dt : map.time_steps) {
        PlannedRun run;
        run.method = method;
        run.overrides = overrides;
        run.overrides.push_back("method=\"" + method + "\"");
        run.overrides.push_back("time.dt=" + format_value(dt));
        const auto steps = static_cast<std::uint64_t>(std::ceil(map.duration / dt - 1e-9));
        run.overrides.push_back("time.steps=" + std::to_string(std::max<std::uint64_t>(steps, 1)));
        // Average over the second half of the run, in blocks of at least lambda_H (the
        // correlation time of the polymer stress), 2 to 10 of them.
        const double window = 0.5 * map.duration;
        run.overrides.push_back("statistics.discard=" + format_value(window));
        run.overrides.push_back("statistics.blocks=" +
                                std::to_string(std::clamp<std::uint64_t>(static_cast<std::uint64_t>(window), 2, 10)));
        run.overrides.push_back("statistics.sample_every=1");
        if (!map.weissenberg.empty()) run.overrides.push_back(weissenberg_key(scene) + "=" + format_value(wi));
        run.parameters = {{"dt", dt}, {"Wi", wi}};
        run.folder = "stability/" + method + "-Wi" + format_value(wi) + "-dt" + format_value(dt);
        plan.push_back(run);
      }
    }
  }
  return plan;
}

StabilityPoint classify_stability(const RunRecord& run, bool refused, double tolerance) {
  StabilityPoint point;
  point.method = run.method;
  point.dt = run.parameters.at("dt");
  point.weissenberg = run.parameters.at("Wi");
  point.directory = run.directory;
  if (refused) {
    point.classification = "refused";
    point.reason = run.failure_reason;
    return point;
  }
  if (run.status != "ok") {
    point.classification = "unstable";
    point.reason = run.failure_reason;
    point.time = run.failure_time;
    return point;
  }
  // The largest relative error beyond noise, (|mean - exact| - 4 stderr) / |exact|, over the
  // observables with a nonzero exact value.
  double worst = 0.0;
  std::string worst_name;
  bool judged = false;
  for (const auto& o : run.observables) {
    const std::optional<double> reference = judged_reference(o);
    if (!reference || *reference == 0.0 || !std::isfinite(o.mean)) continue;
    judged = true;
    const double excess = (std::abs(o.mean - *reference) - 4.0 * o.standard_error) / std::abs(*reference);
    if (excess > worst || worst_name.empty()) worst = std::max(excess, 0.0), worst_name = o.name;
  }
  if (judged) point.relative_error = worst;
  if (judged && worst > tolerance) {
    point.classification = "inaccurate";
    point.reason = worst_name + " off its exact value by " + format_value(100.0 * worst) +
                   "% beyond 4 standard errors";
  } else {
    point.classification = "stable";
    if (!judged) point.reason = "no exact value to judge the accuracy by";
  }
  return point;
}

}  // namespace qflow::compare

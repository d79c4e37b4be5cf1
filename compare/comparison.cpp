#include "compare/comparison.h"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "compare/report.h"
#include "compare/runner.h"
#include "compare/scheduler.h"
#include "compare/scene.h"
#include "compare/stability.h"
#include "compare/summary.h"

namespace qflow::compare {

std::string format_value(double x) {
  std::ostringstream text;
  text << x;
  return text.str();
}

namespace {

// The resolution ladder of a method: the scene key it varies and the values.
std::pair<std::string, std::vector<double>> resolution_ladder(const Scene& scene, const std::string& method) {
  if (method == "ensemble") {
    std::vector<double> values;
    for (auto n : scene.compare.ensemble_dumbbells) values.push_back(static_cast<double>(n));
    if (values.empty()) values.push_back(static_cast<double>(scene.polymer.dumbbells));
    return {"polymer.dumbbells", values};
  }
  // Between walls (start-up Couette) the sph resolution is the lattice rows across the gap.
  if (method == "sph" && scene.flow.type == FlowType::startup_couette)
    return {"sph.gap_particles", {static_cast<double>(scene.sph.gap_particles)}};
  if (method == "sph") {
    std::vector<double> values;
    for (auto n : scene.compare.sph_particles) values.push_back(static_cast<double>(n));
    if (values.empty()) values.push_back(static_cast<double>(scene.sph.particles));
    return {"sph.particles", values};
  }
  // The continuum method in a homogeneous flow is one conformation cell, integrated under error
  // control: a single run, no resolution to vary.
  if (method == "continuum" && scene.flow.type != FlowType::startup_couette) return {"", {0.0}};
  // The grid methods of start-up Couette flow: cells (continuum), configuration fields (bcf),
  // dumbbells per cell (connffessit).
  if (method == "continuum" || method == "bcf" || method == "connffessit") {
    const bool continuum = method == "continuum";
    const auto& ladder = continuum ? scene.compare.continuum_cells
                         : method == "bcf" ? scene.compare.bcf_fields
                                           : scene.compare.connffessit_dumbbells;
    std::vector<double> values;
    for (auto n : ladder) values.push_back(static_cast<double>(n));
    if (values.empty()) values.push_back(static_cast<double>(continuum ? scene.couette.cells : scene.polymer.dumbbells));
    return {continuum ? "couette.cells" : "polymer.dumbbells", values};
  }
  return {"", {}};
}

}  // namespace

std::vector<PlannedRun> plan_comparison(const std::string& scene_source,
                                        const std::vector<std::string>& overrides) {
  const Scene scene = load_scene(scene_source, overrides);
  std::vector<double> shear_rates = scene.compare.shear_rates;
  const bool sweep_shear = scene.flow.type == FlowType::shear && !shear_rates.empty();
  if (!sweep_shear) shear_rates = {scene.flow.shear_rate};

  std::vector<PlannedRun> plan;
  for (const auto& method : scene.compare.methods) {
    const auto [ladder_key, ladder] = resolution_ladder(scene, method);
    for (double rate : shear_rates) {
      for (double resolution : ladder) {
        PlannedRun run;
        run.method = method;
        run.overrides = overrides;
        run.overrides.push_back("method=\"" + method + "\"");
        // Each run its own noise (seed, seed + 1, ...), so that the errors of the runs of a
        // sweep or a ladder are independent; each run's summary records its seed.
        run.overrides.push_back("seed=" + std::to_string((scene.seed + plan.size()) & 0xffffffffu));
        std::string folder = method;
        if (sweep_shear) {
          run.overrides.push_back("flow.shear_rate=" + format_value(rate));
          run.parameters["shear_rate"] = rate;
          folder += "-rate" + format_value(rate);
        }
        if (!ladder_key.empty()) {
          run.overrides.push_back(ladder_key + "=" + format_value(resolution));
          const std::string leaf = ladder_key.substr(ladder_key.rfind('.') + 1);
          run.parameters[leaf] = resolution;
          folder += "-" + leaf + format_value(resolution);
        }
        run.folder = folder;
        load_scene(scene_source, run.overrides);  // refuse a bad variant before anything runs
        plan.push_back(run);
      }
    }
  }
  return plan;
}

Comparison run_comparison(const std::string& scene_source, const std::vector<std::string>& overrides,
                          const ComparisonOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Scene scene = load_scene(scene_source, overrides);
  const std::vector<PlannedRun> plan = plan_comparison(scene_source, overrides);

  const std::vector<PlannedRun> map = plan_stability(scene_source, overrides);

  Comparison comparison;
  comparison.scene_name = scene.name;
  comparison.description = scene.description;
  comparison.stability_tolerance = scene.stability.tolerance;
  std::filesystem::create_directories(options.directory);
  const std::size_t total = plan.size() + map.size();
  for (auto& outcome : run_planned(scene_source, plan, options, 1, total)) comparison.runs.push_back(outcome.record);
  for (const auto& outcome : run_planned(scene_source, map, options, plan.size() + 1, total))
    comparison.stability.push_back(classify_stability(outcome.record, outcome.refused, scene.stability.tolerance));
  comparison.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_file_atomically(options.directory / "comparison.json",
                        comparison_json(comparison, scene).dump(2) + "\n");
  write_report(comparison, options.directory);
  return comparison;
}

}  // namespace qflow::compare

#include "compare/comparison.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "compare/method.h"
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
  return {"", {0.0}};  // a method without a ladder: one run at the scene's own resolution
}

// The scene's counts in steps of time.dt: what a method's own time step rescales
// (method_time_overrides) and what its own assignments may not set (method_setting_overrides).
// The checkpoint and snapshot intervals are 0 when off.
std::vector<std::pair<std::string, std::uint64_t>> step_counts(const Scene& scene) {
  return {{"time.steps", scene.time.steps},
          {"statistics.sample_every", scene.statistics.sample_every},
          {"output.series_every", scene.output.series_every},
          {"output.checkpoint_every", scene.output.checkpoint_every},
          {"output.snapshot_every", scene.output.snapshot_every}};
}

// An assignment of a method's own settings (compare.<method>.set or .forms, named `where`):
// the time keys are compare.<method>.dt's, and the method and the comparison's own keys are not
// the run's to change (SceneError).
void refuse_method_assignment(const Scene& scene, const std::string& method, const std::string& where,
                              const std::string& assignment) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw SceneError(where + " holds '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, equals);
  const auto counts = step_counts(scene);
  const bool counted = std::any_of(counts.begin(), counts.end(), [&](const auto& c) { return c.first == key; });
  if (key.rfind("time.", 0) == 0 || counted)
    throw SceneError(where + " assigns " + key + ": a method's time step and its intervals are compare." + method +
                     ".dt's, which keeps the methods' output times together");
  if (key == "method" || key == "seed" || key.rfind("compare.", 0) == 0 || key.rfind("stability.", 0) == 0)
    throw SceneError(where + " assigns " + key + ": the comparison's own key, not a run's");
}

// A method's own assignments in a comparison (compare.<method>.set): each key=value, for the
// method's runs alone.
std::vector<std::string> method_setting_overrides(const Scene& scene, const std::string& method) {
  const auto own = scene.compare.method_settings.find(method);
  if (own == scene.compare.method_settings.end()) return {};
  for (const std::string& assignment : own->second)
    refuse_method_assignment(scene, method, "scene key 'compare." + method + ".set'", assignment);
  return own->second;
}

// A method's own time step in a comparison (compare.<method>.dt): the method's runs take it,
// with every step count of the scene (step_counts) scaled by time.dt / dt, so that their
// duration and output times are the other methods' (a particle method at its sound-speed step
// beside a grid or an ensemble at its own). Each scaled count must be a whole number of the
// method's steps: SceneError, naming the key, otherwise.
std::vector<std::string> method_time_overrides(const Scene& scene, const std::string& method) {
  const auto own = scene.compare.time_steps.find(method);
  if (own == scene.compare.time_steps.end() || own->second == 0.0) return {};
  const double dt = own->second, ratio = scene.time.dt / dt;
  std::vector<std::string> overrides{"time.dt=" + format_value(dt)};
  for (const auto& [key, count] : step_counts(scene)) {
    if (count == 0) continue;  // an interval that is off
    const double steps = static_cast<double>(count) * ratio, whole = std::round(steps);
    if (whole < 1.0 || std::abs(steps - whole) > 1e-9 * steps) {
      throw SceneError("scene key 'compare." + method + ".dt' = " + format_value(dt) + ": " + key + " = " +
                       std::to_string(count) + " (steps of time.dt = " + format_value(scene.time.dt) + ") would be " +
                       format_value(steps) + " steps of the " + method + " runs; choose a time step that divides " +
                       key + " * time.dt = " + format_value(static_cast<double>(count) * scene.time.dt) + " lambda_H");
    }
    overrides.push_back(key + "=" + std::to_string(static_cast<std::uint64_t>(whole)));
  }
  return overrides;
}

}  // namespace

namespace {

// A variant of compare.variants or a form of compare.<method>.forms: its name (the folder its
// runs go in) and assignments.
struct Variant {
  std::string name;
  std::vector<std::string> assignments;
};

// Named sets of assignments, each "name; key=value; ...", of the scene key `key`: a name is a
// folder's (letters, digits, '.', '_', '-') and unique; the assignments are the runs', not the
// comparison's (the method, the seed, compare.*, stability.*: SceneError). None: the scene as
// it is, one unnamed variant.
std::vector<Variant> named_variants(const std::vector<std::string>& texts, const std::string& key) {
  if (texts.empty()) return {Variant{}};
  std::vector<Variant> variants;
  for (const std::string& text : texts) {
    const HeadedAssignments parsed = parse_headed_assignments(text);
    const std::string where = "scene key '" + key + "': \"" + text + "\": ";
    const bool folder_name = !parsed.head.empty() && std::all_of(parsed.head.begin(), parsed.head.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    });
    if (!folder_name) throw SceneError(where + "its name (before the first ';') must be letters, digits, '.', '_', '-'");
    for (const Variant& seen : variants)
      if (seen.name == parsed.head) throw SceneError(where + "a second one named " + parsed.head);
    for (const std::string& assignment : parsed.assignments) {
      const std::string assigned = assignment.substr(0, assignment.find('='));
      if (assigned == "method" || assigned == "seed" || assigned.rfind("compare.", 0) == 0 ||
          assigned.rfind("stability.", 0) == 0)
        throw SceneError(where + "assigns " + assigned + ": the comparison's own key, not a run's");
    }
    variants.push_back({parsed.head, parsed.assignments});
  }
  return variants;
}

// The forms of a method in a comparison (compare.<method>.forms), or its one unnamed form; a
// form may not set the time keys either (refuse_method_assignment).
std::vector<Variant> method_forms(const Scene& scene, const std::string& method) {
  const std::string key = "compare." + method + ".forms";
  const auto own = scene.compare.method_forms.find(method);
  if (own == scene.compare.method_forms.end()) return {Variant{}};
  std::vector<Variant> forms = named_variants(own->second, key);
  for (const Variant& form : forms)
    for (const std::string& assignment : form.assignments)
      refuse_method_assignment(scene, method, "scene key '" + key + "': form " + form.name, assignment);
  return forms;
}

// The shear rates of a method's runs: those of the sweep up to compare.<method>.max_shear_rate
// (its dumbbells run away above it, say), or all of them.
std::vector<double> method_shear_rates(const Scene& scene, const std::string& method,
                                       const std::vector<double>& sweep) {
  const auto own = scene.compare.max_shear_rates.find(method);
  if (own == scene.compare.max_shear_rates.end() || own->second == 0.0) return sweep;
  std::vector<double> rates;
  for (double rate : sweep)
    if (std::abs(rate) <= own->second) rates.push_back(rate);
  return rates;
}

// An assignment of a variant or a form (of the scene key `key`) that a run's later override
// (its form's, its shear rate, its resolution) would replace by another value: refused, since
// the run would not be the variant it is filed as.
void refuse_overridden_assignment(const Variant& variant, const std::string& key,
                                  const std::vector<std::string>& run_overrides) {
  for (const std::string& assignment : variant.assignments) {
    const std::string assigned = assignment.substr(0, assignment.find('=') + 1);
    for (const std::string& o : run_overrides)
      if (o.rfind(assigned, 0) == 0 && o != assignment)
        throw SceneError("scene key '" + key + "': \"" + variant.name + "\" assigns " + assignment +
                         ", which the comparison sets to " + o + " for its runs (by a method's form, the sweep or "
                         "a ladder: empty that list, compare.shear_rates or compare.METHOD.*, to let it be set here)");
  }
}

}  // namespace

namespace {

// A planned run's replicas into the plan, each its own noise (seed, seed + 1, ... by place in
// the plan), so that the errors of the runs of a sweep, a ladder, a set of variants or forms
// or of replicas are independent; each run's summary records its seed.
void add_replicas(std::vector<PlannedRun>& plan, const PlannedRun& run, const std::string& folder,
                  std::size_t replicas, std::uint64_t seed) {
  for (std::size_t k = 1; k <= replicas; ++k) {
    PlannedRun replica = run;
    replica.overrides.push_back("seed=" + std::to_string((seed + plan.size()) & 0xffffffffu));
    replica.folder = replicas > 1 ? folder + "/replica-" + std::to_string(k) : folder;
    replica.replica = replicas > 1 ? k : 0;
    replica.replicas = replicas;
    plan.push_back(replica);
  }
}

}  // namespace

std::vector<PlannedRun> plan_comparison(const std::string& scene_source,
                                        const std::vector<std::string>& overrides) {
  const Scene comparison_scene = load_scene(scene_source, overrides);
  std::vector<PlannedRun> plan;
  const std::vector<Variant> variants = named_variants(comparison_scene.compare.variants, "compare.variants");
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const Variant& variant = variants[v];
    // The variant's scene: the sweep, the ladders and the methods' own settings are its own.
    std::vector<std::string> variant_overrides = overrides;
    variant_overrides.insert(variant_overrides.end(), variant.assignments.begin(), variant.assignments.end());
    const Scene scene = load_scene(scene_source, variant_overrides);
    std::vector<double> shear_rates = scene.compare.shear_rates;
    const bool sweep_shear = scene.flow.type == FlowType::shear && !shear_rates.empty();
    if (!sweep_shear) shear_rates = {scene.flow.shear_rate};
    const std::string variant_folder = variant.name.empty() ? "" : variant.name + "/";

    for (const auto& method : scene.compare.methods) {
      const auto [ladder_key, ladder] = resolution_ladder(scene, method);
      const std::size_t replicas = find_method(method).deterministic ? 1 : scene.compare.replicas;
      const std::vector<double> rates = method_shear_rates(scene, method, shear_rates);
      // What the comparison sets for every run of the method: the method and its own
      // assignments, then (per form) the form's, then its time step's counts.
      std::vector<std::string> method_head{"method=\"" + method + "\""};
      for (const std::string& o : method_setting_overrides(scene, method)) method_head.push_back(o);
      const std::vector<std::string> method_times = method_time_overrides(scene, method);
      for (const Variant& form : method_forms(scene, method)) {
        std::vector<std::string> form_own = method_head;
        form_own.insert(form_own.end(), form.assignments.begin(), form.assignments.end());
        form_own.insert(form_own.end(), method_times.begin(), method_times.end());
        const std::string form_folder = variant_folder + method + (form.name.empty() ? "" : "-" + form.name);
        for (double rate : rates) {
          for (double resolution : ladder) {
            PlannedRun run;
            run.method = method;
            run.form = form.name;
            run.overrides = variant_overrides;
            if (!variant.name.empty()) run.parameters["variant"] = static_cast<double>(v + 1);
            std::string folder = form_folder;
            std::vector<std::string> swept;  // the sweep's and the ladder's
            if (sweep_shear) {
              swept.push_back("flow.shear_rate=" + format_value(rate));
              run.parameters["shear_rate"] = rate;
              folder += "-rate" + format_value(rate);
            }
            if (!ladder_key.empty()) {
              swept.push_back(ladder_key + "=" + format_value(resolution));
              const std::string leaf = ladder_key.substr(ladder_key.rfind('.') + 1);
              run.parameters[leaf] = resolution;
              folder += "-" + leaf + format_value(resolution);
            }
            refuse_overridden_assignment(form, "compare." + method + ".forms", swept);
            std::vector<std::string> own = form_own;  // what the comparison sets for this run
            own.insert(own.end(), swept.begin(), swept.end());
            refuse_overridden_assignment(variant, "compare.variants", own);
            run.overrides.insert(run.overrides.end(), own.begin(), own.end());
            load_scene(scene_source, run.overrides);  // refuse a bad variant before anything runs
            add_replicas(plan, run, folder, replicas, scene.seed);
          }
        }
      }
    }
  }
  return plan;
}

namespace {

double mean_of(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

// sd(x) / sqrt(n), the standard error of the mean of independent values.
double standard_error_of_mean(const std::vector<double>& x) {
  const double mean = mean_of(x);
  double squares = 0.0;
  for (double v : x) squares += (v - mean) * (v - mean);
  const double n = static_cast<double>(x.size());
  return std::sqrt(squares / (n - 1.0) / n);
}

// sqrt(sum s_k^2) / R: the standard error of the mean of R independent estimates, from theirs.
double combined_standard_error(const std::vector<double>& errors) {
  double squares = 0.0;
  for (double e : errors) squares += e * e;
  return std::sqrt(squares) / static_cast<double>(errors.size());
}

ObservableResult combine_observable(const std::vector<RunRecord>& replicas, std::size_t k) {
  ObservableResult combined = replicas.front().observables[k];
  ReplicaStatistics r;
  r.count = replicas.size();
  std::vector<double> errors;
  for (const RunRecord& run : replicas) {
    r.means.push_back(run.observables[k].mean);
    errors.push_back(run.observables[k].standard_error);
  }
  combined.mean = mean_of(r.means);
  r.stderr_within = combined_standard_error(errors);
  r.stderr_replicas = standard_error_of_mean(r.means);
  combined.standard_error = r.count >= kReplicaStandardErrorMinimum ? r.stderr_replicas : r.stderr_within;
  if (combined.window) {  // the replicas' windows together: their times, samples and errors
    std::vector<double> taus, by[3];
    WindowStatistics& w = *combined.window;
    w.effective_samples = 0.0;
    for (const RunRecord& run : replicas) {
      const WindowStatistics& own = *run.observables[k].window;
      taus.push_back(own.tau_int);
      w.effective_samples += own.effective_samples;
      w.converged = w.converged && own.converged;
      by[0].push_back(own.stderr_autocorrelation), by[1].push_back(own.stderr_blocking), by[2].push_back(own.stderr_blocks);
    }
    w.tau_int = mean_of(taus);
    w.stderr_autocorrelation = combined_standard_error(by[0]);
    w.stderr_blocking = combined_standard_error(by[1]);
    w.stderr_blocks = combined_standard_error(by[2]);
  }
  combined.replicas = std::move(r);
  return combined;
}

// The replicas' Green-Kubo curves: at each lag and frequency the mean of the R estimates, with
// the standard error of that mean from theirs (combined_standard_error).
GreenKuboCurves combine_green_kubo(const std::vector<RunRecord>& replicas) {
  GreenKuboCurves combined = *replicas.front().green_kubo;
  using Curve = std::vector<double> GreenKuboCurves::*;
  for (const auto& [value, error] : {std::pair<Curve, Curve>{&GreenKuboCurves::modulus, &GreenKuboCurves::modulus_stderr},
                                     {&GreenKuboCurves::storage, &GreenKuboCurves::storage_stderr},
                                     {&GreenKuboCurves::loss, &GreenKuboCurves::loss_stderr}}) {
    for (std::size_t i = 0; i < (combined.*value).size(); ++i) {
      std::vector<double> means, errors;
      for (const RunRecord& run : replicas) means.push_back((*run.green_kubo.*value)[i]), errors.push_back((*run.green_kubo.*error)[i]);
      (combined.*value)[i] = mean_of(means);
      (combined.*error)[i] = combined_standard_error(errors);
    }
  }
  std::vector<double> means, errors;
  for (const RunRecord& run : replicas) means.push_back(run.green_kubo->viscosity), errors.push_back(run.green_kubo->viscosity_stderr);
  combined.viscosity = mean_of(means);
  combined.viscosity_stderr = combined_standard_error(errors);
  return combined;
}

}  // namespace

RunRecord combine_replicas(const std::vector<RunRecord>& replicas, const std::string& directory) {
  RunRecord combined = replicas.front();
  combined.directory = directory;
  const std::string& first = replicas.front().label;  // "VARIANT/replica-1"
  combined.label = first.substr(0, first.rfind("/replica-")) + " (" + std::to_string(replicas.size()) + " replicas)";
  combined.cost = {};
  combined.cost.threads = replicas.front().cost.threads;
  combined.cost.ranks = replicas.front().cost.ranks;
  for (std::size_t i = 0; i < replicas.size(); ++i) {
    const RunRecord& run = replicas[i];
    combined.cost.wall_s += run.cost.wall_s;
    combined.cost.cpu_s += run.cost.cpu_s;
    combined.cost.steps += run.cost.steps;
    combined.cost.peak_rss_mb = std::max(combined.cost.peak_rss_mb, run.cost.peak_rss_mb);
    if (run.status != "ok" && combined.status == "ok") {
      combined.status = run.status;
      combined.failure_reason = "replica " + std::to_string(i + 1) + " of " + std::to_string(replicas.size()) +
                                ": " + run.failure_reason.value_or(run.status);
      combined.failure_time = run.failure_time;
    }
  }
  if (combined.status != "ok") {
    for (auto& o : combined.observables) o.mean = o.standard_error = std::nan(""), o.window.reset();
    combined.green_kubo.reset();
    return combined;
  }
  for (std::size_t k = 0; k < combined.observables.size(); ++k) combined.observables[k] = combine_observable(replicas, k);
  if (combined.green_kubo) combined.green_kubo = combine_green_kubo(replicas);
  // The time series and profiles: the replicas' mean at the same times and positions.
  for (std::size_t s = 0; s < combined.series.size(); ++s) {
    for (std::size_t i = 1; i < replicas.size(); ++i)
      for (std::size_t t = 0; t < combined.series[s].value.size(); ++t)
        combined.series[s].value[t] += replicas[i].series[s].value[t];
    for (double& v : combined.series[s].value) v /= static_cast<double>(replicas.size());
  }
  for (std::size_t p = 0; p < combined.profiles.size(); ++p) {
    for (std::size_t i = 1; i < replicas.size(); ++i)
      for (std::size_t y = 0; y < combined.profiles[p].value.size(); ++y)
        combined.profiles[p].value[y] += replicas[i].profiles[p].value[y];
    for (double& v : combined.profiles[p].value) v /= static_cast<double>(replicas.size());
  }
  return combined;
}

ComparisonPlan plan_runs(const std::string& scene_source, const std::vector<std::string>& overrides,
                         const std::filesystem::path& directory) {
  return {scene_source, overrides, directory, plan_comparison(scene_source, overrides),
          plan_stability(scene_source, overrides)};
}

std::vector<ScheduledRun> scheduled_runs(const ComparisonPlan& plan) {
  std::vector<ScheduledRun> runs;
  for (const auto* list : {&plan.runs, &plan.stability})
    for (const PlannedRun& run : *list) runs.push_back({plan.scene_source, run, plan.directory / run.folder});
  return runs;
}

double span_of(const std::vector<RunOutcome>& outcomes) {
  if (outcomes.empty()) return 0.0;
  double first = outcomes.front().started_s, last = outcomes.front().finished_s;
  for (const RunOutcome& o : outcomes) first = std::min(first, o.started_s), last = std::max(last, o.finished_s);
  return last - first;
}

Comparison assemble_comparison(const ComparisonPlan& plan, const std::vector<RunOutcome>& outcomes, double wall_s) {
  const Scene scene = load_scene(plan.scene_source, plan.overrides);
  Comparison comparison;
  comparison.scene_name = scene.name;
  comparison.description = scene.description;
  comparison.stability_tolerance = scene.stability.tolerance;
  const std::vector<PlannedRun>& runs = plan.runs;
  for (std::size_t i = 0; i < runs.size(); i += runs[i].replicas) {
    if (runs[i].replica == 0) {
      comparison.runs.push_back(outcomes[i].record);
      continue;
    }
    std::vector<RunRecord> replicas;
    for (std::size_t k = 0; k < runs[i].replicas; ++k) replicas.push_back(outcomes[i + k].record);
    const std::string variant = runs[i].folder.substr(0, runs[i].folder.rfind('/'));
    comparison.runs.push_back(combine_replicas(replicas, (plan.directory / variant).string()));
    // Its folder exists unless every replica failed before writing anything (a refusal at build).
    std::filesystem::create_directories(plan.directory / variant);
    write_file_atomically(plan.directory / variant / "summary.json",
                          summary_json(comparison.runs.back(), load_scene(plan.scene_source, runs[i].overrides)).dump(2) + "\n");
  }
  for (std::size_t k = 0; k < plan.stability.size(); ++k) {
    const RunOutcome& outcome = outcomes[runs.size() + k];
    comparison.stability.push_back(classify_stability(outcome.record, outcome.refused, scene.stability.tolerance));
  }
  comparison.wall_s = wall_s;
  write_file_atomically(plan.directory / "comparison.json", comparison_json(comparison, scene).dump(2) + "\n");
  write_report(comparison, plan.directory);
  return comparison;
}

Comparison run_comparison(const std::string& scene_source, const std::vector<std::string>& overrides,
                          const ComparisonOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ComparisonPlan plan = plan_runs(scene_source, overrides, options.directory);
  std::filesystem::create_directories(options.directory);
  const std::vector<RunOutcome> outcomes = run_scheduled(scheduled_runs(plan), options);
  return assemble_comparison(plan, outcomes,
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace qflow::compare

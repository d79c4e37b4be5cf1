#include "compare/suite.h"

#include <chrono>
#include <set>

#include "compare/report.h"
#include "compare/runner.h"
#include "compare/scheduler.h"
#include "compare/scene.h"
#include "compare/summary.h"

namespace qflow::compare {
namespace {

// "scene; a = 1; b=[2, 3]" -> the scene and its assignments, "a=1" and "b=[2, 3]".
SuiteCase parse_case(const std::string& text) {
  const HeadedAssignments parsed = parse_headed_assignments(text);
  SuiteCase c;
  c.scene = parsed.head;
  c.overrides = parsed.assignments;
  return c;
}

}  // namespace

std::vector<SuiteCase> suite_cases(const std::string& suite_source, const std::vector<std::string>& overrides) {
  const Scene suite = load_scene(suite_source, overrides);
  std::vector<SuiteCase> cases;
  std::set<std::string> folders;
  for (const auto& text : suite.compare.cases) {
    SuiteCase c = parse_case(text);
    const std::string where = "scene key 'compare.cases': case \"" + text + "\": ";
    if (c.scene.empty()) throw SceneError(where + "names no scene (write \"scene; key=value; ...\")");
    try {
      const Scene scene = load_scene(c.scene, c.overrides);
      if (!scene.compare.cases.empty()) throw SceneError("a suite cannot hold another suite");
      plan_comparison(c.scene, c.overrides);
      c.folder = scene.name;
    } catch (const SceneError& error) {
      throw SceneError(where + error.what());
    }
    for (int k = 2; !folders.insert(c.folder).second; ++k) c.folder = c.folder + "-" + std::to_string(k);
    cases.push_back(c);
  }
  return cases;
}

SuiteResult run_suite(const std::string& suite_source, const std::vector<std::string>& overrides,
                      const ComparisonOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Scene suite = load_scene(suite_source, overrides);
  SuiteResult result;
  result.cases = suite_cases(suite_source, overrides);
  std::filesystem::create_directories(options.directory);
  // Every case's runs in one pool, so that ranks or jobs freed by one case take the next case's
  // runs instead of waiting for the slowest run of each case in turn.
  std::vector<ComparisonPlan> plans;
  std::vector<ScheduledRun> pool;
  for (const auto& c : result.cases) {
    plans.push_back(plan_runs(c.scene, c.overrides, options.directory / c.folder));
    std::filesystem::create_directories(plans.back().directory);
    for (ScheduledRun& run : scheduled_runs(plans.back())) pool.push_back(std::move(run));
  }
  const std::vector<RunOutcome> outcomes = run_scheduled(pool, options);
  std::size_t next = 0;
  for (const ComparisonPlan& plan : plans) {
    const std::size_t count = plan.runs.size() + plan.stability.size();
    const std::vector<RunOutcome> own(outcomes.begin() + static_cast<std::ptrdiff_t>(next),
                                      outcomes.begin() + static_cast<std::ptrdiff_t>(next + count));
    result.comparisons.push_back(assemble_comparison(plan, own, span_of(own)));
    next += count;
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json index = {{"qflow_version", qflow_version}, {"scene", scene_json(suite)},
                          {"wall_s", result.wall_s}, {"cases", nlohmann::json::array()}};
  for (std::size_t k = 0; k < result.cases.size(); ++k) {
    std::size_t not_ok = 0;
    for (const auto& run : result.comparisons[k].runs) not_ok += run.status == "ok" ? 0 : 1;
    index["cases"].push_back({{"scene", result.cases[k].scene}, {"overrides", result.cases[k].overrides},
                              {"directory", result.cases[k].folder}, {"runs", result.comparisons[k].runs.size()},
                              {"runs_not_ok", not_ok}, {"wall_s", result.comparisons[k].wall_s}});
  }
  write_file_atomically(options.directory / "suite.json", index.dump(2) + "\n");
  std::vector<SuiteEntry> entries;
  for (std::size_t k = 0; k < result.cases.size(); ++k) entries.push_back({result.cases[k].folder, result.comparisons[k]});
  write_suite_report(suite.name, suite.description, entries, result.wall_s, options.directory);
  return result;
}

}  // namespace qflow::compare

#pragma once
// A suite (scene key compare.cases): several comparisons run by one `qflow compare`, each in
// its own folder with its own comparison.json and report.html, and an index: DIR/suite.json and
// DIR/report.html, which holds every case's conclusions, charts and tables. The README's main
// command runs the built-in suite `default`.
#include <filesystem>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/run_record.h"

namespace qflow::compare {

// One case of a suite: a scene (built-in name or file) and the assignments that adapt it.
struct SuiteCase {
  std::string scene;
  std::vector<std::string> overrides;
  std::string folder;  // under the suite's directory: the scene's name, made unique
};

// The cases of compare.cases, each "scene; key=value; key=value". Every case is loaded and
// planned, so a bad one is refused (SceneError naming the case) before anything runs.
std::vector<SuiteCase> suite_cases(const std::string& suite_source, const std::vector<std::string>& overrides);

struct SuiteResult {
  std::vector<SuiteCase> cases;
  std::vector<Comparison> comparisons;  // one per case
  double wall_s = 0.0;
};

SuiteResult run_suite(const std::string& suite_source, const std::vector<std::string>& overrides,
                      const ComparisonOptions& options);

}  // namespace qflow::compare

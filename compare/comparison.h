#pragma once
// `qflow compare`: runs a scene through every method it lists, over its sweep of shear rates
// and each method's resolution ladder, and writes one folder per run, comparison.json and
// report.html.
#include <filesystem>
#include <string>
#include <vector>

#include "compare/run_record.h"

namespace qflow::compare {

struct ComparisonOptions {
  std::filesystem::path directory;
  int threads = 0;                  // OpenMP threads in all (0: every core)
  bool quiet = false;
  int jobs = 1;                     // runs at once (scheduler.h); > 1 needs `worker`
  std::filesystem::path worker;     // the qflow executable the worker processes run
};

// One run of a comparison: the scene with these overrides added to the user's.
struct PlannedRun {
  std::string method;
  std::string folder;                       // under the comparison directory
  std::vector<std::string> overrides;       // --set assignments that make this run
  std::map<std::string, double> parameters;  // what varies, for the report
};

// A number as an override takes it and a folder name shows it: the shortest text that reads
// back as the number at stream precision (0.625, 1e-05).
std::string format_value(double x);

// Every run the scene asks for; each is validated (SceneError) before any is started.
std::vector<PlannedRun> plan_comparison(const std::string& scene_source,
                                        const std::vector<std::string>& overrides);

Comparison run_comparison(const std::string& scene_source, const std::vector<std::string>& overrides,
                          const ComparisonOptions& options);

}  // namespace qflow::compare

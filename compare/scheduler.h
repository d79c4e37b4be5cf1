#pragma once
// Runs the planned runs of a comparison (comparison.h) on the available cores. With one job
// they run one after the other in this process, each over options.threads OpenMP threads.
// With J > 1 jobs, J runs go at once, each in its own worker process (`qflow run ...
// --record FILE`, the qflow executable given in the options) over threads/J threads: each
// run's CPU time and peak memory are its own process's, and since every method gives the
// same bits at any thread count, the numbers do not depend on J.
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/run_record.h"
#include "compare/runner.h"

namespace qflow::compare {

struct RunOutcome {
  RunRecord record;
  bool refused = false;  // the scene or the method refused the run (SceneError) before it ran
};

// The outcomes in plan order; `first_number` numbers the progress lines ("run k/total").
std::vector<RunOutcome> run_planned(const std::string& scene_source, const std::vector<PlannedRun>& plan,
                                    const ComparisonOptions& options, std::size_t first_number,
                                    std::size_t total);

// One planned run in this process (what a worker does): a failed run is recorded, not thrown.
RunOutcome run_one(const std::string& scene_source, const PlannedRun& planned, const RunOptions& options);

}  // namespace qflow::compare

#pragma once
// Runs the planned runs of one comparison or of a whole suite (comparison.h, suite.h) on the
// cores or ranks available, in one pool. Three ways, the same numbers from each:
//  - one job: one run after the other in this process, over options.threads OpenMP threads;
//  - J > 1 jobs (`--jobs J`): J runs at once, each in its own worker process (`qflow run ...
//    --record FILE`, the qflow executable given in the options) over threads/J threads;
//  - over MPI ranks (`mpirun -n R qflow compare`, options.over_ranks): rank 0 hands the runs
//    to the ranks as they become free (compare/rank_scheduler.h).
// With several at once, the runs start longest first (by their estimated cost), so that the
// longest does not start last and run alone. Each run's CPU time and peak memory are its own
// process's; since every method gives the same bits at any thread count, the numbers do not
// depend on how the runs were spread.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/comparison.h"
#include "compare/run_record.h"
#include "compare/runner.h"

namespace qflow::compare {

// One run to be run: the scene it varies, how, and its output folder.
struct ScheduledRun {
  std::string scene_source;
  PlannedRun planned;
  std::filesystem::path directory;
};

struct RunOutcome {
  RunRecord record;
  bool refused = false;      // the scene or the method refused the run (SceneError) before it ran
  double started_s = 0.0;    // wall time from the start of the pool to the run's start
  double finished_s = 0.0;   // and to its end
};

// The outcomes in the order of `runs`; progress lines number them "run k/total" in that order.
std::vector<RunOutcome> run_scheduled(const std::vector<ScheduledRun>& runs, const ComparisonOptions& options);

// One run in this process (what a worker does): a failed run is recorded, not thrown.
RunOutcome run_one(const ScheduledRun& run, int threads, bool quiet);

// The indices of `runs` in the order to start them: the largest estimated cost first (time.steps
// x the method's estimated work per step, MethodInfo::estimated_work), ties in plan order.
std::vector<std::size_t> longest_first(const std::vector<ScheduledRun>& runs);

// A run to be run and a run's outcome as JSON, as they travel to and from a worker (a process
// of --jobs, or a rank); doubles round-trip exactly (record_json.h).
nlohmann::json scheduled_run_json(const ScheduledRun& run);
ScheduledRun scheduled_run_from_json(const nlohmann::json& json);  // throws nlohmann::json::exception
nlohmann::json outcome_json(const RunOutcome& outcome);
RunOutcome outcome_from_json(const nlohmann::json& json, const ScheduledRun& run);  // throws too

}  // namespace qflow::compare

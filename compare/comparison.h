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
  bool over_ranks = false;          // spread the runs over the MPI ranks (rank_scheduler.h)
};

// One run of a comparison: the scene with these overrides added to the user's. With
// compare.replicas = R > 1, each variant is R consecutive planned runs (replica 1..R, each its
// own seed, in the folders VARIANT/replica-k) whose records are combined into one.
struct PlannedRun {
  std::string method;
  std::string form;                         // its method's form (compare.<method>.forms), or empty
  std::string folder;                       // under the comparison directory
  std::vector<std::string> overrides;       // --set assignments that make this run
  std::map<std::string, double> parameters;  // what varies, for the report
  std::size_t replica = 0;                  // 1..R of its variant; 0 for an unreplicated run
  std::size_t replicas = 1;                 // R of its variant
};

// The records of one variant's replicas, in replica order, as one record (run_record.h
// ReplicaStatistics): each observable the mean of the replica means, its standard error from
// their scatter when there are at least kReplicaStandardErrorMinimum replicas (below that, the
// within-run one), both kept with their ratio. The cost is the replicas' sum. A variant with an
// unstable or failed replica is unstable or failed, with that replica's reason.
inline constexpr std::size_t kReplicaStandardErrorMinimum = 4;
RunRecord combine_replicas(const std::vector<RunRecord>& replicas, const std::string& directory);

// A number as an override takes it and a folder name shows it: the shortest text that reads
// back as the number at stream precision (0.625, 1e-05).
std::string format_value(double x);

// Every run the scene asks for; each is validated (SceneError) before any is started.
std::vector<PlannedRun> plan_comparison(const std::string& scene_source,
                                        const std::vector<std::string>& overrides);

// Every run of one comparison: its methods' runs (plan_comparison), then its stability map's
// (stability.h plan_stability), each with its output folder under `directory`.
struct ComparisonPlan {
  std::string scene_source;
  std::vector<std::string> overrides;
  std::filesystem::path directory;
  std::vector<PlannedRun> runs;
  std::vector<PlannedRun> stability;
};
ComparisonPlan plan_runs(const std::string& scene_source, const std::vector<std::string>& overrides,
                         const std::filesystem::path& directory);

// What the scheduler (scheduler.h) runs for a plan: its runs, then its stability map's, in plan
// order.
struct ScheduledRun;
struct RunOutcome;
std::vector<ScheduledRun> scheduled_runs(const ComparisonPlan& plan);

// The comparison from the outcomes of scheduled_runs(plan), in that order: replicas combined
// (each variant's summary.json written), the stability map classified, comparison.json and the
// report written, with `wall_s` as the comparison's wall time.
Comparison assemble_comparison(const ComparisonPlan& plan, const std::vector<RunOutcome>& outcomes, double wall_s);

// The wall time from the first of these runs' start to the last one's end (0 for none): a
// suite case's wall time, its runs pooled with the other cases'.
double span_of(const std::vector<RunOutcome>& outcomes);

// plan_runs, the scheduler, assemble_comparison.
Comparison run_comparison(const std::string& scene_source, const std::vector<std::string>& overrides,
                          const ComparisonOptions& options);

}  // namespace qflow::compare

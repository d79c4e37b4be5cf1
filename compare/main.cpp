// The `qflow` command (DESIGN.md "Interface that scripts and reports rely on").
// Exit status: 0 ok, 1 a run failed or went unstable, 2 bad input (nothing is written then).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "compare/comparison.h"
#include "compare/record_json.h"
#include "compare/runner.h"
#include "compare/rank_scheduler.h"
#include "compare/scheduler.h"
#include "compare/scene.h"
#include "compare/suite.h"
#include "ranks/team.h"

namespace {

using namespace qflow::compare;

constexpr int exit_ok = 0;
constexpr int exit_run_failed = 1;
constexpr int exit_bad_input = 2;

struct CommonOptions {
  std::string scene;
  std::vector<std::string> overrides;
  std::string out;
  int threads = 0;
  bool quiet = false;
  int jobs = 0;        // compare: runs at once (0: one per core)
  std::string record;  // run: where a worker writes its whole record (scheduler.h)
};

void add_scene_options(CLI::App& command, CommonOptions& options) {
  command.add_option("SCENE", options.scene, "a .toml scene file or a built-in scene name (qflow scenes)")
      ->required();
  command.add_option("--set", options.overrides, "override a scene key: --set flow.shear_rate=0.5")
      ->take_all();
  command.add_option("--out", options.out, "output folder (default: a new folder under ./runs/)");
  command.add_option("--threads", options.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  command.add_flag("--quiet", options.quiet, "no progress lines on stderr");
}

std::filesystem::path output_directory(const CommonOptions& options, const Scene& scene) {
  return options.out.empty() ? default_run_directory(scene.name) : std::filesystem::path(options.out);
}

// The lines `run` and `restart` print for a finished run; the exit status from its status.
int report_run(const std::string& name, const RunRecord& record, const std::filesystem::path& directory) {
  std::printf("%s: %s, %llu steps in %.2f s; wrote %s\n", name.c_str(), record.status.c_str(),
              static_cast<unsigned long long>(record.cost.steps), record.cost.wall_s,
              (directory / "summary.json").c_str());
  for (const auto& o : record.observables) {
    const std::optional<double> exact = judged_reference(o);
    if (exact && o.reference && *exact != *o.reference) {
      std::printf("  %-9s %12.6g +- %-10.3g exact %12.6g (window; steady %.6g)\n", o.name.c_str(), o.mean,
                  o.standard_error, *exact, *o.reference);
    } else if (exact) {
      std::printf("  %-9s %12.6g +- %-10.3g exact %12.6g\n", o.name.c_str(), o.mean, o.standard_error, *exact);
    } else {
      std::printf("  %-9s %12.6g +- %-10.3g\n", o.name.c_str(), o.mean, o.standard_error);
    }
  }
  if (record.status != "ok") {
    std::fprintf(stderr, "qflow: run %s at t = %g lambda_H: %s\n", record.status.c_str(),
                 record.failure_time.value_or(0.0), record.failure_reason.value_or("").c_str());
    return exit_run_failed;
  }
  return exit_ok;
}

// A worker of `qflow compare --jobs`: the run, and its whole record in the file it was given.
int worker_command(const CommonOptions& options) {
  ScheduledRun run;
  run.scene_source = options.scene;
  run.planned.overrides = options.overrides;
  run.directory = options.out;
  const RunOutcome outcome = run_one(run, options.threads, true);
  write_file_atomically(options.record, outcome_json(outcome).dump() + "\n");
  if (outcome.refused) return exit_bad_input;
  return outcome.record.status == "ok" ? exit_ok : exit_run_failed;
}

// The OpenMP threads of a run: --threads, else under mpirun each rank's share of its machine's
// cores (ranks that each took every core would spin on each other's), else OpenMP's default.
int run_threads(int threads, const qflow::ranks::Team& team) {
  if (threads > 0 || team.size() == 1) return threads;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / qflow::ranks::ranks_on_this_node());
}

int run_command(const CommonOptions& options) {
  if (!options.record.empty()) return worker_command(options);
  const Scene scene = load_scene(options.scene, options.overrides);
  if (!scene.compare.cases.empty())
    throw SceneError("scene '" + scene.name + "' is a suite of comparisons (compare.cases): run it with qflow compare");
  const auto directory = output_directory(options, scene);
  const qflow::ranks::Team team = qflow::ranks::Team::world();  // `mpirun -n R qflow run`: the run split over R ranks
  const RunRecord record =
      run_scene(scene, {directory, run_threads(options.threads, team), options.quiet || !team.leader(), team});
  if (!team.leader()) return record.status == "ok" ? exit_ok : exit_run_failed;
  return report_run(scene.name, record, directory);
}

// How a comparison runs its runs: over the MPI ranks when there are several (each rank over
// --threads threads, by default its share of its machine's cores), else --jobs at once (default
// one per core), each a worker process of this executable.
ComparisonOptions comparison_options(const CommonOptions& options, const std::filesystem::path& directory) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (qflow::ranks::world_size() > 1) {
    if (options.jobs > 0)
      throw SceneError("option --jobs: under mpirun the " + std::to_string(qflow::ranks::world_size()) +
                       " ranks run the runs, one each at a time; leave --jobs out (or run without mpirun)");
    return {directory, run_threads(options.threads, qflow::ranks::Team::world()), options.quiet, 1, {}, true};
  }
  return {directory, options.threads, options.quiet, options.jobs > 0 ? options.jobs : cores,
          std::filesystem::read_symlink("/proc/self/exe")};
}

// " on R ranks" for a comparison spread over several, else nothing.
std::string on_ranks() {
  const int ranks = qflow::ranks::world_size();
  return ranks > 1 ? " on " + std::to_string(ranks) + " ranks" : "";
}

// Every rank but 0 of `mpirun qflow compare`: the runs rank 0 hands it, until it says done.
int serve_command(const ComparisonOptions& options) {
  serve_runs(options.threads);
  return exit_ok;
}

// A suite: every case, then the index page; the line printed at the end has the wall time.
int suite_command(const CommonOptions& options, const Scene& suite) {
  suite_cases(options.scene, options.overrides);  // every case valid before any output
  if (qflow::ranks::world_rank() != 0) return serve_command(comparison_options(options, {}));
  const auto directory = output_directory(options, suite);
  const ComparisonOptions how = comparison_options(options, directory);
  const SuiteResult result = run_suite(options.scene, options.overrides, how);
  std::size_t runs = 0, failed = 0;
  for (const auto& comparison : result.comparisons)
    for (const auto& run : comparison.runs) runs += 1, failed += run.status == "ok" ? 0 : 1;
  std::printf("%s: %zu cases, %zu runs (%zu not ok) in %.1f s%s; wrote %s\n", suite.name.c_str(), result.cases.size(),
              runs, failed, result.wall_s, on_ranks().c_str(), (directory / "report.html").c_str());
  return failed == 0 ? exit_ok : exit_run_failed;
}

int compare_command(const CommonOptions& options) {
  const Scene scene = load_scene(options.scene, options.overrides);
  if (!scene.compare.cases.empty()) return suite_command(options, scene);
  plan_comparison(options.scene, options.overrides);  // every variant valid before any output
  if (qflow::ranks::world_rank() != 0) return serve_command(comparison_options(options, {}));
  const auto directory = output_directory(options, scene);
  const ComparisonOptions how = comparison_options(options, directory);
  const Comparison comparison = run_comparison(options.scene, options.overrides, how);
  std::size_t failed = 0;
  for (const auto& run : comparison.runs) failed += run.status == "ok" ? 0 : 1;
  std::printf("%s: %zu runs (%zu not ok) in %.1f s%s; wrote %s\n", scene.name.c_str(),
              comparison.runs.size(), failed, comparison.wall_s, on_ranks().c_str(), (directory / "report.html").c_str());
  return failed == 0 ? exit_ok : exit_run_failed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"qflow: dilute polymer solutions by several methods side by side"};
  app.require_subcommand(1);

  CommonOptions run_options, compare_options;
  auto* run = app.add_subcommand("run", "run one scene through its method");
  add_scene_options(*run, run_options);
  run->add_option("--record", run_options.record,
                   "write the run's whole record as JSON to FILE (how qflow compare's worker processes report)");
  auto* compare = app.add_subcommand("compare", "run a scene through every method it lists and write the report");
  add_scene_options(*compare, compare_options);
  compare->add_option("--jobs", compare_options.jobs,
                      "runs at once, each in its own process over threads/jobs OpenMP threads (default: one per core)")
      ->check(CLI::Range(1, 1024));
  std::string restart_directory;
  int restart_threads = 0;
  bool restart_quiet = false;
  auto* restart = app.add_subcommand("restart", "continue a run from DIR/checkpoint.h5 to its end");
  restart->add_option("DIR", restart_directory, "the run's output folder")->required();
  restart->add_option("--threads", restart_threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  restart->add_flag("--quiet", restart_quiet, "no progress lines on stderr");
  app.add_subcommand("scenes", "list the built-in scenes");
  std::string show_scene;
  std::vector<std::string> show_overrides;
  auto* show = app.add_subcommand("show", "print the resolved scene, every default filled in, as TOML");
  show->add_option("SCENE", show_scene, "a .toml scene file or a built-in scene name")->required();
  show->add_option("--set", show_overrides, "override a scene key")->take_all();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int status = app.exit(error);
    return status == 0 ? exit_ok : exit_bad_input;
  }

  // MPI for the life of the process when a launcher started it, but never in a worker process
  // of `qflow compare --jobs`, which inherits its parent's launcher environment.
  std::optional<qflow::ranks::Session> mpi;
  try {
    if (!(*run && !run_options.record.empty())) mpi.emplace(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "qflow: %s\n", error.what());
    return exit_bad_input;
  }

  try {
    if (*run) return run_command(run_options);
    if (*compare) return compare_command(compare_options);
    if (*restart) {
      const qflow::ranks::Team team = qflow::ranks::Team::world();  // `mpirun -n R qflow restart`, as run_command
      const RunRecord record =
          restart_run(restart_directory,
                      {restart_directory, run_threads(restart_threads, team), restart_quiet || !team.leader(), team});
      if (!team.leader()) return record.status == "ok" ? exit_ok : exit_run_failed;
      return report_run(record.method, record, restart_directory);
    }
    // A listing under mpirun: said once.
    if ((app.got_subcommand("scenes") || *show) && qflow::ranks::world_rank() != 0) return exit_ok;
    if (app.got_subcommand("scenes")) {
      for (const auto& scene : builtin_scenes()) std::printf("%-22s %s\n", scene.name.c_str(), scene.summary.c_str());
      return exit_ok;
    }
    if (*show) {
      std::fputs(load_scene(show_scene, show_overrides).to_toml().c_str(), stdout);
      return exit_ok;
    }
  } catch (const SceneError& error) {
    // Every rank reads the same scene and refuses it alike: one of them says so.
    if (qflow::ranks::world_rank() == 0) std::fprintf(stderr, "qflow: bad scene: %s\n", error.what());
    return exit_bad_input;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "qflow: run failed: %s\n", error.what());
    return exit_run_failed;
  }
  return exit_bad_input;
}

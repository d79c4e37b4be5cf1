#include "compare/scheduler.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <thread>

#include "compare/method.h"
#include "compare/rank_scheduler.h"
#include "compare/record_json.h"
#include "compare/scene.h"

extern char** environ;

namespace qflow::compare {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// The record of a run that left none, saying why.
RunOutcome failed_outcome(const ScheduledRun& run, const std::string& reason) {
  RunOutcome outcome;
  outcome.record.method = run.planned.method;
  outcome.record.directory = run.directory.string();
  outcome.record.status = "failed";
  outcome.record.failure_reason = reason;
  return outcome;
}

// What the plan, not the run, knows: the method and its form, the label and what varies.
void label_outcome(RunOutcome& outcome, const PlannedRun& planned) {
  outcome.record.method = planned.method;
  outcome.record.form = planned.form;
  outcome.record.label = planned.folder;
  outcome.record.parameters = planned.parameters;
}

// A worker process and the file it leaves its record in.
struct Worker {
  std::size_t index;
  std::filesystem::path record;
  Clock::time_point started;
};

// Starts `qflow run SCENE --set ... --out DIR --threads T --quiet --record FILE`.
pid_t start_worker(const std::filesystem::path& executable, const ScheduledRun& run, int threads,
                   const std::filesystem::path& record) {
  std::vector<std::string> arguments = {executable.string(), "run", run.scene_source};
  for (const auto& o : run.planned.overrides) arguments.insert(arguments.end(), {"--set", o});
  arguments.insert(arguments.end(), {"--out", run.directory.string(), "--threads", std::to_string(threads), "--quiet",
                                     "--record", record.string()});
  std::vector<char*> argv;
  for (auto& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (error != 0)
    throw std::runtime_error("compare: cannot start the worker " + executable.string() + ": " + std::strerror(error));
  return pid;
}

// The record a worker process left, or a failed one saying how the worker ended.
RunOutcome collect(const ScheduledRun& run, const Worker& worker, int status) {
  std::ifstream in(worker.record);
  if (in) {
    try {
      RunOutcome outcome = outcome_from_json(nlohmann::json::parse(in), run);
      in.close();
      std::filesystem::remove(worker.record);
      return outcome;
    } catch (const nlohmann::json::exception&) {
      // fall through: a half-written record is no record
    }
  }
  return failed_outcome(run, WIFSIGNALED(status)
                                 ? "the run's worker process was killed by signal " + std::to_string(WTERMSIG(status))
                                 : "the run's worker process exited with status " +
                                       std::to_string(WEXITSTATUS(status)) + " and left no record");
}

// `--jobs J`: J worker processes at once, longest first.
std::vector<RunOutcome> run_in_worker_processes(const std::vector<ScheduledRun>& runs, const ComparisonOptions& options,
                                                const std::function<void(const char*, std::size_t)>& progress) {
  std::vector<RunOutcome> outcomes(runs.size());
  const int cores = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, cores / options.jobs);
  const auto start = Clock::now();
  const std::vector<std::size_t> order = longest_first(runs);
  std::map<pid_t, Worker> running;
  std::size_t next = 0;
  while (next < order.size() || !running.empty()) {
    while (next < order.size() && running.size() < static_cast<std::size_t>(options.jobs)) {
      const std::size_t k = order[next++];
      const auto record = options.directory / (".record-" + std::to_string(k + 1) + ".json");
      std::filesystem::remove(record);
      running[start_worker(options.worker, runs[k], threads, record)] = {k, record, Clock::now()};
      progress("started", k);
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("compare: waiting for the workers failed: ") + std::strerror(errno));
    }
    const auto found = running.find(pid);
    if (found == running.end()) continue;  // not one of ours
    const Worker worker = found->second;
    running.erase(found);
    RunOutcome& outcome = outcomes[worker.index] = collect(runs[worker.index], worker, status);
    label_outcome(outcome, runs[worker.index].planned);
    outcome.started_s = seconds_between(start, worker.started);
    outcome.finished_s = seconds_between(start, Clock::now());
    progress("finished", worker.index);
  }
  return outcomes;
}

}  // namespace

RunOutcome run_one(const ScheduledRun& run, int threads, bool quiet) {
  RunOutcome outcome;
  try {
    outcome.record = run_scene(load_scene(run.scene_source, run.planned.overrides), {run.directory, threads, quiet});
  } catch (const std::exception& error) {
    outcome = failed_outcome(run, error.what());
    outcome.refused = dynamic_cast<const SceneError*>(&error) != nullptr;
  }
  label_outcome(outcome, run.planned);
  return outcome;
}

std::vector<std::size_t> longest_first(const std::vector<ScheduledRun>& runs) {
  std::vector<double> cost(runs.size(), 0.0);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    try {
      const Scene scene = load_scene(runs[k].scene_source, runs[k].planned.overrides);
      cost[k] = static_cast<double>(scene.time.steps) * find_method(runs[k].planned.method).estimated_work(scene);
    } catch (const SceneError&) {
      // A run its method refuses costs nothing; the run itself says why.
    }
  }
  std::vector<std::size_t> order(runs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  return order;
}

nlohmann::json scheduled_run_json(const ScheduledRun& run) {
  return {{"scene", run.scene_source}, {"overrides", run.planned.overrides}, {"directory", run.directory.string()}};
}

ScheduledRun scheduled_run_from_json(const nlohmann::json& json) {
  ScheduledRun run;
  run.scene_source = json.at("scene").get<std::string>();
  run.planned.overrides = json.at("overrides").get<std::vector<std::string>>();
  run.directory = json.at("directory").get<std::string>();
  return run;
}

nlohmann::json outcome_json(const RunOutcome& outcome) {
  return {{"record", record_to_json(outcome.record)}, {"refused", outcome.refused}};
}

RunOutcome outcome_from_json(const nlohmann::json& json, const ScheduledRun& run) {
  RunOutcome outcome{record_from_json(json.at("record")), json.at("refused").get<bool>()};
  label_outcome(outcome, run.planned);
  return outcome;
}

std::vector<RunOutcome> run_scheduled(const std::vector<ScheduledRun>& runs, const ComparisonOptions& options) {
  auto progress = [&](const char* what, std::size_t k) {
    if (!options.quiet)
      std::fprintf(stderr, "compare: run %zu/%zu %s: %s\n", k + 1, runs.size(), what,
                   std::filesystem::relative(runs[k].directory, options.directory).c_str());
  };
  if (options.over_ranks) return run_over_ranks(runs, options);
  if (options.jobs > 1) return run_in_worker_processes(runs, options, progress);
  std::vector<RunOutcome> outcomes;
  const auto start = Clock::now();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    progress("", k);
    const auto started = Clock::now();
    outcomes.push_back(run_one(runs[k], options.threads, options.quiet));
    outcomes.back().started_s = seconds_between(start, started);
    outcomes.back().finished_s = seconds_between(start, Clock::now());
  }
  return outcomes;
}

}  // namespace qflow::compare

#include "compare/scheduler.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#include "compare/record_json.h"
#include "compare/scene.h"

extern char** environ;

namespace qflow::compare {
namespace {

// A worker process and the file it leaves its record in.
struct Worker {
  std::size_t index;
  std::filesystem::path record;
};

// Starts `qflow run SCENE --set ... --out DIR --threads T --quiet --record FILE`.
pid_t start_worker(const ComparisonOptions& options, const std::string& scene_source, const PlannedRun& planned,
                   int threads, const std::filesystem::path& record) {
  std::vector<std::string> arguments = {options.worker.string(), "run", scene_source};
  for (const auto& o : planned.overrides) arguments.insert(arguments.end(), {"--set", o});
  arguments.insert(arguments.end(), {"--out", (options.directory / planned.folder).string(), "--threads",
                                     std::to_string(threads), "--quiet", "--record", record.string()});
  std::vector<char*> argv;
  for (auto& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (error != 0)
    throw std::runtime_error("compare: cannot start the worker " + options.worker.string() + ": " +
                             std::strerror(error));
  return pid;
}

// The record a worker left, or a failed one saying how the worker ended.
RunOutcome collect(const PlannedRun& planned, const std::filesystem::path& directory, const Worker& worker,
                   int status) {
  std::ifstream in(worker.record);
  if (in) {
    try {
      const auto json = nlohmann::json::parse(in);
      RunOutcome outcome{record_from_json(json.at("record")), json.at("refused").get<bool>()};
      in.close();
      std::filesystem::remove(worker.record);
      outcome.record.method = planned.method;
      outcome.record.label = planned.folder;
      outcome.record.parameters = planned.parameters;
      return outcome;
    } catch (const nlohmann::json::exception&) {
      // fall through: a half-written record is no record
    }
  }
  RunOutcome outcome;
  outcome.record.method = planned.method;
  outcome.record.label = planned.folder;
  outcome.record.parameters = planned.parameters;
  outcome.record.directory = (directory / planned.folder).string();
  outcome.record.status = "failed";
  outcome.record.failure_reason =
      WIFSIGNALED(status) ? "the run's worker process was killed by signal " + std::to_string(WTERMSIG(status))
                          : "the run's worker process exited with status " + std::to_string(WEXITSTATUS(status)) +
                                " and left no record";
  return outcome;
}

}  // namespace

RunOutcome run_one(const std::string& scene_source, const PlannedRun& planned, const RunOptions& options) {
  RunOutcome outcome;
  try {
    outcome.record = run_scene(load_scene(scene_source, planned.overrides), options);
  } catch (const std::exception& error) {
    outcome.refused = dynamic_cast<const SceneError*>(&error) != nullptr;
    outcome.record.method = planned.method;
    outcome.record.directory = options.directory.string();
    outcome.record.status = "failed";
    outcome.record.failure_reason = error.what();
  }
  outcome.record.label = planned.folder;
  outcome.record.parameters = planned.parameters;
  return outcome;
}

std::vector<RunOutcome> run_planned(const std::string& scene_source, const std::vector<PlannedRun>& plan,
                                    const ComparisonOptions& options, std::size_t first_number,
                                    std::size_t total) {
  std::vector<RunOutcome> outcomes(plan.size());
  auto progress = [&](const char* what, std::size_t k) {
    if (!options.quiet)
      std::fprintf(stderr, "compare: run %zu/%zu %s: %s\n", first_number + k, total, what, plan[k].folder.c_str());
  };
  if (options.jobs <= 1) {
    for (std::size_t k = 0; k < plan.size(); ++k) {
      progress("", k);
      outcomes[k] = run_one(scene_source, plan[k], {options.directory / plan[k].folder, options.threads, options.quiet});
    }
    return outcomes;
  }
  const int cores = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, cores / options.jobs);
  std::map<pid_t, Worker> running;
  std::size_t next = 0;
  while (next < plan.size() || !running.empty()) {
    while (next < plan.size() && running.size() < static_cast<std::size_t>(options.jobs)) {
      const auto record = options.directory / (".record-" + std::to_string(first_number + next) + ".json");
      std::filesystem::remove(record);
      running[start_worker(options, scene_source, plan[next], threads, record)] = {next, record};
      progress("started", next);
      ++next;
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
    outcomes[worker.index] = collect(plan[worker.index], options.directory, worker, status);
    progress("finished", worker.index);
  }
  return outcomes;
}

}  // namespace qflow::compare

#include "compare/rank_scheduler.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <thread>

#include "compare/fault_injection.h"
#include "ranks/team.h"

namespace qflow::compare {
namespace {

using Clock = std::chrono::steady_clock;

// The messages between rank 0 and the others.
enum Tag : int {
  tag_run = 1,     // rank 0 -> rank: a run to run (scheduled_run_json)
  tag_record = 2,  // rank -> rank 0: its outcome (outcome_json)
  tag_done = 3,    // rank 0 -> rank: no more runs
};

// How long a rank waits between two looks for a message when it has nothing else to do: short
// beside any run, long enough that waiting costs no core (OpenMPI's blocking receive spins).
constexpr auto kPollInterval = std::chrono::milliseconds(2);

// The runs each rank has in hand, as text for the stop handler. The handler may only write(2)
// what is already there: the text is built beside it and swapped in whole.
char in_hand_buffers[2][16384];
std::atomic<const char*> in_hand_text{nullptr};

void stopped_by_launcher(int signal) {
  const char* text = in_hand_text.load();
  const char header[] = "qflow compare: the MPI job is being stopped (a rank died, or the job was cancelled); runs in hand:\n";
  ssize_t written = ::write(STDERR_FILENO, header, sizeof header - 1);
  if (text != nullptr) written += ::write(STDERR_FILENO, text, std::strlen(text));
  (void)written;
  ::_exit(128 + signal);
}

// Rank 0's picture of who runs what.
class Dispatcher {
 public:
  Dispatcher(const std::vector<ScheduledRun>& runs, const ComparisonOptions& options)
      : runs_(runs), options_(options), order_(longest_first(runs)), outcomes_(runs.size()), start_(Clock::now()) {
    for (int r = 1; r < ranks::world_size(); ++r) idle_.push_back(r);
  }

  std::vector<RunOutcome> run() {
    while (finished_ < runs_.size()) {
      bool busy = hand_out();
      busy = collect_records() || busy;
      busy = collect_own() || busy;
      if (!busy) std::this_thread::sleep_for(kPollInterval);
    }
    for (int r = 1; r < ranks::world_size(); ++r) ranks::send_text(r, tag_done, "");
    return std::move(outcomes_);
  }

 private:
  std::string label(std::size_t k) const {
    return std::filesystem::relative(runs_[k].directory, options_.directory).string() + " (run " +
           std::to_string(k + 1) + "/" + std::to_string(runs_.size()) + ")";
  }

  void progress(const char* what, std::size_t k, int rank) const {
    if (!options_.quiet) std::fprintf(stderr, "compare: %s on rank %d: %s\n", what, rank, label(k).c_str());
  }

  // The next runs to the idle ranks, and one to this rank's own thread if it is idle.
  bool hand_out() {
    bool handed = false;
    while (next_ < order_.size() && !idle_.empty()) {
      const int rank = idle_.back();
      idle_.pop_back();
      const std::size_t k = order_[next_++];
      in_hand_[rank] = k;
      started_[k] = Clock::now();
      publish_in_hand();  // before the run leaves: a rank may die as soon as it has it
      ranks::send_text(rank, tag_run, scheduled_run_json(runs_[k]).dump());
      progress("started", k, rank);
      handed = true;
    }
    if (next_ < order_.size() && !own_.joinable()) {
      const std::size_t k = order_[next_++];
      in_hand_[0] = k;
      started_[k] = Clock::now();
      publish_in_hand();
      own_done_ = false;
      own_ = std::thread([this, k] {
        own_outcome_ = run_one(runs_[k], options_.threads, true);
        own_done_ = true;
      });
      progress("started", k, 0);
      handed = true;
    }
    return handed;
  }

  bool collect_records() {
    bool collected = false;
    while (const std::optional<ranks::Message> message = ranks::poll_text()) {
      if (message->tag != tag_record) continue;
      const std::size_t k = in_hand_.at(message->source);
      try {
        finish(k, outcome_from_json(nlohmann::json::parse(message->text), runs_[k]), message->source);
      } catch (const nlohmann::json::exception& error) {
        RunOutcome failed;
        failed.record.status = "failed";
        failed.record.directory = runs_[k].directory.string();
        failed.record.failure_reason = "rank " + std::to_string(message->source) + " sent an unreadable record: " + error.what();
        finish(k, failed, message->source);
      }
      idle_.push_back(message->source);
      collected = true;
    }
    return collected;
  }

  bool collect_own() {
    if (!own_.joinable() || !own_done_) return false;
    own_.join();
    finish(in_hand_.at(0), own_outcome_, 0);
    return true;
  }

  void finish(std::size_t k, RunOutcome outcome, int rank) {
    outcome.started_s = std::chrono::duration<double>(started_[k] - start_).count();
    outcome.finished_s = std::chrono::duration<double>(Clock::now() - start_).count();
    outcomes_[k] = std::move(outcome);
    in_hand_.erase(rank);
    ++finished_;
    progress("finished", k, rank);
    publish_in_hand();
  }

  // The in-hand table as the stop handler prints it.
  void publish_in_hand() {
    std::string text;
    for (const auto& [rank, k] : in_hand_) text += "  rank " + std::to_string(rank) + ": " + label(k) + "\n";
    if (in_hand_.empty()) text = "  none\n";
    char* buffer = in_hand_buffers[in_hand_next_.fetch_xor(1)];
    std::snprintf(buffer, sizeof in_hand_buffers[0], "%s", text.c_str());
    in_hand_text.store(buffer);
  }

  const std::vector<ScheduledRun>& runs_;
  const ComparisonOptions& options_;
  const std::vector<std::size_t> order_;
  std::vector<RunOutcome> outcomes_;
  const Clock::time_point start_;
  std::vector<int> idle_;
  std::map<int, std::size_t> in_hand_;  // rank -> run
  std::map<std::size_t, Clock::time_point> started_;
  std::size_t next_ = 0, finished_ = 0;
  std::thread own_;  // rank 0's own run
  std::atomic<bool> own_done_{false};
  RunOutcome own_outcome_;
  std::atomic<int> in_hand_next_{0};
};

}  // namespace

std::vector<RunOutcome> run_over_ranks(const std::vector<ScheduledRun>& runs, const ComparisonOptions& options) {
  std::signal(SIGTERM, stopped_by_launcher);
  std::signal(SIGINT, stopped_by_launcher);
  Dispatcher dispatcher(runs, options);
  try {
    return dispatcher.run();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "qflow compare: %s; runs in hand:\n%s", error.what(),
                 in_hand_text.load() != nullptr ? in_hand_text.load() : "  none\n");
    ranks::abort_job(1);
  }
}

void serve_runs(int threads) {
  for (;;) {
    const std::optional<ranks::Message> message = ranks::poll_text();
    if (!message) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    if (message->tag == tag_done) return;
    if (message->tag != tag_run) continue;
    fault_injection::rank_handed_a_run(ranks::world_rank());
    const ScheduledRun run = scheduled_run_from_json(nlohmann::json::parse(message->text));
    ranks::send_text(0, tag_record, outcome_json(run_one(run, threads, true)).dump());
  }
}

}  // namespace qflow::compare

#pragma once
// Fault injection for the reliability tests: environment variables that make the process
// kill itself (SIGKILL, as a user's kill -9 or the out-of-memory killer would) at a chosen
// point of a checkpoint, so that tests can check what a killed run leaves behind, or that
// make a run's observations go bad at a chosen step, so that tests can check how the runner
// stops an unstable run.
//   QFLOW_KILL_AFTER_CHECKPOINT=STEP   after the checkpoint of step STEP is in place
//   QFLOW_KILL_DURING_CHECKPOINT=STEP  while the checkpoint of step STEP is half written
//   QFLOW_POISON_AT_STEP=STEP          the observations of step STEP read NaN, as those of a
//                                      state gone non-finite would
//   QFLOW_KILL_RANK=RANK               MPI rank RANK of `mpirun qflow compare`, handed its
//                                      first run, kills itself (a node lost mid-comparison)
// Unset (always, outside tests), each kill check is one getenv per checkpoint and the poison
// check one getenv per run.
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

namespace qflow::compare::fault_injection {

// The step a variable names, or nullopt if it is unset or not a step number.
inline std::optional<std::uint64_t> step_in(const char* variable) {
  const char* value = std::getenv(variable);
  if (value == nullptr || *value == '\0') return std::nullopt;
  char* end = nullptr;
  const unsigned long long step = std::strtoull(value, &end, 10);
  if (*end != '\0') return std::nullopt;
  return step;
}

inline void kill_at(const char* variable, std::uint64_t step) {
  if (step_in(variable) == step) std::raise(SIGKILL);
}

inline void after_checkpoint(std::uint64_t step) { kill_at("QFLOW_KILL_AFTER_CHECKPOINT", step); }
inline void during_checkpoint_write(std::uint64_t step) { kill_at("QFLOW_KILL_DURING_CHECKPOINT", step); }
inline void rank_handed_a_run(int rank) { kill_at("QFLOW_KILL_RANK", static_cast<std::uint64_t>(rank)); }
inline std::optional<std::uint64_t> poisoned_step() { return step_in("QFLOW_POISON_AT_STEP"); }

}  // namespace qflow::compare::fault_injection

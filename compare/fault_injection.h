#pragma once
// Fault injection for the reliability tests: environment variables that make the process
// kill itself (SIGKILL, as a user's kill -9 or the out-of-memory killer would) at a chosen
// point of a checkpoint, so that tests can check what a killed run leaves behind.
//   QFLOW_KILL_AFTER_CHECKPOINT=STEP   after the checkpoint of step STEP is in place
//   QFLOW_KILL_DURING_CHECKPOINT=STEP  while the checkpoint of step STEP is half written
// Unset (always, outside tests), each check is one getenv per checkpoint.
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace qflow::compare::fault_injection {

inline void kill_at(const char* variable, std::uint64_t step) {
  const char* value = std::getenv(variable);
  if (value != nullptr && std::to_string(step) == value) std::raise(SIGKILL);
}

inline void after_checkpoint(std::uint64_t step) { kill_at("QFLOW_KILL_AFTER_CHECKPOINT", step); }
inline void during_checkpoint_write(std::uint64_t step) { kill_at("QFLOW_KILL_DURING_CHECKPOINT", step); }

}  // namespace qflow::compare::fault_injection

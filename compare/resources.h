#pragma once
// Resource measurements and guards shared by the runner and the methods.
#include <string>

namespace qflow::compare {

// Refuses (SceneError) a run whose state needs more memory than this machine has: checked
// before anything is allocated, with the estimate in the message.
void require_memory(double bytes, const std::string& what);

double physical_memory_bytes();
double peak_rss_mb();        // of this process so far
double process_cpu_seconds();  // user + system, all threads

}  // namespace qflow::compare

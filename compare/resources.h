#pragma once
// Resource measurements and guards shared by the runner and the methods.
#include <string>

namespace qflow::compare {

// Refuses (SceneError) a run whose state needs more memory than this machine has: checked
// before anything is allocated, with the estimate in the message.
void require_memory(double bytes, const std::string& what);

double physical_memory_bytes();
double peak_rss_mb();        // of this process since the last reset_peak_rss()
void reset_peak_rss();       // so that each run of a comparison reports its own peak
double process_cpu_seconds();  // user + system, all threads

}  // namespace qflow::compare

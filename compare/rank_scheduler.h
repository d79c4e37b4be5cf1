#pragma once
// `mpirun -n R qflow compare` (and `srun`): the runs of a comparison or a suite spread over R
// MPI ranks (DESIGN.md "Over MPI ranks"). Every rank reads and checks the scene; rank 0 plans,
// hands each rank one run at a time as it becomes free (longest first, scheduler.h), runs runs
// itself in a thread of its own while its main thread does all the talking (only the main
// thread calls MPI), and writes comparison.json, the reports and suite.json from the records
// the ranks send back. Each rank runs its run over its own OpenMP threads and writes the run's
// folder itself, so the output folder must be on a file system every rank sees.
// What crosses the network per run: its scene source, overrides and folder out (hundreds of
// bytes), its whole record back as JSON (record_json.h: kilobytes, up to a megabyte with long
// series).
// A rank that dies ends the job: the launcher stops every other rank, and rank 0, told to stop,
// says which run each rank had in hand. An MPI call that fails on rank 0 ends the job with a
// message naming the runs in hand.
#include <vector>

#include "compare/scheduler.h"

namespace qflow::compare {

// Rank 0's part: the outcomes in the order of `runs`, as run_scheduled gives them.
std::vector<RunOutcome> run_over_ranks(const std::vector<ScheduledRun>& runs, const ComparisonOptions& options);

// Every other rank's part: runs what rank 0 hands it, over `threads` OpenMP threads, until rank
// 0 says the comparison is done.
void serve_runs(int threads);

}  // namespace qflow::compare

#pragma once
// Runs one scene through its method: the time loop, sampling, instability checks, progress,
// and the outputs result.h5 and summary.json (DESIGN.md "Interface that scripts and reports
// rely on").
#include <filesystem>
#include <string>

#include "compare/atomic_file.h"  // write_file_atomically, used with the runner's outputs
#include "compare/run_record.h"
#include "compare/scene.h"
#include "ranks/team.h"

namespace qflow::compare {

struct RunOptions {
  std::filesystem::path directory;  // where result.h5 and summary.json go (created)
  int threads = 0;                  // 0: OpenMP's default
  bool quiet = false;               // no progress lines
  // The ranks the run is split over (`mpirun -n R qflow run`); alone inside a comparison.
  ranks::Team team = ranks::Team::alone();
};

// Builds the method (SceneError if the scene does not fit it: nothing is created then),
// runs it and writes DIR/result.h5 and DIR/summary.json, each written under a temporary name
// and renamed into place. An unstable run is recorded with status "unstable".
RunRecord run_scene(const Scene& scene, const RunOptions& options);

// Continues the run whose checkpoint is DIR/checkpoint.h5 (`qflow restart DIR`) to its end
// and writes its outputs in DIR: the same numbers as the uninterrupted run, bit for bit.
RunRecord restart_run(const std::filesystem::path& directory, const RunOptions& options);

// A fresh folder name under ./runs/ for a scene: runs/NAME-YYYYmmdd-HHMMSS[-k].
std::filesystem::path default_run_directory(const std::string& scene_name);

}  // namespace qflow::compare

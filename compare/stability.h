#pragma once
// The stability map of `qflow compare` (scene table [stability]): each method of
// compare.methods run at every time step and Weissenberg number of the map, for a fixed
// duration, and each run classified:
//   stable      finished, every observable with an exact steady value within the tolerance;
//   inaccurate  finished, but some observable off its exact value by more than `tolerance`
//               (relative) beyond 4 standard errors;
//   unstable    stopped by the method's instability check (NaN, FENE extension exceeded,
//               unbounded stretching, ...) or failed while running, with the reason and time;
//   refused     not run: the method's own stability analysis or input checks refuse the
//               time step or the flow before any work (the reason says which).
#include <optional>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/run_record.h"

namespace qflow::compare {

// The runs of the scene's stability map (none without stability.time_steps). Not validated
// here: a variant the method refuses is a result of the map.
std::vector<PlannedRun> plan_stability(const std::string& scene_source,
                                       const std::vector<std::string>& overrides);

// Classifies a finished (or failed) run of the map; `refused` says whether it failed with a
// SceneError, before running.
StabilityPoint classify_stability(const RunRecord& run, bool refused, double tolerance);

}  // namespace qflow::compare

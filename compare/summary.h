#pragma once
// summary.json and comparison.json (DESIGN.md): the files scripts read.
#include <nlohmann/json.hpp>

#include "compare/run_record.h"
#include "compare/scene.h"

namespace qflow::compare {

inline constexpr const char* qflow_version = "0.1.0";

// The resolved scene as JSON (every applicable key).
nlohmann::json scene_json(const Scene& scene);

// summary.json of one run: qflow_version, method, scene, status, failure, cost, observables
// {mean, stderr, reference}, groups.
nlohmann::json summary_json(const RunRecord& record, const Scene& scene);

// comparison.json: every run's summary (without the scene), with its label and parameters.
nlohmann::json comparison_json(const Comparison& comparison, const Scene& scene);

}  // namespace qflow::compare

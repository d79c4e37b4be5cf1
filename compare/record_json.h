#pragma once
// A run's whole record as JSON and back, to carry it from the worker process that ran it to
// the comparison (comparison.h, --jobs): every field, series and profiles included; doubles
// round-trip exactly (nlohmann's shortest round-trip form), NaN travels as null.
#include <nlohmann/json.hpp>

#include "compare/run_record.h"

namespace qflow::compare {

nlohmann::json record_to_json(const RunRecord& record);
RunRecord record_from_json(const nlohmann::json& json);  // throws nlohmann::json::exception

// The Green-Kubo curves (run_record.h) as summary.json's `green_kubo`: lag, G, G_stderr,
// G_reference; omega, storage, loss with their stderr and Maxwell references; cutoff, blocks,
// eta_p, eta_p_stderr, eta_p_reference.
nlohmann::json green_kubo_json(const GreenKuboCurves& curves);

}  // namespace qflow::compare

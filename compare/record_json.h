#pragma once
// A run's whole record as JSON and back, to carry it from the worker process that ran it to
// the comparison (comparison.h, --jobs): every field, series and profiles included; doubles
// round-trip exactly (nlohmann's shortest round-trip form), NaN travels as null.
#include <nlohmann/json.hpp>

#include "compare/run_record.h"

namespace qflow::compare {

nlohmann::json record_to_json(const RunRecord& record);
RunRecord record_from_json(const nlohmann::json& json);  // throws nlohmann::json::exception

}  // namespace qflow::compare

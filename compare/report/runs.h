#pragma once
// Which runs, methods and observables of a comparison the report's charts, conclusions and
// tables look at, and in what order.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "compare/run_record.h"

namespace qflow::compare::report {

// Whether a run finished (its observables are judged; unstable and failed runs are not).
bool finished(const RunRecord& run);

// The value of one of the swept parameters of a run.
std::optional<double> parameter(const RunRecord& run, const std::string& key);

// The parameters of a run that set its resolution: all but the swept shear rate.
std::map<std::string, double> resolution(const RunRecord& run);

// The name a run is tabled and drawn under: its method, with its form when the comparison ran
// the method in several (compare.<method>.forms): "sph model-b".
std::string method_name(const RunRecord& run);

// The methods of a comparison (each form its own, method_name), in the order of their first run.
std::vector<std::string> methods(const Comparison& comparison);

// The methods of a comparison's stability map, in the order of their first point.
std::vector<std::string> map_methods(const Comparison& comparison);

// The runs of one method (a method_name), in comparison order.
std::vector<const RunRecord*> runs_of(const Comparison& comparison, const std::string& method);

// The names of the observables of some runs, in the order of their first appearance.
std::vector<std::string> observable_names(const std::vector<const RunRecord*>& runs);

// The observable the speed-accuracy chart and the cost sentences judge: eta_p (homogeneous
// shear) or u_mid_peak (start-up Couette flow, where the steady u_mid = 1/2 is trivially
// exact) when a finished run has a nonzero exact value of it, else the first such observable
// in run order.
std::optional<std::string> headline_observable(const Comparison& comparison);

}  // namespace qflow::compare::report

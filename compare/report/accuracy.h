#pragma once
// How the report judges one observable against its exact value (MODEL.md section 6): its
// relative error, its deviation in standard errors, and whether it agrees.
#include <optional>

#include "compare/run_record.h"

namespace qflow::compare::report {

inline constexpr double kAgreementStandardErrors = 4.0;  // "within 4 standard errors of the exact value"
inline constexpr double kNoiseFreeTolerance = 1e-3;      // relative agreement of results without noise
inline constexpr double kTargetRelativeError = 0.01;     // the "1% error" of the cost sentences

// |mean - reference| / |reference|, where a nonzero reference is known and the value is finite.
std::optional<double> relative_error(const ObservableResult& o);

// A window average whose window spans fewer than 50 integrated autocorrelation times
// (WindowStatistics::converged false), unless at least kReplicaStandardErrorMinimum replicas
// give its standard error from their scatter: its standard error is not to be trusted, so the
// report marks it and does not judge it.
bool unconverged(const ObservableResult& o);

// (mean - reference) / stderr: the deviation in standard errors, where both are known, the
// deviation is finite and the value is not unconverged.
std::optional<double> standard_errors_off(const ObservableResult& o);

// Whether an observable has an exact value and agrees with it: within 4 standard errors for a noisy
// estimate, within 0.1% for a noise-free one (stderr 0, as from a continuum solver). An
// unconverged value does not agree (nor is it counted against the method: see conclusions).
bool agrees(const ObservableResult& o);

// The larger of the deviation and the standard error, relative to the exact value: a run has
// "reached 1% error" when this is at most 1%, so that luck alone does not count.
std::optional<double> error_bound(const ObservableResult& o);

}  // namespace qflow::compare::report

#include "compare/report/accuracy.h"

#include <algorithm>
#include <cmath>

#include "compare/comparison.h"

namespace qflow::compare::report {

std::optional<double> relative_error(const ObservableResult& o) {
  const std::optional<double> reference = judged_reference(o);
  if (!reference || *reference == 0.0) return std::nullopt;
  const double relative = std::abs(o.mean - *reference) / std::abs(*reference);
  if (!std::isfinite(relative)) return std::nullopt;
  return relative;
}

bool unconverged(const ObservableResult& o) {
  const bool replica_error = o.replicas && o.replicas->count >= kReplicaStandardErrorMinimum;
  return o.window && !o.window->converged && !replica_error;
}

std::optional<double> standard_errors_off(const ObservableResult& o) {
  const std::optional<double> reference = judged_reference(o);
  if (!reference || !(o.standard_error > 0.0) || unconverged(o)) return std::nullopt;
  const double z = (o.mean - *reference) / o.standard_error;
  if (!std::isfinite(z)) return std::nullopt;
  return z;
}

bool agrees(const ObservableResult& o) {
  const std::optional<double> reference = judged_reference(o);
  if (!reference || unconverged(o)) return false;
  const double deviation = std::abs(o.mean - *reference);
  if (o.standard_error > 0.0) return deviation <= kAgreementStandardErrors * o.standard_error;
  return deviation <= kNoiseFreeTolerance * std::abs(*reference);
}

std::optional<double> error_bound(const ObservableResult& o) {
  const auto relative = relative_error(o);
  if (!relative) return std::nullopt;
  const double relative_stderr = o.standard_error / std::abs(*judged_reference(o));
  if (!std::isfinite(relative_stderr)) return std::nullopt;
  return std::max(*relative, relative_stderr);
}

}  // namespace qflow::compare::report

#pragma once
// Helpers of the polymer tests: ensembles run to a time, and standard errors of ensemble
// averages of independent dumbbells (MODEL.md section 6).
#include <cmath>
#include <memory>
#include <vector>

#include "polymer/ensemble.h"

namespace qflow::polymer::testing {

inline EnsembleParameters shear_parameters(int dimension, std::size_t n, double wi, double dt,
                                           std::uint32_t seed = 1) {
  EnsembleParameters p;
  p.dimension = dimension;
  p.dumbbells = n;
  p.kappa = Eigen::Matrix3d::Zero();
  p.kappa(0, 1) = wi;  // v_x = Wi y: kappa = (grad v)^T has kappa_xy = Wi
  p.dt = dt;
  p.seed = seed;
  return p;
}

inline std::unique_ptr<Ensemble> run_until(const EnsembleParameters& p, double t) {
  auto ensemble = Ensemble::create(p);
  while (ensemble->time() < t - 1e-9) ensemble->step();
  return ensemble;
}

// Mean and standard error of a per-dumbbell quantity g(Q) over the ensemble (independent
// dumbbells: SE = sd / sqrt(N)).
template <class G>
std::pair<double, double> ensemble_mean(const Ensemble& ensemble, G g) {
  const auto q = ensemble.configurations();
  const int d = ensemble.parameters().dimension;
  const std::size_t n = ensemble.parameters().dumbbells;
  double sum = 0.0, squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = g(&q[i * d]);
    sum += x;
    squares += x * x;
  }
  const double mean = sum / n;
  const double variance = (squares / n - mean * mean) * n / (n - 1.0);
  return {mean, std::sqrt(variance / n)};
}

}  // namespace qflow::polymer::testing

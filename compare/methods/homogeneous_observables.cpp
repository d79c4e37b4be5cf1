#include "compare/methods/homogeneous_observables.h"

namespace qflow::compare {

Eigen::Matrix3d scene_kappa(const Scene& scene) {
  const auto gradient = scene.velocity_gradient();
  const int d = scene.dimension;
  Eigen::Matrix3d kappa = Eigen::Matrix3d::Zero();
  for (int a = 0; a < d; ++a)
    for (int b = 0; b < d; ++b) kappa(a, b) = gradient[b * d + a];  // kappa = (grad v)^T
  return kappa;
}

HomogeneousObservables homogeneous_observables(const Scene& scene, double q2_equilibrium) {
  const bool shear = scene.flow.type == FlowType::shear;
  if (shear && scene.flow.shear_rate == 0.0) {
    throw SceneError("scene key 'flow.shear_rate' = 0: eta_p and psi1 need a non-zero shear rate "
                     "(use flow.type = \"rest\" for equilibrium)");
  }
  return {shear, scene.flow.shear_rate, scene.reduced.c2, scene.reduced.c3, q2_equilibrium};
}

}  // namespace qflow::compare

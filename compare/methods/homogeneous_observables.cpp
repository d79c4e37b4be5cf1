#include "compare/methods/homogeneous_observables.h"

#include "polymer/references.h"

namespace qflow::compare {

double dumbbell_equilibrium_q2(int dimension, const polymer::Spring& spring) {
  switch (spring.law) {
    case polymer::SpringLaw::fene: return polymer::reference::fene_equilibrium_q2(dimension, spring.b);
    case polymer::SpringLaw::cohen: return polymer::reference::equilibrium_q2(dimension, spring);
    case polymer::SpringLaw::hookean: break;
  }
  return static_cast<double>(dimension);
}

PolymerMoments equilibrium_moments(int dimension, double a) {
  const int d = dimension;
  PolymerMoments m;
  m.conformation.topLeftCorner(d, d) = Eigen::MatrixXd::Identity(d, d) * a;
  m.kramers.topLeftCorner(d, d) = Eigen::MatrixXd::Identity(d, d);
  return m;
}

std::optional<PolymerMoments> hookean_moments(int dimension, const Eigen::Matrix3d& kappa, std::optional<double> t) {
  const Eigen::Matrix3d a = polymer::reference::hookean_conformation(dimension, kappa, t);
  if (!a.allFinite()) return std::nullopt;
  return PolymerMoments{a, a};  // Hookean: <Q f(Q)> = <QQ>
}

Eigen::Matrix3d scene_kappa(const Scene& scene) {
  const auto gradient = scene.velocity_gradient();
  const int d = scene.dimension;
  Eigen::Matrix3d kappa = Eigen::Matrix3d::Zero();
  for (int a = 0; a < d; ++a)
    for (int b = 0; b < d; ++b) kappa(a, b) = gradient[b * d + a];  // kappa = (grad v)^T
  return kappa;
}

bool has_steady_state(const Scene& scene) {
  if (scene.spring().finitely_extensible()) return true;
  return polymer::reference::hookean_conformation(scene.dimension, scene_kappa(scene), std::nullopt).allFinite();
}

std::optional<std::string> unbounded_stretching(bool steady_state_exists, double q2_ratio) {
  if (steady_state_exists || !(q2_ratio > kUnboundedStretch)) return std::nullopt;
  return "unbounded stretching: <Q^2> = " + std::to_string(q2_ratio) +
         " <Q^2>_eq and growing; Hookean dumbbells have no steady state in this flow (an eigenvalue "
         "of kappa - I/2 with a non-negative real part, e.g. elongation at Wi >= 1/2)";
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

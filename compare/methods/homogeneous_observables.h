#pragma once
// The observables of a homogeneous flow (DESIGN.md), shared by the methods that impose one
// (`ensemble`, and `continuum` on a homogeneous scene), in the reduced units of MODEL.md
// section 5. Dumbbell units convert to reduced ones through the groups: lengths by C2
// (Q_reduced = C2 Q), stresses by C3 (tau_reduced = C3 tau / (n kT)).
#include <optional>
#include <string>
#include <vector>

#include "compare/scene.h"
#include "polymer/tensor.h"

namespace qflow::compare {

// From the conformation A = <QQ> and the Kramers average K = <Q f(Q)> (both in kT/H): extra
// stress tau = C3 (K - I) (MODEL.md section 2, sign reversed to tension-positive); eta_p =
// tau_xy / rate, psi1 = n1 / rate^2 in simple shear; q2 = C2^2 tr A, q2_ratio = tr A / <Q^2>_eq.
struct HomogeneousObservables {
  bool shear;
  double shear_rate;
  double c2, c3;
  double q2_equilibrium;  // <Q^2>_eq in kT/H

  std::vector<std::string> names() const {
    if (shear) return {"tau_xy", "n1", "eta_p", "psi1", "q2", "q2_ratio"};
    return {"tau_xy", "n1", "q2", "q2_ratio"};
  }

  std::vector<double> values(const Eigen::Matrix3d& conformation, const Eigen::Matrix3d& kramers) const {
    const double tau_xy = c3 * kramers(0, 1);
    const double n1 = c3 * (kramers(0, 0) - kramers(1, 1));
    const double trace = conformation.trace();
    if (shear) {
      return {tau_xy, n1, tau_xy / shear_rate, n1 / (shear_rate * shear_rate), c2 * c2 * trace,
              trace / q2_equilibrium};
    }
    return {tau_xy, n1, c2 * c2 * trace, trace / q2_equilibrium};
  }
};

// Hookean dumbbells in a flow without a steady state (an eigenvalue of kappa - I/2 with a
// non-negative real part, e.g. planar elongation at Wi >= 1/2; MODEL.md section 6) stretch
// exponentially without bound. A run stops, as unstable, once <Q^2> passes this multiple of
// its equilibrium value: far beyond the extension of any real chain.
constexpr double kUnboundedStretch = 1e4;

// Whether Hookean dumbbells have a steady state in the scene's flow (FENE ones always do).
bool has_steady_state(const Scene& scene);

// The reason to stop a run without a steady state whose q2_ratio has passed kUnboundedStretch.
std::optional<std::string> unbounded_stretching(bool steady_state_exists, double q2_ratio);

// The scene's kappa = (grad v)^T in 1/lambda_H, embedded in 3 x 3.
Eigen::Matrix3d scene_kappa(const Scene& scene);

// The observables of the scene's homogeneous flow, with <Q^2>_eq of its model (`q2_equilibrium`:
// D for Hookean springs; the FENE or the FENE-P value). Refuses (SceneError) simple shear at a
// zero rate (eta_p and psi1 need one).
HomogeneousObservables homogeneous_observables(const Scene& scene, double q2_equilibrium);

}  // namespace qflow::compare

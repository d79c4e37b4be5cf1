#pragma once
// The observables of a homogeneous flow (DESIGN.md), shared by the methods that impose one
// (`ensemble`, and `continuum` on a homogeneous scene), in the reduced units of MODEL.md
// section 5. Dumbbell units convert to reduced ones through the groups: lengths by C2
// (Q_reduced = C2 Q), stresses by C3 (tau_reduced = C3 tau / (n kT)).
#include <functional>
#include <optional>
#include <string>

#include "compare/methods/observable_list.h"
#include "compare/scene.h"
#include "polymer/spring.h"
#include "polymer/tensor.h"

namespace qflow::compare {

// The conformation A = <QQ> and the Kramers average K = <Q f(Q)>, both in kT/H.
struct PolymerMoments {
  Eigen::Matrix3d conformation = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d kramers = Eigen::Matrix3d::Zero();
};

// The exact moments in the steady state (t = nullopt) or along the run at time t; nullopt where
// none is known.
using ExactMoments = std::function<std::optional<PolymerMoments>(std::optional<double> t)>;

// <Q^2>_eq of dumbbells in kT/H: D for Hookean springs, D b / (b + D + 2) for FENE ones, by
// quadrature for Cohen's (polymer/references.h equilibrium_q2).
double dumbbell_equilibrium_q2(int dimension, const polymer::Spring& spring);

// An isotropic equilibrium in D dimensions: A = a I, K = I (any spring law: a = <Q^2>_eq / D;
// FENE-P: a = b / (b + D)).
PolymerMoments equilibrium_moments(int dimension, double a);

// Hookean dumbbells (MODEL.md section 6): K = A, the steady state (t = nullopt) or the start-up
// from equilibrium at time t; nullopt without a steady state (elongation beyond Wi = 1/2).
std::optional<PolymerMoments> hookean_moments(int dimension, const Eigen::Matrix3d& kappa, std::optional<double> t);

// From the moments: extra stress tau = C3 (K - I) (MODEL.md section 2, sign reversed to
// tension-positive); eta_p = tau_xy / rate, psi1 = n1 / rate^2 in simple shear; q2 = C2^2 tr A,
// q2_ratio = tr A / <Q^2>_eq.
struct HomogeneousObservables {
  bool shear;
  double shear_rate;
  double c2, c3;
  double q2_equilibrium;  // <Q^2>_eq in kT/H

  // Registers tau_xy, n1, [eta_p, psi1,] q2, q2_ratio on `list`: each reads the moments that
  // `moments` takes from a sample, and its reference is the same formula on `exact`'s moments.
  template <class Sample>
  void register_on(ObservableList<Sample>& list, std::function<const PolymerMoments&(const Sample&)> moments,
                   const ExactMoments& exact) const {
    const auto add = [&](const char* name, std::function<double(const PolymerMoments&)> formula) {
      list.add(
          name, [moments, formula](const Sample& s) { return formula(moments(s)); },
          [exact, formula](std::optional<double> t) -> std::optional<double> {
            const std::optional<PolymerMoments> m = exact(t);
            if (!m) return std::nullopt;
            return formula(*m);
          });
    };
    add("tau_xy", [c3 = c3](const PolymerMoments& m) { return c3 * m.kramers(0, 1); });
    add("n1", [c3 = c3](const PolymerMoments& m) { return c3 * (m.kramers(0, 0) - m.kramers(1, 1)); });
    if (shear) {
      add("eta_p", [c3 = c3, rate = shear_rate](const PolymerMoments& m) { return c3 * m.kramers(0, 1) / rate; });
      add("psi1", [c3 = c3, rate = shear_rate](const PolymerMoments& m) {
        return c3 * (m.kramers(0, 0) - m.kramers(1, 1)) / (rate * rate);
      });
    }
    add("q2", [c2 = c2](const PolymerMoments& m) { return c2 * c2 * m.conformation.trace(); });
    add("q2_ratio", [q2 = q2_equilibrium](const PolymerMoments& m) { return m.conformation.trace() / q2; });
  }
  // The same for a method whose sample is the moments themselves.
  void register_on(ObservableList<PolymerMoments>& list, const ExactMoments& exact) const {
    register_on<PolymerMoments>(list, [](const PolymerMoments& m) -> const PolymerMoments& { return m; }, exact);
  }
};

// Hookean dumbbells in a flow without a steady state (an eigenvalue of kappa - I/2 with a
// non-negative real part, e.g. planar elongation at Wi >= 1/2; MODEL.md section 6) stretch
// exponentially without bound. A run stops, as unstable, once <Q^2> passes this multiple of
// its equilibrium value: far beyond the extension of any real chain.
constexpr double kUnboundedStretch = 1e4;

// Whether Hookean dumbbells have a steady state in the scene's flow (finitely extensible ones
// always do).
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

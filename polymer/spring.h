#pragma once
// Spring laws of the dumbbell (MODEL.md section 2), in dumbbell units: lengths in
// sqrt(kT/H), energies in kT. The spring force is F(Q) = -H f(Q), f(Q) = factor(Q^2) Q:
//   Hookean  f(Q) = Q                      V/kT = Q^2 / 2
//   FENE     f(Q) = Q / (1 - Q^2 / b)      V/kT = -(b/2) ln(1 - Q^2 / b),  b = H Q0^2 / kT
// (Bird et al., Dynamics of Polymeric Liquids vol. 2, Table 10.2-1; Eq. 17 of the seed paper).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace qflow::polymer {

enum class SpringLaw { hookean, fene };

struct Spring {
  SpringLaw law = SpringLaw::hookean;
  double b = std::numeric_limits<double>::infinity();  // FENE extensibility H Q0^2 / kT

  static Spring hookean() { return {SpringLaw::hookean, std::numeric_limits<double>::infinity()}; }
  static Spring fene(double b) {
    if (!(b > 0.0) || !std::isfinite(b)) {
      throw std::invalid_argument("FENE extensibility b must be positive and finite, got " +
                                  std::to_string(b));
    }
    return {SpringLaw::fene, b};
  }

  // f(Q) / Q as a function of Q^2: the factor that multiplies Q in the spring force.
  double force_factor(double q2) const {
    return law == SpringLaw::hookean ? 1.0 : 1.0 / (1.0 - q2 / b);
  }

  // V(Q) / kT as a function of Q^2.
  double potential(double q2) const {
    return law == SpringLaw::hookean ? 0.5 * q2 : -0.5 * b * std::log1p(-q2 / b);
  }

  // Q^2 / b: the fraction of the maximal extension squared (0 for Hookean springs).
  double extension_fraction(double q2) const { return law == SpringLaw::hookean ? 0.0 : q2 / b; }
};

// The Peterlin closure of FENE-P: Z = 1 / (1 - tr<QQ> / b), with <QQ> in units of kT/H
// (Bird et al. vol. 2, Eq. 13.5-56). The FENE-P extra stress is n kT (Z <QQ> - I).
inline double fene_p_closure(double trace_conformation, double b) {
  return 1.0 / (1.0 - trace_conformation / b);
}

inline const char* to_string(SpringLaw law) {
  return law == SpringLaw::hookean ? "hookean" : "fene";
}

}  // namespace qflow::polymer

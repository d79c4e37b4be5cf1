#pragma once
// Spring laws of the dumbbell (MODEL.md section 2), in dumbbell units: lengths in
// sqrt(kT/H), energies in kT. The spring force is F(Q) = -H f(Q), f(Q) = factor(Q^2) Q, and
// for the finitely extensible laws x = Q^2 / b with b = H Q0^2 / kT:
//   Hookean  f(Q)/Q = 1                          V/kT = Q^2 / 2
//   FENE     f(Q)/Q = 1 / (1 - x)                V/kT = -(b/2) ln(1 - x)
//   Cohen    f(Q)/Q = (3 - x) / (3 (1 - x))      V/kT = (b/6) (x - 2 ln(1 - x))
// (FENE: Bird et al., Dynamics of Polymeric Liquids vol. 2, Table 10.2-1; Eq. 17 of the seed
// paper. Cohen: the Pade approximant y (3 - y^2) / (1 - y^2) of the inverse Langevin function
// at y = Q/Q0, A. Cohen, Rheol. Acta 30, 270 (1991); Hookean at small Q, f(Q)/Q -> 1.)
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace qflow::polymer {

enum class SpringLaw { hookean, fene, cohen };

// f(Q)/Q of each law as a function of Q^2 (b unused for Hookean springs): written once per
// law, called with the law known at compile time by the steppers' loops (with_law below).
template <SpringLaw Law>
inline double force_factor_of(double q2, double b) {
  if constexpr (Law == SpringLaw::hookean) {
    (void)q2, (void)b;
    return 1.0;
  } else if constexpr (Law == SpringLaw::fene) {
    return 1.0 / (1.0 - q2 / b);
  } else {
    const double x = q2 / b;
    return (3.0 - x) / (3.0 * (1.0 - x));
  }
}

// f(std::integral_constant<SpringLaw, law>{}): one switch on the law outside a loop, inside
// which the law is then a constant (the law is fixed for a run).
template <class F>
decltype(auto) with_law(SpringLaw law, F&& f) {
  switch (law) {
    case SpringLaw::fene: return f(std::integral_constant<SpringLaw, SpringLaw::fene>{});
    case SpringLaw::cohen: return f(std::integral_constant<SpringLaw, SpringLaw::cohen>{});
    case SpringLaw::hookean: break;
  }
  return f(std::integral_constant<SpringLaw, SpringLaw::hookean>{});
}

inline const char* to_string(SpringLaw law) {
  switch (law) {
    case SpringLaw::fene: return "fene";
    case SpringLaw::cohen: return "cohen";
    case SpringLaw::hookean: break;
  }
  return "hookean";
}

// The law's name in prose, for messages: "Hookean", "FENE", "Cohen".
inline const char* display_name(SpringLaw law) {
  switch (law) {
    case SpringLaw::fene: return "FENE";
    case SpringLaw::cohen: return "Cohen";
    case SpringLaw::hookean: break;
  }
  return "Hookean";
}

struct Spring {
  SpringLaw law = SpringLaw::hookean;
  double b = std::numeric_limits<double>::infinity();  // extensibility H Q0^2 / kT (finite laws)

  static Spring hookean() { return {SpringLaw::hookean, std::numeric_limits<double>::infinity()}; }
  static Spring fene(double b) { return finite(SpringLaw::fene, b); }
  static Spring cohen(double b) { return finite(SpringLaw::cohen, b); }

  // Whether |Q| is bounded by Q0 = sqrt(b): every law but the Hookean one.
  bool finitely_extensible() const { return law != SpringLaw::hookean; }

  // f(Q) / Q as a function of Q^2: the factor that multiplies Q in the spring force.
  double force_factor(double q2) const {
    return with_law(law, [&](auto l) { return force_factor_of<decltype(l)::value>(q2, b); });
  }

  // V(Q) / kT as a function of Q^2 (the table above).
  double potential(double q2) const {
    switch (law) {
      case SpringLaw::fene: return -0.5 * b * std::log1p(-q2 / b);
      case SpringLaw::cohen: return q2 / 6.0 - (b / 3.0) * std::log1p(-q2 / b);
      case SpringLaw::hookean: break;
    }
    return 0.5 * q2;
  }

  // Q^2 / b: the fraction of the maximal extension squared (0 for Hookean springs).
  double extension_fraction(double q2) const { return finitely_extensible() ? q2 / b : 0.0; }

 private:
  static Spring finite(SpringLaw law, double b) {
    if (!(b > 0.0) || !std::isfinite(b)) {
      throw std::invalid_argument(std::string(display_name(law)) +
                                  " extensibility b must be positive and finite, got " + std::to_string(b));
    }
    return {law, b};
  }
};

// The Peterlin closure of FENE-P: Z = 1 / (1 - tr<QQ> / b), with <QQ> in units of kT/H
// (Bird et al. vol. 2, Eq. 13.5-56). The FENE-P extra stress is n kT (Z <QQ> - I).
inline double fene_p_closure(double trace_conformation, double b) {
  return 1.0 / (1.0 - trace_conformation / b);
}

}  // namespace qflow::polymer

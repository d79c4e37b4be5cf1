#pragma once
// The term sets of the fluid (fluid.h): which terms a fluid carries, fixed at compile time, so
// that a scene pays nothing for the terms it leaves off (no per-pair branch, no state).
// Isothermal: the seed paper's Sec. VII system. NonIsothermal: the GENERIC model of fluid.h
// (ThermalParameters), with or without the dumbbell-number exchange, with or without thermal
// fluctuations; the isothermal one with or without Monaghan's artificial stress
// (pair_terms.h). Two dimensions times these six sets are the fluids fluid.cpp instantiates.
#include "particles/fluid.h"

namespace qflow::particles {

template <bool ArtificialStress>
struct Isothermal {
  static constexpr bool thermal = false, diffusing = false, fluctuating = false, artificial_stress = ArtificialStress;
};
template <bool Diffusing, bool Fluctuating>
struct NonIsothermal {
  static constexpr bool thermal = true, diffusing = Diffusing, fluctuating = Fluctuating, artificial_stress = false;
};

// Which term sets carry a piece of state (fluid/state.h): every one, the thermal ones, those
// with the dumbbell-number exchange, or those with the artificial stress.
enum class Carrier { every, thermal, diffusing, artificial_stress };

template <class Terms>
constexpr bool carries(Carrier c) {
  return c == Carrier::every || (c == Carrier::thermal && Terms::thermal) ||
         (c == Carrier::diffusing && Terms::diffusing) || (c == Carrier::artificial_stress && Terms::artificial_stress);
}

// Calls use.template operator()<Terms>() with the term set that p asks for.
template <class Use>
decltype(auto) with_terms(const FluidParticleParameters& p, Use&& use) {
  const ThermalParameters& t = p.thermal;
  if (t.energy == EnergyEquation::isothermal) {
    if (p.artificial_stress > 0.0) return use.template operator()<Isothermal<true>>();
    return use.template operator()<Isothermal<false>>();
  }
  if (t.fluctuations) {
    if (t.polymer_diffusivity > 0.0) return use.template operator()<NonIsothermal<true, true>>();
    return use.template operator()<NonIsothermal<false, true>>();
  }
  if (t.polymer_diffusivity > 0.0) return use.template operator()<NonIsothermal<true, false>>();
  return use.template operator()<NonIsothermal<false, false>>();
}

}  // namespace qflow::particles

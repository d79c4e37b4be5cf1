#pragma once
// The term sets of the fluid (fluid.h): which terms a fluid carries, fixed at compile time, so
// that a scene pays nothing for the terms it leaves off (no per-pair branch, no state).
// Isothermal: the seed paper's Sec. VII system. NonIsothermal: the GENERIC model of fluid.h
// (ThermalParameters), with or without the dumbbell-number exchange, with or without thermal
// fluctuations. Two dimensions times these five sets are the fluids fluid.cpp instantiates.
#include "particles/fluid.h"

namespace qflow::particles {

struct Isothermal {
  static constexpr bool thermal = false, diffusing = false, fluctuating = false;
};
template <bool Diffusing, bool Fluctuating>
struct NonIsothermal {
  static constexpr bool thermal = true, diffusing = Diffusing, fluctuating = Fluctuating;
};

// Which term sets carry a piece of state (fluid/state.h): every one, the thermal ones, or those
// with the dumbbell-number exchange.
enum class Carrier { every, thermal, diffusing };

template <class Terms>
constexpr bool carries(Carrier c) {
  return c == Carrier::every || (c == Carrier::thermal && Terms::thermal) || (c == Carrier::diffusing && Terms::diffusing);
}

// Calls use.template operator()<Terms>() with the term set that p asks for.
template <class Use>
decltype(auto) with_terms(const FluidParticleParameters& p, Use&& use) {
  const ThermalParameters& t = p.thermal;
  if (t.energy == EnergyEquation::isothermal) return use.template operator()<Isothermal>();
  if (t.fluctuations) {
    if (t.polymer_diffusivity > 0.0) return use.template operator()<NonIsothermal<true, true>>();
    return use.template operator()<NonIsothermal<false, true>>();
  }
  if (t.polymer_diffusivity > 0.0) return use.template operator()<NonIsothermal<true, false>>();
  return use.template operator()<NonIsothermal<false, false>>();
}

}  // namespace qflow::particles

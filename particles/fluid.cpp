// The fluid of fluid.h composed from its concepts (fluid/particles_of.h lists them): the
// constructor, the step, and the term set and dimension chosen at run time. The one
// translation unit that instantiates FluidParticlesOf, for 2 and 3 dimensions times the five
// term sets of fluid/terms.h.
#include "particles/fluid.h"

#include <memory>

#include "particles/fluid/decomposed_fluid.h"
#include "particles/fluid/decomposition.h"
#include "particles/fluid/density.h"
#include "particles/fluid/diagnostics.h"
#include "particles/fluid/dumbbells.h"
#include "particles/fluid/initial_state.h"
#include "particles/fluid/integrator.h"
#include "particles/fluid/particles_of.h"
#include "particles/fluid/rates.h"
#include "particles/fluid/state.h"
#include "particles/fluid/terms.h"
#include "particles/fluid/wall_terms.h"

namespace qflow::particles {
namespace {

template <int D, class Terms>
FluidParticlesOf<D, Terms>::FluidParticlesOf(const FluidParticleParameters& p)
    : FluidParticles(p), owned_(p.particles()), owned_fluid_(p.fluid_particles()), kernel_(p.cutoff),
      mass_(1.0 / static_cast<double>(p.particles())),
      stepper_(polymer::make_stepper<D>(p.integrator, polymer::Tensor<D>::Zero(), p.spring, p.dt)),
      advect_in_stepper_(p.spring.finitely_extensible()) {
  set_constants();
  size_arrays();
  place_on_lattice();
  draw_equilibrium_dumbbells();
  rebuild_list();
  sum_density<initial_density_lanes>(particles());
  if constexpr (Terms::thermal) set_initial_thermal_state();
  evaluate_rates();
}

template <int D, class Terms>
FluidParticlesOf<D, Terms>::FluidParticlesOf(const FluidParticleParameters& p, const ranks::Team& team)
    : FluidParticles(p), team_(team), kernel_(p.cutoff), mass_(1.0 / static_cast<double>(p.particles())),
      stepper_(polymer::make_stepper<D>(p.integrator, polymer::Tensor<D>::Zero(), p.spring, p.dt)),
      advect_in_stepper_(p.spring.finitely_extensible()) {
  set_constants();
  Box box;  // the neighbour list's cells, which the bricks are made of (particles/bricks.h)
  bricks_.emplace(D, NeighbourList<D>::cells_per_side(box, p.list_radius()), team.size());
}

// The box, the walls and the constants of the terms the fluid carries.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::set_constants() {
  const FluidParticleParameters& p = parameters_;
  box_.length = 1.0;
  box_.shear_rate = p.shear_rate;
  walls_ = Walls(p.walls, p.particles_per_side, D, box_.length);
  if constexpr (Terms::thermal) gas_ = IdealGasParticle::of(p, mass_);
  if constexpr (Terms::artificial_stress) inverse_spacing_kernel_ = 1.0 / kernel_.value(box_.length / static_cast<double>(p.particles_per_side));
  if constexpr (Terms::fluctuating) {  // k_B = C5 m / molecules_per_particle (fluid.h)
    const double boltzmann = gas_.gas_constant / p.thermal.molecules_per_particle;
    noise_ = thermal_noise::amplitudes(boltzmann, gas_.heat_capacity, p.thermal.conductivity, p.viscous.a,
                                       p.viscous.b, p.dt, p.seed);
  }
}

template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::step() {
  kick(0.5 * parameters_.dt);
  relax_dumbbells();
  drift(parameters_.dt);
  if (list_expired()) rebuild_list();
  else exchange_ghosts(GhostFields::motion);  // over ranks: the ghosts' r and v (fluid/decomposition.h)
  if (parameters_.density == DensityForm::summed) sum_density<lanes>(owned_fluid(), Terms::thermal);
  ++steps_taken_;  // the pass of step n + 1 keys its thermal noise by n + 1 (the first, by 0)
  evaluate_rates();
  kick(0.5 * parameters_.dt);
}

template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::refresh() {
  rebuild_list();
  if constexpr (Terms::thermal) sum_density<lanes>(owned_fluid());  // the same density; selects the pairs in r_c
  evaluate_rates();
}

// Calls use.template operator()<Fluid>() with the FluidParticlesOf that p asks for.
template <class Use>
decltype(auto) with_fluid(const FluidParticleParameters& p, Use&& use) {
  auto of = [&]<int D>() -> decltype(auto) {
    return with_terms(p, [&]<class Terms>() -> decltype(auto) { return use.template operator()<FluidParticlesOf<D, Terms>>(); });
  };
  if (p.dimension == 2) return of.template operator()<2>();
  return of.template operator()<3>();
}

}  // namespace

std::unique_ptr<FluidParticles> FluidParticles::create(const FluidParticleParameters& p, const ranks::Team& team) {
  validate(p);
  return with_fluid(p, [&]<class Fluid>() -> std::unique_ptr<FluidParticles> {
    if (team.size() > 1) return std::make_unique<DecomposedFluid<Fluid>>(p, team);
    return std::make_unique<Fluid>(p);
  });
}

std::size_t estimated_state_bytes(const FluidParticleParameters& p) {
  return with_fluid(p, [&]<class Fluid>() { return Fluid::estimated_bytes(p); });
}

}  // namespace qflow::particles

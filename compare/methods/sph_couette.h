#pragma once
// The `sph` method on start-up Couette flow between walls of particles (flow.type =
// "startup-couette"; particles/walls.h). The [couette] groups (Wi, Re, beta) with
// sph.gap_particles, sph.cutoff_spacings and sph.mach make the fluid
// (compare/methods/sph_parameters.h); couette.realisations independent fluids (seeds seed + r)
// are sampled in the flow's units (y in h, t in lambda_H, u in U, stresses in eta_0 U/h) on
// sph.bins bins across the gap and run through the grid methods' CouetteMethod
// (couette_methods.h): the same observables, exact references, run observables, profiles and
// records.
#include <memory>

#include "compare/method.h"
#include "ranks/team.h"

namespace qflow::compare {

std::unique_ptr<Method> make_sph_couette_method(const Scene& scene, const ranks::Team& team = ranks::Team::alone());

}  // namespace qflow::compare

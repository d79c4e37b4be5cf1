#pragma once
#include <memory>

#include "compare/method.h"

namespace qflow::compare {

// The `sph` method: SPH fluid particles carrying one Q (polymer.dumbbells = 1) or N_d explicit
// dumbbells each (polymer.dumbbells = N_d > 1), particles::FluidParticles, in a periodic box at
// rest or a Lees–Edwards box in simple shear; or, with flow.type = "startup-couette", between
// walls of particles (particles/walls.h) through the grid methods' observables.
std::unique_ptr<Method> make_sph_method(const Scene& scene);

}  // namespace qflow::compare

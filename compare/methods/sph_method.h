#pragma once
#include <memory>

#include "compare/method.h"
#include "particles/fluid.h"
#include "ranks/team.h"

namespace qflow::compare {

// The `sph` method: SPH fluid particles carrying one Q (polymer.dumbbells = 1) or N_d explicit
// dumbbells each (polymer.dumbbells = N_d > 1), particles::FluidParticles, in a periodic box at
// rest or a Lees–Edwards box in simple shear; or, with flow.type = "startup-couette", between
// walls of particles (particles/walls.h) through the grid methods' observables.
// Over the ranks of `team` the fluid is decomposed into bricks (particles/fluid/decomposed_fluid.h):
// the same run, in the same bits, at any number of ranks.
std::unique_ptr<Method> make_sph_method(const Scene& scene, const ranks::Team& team = ranks::Team::alone());

// The fluid of parameters p over the ranks of `team`; SceneError when the ranks cannot cut the
// box into bricks (particles/bricks.h).
std::unique_ptr<particles::FluidParticles> sph_fluid(const particles::FluidParticleParameters& p, const ranks::Team& team);

}  // namespace qflow::compare

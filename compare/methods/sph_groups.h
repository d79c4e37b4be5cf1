#pragma once
// The `sph` method's dimensionless numbers and constants for summary.json: the reduced groups
// C1-C5, Wi, the box's Reynolds and Mach numbers, the viscous coefficients, the expected
// neighbours and the time-step limit; with the thermal model its constants and mode rates.
#include <map>
#include <string>

#include "compare/scene.h"
#include "particles/fluid.h"

namespace qflow::compare {

std::map<std::string, double> sph_groups(const Scene& scene, const particles::FluidParticles& fluid);

// The sound speed of the fluid at rho0 (and theta = 1): the isothermal sqrt(C5), the adiabatic
// sqrt(gamma C5) of the thermal model (MODEL.md section 2), in L0 / lambda_H.
double sound_speed(const particles::FluidParticleParameters& p);

}  // namespace qflow::compare

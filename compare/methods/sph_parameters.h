#pragma once
// The scene's sph keys read into the fluid particles' parameters (particles/fluid.h,
// particles/walls.h), in the reduced units of MODEL.md section 5: the solvent through C1
// (eta_s = 3 C1 / 5 in rho0 L0 v0) and C5 (P_s = C5 rho theta), the polymer through C3 (stress
// scale) and C2 (Q in L0 = C2 Q in sqrt(kT/H)); the thermal keys are reduced already
// (temperatures in T0). Each refuses (SceneError, naming the key) what the model cannot run.
#include "compare/scene.h"
#include "particles/fluid.h"
#include "particles/walls.h"

namespace qflow::compare {

// The periodic box (flow.type = "rest") or the Lees–Edwards box (flow.type = "shear").
particles::FluidParticleParameters sph_fluid_parameters(const Scene& scene);

// The wavenumber k = 2 pi mode_number / L0 of the thermal model's initial modes.
double sph_mode_wavenumber(int mode_number);

// Start-up Couette flow between walls (flow.type = "startup-couette"): the [couette] groups
// (Wi, Re, beta) with sph.gap_particles, sph.cutoff_spacings and sph.mach.
particles::StartupCouette sph_startup_couette(const Scene& scene);

// The fluid of one realisation of that flow (particles::startup_couette_fluid, whose comment
// gives the units) at the scene's time.dt, with sph.density and sph.dumbbell_noise as in the
// periodic box.
particles::FluidParticleParameters sph_wall_fluid_parameters(const Scene& scene,
                                                             const particles::StartupCouette& realisation);

}  // namespace qflow::compare

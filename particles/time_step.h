#pragma once
// The stability limits of the fluid's time step (each with its safety factor, in lambda_H):
//   sound       0.25 r_c / (c_s + |gdot| r_c)       (acoustic CFL; MODEL.md section 5)
//   viscous     r_c^2 / (32 (a + b))                 (0.125 h^2 / nu, h = r_c/2, Morris 1997)
//   flow        0.1 / |gdot|                         (Q advection, explicit)
//   relaxation  0.1                                  (Strang split of Q, lambda_H = 1; with dumbbells)
//   conduction  r_c^2 rho0 c_v / (32 kappa_T)        (thermal model: as viscous, chi = kappa_T/(rho c_v))
//   diffusion   r_c^2 / (32 D_p)                     (thermal model with polymer diffusion)
// The sound speed of the thermal model is the adiabatic one, sqrt(gamma C5). A limit that does
// not apply is infinite.
#include <cmath>
#include <optional>
#include <string>

namespace qflow::particles {

struct FluidParticleParameters;

struct TimeStepLimits {
  double sound, viscous, flow, relaxation, conduction = INFINITY, diffusion = INFINITY;
  double limit() const;
  std::string binding() const;  // which constraint sets the limit
};
TimeStepLimits time_step_limits(const FluidParticleParameters& p);

// Why p.dt cannot run (not above 0, or above the limit): the one message, naming the binding
// constraint and every limit with its formula, that validate() and compare/'s sph method give;
// nothing when dt is allowed.
std::optional<std::string> time_step_refusal(const FluidParticleParameters& p);

}  // namespace qflow::particles

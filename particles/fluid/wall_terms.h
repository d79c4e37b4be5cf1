#pragma once
// The wall pass (walls.h): the no-slip extrapolation and the mirrored polymer stress of the
// fluid-wall pairs, after the rates' pass.
#include "particles/fluid/particles_of.h"

namespace qflow::particles {
namespace {

// The wall pass (walls.h): for a fluid particle i and a wall particle j within r_c, with
// x = beta_ij - 1 (Morris, Fox and Zhu 1997), the extrapolated part x (v_i - U) of v_ij in the
// viscous force (Eq. 43) and in the gradient of Eq. 28, and the wall particle's share
// -tau_i/d_j^2 of the reversible force (the mirrored extra stress); `force` returns the whole
// force of j on i (the neighbour pass's and these), summed into the wall force.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::add_wall_terms() {
  wall_shares_current_ = true;
  walls_.apply<D>(list_, r_[1], parameters_.cutoff, owned_fluid(), ids(), [&](std::size_t i, std::size_t j, int, double excess, double* force) {
    double r[D], v[D], r2;
    const double f = pair_geometry(i, j, r, v, r2);
    if (f == 0.0) return;
    pair_force(i, j, f, r2, r, v, force);
    double extrapolated[D], mirrored[packed_size<D>], extra[3] = {0.0, 0.0, 0.0}, g[D * D] = {};
    for (int a = 0; a < D; ++a) extrapolated[a] = excess * v[a];
    // -tau_i V_i^2 = Pi_i/d_i^2 - P(rho_i) V_i^2 I, carried by j at its volume: times (V_j/V_i)^2.
    const double ratio = (volume_[j] / volume_[i]) * (volume_[j] / volume_[i]);
    for (int c = 0; c < packed_size<D>; ++c) mirrored[c] = scaled_stress_[c][i];
    for (int a = 0; a < D; ++a) mirrored[packed<D>(a, a)] -= solvent_pressure(rho_[i]) * volume_[i] * volume_[i];
    for (int c = 0; c < packed_size<D>; ++c) mirrored[c] *= ratio;
    pressure_force<D>(f, mirrored, r, extra);
    viscous_force<D>(f * (volume_[i] * volume_[j]), parameters_.viscous, r2, r, extrapolated, extra);
    velocity_gradient_term<D>(f, r, extrapolated, g);
    for (int a = 0; a < D; ++a) {
      accel_[a][i] += extra[a] / mass_;
      force[a] += extra[a];
    }
    for (int c = 0; c < D * D; ++c) grad_[c][i] += g[c] * volume_[i];
  });
}

}  // namespace
}  // namespace qflow::particles

#pragma once
// Particle statistics of the `sph` method's final state, each with its standard error from the
// spread over 8 slabs of y (0.125 L0 each, beyond the kernel's reach r_c, so nearly
// independent); only with dumbbells:
//   polymer_force_rms          rms over the fluid particles of the polymer part of the pair
//                              force per unit mass, |f_i| / m (the discrete stress divergence,
//                              particles/fluid.h)
//   tau_xy_particle_variance   variance over the particles of tau_xy,i / C3, the average over
//                              its N_d dumbbells; for independent dumbbells of conformation A
//                              it is Var(Q_x Q_y) / N_d = (A_xx A_yy + A_xy^2) / N_d (MODEL.md
//                              section 6), the reference at the imposed flow (independent noise)
#include <vector>

#include "compare/run_record.h"
#include "compare/scene.h"
#include "particles/fluid.h"
#include "polymer/tensor.h"

namespace qflow::compare {

// kappa = (grad v)^T of the imposed flow, for the reference at the fluid's time.
std::vector<ObservableResult> sph_particle_statistics(const Scene& scene, const particles::FluidParticles& fluid,
                                                      const Eigen::Matrix3d& kappa);

}  // namespace qflow::compare

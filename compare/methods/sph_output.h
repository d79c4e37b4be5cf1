#pragma once
// What the `sph` method writes of its particles: their state (positions, velocities,
// densities, Q, and the thermal model's fields) into a group, the XDMF description ParaView
// reads a snapshot by, and the Q scatters recorded at sph.scatter_times.
#include <functional>
#include <vector>

#include "compare/hdf5.h"
#include "compare/run_record.h"
#include "particles/fluid.h"

namespace qflow::compare {

// Every particle's position, velocity, density and Q (with the thermal model also theta_i,
// S_i, E_i and N_i), with their units, the Lees–Edwards offset, the step and the time.
void write_particles(const hdf5::Group& group, const particles::FluidParticles& fluid);

// write_particles, and in the group's xdmf_grid attribute the XDMF description of its
// datasets, with @FILE@ standing for the snapshot's file.
void write_particle_snapshot(const hdf5::Group& group, const particles::FluidParticles& fluid);

// The scatters recorded so far: group q_scatter with time (n) and q_x, q_y (n x points); none
// without scatters.
void write_scatters(const hdf5::Group& group, const std::vector<Scatter>& scatters);

// The scatters of write_scatters read back (a checkpoint's), each with the reference covariance
// `covariance` gives at its time.
std::vector<Scatter> read_scatters(const hdf5::Group& group,
                                   const std::function<std::vector<double>(double)>& covariance);

}  // namespace qflow::compare

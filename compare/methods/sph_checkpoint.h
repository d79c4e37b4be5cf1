#pragma once
// A fluid's whole state (particles::FluidCheckpoint) in a checkpoint group: its arrays under
// "arrays", the counters and the neighbour list's bookkeeping as attributes; and the fluid
// restored from one, bit for bit. Shared by the periodic box and the walls' realisations.
#include "compare/hdf5.h"
#include "particles/fluid.h"

namespace qflow::compare {

void write_fluid_checkpoint(const hdf5::Group& group, const particles::FluidParticles& fluid);
void restore_fluid_checkpoint(const hdf5::Group& group, particles::FluidParticles& fluid);

}  // namespace qflow::compare

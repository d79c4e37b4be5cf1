// The parts of ranks/team.h that do not depend on MPI.
#include "ranks/team.h"

#include <algorithm>
#include <cstdlib>

namespace qflow::ranks {

bool launched_by_mpi() {
  // OpenMPI's mpirun, PMIx launchers (OpenMPI, srun --mpi=pmix) and PMI-1/2 launchers (srun,
  // MPICH's mpiexec) each leave one of these in a rank's environment.
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(variable) != nullptr) return true;
  return false;
}

std::pair<std::size_t, std::size_t> share_of(std::size_t items, int rank, int ranks) {
  const std::size_t r = static_cast<std::size_t>(rank), n = static_cast<std::size_t>(ranks);
  const std::size_t base = items / n, extra = items % n;
  const std::size_t first = r * base + std::min(r, extra);
  return {first, first + base + (r < extra ? 1 : 0)};
}

Team Team::alone() { return Team(0, 1); }

}  // namespace qflow::ranks

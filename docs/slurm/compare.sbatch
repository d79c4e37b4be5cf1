#!/bin/bash
# A method-comparison suite over MPI ranks under Slurm: `sbatch docs/slurm/compare.sbatch`.
# Every rank runs whole runs, one at a time, each over its own OpenMP threads; rank 0 plans,
# hands the runs out longest first and writes the reports (README "Over MPI ranks").
# The output folder must be on a file system every node sees: each rank writes its runs there.
#SBATCH --job-name=qflow-seed-paper
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=16      # ranks per node: runs at once per node
#SBATCH --cpus-per-task=2         # OpenMP threads per run
#SBATCH --time=02:00:00
#SBATCH --output=qflow-%j.log

set -euo pipefail
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK}
export OMP_PROC_BIND=close OMP_PLACES=cores

# srun starts the ranks (PMIx or PMI-2, whichever the site's Slurm offers to OpenMPI);
# `mpirun` inside the allocation works as well.
srun --mpi=pmix --cpu-bind=cores build/compare/qflow compare seed-paper \
  --threads "${SLURM_CPUS_PER_TASK}" --out "runs/seed-paper-${SLURM_JOB_ID}"

#!/bin/bash
# A sweep as one MPI job: every rank runs points, rank 0 owns the store and hands them out,
# largest first. No merge needed:
#
#   sbatch --ntasks=64 examples/slurm/sweep_mpi.sbatch disorder.toml disorder.sqlite
#
# Submitted again after a kill, it resumes: done points are skipped. RESTITUTION names the
# executable (default: on PATH), MPIRUN the launcher (default: mpirun; OpenMPI takes the
# allocation from Slurm).
#SBATCH --job-name=restitution-sweep-mpi
#SBATCH --ntasks=4
#SBATCH --output=restitution-sweep-mpi-%j.out
set -euo pipefail
spec=${1:?usage: sbatch --ntasks=N sweep_mpi.sbatch SPEC [STORE]}
store=${2:-results.sqlite}
exe=${RESTITUTION:-restitution}
exec ${MPIRUN:-mpirun} -np "${SLURM_NTASKS:-1}" "$exe" sweep "$spec" --store "$store"

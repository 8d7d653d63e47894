#!/bin/bash
# A sweep as a Slurm job array: each array task runs its share of the spec's points (those whose
# hash modulo the array's size is its index: restitution reads SLURM_ARRAY_TASK_ID, _MIN, _STEP
# and _COUNT) into a store of its own, on the cores Slurm gave it. When all are done, merge:
#
#   sbatch --array=0-9 examples/slurm/sweep.sbatch disorder.toml results
#   restitution sweep merge results.sqlite results-*.sqlite
#
# A task that was killed (time limit, preemption) resumes where it stopped when the array is
# submitted again: done points are skipped. RESTITUTION names the executable (default: on PATH).
#SBATCH --job-name=restitution-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=restitution-sweep-%A_%a.out
set -euo pipefail
spec=${1:?usage: sbatch --array=0-K sweep.sbatch SPEC [PREFIX]}
prefix=${2:-results}
exe=${RESTITUTION:-restitution}
exec "$exe" sweep "$spec" --store "${prefix}-${SLURM_ARRAY_TASK_ID}.sqlite" \
  --workers "${SLURM_CPUS_PER_TASK:-1}"

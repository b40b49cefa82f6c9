#!/bin/bash
# A frictionlab sweep on a Slurm cluster: 4 nodes x 8 ranks, 2 threads each
# (64 cores). Submit from the folder holding the build: sbatch examples/slurm_sweep.sh
# See docs/mpi.md for how the cases are spread and what scaling to expect.
#SBATCH --job-name=frictionlab-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=frictionlab-sweep-%j.log
set -euo pipefail

frictionlab=${FRICTIONLAB:-$PWD/build/frictionlab}
out=${OUT:-results/cluster/sweep.csv}
# On a folder every node sees: each reference is computed once for the job
# and kept for the next one (several jobs may share it).
cache=${CACHE:-results/cluster/reference-cache}

# Each rank runs --jobs threads on the cores Slurm gave it (--cpus-per-task);
# without --jobs a rank takes as many threads as it has cores.
# The whole study; a config (examples/*.toml, docs/results.md) narrows it.
# An interrupted job (time limit, node failure) goes on where it stopped
# when resubmitted with --resume: rank 0 keeps a journal of finished rows.
srun --mpi=pmix --cpu-bind=cores "$frictionlab" sweep \
  --scenarios figure3-step,sine-tracking,low-speed-ramp,hold-under-load,chirp \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --cache "$cache" \
  --out "$out" \
  ${RESUME:+--resume}

# Without Slurm's PMIx plugin, Open MPI's launcher inside the allocation works too:
#   mpirun -n "$SLURM_NTASKS" --map-by ppr:8:node:PE=2 "$frictionlab" sweep ... --jobs 2

#!/usr/bin/env bash
# An example Slurm job array that spreads one clogsim sweep over nodes: task K of N runs
# `clogsim sweep CONFIG --out DIR --shard K/N --jobs C` (C = the cores Slurm gave the task), every
# task writing its own realizations into the same DIR, which must be on a file system that every
# node sees. Shards are disjoint (realization index i goes to shard i mod N + 1) and deterministic,
# so any task can be re-submitted alone, and each skips what is already complete.
#
# Submit (N tasks, 1..N, here 8, each with 4 cores), then merge once every task has ended:
#
#   jid=$(sbatch --parsable --array=1-8 tools/slurm-sweep.sh my-sweep.ini /shared/sweeps/mix 8)
#   sbatch --dependency=afterany:$jid --wrap "build/clogsim sweep --merge /shared/sweeps/mix"
#
# `clogsim sweep --merge DIR` writes DIR/results.csv, refuses run folders whose config is not the
# sweep's, and lists (exit status 1) the realizations that are missing; re-submit the array (or
# the tasks that failed: --array=3,5, with the same N = 8 as the last argument) and merge again. A task killed at its time limit loses only
# the realizations it had in flight: Box2D ones entirely, edmd ones only what they simulated since
# their last checkpoint (every simulated second; the re-submitted task continues them). Override
# the binary with CLOGSIM=/path/to/clogsim.
#
# One MPI job instead of an array (a build with -DCLOGSIM_MPI=ON): `srun --kill-on-bad-exit=1
# clogsim sweep CONFIG --out DIR` or `mpirun clogsim sweep CONFIG --out DIR`, which hands out
# realizations dynamically and writes results.csv itself. (Without --kill-on-bad-exit, a rank
# that crashes leaves the others running, and rank 0 waiting for its result until the time limit;
# with it, a rank stopped by a signal of its own (exit 130) ends the whole step too, and the same
# command resumes from the checkpoints.)
#
#SBATCH --job-name=clogsim-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=12:00:00
#SBATCH --output=clogsim-sweep-%A_%a.log
set -euo pipefail
usage="usage: sbatch --array=1-N tools/slurm-sweep.sh SWEEP_CONFIG DIR N"
config=${1:?$usage}
dir=${2:?$usage}
# N, the number of shards, is given, not read from the array: a re-submission of some tasks
# (--array=3,5) must keep the N of the whole sweep, or its shards would be other ones.
n=${3:?$usage}
clogsim=${CLOGSIM:-${SLURM_SUBMIT_DIR:-.}/build/clogsim}
k=${SLURM_ARRAY_TASK_ID:?not a job array task: $usage}
if ! [[ $k =~ ^[0-9]+$ && $n =~ ^[0-9]+$ ]] || ((k < 1 || k > n)); then
  echo "slurm-sweep.sh: task $k of N = $n: the array ids must run from 1 to N ($usage)" >&2
  exit 2
fi
exec "$clogsim" sweep "$config" --out "$dir" --shard "$k/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}"

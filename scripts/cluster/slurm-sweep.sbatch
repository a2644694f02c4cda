#!/usr/bin/env bash
# One sweep on a Slurm cluster: a job array of N shards, each running its slice of the runs with
# the same binary (deterministic slices: sabench sweep --shard I/N), then one dependent job that
# merges them. Submit from the repository root on a shared filesystem, after scripts/build:
#
#   N=8 SWEEP=bench/fig7.toml sbatch --array=1-8 scripts/cluster/slurm-sweep.sbatch
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/sabench merge results/fig7.shard-*-of-8 --out results/fig7"
#
# or let this script submit the merge itself (MERGE=1, the default). A shard that is cut off
# (time limit, preemption) keeps its finished runs: resubmit the same array index to finish it.
#SBATCH --job-name=sabench-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${SWEEP:?set SWEEP=bench/NAME.toml}"
: "${N:?set N to the number of shards (= the --array size)}"
I=${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=1-$N}
NAME=$(basename "$SWEEP" .toml)
OUT=${OUT:-results}
build/sabench sweep "$SWEEP" --shard "$I/$N" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT/$NAME.shard-$I-of-$N"
# The first task queues the merge once every task of the array has ended successfully.
if [ "${MERGE:-1}" = 1 ] && [ "$I" = 1 ]; then
  sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=sabench-merge --output="slurm-%j-merge.out" \
    --wrap "build/sabench merge $(for k in $(seq 1 "$N"); do printf '%s ' "$OUT/$NAME.shard-$k-of-$N"; done) --out $OUT/$NAME"
fi

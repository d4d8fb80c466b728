#!/bin/bash
# One shard of a fuzzynav batch per task of a Slurm job array (docs/batch.md, "Sharding").
#
#   mkdir -p out/logs
#   jobid=$(sbatch --parsable scripts/slurm/batch-array.sbatch)
#   sbatch --dependency=afterok:"$jobid" scripts/slurm/merge.sbatch
#
# The array must count from 0 (--array=0-(N-1)): task K runs shard K/N with N the array's task
# count. A task that fails can be resubmitted alone (sbatch --array=K ...): it writes the same
# rows. Everything below the #SBATCH lines can be overridden from the environment
# (sbatch --export=ALL,SEEDS=0..500 ...).
#SBATCH --job-name=fuzzynav-batch
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=out/logs/batch-%A_%a.log
set -euo pipefail

FUZZYNAV=${FUZZYNAV:-fuzzynav}
SCENARIOS=${SCENARIOS:-scenarios/}
SEEDS=${SEEDS:-0..100}
OUT=${OUT:-out/shards}
mkdir -p "$OUT"

# shellcheck disable=SC2086 # SCENARIOS may name several paths
"$FUZZYNAV" batch $SCENARIOS --methods proposed,baseline --seeds "$SEEDS" \
    --sonar-noise 0.01 --start-jitter 0.1 --target-jitter 0.1 --obstacle-jitter 0.05 \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --no-progress \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
    --csv "$OUT/batch-${SLURM_ARRAY_TASK_ID}.csv" \
    --json "$OUT/batch-${SLURM_ARRAY_TASK_ID}.jsonl"

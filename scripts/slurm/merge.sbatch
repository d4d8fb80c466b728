#!/bin/bash
# Joins the shards of scripts/slurm/batch-array.sbatch into the unsharded batch's files; run
# it after the array (sbatch --dependency=afterok:JOBID). It fails, naming the shard, if one
# is missing or belongs to another batch.
#SBATCH --job-name=fuzzynav-merge
#SBATCH --time=00:10:00
#SBATCH --output=out/logs/merge-%j.log
set -euo pipefail

FUZZYNAV=${FUZZYNAV:-fuzzynav}
OUT=${OUT:-out/shards}
MERGED=${MERGED:-out}

"$FUZZYNAV" merge "$OUT"/batch-*.csv -o "$MERGED/batch.csv"
"$FUZZYNAV" merge "$OUT"/batch-*.jsonl -o "$MERGED/batch.jsonl"

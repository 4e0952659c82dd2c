#!/bin/bash
# The nightly report job on Slurm: a job array of SHARDS tasks (each runs
# `apsis nightly --shard auto/SHARDS`, its index from SLURM_ARRAY_TASK_ID), then the summary,
# submitted to start once every task has ended well. docs/nightly.md explains the run.
#
#   bash deploy/slurm/nightly.sbatch   # submits the array (this file), then the summary after it
#
# Set APSIS_DB (postgresql://apsis@db/apsis; the password in ~/.pgpass), INBOX and OUT (shared
# file systems) in the environment or below.
#SBATCH --job-name=apsis-nightly
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=apsis-nightly-%A_%a.log
set -euo pipefail

: "${APSIS_DB:?set APSIS_DB to the store URL (postgresql://...)}"
INBOX=${INBOX:-/shared/cdm-inbox}
OUT=${OUT:-/shared/apsis-nightly}
SHARDS=8  # keep equal to the size of --array above

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  # Not inside the array: this is the submission. The summary waits for every task.
  array=$(sbatch --parsable "$0")
  sbatch --dependency=afterok:"$array" --job-name=apsis-nightly-summary \
    --output=apsis-nightly-summary-%j.log --wrap \
    "apsis nightly-summary --db '$APSIS_DB' -o '$OUT'"
  exit 0
fi

export MESA_SHADER_CACHE_DIR=${TMPDIR:-/tmp}/apsis-mesa-cache
# A requeued or rerun task is safe: each event is one transaction, every file atomic.
exec apsis nightly "$INBOX" -o "$OUT" --db "$APSIS_DB" --shard "auto/$SHARDS" \
  --jobs "${SLURM_CPUS_PER_TASK:-2}" --lock-wait 600

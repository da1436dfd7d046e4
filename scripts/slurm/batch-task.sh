#!/usr/bin/env bash
# One task of submit.sh's job array: one shard of the batch (see submit.sh).
#   batch-task.sh PROGRAM ROOT OUT N [batch options...]
set -euo pipefail
program=$1 root=$2 out=$3 n=$4
shift 4
echo "task ${SLURM_ARRAY_TASK_ID} of $n on $(hostname) (job ${SLURM_JOB_ID}, restart ${SLURM_RESTART_COUNT:-0})"
# exec: the batch itself takes Slurm's SIGTERM and stops between writes.
exec "$program" batch "$root" -o "$out" --shard "${SLURM_ARRAY_TASK_ID}/$n" -j "${SLURM_CPUS_PER_TASK:-1}" "$@"

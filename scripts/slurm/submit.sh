#!/usr/bin/env bash
# Submits `mocaptopo batch` over a Slurm job array, then a merge job that runs when every task has
# ended (whatever their outcome), and prints both job ids:
#   scripts/slurm/submit.sh ROOT OUT N [sbatch options...] [-- batch options...]
#   -> array_job=<id>   (tasks 0..N-1: batch ROOT -o OUT --shard $SLURM_ARRAY_TASK_ID/N
#                        -j $SLURM_CPUS_PER_TASK [batch options])
#      merge_job=<id>   (batch ROOT -o OUT --merge, --dependency=afterany on the array)
# sbatch options go to both jobs (--partition, --time, --mem, --cpus-per-task, --account...);
# batch options (--segments MAP.json, --markerset NAME, --force...) to the tasks. The program is
# $MOCAPTOPO, else this checkout's build/bin/mocaptopo. Logs go to OUT/slurm/ (batch-<array>_<task>.log,
# merge-<job>.log), appended to when a task is requeued.
#
# Rerunning is safe and cheap: a task resumes through the batch's reuse (sessions already solved
# are not solved again), so submitting the same command again reruns only what did not finish,
# and a task killed (scancel, a time limit: SIGTERM) leaves no half-written file.
set -euo pipefail

usage() { echo "usage: $0 ROOT OUT N [sbatch options...] [-- batch options...]" >&2; exit 2; }
[ $# -ge 3 ] || usage
root=$1 out=$2 n=$3
shift 3
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "submit: N must be a positive number of tasks, not '$n'" >&2; exit 2; }
sbatch_options=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do sbatch_options+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
batch_options=("$@")

here=$(cd "$(dirname "$0")" && pwd)
program=${MOCAPTOPO:-$here/../../build/bin/mocaptopo}
[ -x "$program" ] || { echo "submit: $program is not a program: build first, or set MOCAPTOPO" >&2; exit 1; }
program=$(cd "$(dirname "$program")" && pwd)/$(basename "$program")
[ -d "$root" ] || { echo "submit: $root is not a folder" >&2; exit 1; }
root=$(cd "$root" && pwd)
mkdir -p "$out/slurm"
out=$(cd "$out" && pwd)
command -v sbatch >/dev/null || { echo "submit: sbatch not found (Slurm's client)" >&2; exit 1; }
if [ -z "${SLURM_CONF:-}" ] && [ ! -f /etc/slurm/slurm.conf ]; then
  echo "submit: no Slurm configuration: set SLURM_CONF (for the local cluster:" \
    "eval \"\$($here/local-cluster.sh env)\")" >&2
  exit 1
fi

array=$(sbatch --parsable --job-name=mocaptopo-batch --array="0-$((n - 1))" --requeue --open-mode=append \
  --output="$out/slurm/batch-%A_%a.log" "${sbatch_options[@]}" \
  "$here/batch-task.sh" "$program" "$root" "$out" "$n" "${batch_options[@]}")
array=${array%%;*}
merge=$(sbatch --parsable --job-name=mocaptopo-merge --dependency="afterany:$array" --open-mode=append \
  --output="$out/slurm/merge-%j.log" "${sbatch_options[@]}" \
  "$here/merge-task.sh" "$program" "$root" "$out")
merge=${merge%%;*}
echo "array_job=$array"
echo "merge_job=$merge"

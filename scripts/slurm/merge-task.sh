#!/usr/bin/env bash
# submit.sh's merge job: the summary from every shard's results, naming those missing.
#   merge-task.sh PROGRAM ROOT OUT
set -euo pipefail
exec "$1" batch "$2" -o "$3" --merge

#!/usr/bin/env bash
# The paper's 2-D path (#12 item 5): `synth PRESET`'s trees against the MI's two motion
# thresholds, chosen on one set of seeds and judged on another, and what the edge flags say.
#   scripts/paper-thresholds.sh PRESET FIRST LAST "ROTATION_SIGMAS..." "SHIFT_SIGMAS..." [--replicas N]
# prints, for each pair of thresholds over seeds FIRST..LAST: exact trees; wrong edges, and of
# them the silent ones (no alternatives); right edges flagged (with alternatives).
# Example: scripts/paper-thresholds.sh torso5 1 100 "1 2 3" "0.3 0.6 1"
# Needs a build in build/ (or MOCAPTOPO_BIN=dir of mocaptopo).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
bin=${MOCAPTOPO_BIN:-$root/build/bin}/mocaptopo
[[ $# -eq 5 || $# -eq 7 ]] || { sed -n '2,9p' "$0" >&2; exit 2; }
preset=$1 first=$2 last=$3 rotations=$4 shifts=$5
shift 5
[[ -x "$bin" ]] || { echo "paper-thresholds.sh: $bin not found: build first (README)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for seed in $(seq "$first" "$last"); do
  "$bin" -q synth "$preset" --seed "$seed" -o "$work/$seed.csv" --truth "$work/$seed.truth.json" >/dev/null
done
echo "preset $preset, seeds $first-$last"
for r in $rotations; do
  for s in $shifts; do
    for seed in $(seq "$first" "$last"); do
      "$bin" -q topology "$work/$seed.csv" --rotation-sigmas "$r" --shift-sigmas "$s" "$@" \
        --json "$work/$seed.result.json" >/dev/null
    done
    summary=$(python3 - "$work" "$first" "$last" <<'PY'
import json, sys
work, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
exact = edges = wrong = silent = right_flagged = 0
for seed in range(first, last + 1):
    truth = {frozenset((e["parent"], e["child"])) for e in json.load(open(f"{work}/{seed}.truth.json"))["edges"]}
    found = json.load(open(f"{work}/{seed}.result.json"))["edges"]
    misses = 0
    for e in found:
        edges += 1
        flagged = bool(e.get("alternatives"))
        if frozenset((e["parent"], e["child"])) in truth:
            right_flagged += flagged
        else:
            misses += 1
            silent += not flagged
    wrong += misses
    exact += misses == 0
print(f"{exact} / {last - first + 1} exact; {wrong} of {edges} edges wrong, {silent} silent; "
      f"{right_flagged} of {edges - wrong} right edges flagged")
PY
)
    echo "  --rotation-sigmas $r --shift-sigmas $s: $summary"
  done
done

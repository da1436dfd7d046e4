#!/usr/bin/env bash
# The main job on an embedded default: generate a synthetic humanoid torso (the paper's
# Figure 6.2 experiment), recover its topology, and score it against the true tree.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=$root/build/bin/mocaptopo
bash "$root/datasets/generate.sh" "$cli"
data=$root/datasets/synthetic
"$cli" topology "$data/torso5-seed1.csv" --json "$data/torso5-seed1.topology.json"
"$cli" eval "$data/torso5-seed1.topology.json" "$data/torso5-seed1.truth.json"
echo "topology JSON: $data/torso5-seed1.topology.json"

#!/usr/bin/env bash
# The main job on an embedded default: markers on a made-up humanoid (generated on the spot) ->
# skeleton -> BVH and report, scored against the humanoid's own tree; then the paper's own
# experiment, the topology of a synthetic 2-D torso (its Figure 6.2), scored the same way.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=$root/build/bin/mocaptopo
bash "$root/datasets/generate.sh" "$cli"
data=$root/datasets/synthetic
"$cli" skeleton "$data/humanoid-seed1.trc" --segments "$data/humanoid-seed1.map.json" \
  -o "$data/humanoid-seed1.skeleton.bvh" --json "$data/humanoid-seed1.skeleton.json"
"$cli" eval "$data/humanoid-seed1.skeleton.json" "$data/humanoid-seed1.truth.json"
echo "skeleton BVH: $data/humanoid-seed1.skeleton.bvh, report: $data/humanoid-seed1.skeleton.json"
"$cli" topology "$data/torso5-seed1.csv" --json "$data/torso5-seed1.topology.json"
"$cli" eval "$data/torso5-seed1.topology.json" "$data/torso5-seed1.truth.json"
echo "topology JSON: $data/torso5-seed1.topology.json"

#!/usr/bin/env bash
# The main job on an embedded default: markers on a made-up humanoid (generated on the spot) ->
# skeleton -> BVH and report, scored against the humanoid's own tree; then an archive of two
# made-up subjects' capture sessions -> batch -> one skeleton a session, each session's tree
# scored against the truth and against its standing trial solved alone; then the paper's own
# experiment, the topology of a synthetic 2-D torso (its Figure 6.2), scored the same way.
# The data go to datasets/synthetic/ (or $MOCAPTOPO_DATASETS); the program is build/bin's (or
# $MOCAPTOPO): the test that runs this script sets both.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${MOCAPTOPO:-$root/build/bin/mocaptopo}
data=${MOCAPTOPO_DATASETS:-$root/datasets/synthetic}
MOCAPTOPO_DATASETS=$data bash "$root/datasets/generate.sh" "$cli"
"$cli" skeleton "$data/humanoid-seed1.trc" --segments "$data/humanoid-seed1.map.json" \
  -o "$data/humanoid-seed1.skeleton.bvh" --json "$data/humanoid-seed1.skeleton.json"
"$cli" eval "$data/humanoid-seed1.skeleton.json" "$data/humanoid-seed1.truth.json"
echo "skeleton BVH: $data/humanoid-seed1.skeleton.bvh, report: $data/humanoid-seed1.skeleton.json"
"$cli" batch "$data/archive" -o "$data/archive-out" --force
for subject in subject1 subject2; do
  session=$subject/session1
  echo "$session, its standing trial 'reach' alone:"
  "$cli" -q skeleton "$data/archive/$session/reach.trc" --segments "$data/archive/$session/segments.json" \
    -o "$data/archive-out/$subject-reach-alone.bvh" --json "$data/archive-out/$subject-reach-alone.json" > /dev/null
  "$cli" eval "$data/archive-out/$subject-reach-alone.json" "$data/archive/$session/truth.json" 2>/dev/null
  echo "$session, the session's skeleton from all its trials:"
  "$cli" eval "$data/archive-out/$session/skeleton.json" "$data/archive/$session/truth.json"
done
echo "batch outputs: $data/archive-out (summary.json, summary.csv, one folder a session)"
"$cli" topology "$data/torso5-seed1.csv" --json "$data/torso5-seed1.topology.json"
"$cli" eval "$data/torso5-seed1.topology.json" "$data/torso5-seed1.truth.json"
echo "topology JSON: $data/torso5-seed1.topology.json"

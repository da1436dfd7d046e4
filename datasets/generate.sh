#!/usr/bin/env bash
# Generates the project's synthetic data sets with the mocaptopo CLI (no downloads):
# the paper's Section 6 bodies as points2d CSV files with their true trees, and a made-up
# humanoid's markers as TRC with its segment map, true tree and the BVH clip they were put on,
# and an archive of two made-up subjects' capture sessions for `batch`.
#   datasets/generate.sh [path/to/mocaptopo]   -> datasets/synthetic/ (or $MOCAPTOPO_DATASETS)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cli=${1:-$here/../build/bin/mocaptopo}
out=${MOCAPTOPO_DATASETS:-$here/synthetic}
mkdir -p "$out"
for preset in chain3 torso5; do
  "$cli" -q synth "$preset" --seed 1 -o "$out/$preset-seed1.csv" --truth "$out/$preset-seed1.truth.json"
done
"$cli" -q synth random --segments 10 --frames 300 --seed 1 \
  -o "$out/random10-seed1.csv" --truth "$out/random10-seed1.truth.json"
"$cli" -q synth humanoid --seed 1 -o "$out/humanoid-seed1.trc" --map "$out/humanoid-seed1.map.json" \
  --truth "$out/humanoid-seed1.truth.json" --bvh "$out/humanoid-seed1.clip.bvh"
for seed in 1 2; do
  "$cli" -q synth session --seed "$seed" -o "$out/archive/subject$seed/session1"
done
echo "datasets/generate.sh: wrote $(ls "$out" | wc -l) files to $out"

#!/usr/bin/env bash
# The session solve measured on virtual markers: sessions of one subject's clips (the shared
# Bandai clips of each of its three performers, with standing and arms-still variants) and of the
# synthetic humanoid's session, one marker placement a seed. Prints each session kind's exact
# trees, the edges missed and the joint errors.
#   scripts/session-eval.sh [NOISE_MM] [MARKERS] [FIRST_SEED] [SEEDS] [EXTRA virtual-markers OPTIONS...]
# Seeds 1-10 are the ones choices were made on; report on others (docs/method.md uses 101-130).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${MOCAPTOPO:-$root/build/bin/mocaptopo}
shared=${MOCAP_SHARED:-$root/../shared}
b=$shared/samples/bvh/bandai/dataset-1
noise=${1:-1}; markers=${2:-4}; first=${3:-101}; seeds=${4:-30}
shift $(( $# < 4 ? $# : 4 ))
out=${SESSION_EVAL_OUT:-$root/datasets/session-eval}
mkdir -p "$out"
tag="noise${noise}-m${markers}-s${first}x${seeds}"
common=(--noise "$noise" --markers "$markers" --missing 0.02 --first-seed "$first" --seeds "$seeds" "$@")

# Performer A: kick, punch and walk 001 share one hierarchy; performer B: the run and walk 002;
# performer C: the dance, cut into five trials.
"$cli" -q virtual-markers "${b}_kick_normal_001.bvh" "${b}_punch_normal_001.bvh" "${b}_walk_normal_001.bvh" \
  "${b}_punch_normal_001.bvh:standing" "${b}_walk_normal_001.bvh:arms-still" "${common[@]}" \
  --json "$out/A-$tag.json" | tee "$out/A-$tag.txt"
"$cli" -q virtual-markers "${b}_run_normal_001.bvh" "${b}_walk_normal_002.bvh" "${b}_run_normal_001.bvh:arms-still" \
  "${b}_walk_normal_002.bvh:standing" "${b}_walk_normal_002.bvh:arms-still" "${common[@]}" \
  --json "$out/B-$tag.json" | tee "$out/B-$tag.txt"
d=${b}_dance-short_normal_001.bvh
"$cli" -q virtual-markers "$d@0-380" "$d:standing@380-760" "$d@760-1140" "$d:arms-still@1140-1520" "$d@1520-1900" \
  "${common[@]}" --json "$out/C-$tag.json" | tee "$out/C-$tag.txt"
# The humanoid's session (synth session's trials as clips).
h=$out/humanoid-clips
[ -f "$h/rom.clip.bvh" ] || "$cli" -q synth session --seed 1 -o "$h"
"$cli" -q virtual-markers "$h/rom.clip.bvh" "$h/reach.clip.bvh" "$h/wave.clip.bvh" "$h/steps.clip.bvh" \
  "${common[@]}" --json "$out/H-$tag.json" | tee "$out/H-$tag.txt"

#!/usr/bin/env bash
# Speed as ratios measured side by side in one run, on this machine (issue #14):
#   1. the 3-D MI: --mi exact against --mi sampled on 4 000 frames, and sampled on 100 000; the
#      paper's 2-D MI the same way on 4 000 frames, and sampled on 20 000;
#   2. `info` on a 42 MB float C3D against `cat` of the same file, and its peak memory against
#      the point data's size;
#   3. `info` on the largest shared BVH clip against `assimp info` (Debian's assimp-utils);
#   4. `skeleton` on 100 000 frames against 10 000 (linear would be 10x).
# Usage: scripts/bench.sh [--quick]   (--quick leaves out the 100 000-frame skeleton, ~2 minutes)
# Needs a Release build in build/ (or MOCAPTOPO_BIN=dir of mocaptopo and mocaptopo_bench) and
# ../shared (or MOCAP_SHARED) for item 3.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
bin=${MOCAPTOPO_BIN:-$root/build/bin}
shared=${MOCAP_SHARED:-$root/../shared}
quick=0
[[ "${1:-}" == "--quick" ]] && quick=1
for tool in "$bin/mocaptopo" "$bin/mocaptopo_bench"; do
  [[ -x "$tool" ]] || { echo "bench.sh: $tool not found: build first (README)" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The median wall time in seconds of N runs of a command, to the microsecond (bash's clock).
median_seconds() {
  local runs=$1 start end
  shift
  for _ in $(seq "$runs"); do
    start=$EPOCHREALTIME
    "$@" >/dev/null 2>&1
    end=$EPOCHREALTIME
    awk -v a="$start" -v b="$end" 'BEGIN {printf "%.4f\n", b - a}'
  done | sort -g | awk '{t[NR] = $1} END {print t[int((NR + 1) / 2)]}'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.1f", a / b}'; }

echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)"

echo "== 1. 3-D MI, 15 segments (synth humanoid's clip)"
"$bin/mocaptopo_bench" --benchmark_filter='BM_RigidMutualInformationHumanoid' --benchmark_format=json \
  >"$work/mi.json" 2>/dev/null
python3 - "$work/mi.json" <<'EOF'
import json, sys
runs = {b["name"].split("/real_time")[0]: b["real_time"] / 1000.0 for b in json.load(open(sys.argv[1]))["benchmarks"]}
exact, sampled, big = (runs[f"BM_RigidMutualInformationHumanoid/{a}"] for a in ("4000/0", "4000/1", "100000/1"))
print(f"  4 000 frames: exact {exact:.2f} s, sampled {sampled:.2f} s: sampled is {exact / sampled:.1f}x faster")
print(f"  100 000 frames: sampled {big:.1f} s ({big / sampled:.1f}x its time on 4 000: linear is 25x)")
EOF

echo "== 1b. the paper's 2-D MI, 15 segments (synth random)"
"$bin/mocaptopo_bench" --benchmark_filter='BM_MutualInformationMatrix/segments:15' --benchmark_format=json \
  >"$work/mi2.json" 2>/dev/null
python3 - "$work/mi2.json" <<'EOF'
import json, sys
runs = {b["name"].split("/real_time")[0]: b["real_time"] / 1000.0 for b in json.load(open(sys.argv[1]))["benchmarks"]}
name = "BM_MutualInformationMatrix/segments:15/frames:{}/sampled:{}"
exact, sampled, big = runs[name.format(4000, 0)], runs[name.format(4000, 1)], runs[name.format(20000, 1)]
print(f"  4 000 frames: exact {exact:.2f} s, sampled {sampled:.2f} s: sampled is {exact / sampled:.1f}x faster")
print(f"  20 000 frames: sampled {big:.1f} s ({big / sampled:.1f}x its time on 4 000: linear is 5x)")
EOF

echo "== 2. info on a float C3D"
"$bin/mocaptopo" -q synth humanoid --frames 20000 --markers 9 --missing 0 -o "$work/big.c3d" >/dev/null
bytes=$(stat -c %s "$work/big.c3d")
cat "$work/big.c3d" >/dev/null  # in the page cache for both
cat_s=$(median_seconds 5 cat "$work/big.c3d")
info_s=$(median_seconds 5 "$bin/mocaptopo" -q info "$work/big.c3d")
/usr/bin/time -f %M -o "$work/rss" "$bin/mocaptopo" -q info "$work/big.c3d" >/dev/null
points_mb=$(awk -v b="$bytes" 'BEGIN {printf "%.1f", b / 1e6}')
echo "  $points_mb MB (20 000 frames, 135 markers): cat ${cat_s} s, info ${info_s} s: $(ratio "$info_s" "$cat_s")x cat"
echo "  info's peak memory $(awk -v k="$(cat "$work/rss")" 'BEGIN {printf "%.0f", k / 1024}') MiB against $(awk -v b="$bytes" 'BEGIN {printf "%.0f", b / 1048576}') MiB of file: $(ratio "$(($(cat "$work/rss") * 1024))" "$bytes")x the point data"

echo "== 3. info on a BVH clip"
clip="$shared/samples/bvh/bandai/dataset-1_dance-short_normal_001.bvh"
if [[ ! -f "$clip" ]]; then
  echo "  skipped: $clip not found (set MOCAP_SHARED)"
elif ! command -v assimp >/dev/null; then
  echo "  skipped: no assimp command (apt-get install assimp-utils)"
else
  ours=$(median_seconds 5 "$bin/mocaptopo" -q info "$clip")
  theirs=$(median_seconds 5 assimp info "$clip")
  echo "  $(basename "$clip"): mocaptopo info ${ours} s, assimp info ${theirs} s: $(ratio "$theirs" "$ours")x faster"
fi

echo "== 4. skeleton, linear in frames (synth humanoid, joint weights)"
frames_list="10000"
((quick)) || frames_list="10000 100000"
for frames in $frames_list; do
  "$bin/mocaptopo" -q synth humanoid --frames "$frames" -o "$work/h$frames.c3d" --map "$work/map.json" >/dev/null
  /usr/bin/time -f "%e %M" -o "$work/skeleton$frames" \
    "$bin/mocaptopo" -q skeleton "$work/h$frames.c3d" --segments "$work/map.json" -o "$work/h$frames.bvh" >/dev/null
  read -r seconds kb <"$work/skeleton$frames"
  echo "  $frames frames: ${seconds} s, peak $((kb / 1024)) MiB"
  echo "$seconds" >"$work/s$frames"
done
if ((!quick)); then
  echo "  100 000 / 10 000: $(ratio "$(cat "$work/s100000")" "$(cat "$work/s10000")")x"
fi

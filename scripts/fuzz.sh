#!/usr/bin/env bash
# Builds the libFuzzer targets of the C3D, TRC and BVH readers with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer, seeds each with the shared samples, and runs each for SECONDS
# (default 60). Crashes land in build-fuzz/crash-*; the corpus grows in build-fuzz/corpus/.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shared=${MOCAP_SHARED:-$root/../shared}
build=$root/build-fuzz
cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMOCAPTOPO_BUILD_FUZZERS=ON -DMOCAPTOPO_BUILD_TESTS=OFF -DMOCAPTOPO_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all"
cmake --build "$build" -j"$(nproc)" --target fuzz_c3d fuzz_trc fuzz_bvh
status=0
for reader in c3d trc bvh; do
  corpus=$build/corpus/$reader
  mkdir -p "$corpus"
  if [ -d "$shared/samples" ]; then
    find "$shared/samples" -iname "*.$reader" -size -4M -exec cp -n {} "$corpus/" \;
  fi
  echo "== fuzz_$reader for ${seconds}s on $(ls "$corpus" | wc -l) seeds"
  (cd "$build" && "./bin/fuzz_$reader" "$corpus" -max_total_time="$seconds" -max_len=65536 \
     -rss_limit_mb=4096 -print_final_stats=1 > "fuzz_$reader.log" 2>&1) || status=1
  grep -E "^(Done|stat::|SUMMARY|artifact_prefix)" "$build/fuzz_$reader.log" || true
done
exit $status

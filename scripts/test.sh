#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite twice: the Release build, then
# a second build under AddressSanitizer and UndefinedBehaviorSanitizer (any report fails it).
# This is what .ci/run calls.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=$(nproc)
bash scripts/install-deps.sh
# The glTF validator and three.js, at the versions tests/js/package-lock.json pins.
npm ci --prefix tests/js --no-audit --no-fund

# Debian's Python, whose numpy, pytest and matplotlib install-deps.sh installs (another python3
# may come first on PATH).
python=/usr/bin/python3
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMOCAPTOPO_WERROR=ON -DMOCAPTOPO_PYTHON=ON -DPython_EXECUTABLE="$python"
cmake --build build -j"$jobs"
ctest --test-dir build -j"$jobs" --output-on-failure
# The Python module against the command line it shares its C++ with.
PYTHONPATH="$root/build/python" MOCAPTOPO_CLI="$root/build/bin/mocaptopo" MPLBACKEND=Agg \
  "$python" -m pytest -q "$root/python/tests"

cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOCAPTOPO_WERROR=ON \
  -DMOCAPTOPO_BUILD_BENCHMARKS=OFF -DMOCAPTOPO_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake --build build-sanitize -j"$jobs"
# The virtual-marker floors on the two longest clips (20 recoveries of 1901 and 358 frames) and
# the 6-marker one (40 recoveries of walk 001, 20 of the run), and the session tests that solve
# 10-30 sessions and trials, run a batch to a SIGKILL or a SIGTERM, or run it on a local Slurm
# cluster, run only in the Release pass above: the
# sanitizers make these solves about 15 times slower (the dance clip alone takes over 10 minutes
# on 2 cores), and the same code is run here by the shorter session, batch and flag tests.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/tests/lsan.supp" \
  ctest --test-dir build-sanitize -j"$jobs" --output-on-failure \
  -E '^(VirtualMarkers\.((Dance|Kick)ClipAtOneMillimetre|SixMarkersASegmentGiveTheWalkAndTheRun)|SessionSolve\.(TheSessionFindsTheTreeItsTrialsMissAlone|MotionFittedToAllMarkersBeatsTheChainedFits)|TreeEvidence\.StillFeetAreNeverJoinedWithoutAFlag|Batch\.(AKilledRunResumesToTheSameOutputs|SigtermStopsBetweenWritesAndTheRerunResumes)|SlurmBatch\..*)$'

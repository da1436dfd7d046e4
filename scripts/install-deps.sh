#!/usr/bin/env bash
# Installs mocaptopo's build, test and benchmark dependencies from Debian's archive.
# Idempotent: packages already installed are skipped, and apt-get runs only when one is missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libceres-dev libboost-graph-dev libassimp-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
  clang libclang-rt-14-dev
  librsvg2-dev libcairo2-dev libtinyxml2-dev libxxhash-dev
  slurm-wlm munge
  assimp-utils
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)

# node and npm run the tests' real glTF clients (tests/js): Debian's, unless the machine has them.
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"

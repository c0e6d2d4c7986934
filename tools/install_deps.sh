#!/usr/bin/env bash
# Installs the Debian 12 packages dds-swarm needs that are not installed yet.
#   tools/install_deps.sh            build, run and test dependencies
#   tools/install_deps.sh --docker   also docker.io, docker-compose and mmdebstrap
# Runs apt-get as root (through sudo when not root). Does nothing when all are present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libspdlog-dev libgtest-dev libgmock-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  python3 python3-matplotlib
  iproute2 tcpdump util-linux procps
)
if [[ "${1:-}" == "--docker" ]]; then
  packages+=(docker.io docker-compose mmdebstrap uidmap)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install_deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO=(sudo)
fi
echo "install_deps: installing ${missing[*]}"
"${SUDO[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"

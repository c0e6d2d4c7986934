#!/usr/bin/env bash
# Installs the Debian 12 packages dds-swarm needs that are not installed yet.
#   tools/install_deps.sh            build, run and test dependencies
#   tools/install_deps.sh --docker   also docker.io, docker-compose, mmdebstrap and uidmap
#   tools/install_deps.sh --build    only what building swarm, swarm-sim and swarm-agent
#                                    needs (the image's builder stage, docker/Dockerfile)
#   tools/install_deps.sh --viewer   only what the replay page's browser test needs
#                                    (tests/viewer: headless chromium driven by selenium)
#   tools/install_deps.sh --fuzz     only clang and its sanitizer / libFuzzer runtime (the
#                                    fuzz preset, docs/fuzzing.md)
# Runs apt-get as root (through sudo when not root). Does nothing when all are present.
set -euo pipefail

build_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  libcpp-httplib-dev
)
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev fastdds-tools
  python3 python3-matplotlib
  iproute2 tcpdump util-linux procps nftables nftables
)
viewer_packages=(chromium chromium-driver python3-selenium)
fuzz_packages=(clang-14 libclang-rt-14-dev)
case "${1:-}" in
  "") packages=("${build_packages[@]}" "${test_packages[@]}") ;;
  --docker) packages=("${build_packages[@]}" "${test_packages[@]}" docker.io docker-compose mmdebstrap uidmap) ;;
  --build) packages=("${build_packages[@]}") ;;
  --viewer) packages=("${viewer_packages[@]}") ;;
  --fuzz) packages=("${fuzz_packages[@]}") ;;
  *) echo "usage: tools/install_deps.sh [--docker | --build | --viewer | --fuzz]" >&2; exit 2 ;;
esac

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

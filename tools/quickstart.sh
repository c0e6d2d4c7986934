#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the default scenario
# (paper_fig5) as a real swarm of processes. Extra arguments go to `swarm run`.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake --preset default >/dev/null
cmake --build --preset default
exec build/swarm run --plot "$@"

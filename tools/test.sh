#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and run the whole test suite.
#   tools/test.sh            the suite (unit, scenario, integration, tools; docker if a daemon runs)
#   tools/test.sh --asan     also the suite again under AddressSanitizer + UBSan
#   tools/test.sh --docker   also install docker and start a daemon for the docker tests
set -euo pipefail
cd "$(dirname "$0")/.."
asan=0
docker=0
for a in "$@"; do
  case "$a" in
    --asan) asan=1 ;;
    --docker) docker=1 ;;
    *) echo "usage: tools/test.sh [--asan] [--docker]" >&2; exit 2 ;;
  esac
done
if [[ $docker -eq 1 ]]; then tools/install_deps.sh --docker; else tools/install_deps.sh; fi
jobs=$(nproc)

cmake --preset default >/dev/null
cmake --build --preset default -j "$jobs"
ctest --preset default -j "$jobs"

if [[ $asan -eq 1 ]]; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  # Everything but the out-of-tree install build, under the sanitizers: the unit and
  # scenario suites, the CLI, and the multi-process runs (every sim and agent process is
  # an ASan/UBSan build; the harness fails a test on any sanitizer report in a child's log).
  # The preset sets SWARM_TEST_SHORT=1: the swarm runs are shortened, not skipped.
  ctest --preset asan -j "$jobs" -L 'unit|scenario|tools|integration|network'
fi

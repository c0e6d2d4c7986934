#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and run the whole test suite.
#   tools/test.sh            the suite (unit, scenario, integration, tools), then the docker
#                            tests (label `docker`), which skip loudly when no daemon runs
#   tools/test.sh --asan     also the suite again under AddressSanitizer + UBSan
#   tools/test.sh --docker   also install docker.io, docker-compose and mmdebstrap, and start
#                            a Docker daemon for the docker tests when none answers (root
#                            only; its log is build/dockerd.log; it is stopped again at the end)
#   tools/test.sh --fuzz     also install clang, build the libFuzzer targets (preset fuzz,
#                            build-fuzz/) and run each for 20 s from its corpus (label fuzz,
#                            docs/fuzzing.md)
set -euo pipefail
cd "$(dirname "$0")/.."
asan=0
docker=0
fuzz=0
for a in "$@"; do
  case "$a" in
    --asan) asan=1 ;;
    --docker) docker=1 ;;
    --fuzz) fuzz=1 ;;
    *) echo "usage: tools/test.sh [--asan] [--docker] [--fuzz]" >&2; exit 2 ;;
  esac
done
if [[ $docker -eq 1 ]]; then tools/install_deps.sh --docker; else tools/install_deps.sh; fi
if [[ $fuzz -eq 1 ]]; then tools/install_deps.sh --fuzz; fi
jobs=$(nproc)

cmake --preset default >/dev/null
cmake --build --preset default -j "$jobs"
ctest --preset default -j "$jobs" -LE docker

# --- docker: a daemon of our own when none answers -------------------------------------------
docker_cli=/usr/bin/docker
[[ -x $docker_cli ]] || docker_cli=$(command -v docker || echo docker)
dockerd_pid=""
stop_dockerd() {
  [[ -n "$dockerd_pid" ]] || return 0
  echo "test.sh: stopping the Docker daemon started here (pid $dockerd_pid)"
  kill -TERM "$dockerd_pid" 2>/dev/null || true
  for _ in $(seq 1 30); do kill -0 "$dockerd_pid" 2>/dev/null || break; sleep 1; done
  kill -KILL "$dockerd_pid" 2>/dev/null || true
  wait "$dockerd_pid" 2>/dev/null || true
  dockerd_pid=""
}
docker_warn() {
  echo "======================================================================" >&2
  echo "test.sh: WARNING: $*" >&2
  echo "test.sh: the docker tests will be SKIPPED: the compose swarm is NOT tested." >&2
  echo "======================================================================" >&2
}
if [[ $docker -eq 1 ]] && ! timeout 20 "$docker_cli" info >/dev/null 2>&1; then
  if [[ $(id -u) -ne 0 ]]; then
    docker_warn "no Docker daemon answers and only root can start one"
  elif ! command -v dockerd >/dev/null; then
    docker_warn "no Docker daemon answers and dockerd is not installed"
  else
    mkdir -p build
    echo "test.sh: starting dockerd (log: build/dockerd.log)"
    # --bridge=none: no default bridge (and no NAT for it); the tests use only their own
    # internal compose networks, and image builds use the host network.
    dockerd --bridge=none >build/dockerd.log 2>&1 &
    dockerd_pid=$!
    trap stop_dockerd EXIT
    up=0
    for _ in $(seq 1 60); do
      if timeout 10 "$docker_cli" info >/dev/null 2>&1; then up=1; break; fi
      kill -0 "$dockerd_pid" 2>/dev/null || break
      sleep 1
    done
    if [[ $up -eq 1 ]]; then
      echo "test.sh: dockerd (pid $dockerd_pid) is up"
    else
      docker_warn "dockerd did not start within 60 s; the end of build/dockerd.log:"
      tail -20 build/dockerd.log >&2 || true
      stop_dockerd
    fi
  fi
fi
docker_start=$SECONDS
ctest --preset default -L docker
echo "test.sh: docker tests took $((SECONDS - docker_start)) s"
stop_dockerd

if [[ $asan -eq 1 ]]; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  # Everything but the out-of-tree install build, under the sanitizers: the unit and
  # scenario suites, the CLI, and the multi-process runs (every sim and agent process is
  # an ASan/UBSan build; the harness fails a test on any sanitizer report in a child's log).
  # The preset sets SWARM_TEST_SHORT=1: the swarm runs are shortened, not skipped.
  # swarm_24x4 (25 processes) is back in: Fast DDS 2.9.1 once crashed in a joining agent
  # under ASan timing (SEGV in WLP::sub_liveliness_changed on its receive thread,
  # docs/faults.md "Known limits"); with acknowledgements once per heartbeat period it passed 7 of 7.
  ctest --preset asan -j "$jobs" -L 'unit|scenario|tools|integration|network'
fi

if [[ $fuzz -eq 1 ]]; then
  # The clang tree builds only the fuzz drivers and the libraries they link (target fuzzers).
  fuzz_start=$SECONDS
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$jobs"
  ctest --preset fuzz -j "$jobs"
  echo "test.sh: fuzz build and smoke runs took $((SECONDS - fuzz_start)) s"
fi

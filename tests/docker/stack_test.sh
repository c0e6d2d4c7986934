#!/usr/bin/env bash
# The swarm as a Docker Swarm mode stack (`swarm compose --stack` + `docker stack deploy`) on
# a one-node swarm of this machine, every container on the stack's attachable internal
# overlay network, nothing published.
#
#   stack_test.sh up   WORK_DIR      a one-node swarm: `docker swarm init --advertise-addr
#                                    127.0.0.1` unless this daemon is already in one (then it
#                                    is used as it is); WORK_DIR/created says which
#   stack_test.sh down WORK_DIR      `docker swarm leave --force` only if `up` created it (and
#                                    docker_gwbridge, if `up` saw none before)
#   stack_test.sh fig5 SWARM WORK_DIR SOURCE_DIR
#       paper_fig5 deployed as a stack == `swarm run paper_fig5 --in-process` (assignments,
#       minimum distance, trajectory.csv to 1e-9); the network is overlay, internal,
#       attachable, encrypted; every container on it alone, CapDrop ALL, read-only root; no
#       service publishes a port; deploy-to-first-tick measured
#   stack_test.sh rejoin SWARM WORK_DIR SOURCE_DIR
#       `docker kill` of UAV 1's task mid-run: lost, its target reassigned in that tick; Swarm
#       restarts the task (restart policy) and the new agent rejoins (`rejoined` in summary.json)
#   stack_test.sh names SWARM WORK_DIR SOURCE_DIR
#       on an attachable internal overlay network: an agent whose --dds-peer never resolves
#       fails (exit 1) naming it after its join timeout; a malformed name is refused at once
#       (exit 2); a peer name that appears 3 s late (a container started with that alias) is
#       resolved by the retries
#   stack_test.sh measure SWARM WORK_DIR SOURCE_DIR N...   (not a CTest: by hand)
#       deploy-to-first-tick and deploy-to-end for a lattice of N UAVs, one line each
#
# After every stack: `docker stack rm`, then nothing of the stack (service, container,
# network, volume by the label com.docker.stack.namespace) may be left. Every wait is
# bounded; a stack left by an earlier SIGKILLed run is removed first (WORK_DIR/stack).
# Exit 77 (skip, loudly) only when no Docker daemon answers; 1 on any failure.
set -uo pipefail

mode=${1:-}
log() { echo "stack_test[$mode]: $*"; }
fail() { echo "stack_test[$mode]: FAIL: $*" >&2; exit 1; }
skip() {
  echo "======================================================================" >&2
  echo "stack_test[$mode]: SKIPPED -- $*" >&2
  echo "stack_test[$mode]: the Docker Swarm mode stack was NOT tested." >&2
  echo "stack_test[$mode]: start a Docker daemon (tools/test.sh --docker does) to test it." >&2
  echo "======================================================================" >&2
  exit 77
}

if [[ -x /usr/bin/docker ]]; then docker_cli=/usr/bin/docker; else docker_cli=$(command -v docker || true); fi
[[ -n "$docker_cli" ]] || skip "no docker client (apt-get install docker.io)"
timeout 30 "$docker_cli" info >/dev/null 2>&1 || skip "no Docker daemon answers '$docker_cli info'"
docker() { "$docker_cli" "$@"; }
swarm_state() { docker info -f '{{.Swarm.LocalNodeState}}' 2>/dev/null; }

case "$mode" in
  up)
    work=${2:?usage: stack_test.sh up WORK_DIR}
    mkdir -p "$work"
    state=$(swarm_state)
    if [[ $state == active ]]; then
      echo 0 >"$work/created"
      log "this daemon is already in a swarm ($(docker info -f '{{.Swarm.NodeID}}')): using it, not leaving it"
      exit 0
    fi
    [[ $state == inactive ]] || fail "the daemon's swarm state is '$state' (neither inactive nor active)"
    gw=0
    docker network inspect docker_gwbridge >/dev/null 2>&1 && gw=1
    t0=$SECONDS
    out=$(timeout 120 docker swarm init --advertise-addr 127.0.0.1 2>&1) || fail "docker swarm init failed: $out"
    printf '1 %s\n' "$gw" >"$work/created"
    log "one-node swarm made in $((SECONDS - t0)) s (docker swarm init --advertise-addr 127.0.0.1)"
    exit 0
    ;;
  down)
    work=${2:?usage: stack_test.sh down WORK_DIR}
    [[ -f "$work/created" ]] || { log "no record of 'up': nothing to do"; exit 0; }
    read -r created gw <"$work/created"
    rm -f "$work/created"
    if [[ $created != 1 ]]; then log "the swarm was not made here: left as it is"; exit 0; fi
    out=$(timeout 120 docker swarm leave --force 2>&1) || fail "docker swarm leave --force failed: $out"
    if [[ ${gw:-1} == 0 ]]; then docker network rm docker_gwbridge >/dev/null 2>&1 || true; fi
    [[ $(swarm_state) == inactive ]] || fail "still in a swarm after 'docker swarm leave --force'"
    log "left the one-node swarm made by 'up'"
    exit 0
    ;;
  fig5|rejoin|names|measure) ;;
  *) echo "usage: stack_test.sh up|down|fig5|rejoin|names|measure ..." >&2; exit 2 ;;
esac

[[ $# -ge 4 ]] || { echo "usage: stack_test.sh $mode SWARM WORK_DIR SOURCE_DIR" >&2; exit 2; }
swarm=$2 work=$3 src=$4
shift 4
[[ -x "$swarm" ]] || fail "$swarm is not executable"
[[ $(swarm_state) == active ]] || fail "this daemon is not in a swarm (the docker_swarm_up fixture makes one)"
image=${SWARM_TEST_IMAGE:-dds-swarm:latest}  # the image under test (docker_images builds dds-swarm:latest)
docker image inspect "$image" >/dev/null 2>&1 \
  || fail "$image is missing (the docker_images test builds dds-swarm:latest: docker/build_images.sh)"
domain=${SWARM_TEST_COMPOSE_DOMAIN:-20}
[[ $domain =~ ^[0-9]+$ && $domain -le 231 ]] || fail "SWARM_TEST_COMPOSE_DOMAIN '$domain' is not a domain 0..231"
case "$mode" in  # one overlay subnet per mode (two build trees: their own domains)
  fig5) subnet=10.221.$domain.0/24 ;;
  rejoin) subnet=10.222.$domain.0/24 ;;
  names) subnet=10.223.$domain.0/24 ;;
  measure) subnet=10.224.0.0/22 ;;
esac
mkdir -p "$work"
work=$(cd "$work" && pwd)

# --- the stack's life, and nothing left after it ----------------------------------------------
stack=""
by_stack() { echo "label=com.docker.stack.namespace=$1"; }
leftovers() {
  docker service ls -q --filter "$(by_stack "$1")" | sed 's/^/service /'
  docker ps -aq --filter "$(by_stack "$1")" | sed 's/^/container /'
  docker network ls -q --filter "$(by_stack "$1")" | sed 's/^/network /'
  docker volume ls -q --filter "$(by_stack "$1")" | sed 's/^/volume /'
}
remove_stack() {  # remove_stack NAME: stack rm, then wait (bounded) until nothing is left
  local s=$1 t0=$SECONDS
  [[ -n "$s" ]] || return 0
  timeout 120 docker stack rm "$s" >"$work/rm.log" 2>&1 || { echo "stack_test[$mode]: 'stack rm $s' failed:" >&2; cat "$work/rm.log" >&2; }
  while ((SECONDS - t0 < 90)); do
    [[ -z "$(leftovers "$s")" ]] && return 0
    sleep 1
  done
  return 1
}
save_logs() {
  [[ -n "$stack" ]] || return 0
  local c
  for c in $(docker ps -aq --filter "$(by_stack "$stack")"); do
    echo "=== $(docker inspect -f '{{.Name}} {{.State.Status}} {{.State.ExitCode}}' "$c")"
    docker logs "$c" 2>&1 | tail -30
  done >"$work/stack_logs.txt" 2>&1
}
on_exit() {
  local rc=$?
  if [[ -n "$stack" ]]; then
    if [[ $rc -ne 0 ]]; then save_logs; echo "stack_test[$mode]: container logs in $work/stack_logs.txt" >&2; tail -60 "$work/stack_logs.txt" >&2; fi
    remove_stack "$stack" || echo "stack_test[$mode]: left after 'stack rm': $(leftovers "$stack" | tr '\n' ' ')" >&2
    rm -f "$work/stack"
  fi
  [[ -z "${extra_cleanup:-}" ]] || eval "$extra_cleanup"
  exit $rc
}
trap on_exit EXIT
trap 'echo "stack_test[$mode]: interrupted" >&2; exit 1' INT TERM HUP
if [[ -f "$work/stack" ]]; then
  old=$(cat "$work/stack")
  log "removing $old, left by an earlier run"
  remove_stack "$old" || true
  rm -f "$work/stack"
fi

cid() {  # cid SERVICE: the container of the service's newest task
  docker ps -aq --filter "label=com.docker.swarm.service.name=${stack}_$1" | head -1
}
state() { docker inspect -f '{{.State.Status}} {{.State.ExitCode}}' "$1" 2>/dev/null; }
wait_exited() {  # wait_exited CONTAINER SECONDS -> prints the exit code; 1 on timeout
  local c=$1 limit=$2 t0=$SECONDS s
  while ((SECONDS - t0 < limit)); do
    s=$(state "$c")
    if [[ ${s%% *} == exited || ${s%% *} == dead ]]; then echo "${s##* }"; return 0; fi
    sleep 0.5
  done
  return 1
}
has_log() { docker logs "$1" 2>&1 | grep -F -- "$2" >/dev/null; }
wait_log() {  # wait_log CONTAINER TEXT SECONDS
  local c=$1 text=$2 limit=$3 t0=$SECONDS
  while ((SECONDS - t0 < limit)); do
    has_log "$c" "$text" && return 0
    [[ $(state "$c") == exited* ]] && { has_log "$c" "$text"; return; }
    sleep 0.5
  done
  return 1
}
sim_time() { docker logs "$1" 2>&1 | sed -n 's/.*\[swarm-sim\] t = \([0-9.]*\) \/.*/\1/p' | tail -1; }
wait_sim_time() {  # wait_sim_time CONTAINER T SECONDS
  local c=$1 want=$2 limit=$3 t0=$SECONDS now
  while ((SECONDS - t0 < limit)); do
    now=$(sim_time "$c")
    [[ -n "$now" ]] && awk -v a="$now" -v b="$want" 'BEGIN { exit !(a >= b) }' && return 0
    [[ $(state "$c") == running* ]] || return 1
    sleep 0.2
  done
  return 1
}
wait_container() {  # wait_container SERVICE SECONDS -> prints the container id
  local s=$1 limit=$2 t0=$SECONDS c
  while ((SECONDS - t0 < limit)); do
    c=$(cid "$s")
    [[ -n "$c" ]] && { echo "$c"; return 0; }
    sleep 0.5
  done
  return 1
}

# deploy NAME SCENARIO OUT [swarm compose options...]: generate and deploy; sets t_deploy.
deploy() {
  local name=$1 scenario=$2 out=$3
  shift 3
  rm -rf "$out" && mkdir -p "$out"
  if [[ $(id -u) -eq 0 ]]; then chown 10001:10001 "$out"; fi  # the sim runs as 10001 then
  "$swarm" compose "$scenario" --stack --out "$out" --subnet "$subnet" --domain "$domain" \
    --image "$image" "$@" -o "$work/stack.yaml" 2>"$work/compose_gen.log" \
    || fail "swarm compose --stack failed: $(cat "$work/compose_gen.log")"
  stack=$name
  echo "$stack" >"$work/stack"
  t_deploy=$(date +%s.%N)
  timeout 300 docker stack deploy --resolve-image never -c "$work/stack.yaml" "$stack" >"$work/deploy.log" 2>&1 \
    || { cat "$work/deploy.log" >&2; fail "docker stack deploy failed"; }
  ! grep -q "Ignoring unsupported options" "$work/deploy.log" \
    || fail "stack deploy ignored options of the generated file: $(grep Ignoring "$work/deploy.log")"
  log "deployed $stack in $(awk -v a="$t_deploy" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
}
# Seconds since t_deploy at which the sim saw every agent join, i.e. issued tick 0.
first_tick_s() {  # first_tick_s SIM_CONTAINER
  local stamp
  stamp=$(docker logs -t "$1" 2>&1 | grep -m1 -E 'all [0-9]+ agents joined in' | cut -d' ' -f1)
  [[ -n "$stamp" ]] || return 1
  awk -v a="$t_deploy" -v b="$(date -d "$stamp" +%s.%N)" 'BEGIN { printf "%.1f", b - a }'
}
finish() {  # remove the stack and assert nothing of it is left
  local s=$stack t0=$SECONDS
  remove_stack "$s" || fail "left after 'docker stack rm $s': $(leftovers "$s" | tr '\n' ' ')"
  stack=""
  rm -f "$work/stack"
  log "ok: 'docker stack rm' left no service, container, network or volume of $s ($((SECONDS - t0)) s)"
}

case "$mode" in
  fig5)
    out=$work/out
    deploy "ddsswarm-fig5-$$" paper_fig5 "$out" --join-timeout 120
    sim=$(wait_container sim 120) || fail "no sim container within 120 s"
    wait_log "$sim" "all 3 agents joined" 150 || fail "the agents did not join within 150 s"
    log "all 3 agents joined; first tick $(first_tick_s "$sim") s after deploy"
    code=$(wait_exited "$sim" 420) || fail "the sim did not finish within 420 s"
    [[ $code -eq 0 ]] || fail "the sim exited $code"
    for id in 1 2 3; do
      c=$(cid "uav-$id")
      code=$(wait_exited "$c" 30) || fail "uav-$id still running 30 s after the sim"
      [[ $code -eq 0 ]] || fail "uav-$id exited $code"
    done
    log "ok: sim and agents exited 0"
    # The network and the containers, checked once the run is over.
    net=${stack}_swarm
    [[ $(docker network inspect -f '{{.Driver}} {{.Internal}} {{.Attachable}} {{index .Options "encrypted"}}' "$net") == "overlay true true " ]] \
      || fail "network $net is not an internal attachable encrypted overlay: $(docker network inspect -f '{{.Driver}} {{.Internal}} {{.Attachable}} {{json .Options}}' "$net")"
    docker network inspect -f '{{json .Options}}' "$net" | grep -q '"encrypted"' || fail "network $net is not encrypted"
    for s in sim uav-1 uav-2 uav-3; do
      c=$(cid "$s")
      nets=$(docker inspect -f '{{range $k, $v := .NetworkSettings.Networks}}{{$k}} {{end}}' "$c")
      [[ $nets == "$net " ]] || fail "$s is on networks '$nets', not only $net"
      [[ $(docker inspect -f '{{json .HostConfig.CapDrop}} {{.HostConfig.ReadonlyRootfs}}' "$c") == '["ALL"] true' ]] \
        || fail "$s: not CapDrop ALL with a read-only root"
      ports=$(docker service inspect -f '{{json .Endpoint.Ports}} {{json .Spec.EndpointSpec.Ports}}' "${stack}_$s")
      [[ $ports == "null null" ]] || fail "$s publishes ports: $ports"
    done
    log "ok: $net is an internal attachable encrypted overlay, each container's only network; CapDrop ALL, read-only root, nothing published"
    # Whether this kernel could carry the encryption between nodes (one node sends no VXLAN).
    log "measured: $("$src/docker/ipsec_check.sh" 2>&1)"
    timeout 300 "$swarm" run paper_fig5 --in-process --out "$work/ref" -q || fail "the in-process reference run failed"
    /usr/bin/python3 "$src/tests/docker/compare_runs.py" equal "$work/ref" "$out" \
      || fail "the stack run differs from the in-process run"
    finish
    ;;
  rejoin)
    out=$work/out
    # 12,001 ticks at most 400 ticks/s (>= 30 s): time for Swarm to restart the killed task
    # and for the new agent to rejoin, however fast the host is.
    deploy "ddsswarm-rejoin-$$" paper_fig5 "$out" --set t_end=120 --max-rate 400 --join-timeout 120
    sim=$(wait_container sim 120) || fail "no sim container within 120 s"
    wait_log "$sim" "all 3 agents joined" 150 || fail "the agents did not join within 150 s"
    wait_sim_time "$sim" 3 120 || fail "the run did not reach t = 3 s within 120 s: $(state "$sim")"
    victim=$(cid uav-1)
    t_kill=$SECONDS
    docker kill "$victim" >/dev/null || fail "docker kill of uav-1's task failed"
    code=$(wait_exited "$victim" 10) || fail "uav-1 still running 10 s after docker kill"
    [[ $code -eq 137 ]] || fail "uav-1 exited $code after docker kill, not 137"
    wait_log "$sim" "agent 1 lost" 15 || fail "the sim did not report agent 1 lost within 15 s"
    log "agent 1 lost $((SECONDS - t_kill)) s after docker kill"
    wait_log "$sim" "agent 1 rejoined" 90 || fail "no restarted uav-1 rejoined within 90 s of the kill"
    log "agent 1 rejoined $((SECONDS - t_kill)) s after docker kill (Swarm restarted its task)"
    restarted=$(cid uav-1)
    [[ -n "$restarted" && $restarted != "$victim" ]] || fail "uav-1 has no new task container"
    tasks=$(docker service ps -q "${stack}_uav-1" | wc -l)
    [[ $tasks -eq 2 ]] || fail "uav-1 has $tasks tasks, not 2 (the killed one and its restart)"
    code=$(wait_exited "$sim" 600) || fail "the sim did not finish within 600 s"
    [[ $code -eq 0 ]] || fail "the sim exited $code"
    for s in uav-1 uav-2 uav-3; do
      code=$(wait_exited "$(cid "$s")" 30) || fail "$s still running 30 s after the sim"
      [[ $code -eq 0 ]] || fail "$s exited $code"
    done
    log "ok: the run completed; the restarted uav-1, uav-2 and uav-3 exited 0"
    /usr/bin/python3 "$src/tests/docker/compare_runs.py" rejoin "$out" 1 \
      || fail "the summary does not show the loss, the reassignment and the rejoin"
    finish
    ;;
  names)
    net=ddsswarm-names-$$
    extra_cleanup='docker rm -f $(docker ps -aq --filter label=org.dds-swarm.test='"$net"') >/dev/null 2>&1; docker network rm '"$net"' >/dev/null 2>&1'
    docker network create -d overlay --attachable --internal --subnet "$subnet" \
      --label "org.dds-swarm.test=$net" "$net" >/dev/null || fail "cannot create the overlay network"
    run_agent() {  # run_agent NAME ARGS...: a swarm-agent container on the network (detached)
      local n=$1
      shift
      docker run -d --name "$n" --label "org.dds-swarm.test=$net" --network "$net" --cap-drop ALL \
        --read-only --init "$image" swarm-agent --id 1 --domain "$domain" \
        --dds-interface "$subnet" --dds-max-participants 1 "$@"
    }
    # 1. A name that never resolves: exit 1 after the join timeout, naming it.
    run_agent "$net-never" --dds-peer "never-$$" --join-timeout 4 >/dev/null || fail "docker run failed"
    code=$(wait_exited "$net-never" 60) || fail "the agent with an unresolvable peer still runs after 60 s"
    [[ $code -eq 1 ]] || fail "the agent with an unresolvable peer exited $code, not 1"
    msg=$(docker logs "$net-never" 2>&1)
    grep -F "DDS peer never-$$ did not resolve within 4 s" <<<"$msg" >/dev/null \
      || fail "no clear error naming the peer: $msg"
    log "ok: unresolvable peer: exit 1, '$(grep -o "DDS peer never-$$ did not resolve[^)]*)" <<<"$msg")'"
    # 2. A malformed name: refused at once (exit 2), naming it.
    code=$(docker run --rm --network "$net" --label "org.dds-swarm.test=$net" "$image" swarm-agent --id 1 \
      --dds-interface "$subnet" --dds-peer "bad_name!" >"$work/bad.log" 2>&1; echo $?)
    [[ $code -eq 2 ]] || fail "a malformed peer name exited $code, not 2: $(cat "$work/bad.log")"
    grep -F "bad_name!" "$work/bad.log" >/dev/null || fail "the error does not name 'bad_name!': $(cat "$work/bad.log")"
    log "ok: malformed peer name: exit 2, '$(grep -F 'bad_name!' "$work/bad.log" | head -1)'"
    # 3. A peer that appears 3 s late is found by the retries (then the agent waits for a sim
    # that never comes: exit 1 after its join timeout, as without names).
    run_agent "$net-early" --dds-peer "late-$$" --join-timeout 20 >/dev/null || fail "docker run failed"
    wait_log "$net-early" "waiting up to 20 s for DDS names to resolve: late-$$" 30 || fail "the agent did not log that it waits for late-$$"
    sleep 3
    docker run -d --name "$net-late" --label "org.dds-swarm.test=$net" --network "$net" --network-alias "late-$$" \
      "$image" sleep 60 >/dev/null || fail "cannot start the late peer"
    late_ip=$(docker inspect -f "{{(index .NetworkSettings.Networks \"$net\").IPAddress}}" "$net-late")
    wait_log "$net-early" "DDS names resolved" 30 || fail "the agent did not resolve late-$$ after it appeared: $(docker logs "$net-early" 2>&1 | tail -5)"
    grep -F "peers $late_ip" <<<"$(docker logs "$net-early" 2>&1)" >/dev/null \
      || fail "the agent did not take late-$$'s address $late_ip: $(docker logs "$net-early" 2>&1 | grep resolved)"
    log "ok: late peer resolved by the retries: $(docker logs "$net-early" 2>&1 | grep -o 'DDS names resolved.*')"
    eval "$extra_cleanup"
    extra_cleanup=""
    [[ -z $(docker ps -aq --filter "label=org.dds-swarm.test=$net") ]] || fail "containers of $net left"
    ;;
  measure)
    [[ $# -ge 1 ]] || fail "usage: stack_test.sh measure SWARM WORK_DIR SOURCE_DIR N..."
    for n in "$@"; do
      file=$work/lattice_$n.yaml
      /usr/bin/python3 - "$n" >"$file" <<'EOF'
import sys
n = int(sys.argv[1])
print(f"name: stack_lattice_{n}\nparams: {{dt: 0.01, t_end: 2}}\nuavs:")
for i in range(n):
    print(f"  - {{id: {i + 1}, x: {10 * (i % 6)}, y: {10 * (i // 6)}, z: 20}}")
print("targets:")
for j in range(max(1, n // 3)):
    print(f"  - {{id: {j + 1}, x: {300 + 20 * j}, y: 0}}")
EOF
      deploy "ddsswarm-measure-$n-$$" "$file" "$work/out_$n" --join-timeout 300
      sim=$(wait_container sim 300) || fail "no sim container within 300 s"
      wait_log "$sim" "all $n agents joined" 400 || fail "N = $n: the agents did not join within 400 s"
      code=$(wait_exited "$sim" 600) || fail "N = $n: the sim did not finish within 600 s"
      [[ $code -eq 0 ]] || fail "N = $n: the sim exited $code"
      end=$(docker inspect -f '{{.State.FinishedAt}}' "$sim")
      echo "[ measured ] N = $n: deploy to first tick $(first_tick_s "$sim") s, to the end of 200 ticks $(awk -v a="$t_deploy" -v b="$(date -d "$end" +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
      finish
    done
    ;;
esac
echo "stack_test[$mode]: PASS"

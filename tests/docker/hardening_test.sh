#!/usr/bin/env bash
# The container hardening of the compose swarm (docs/docker.md "Container hardening") on a
# real Docker daemon:
#
#   hardening_test.sh SWARM WORK_DIR SOURCE_DIR
#
# Generates the compose file of paper_fig5 with `swarm compose`, brings it up, and checks:
#   - with `docker inspect`, every container (the sim and the 3 agents): HostConfig.CapDrop
#     is ALL with no CapAdd, SecurityOpt has no-new-privileges, ReadonlyRootfs is true, a
#     tmpfs on /tmp, not privileged; the sim's only writable mount is its /out bind, the
#     agents have no writable mount;
#   - inside every container while the swarm runs (`docker exec`): every process has empty
#     effective, permitted and bounding capability sets and NoNewPrivs 1; the root file
#     system and the home folder are not writable, /tmp is;
#   - the run completes (the sim and every agent exit 0) and its outputs equal those of
#     `swarm run paper_fig5 --in-process` (tests/docker/compare_runs.py equal);
#   - the network is internal; nothing of the project is left after `down -v`.
# Its own compose project, subnet 10.210.14.0/24 and DDS domain 44; torn down on every path.
#
# Exit 77 (CTest SKIP_RETURN_CODE) with a loud message only when no Docker daemon answers;
# 1 on any failure; 2 on bad arguments.
set -uo pipefail

log() { echo "hardening_test: $*"; }
fail() { echo "hardening_test: FAIL: $*" >&2; exit 1; }
skip() {
  echo "======================================================================" >&2
  echo "hardening_test: SKIPPED -- $*" >&2
  echo "hardening_test: the container hardening was NOT tested." >&2
  echo "hardening_test: start a Docker daemon (tools/test.sh --docker does) to test it." >&2
  echo "======================================================================" >&2
  exit 77
}

[[ $# -eq 3 ]] || { echo "usage: hardening_test.sh SWARM WORK_DIR SOURCE_DIR" >&2; exit 2; }
swarm=$1 work=$2 src=$3
[[ -x "$swarm" ]] || fail "$swarm is not executable"

if [[ -x /usr/bin/docker ]]; then docker_cli=/usr/bin/docker; else docker_cli=$(command -v docker || true); fi
[[ -n "$docker_cli" ]] || skip "no docker client (apt-get install docker.io)"
timeout 30 "$docker_cli" info >/dev/null 2>&1 || skip "no Docker daemon answers '$docker_cli info'"
docker() { "$docker_cli" "$@"; }
if command -v docker-compose >/dev/null 2>&1; then
  compose_cli=(docker-compose)
elif docker compose version >/dev/null 2>&1; then
  compose_cli=("$docker_cli" compose)
else
  fail "a Docker daemon runs but neither docker-compose nor 'docker compose' exists (tools/install_deps.sh --docker)"
fi
docker image inspect dds-swarm:latest >/dev/null 2>&1 \
  || fail "dds-swarm:latest is missing (the docker_images test builds it: docker/build_images.sh)"

subnet=10.210.14.0/24
domain=44
mkdir -p "$work"
work=$(cd "$work" && pwd)
file=$work/compose.yaml
out=$work/out

# --- teardown, on every path (as compose_swarm_test.sh) ---------------------------------------
project=""
torn_down=0
teardown() {  # teardown PROJECT FILE
  local p=$1 f=$2 ids
  [[ -n "$p" ]] || return 0
  if [[ -f "$f" ]]; then
    timeout 120 "${compose_cli[@]}" -p "$p" -f "$f" down -v --remove-orphans -t 5 >"$work/down.log" 2>&1 \
      || { echo "hardening_test: 'down' of $p failed:" >&2; cat "$work/down.log" >&2; }
  fi
  ids=$(docker ps -aq --filter "label=com.docker.compose.project=$p")
  [[ -z "$ids" ]] || docker rm -f $ids >/dev/null 2>&1
  ids=$(docker network ls -q --filter "label=com.docker.compose.project=$p")
  [[ -z "$ids" ]] || docker network rm $ids >/dev/null 2>&1
  ids=$(docker volume ls -q --filter "label=com.docker.compose.project=$p")
  [[ -z "$ids" ]] || docker volume rm $ids >/dev/null 2>&1
  return 0
}
leftovers() {
  local p=$1
  docker ps -aq --filter "label=com.docker.compose.project=$p" | sed 's/^/container /'
  docker network ls -q --filter "label=com.docker.compose.project=$p" | sed 's/^/network /'
  docker volume ls -q --filter "label=com.docker.compose.project=$p" | sed 's/^/volume /'
}
on_exit() {
  local rc=$?
  if [[ $torn_down -eq 0 && -n "$project" ]]; then
    if [[ $rc -ne 0 && -f "$file" ]]; then
      timeout 60 "${compose_cli[@]}" -p "$project" -f "$file" logs --no-color >"$work/compose_logs.txt" 2>&1 || true
      echo "hardening_test: container logs in $work/compose_logs.txt" >&2
      tail -40 "$work/compose_logs.txt" >&2
    fi
    teardown "$project" "$file"
    rm -f "$work/project"
  fi
  exit $rc
}
trap on_exit EXIT
trap 'echo "hardening_test: interrupted" >&2; exit 1' INT TERM HUP

if [[ -f "$work/project" ]]; then
  old=$(cat "$work/project")
  log "tearing down $old, left by an earlier run"
  teardown "$old" "$file"
fi
rm -rf "$out" "$work/ref" "$file" "$work"/*.log "$work/compose_logs.txt"
mkdir -p "$out"
if [[ $(id -u) -eq 0 ]]; then chown 10001:10001 "$out"; fi  # the sim then runs as 10001

project=ddsswarm-hardening-$$-$RANDOM
echo "$project" >"$work/project"

"$swarm" compose paper_fig5 --out "$out" --subnet "$subnet" --domain "$domain" \
  --image dds-swarm:latest -o "$file" 2>"$work/compose_gen.log" \
  || fail "swarm compose failed: $(cat "$work/compose_gen.log")"

t_up=$SECONDS
timeout 180 "${compose_cli[@]}" -p "$project" -f "$file" up -d >"$work/up.log" 2>&1 \
  || { cat "$work/up.log" >&2; fail "'up -d' failed"; }
log "project $project up in $((SECONDS - t_up)) s (${compose_cli[*]})"

cid() {
  docker ps -aq --filter "label=com.docker.compose.project=$project" \
    --filter "label=com.docker.compose.service=$1" | head -1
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
wait_log() {  # wait_log CONTAINER TEXT SECONDS
  local c=$1 text=$2 limit=$3 t0=$SECONDS
  while ((SECONDS - t0 < limit)); do
    docker logs "$c" 2>&1 | grep -F -- "$text" >/dev/null && return 0
    [[ $(state "$c") == exited* ]] && return 1
    sleep 0.5
  done
  return 1
}

declare -A cont
cont[sim]=$(cid sim)
for id in 1 2 3; do cont[uav-$id]=$(cid "uav-$id"); done
for s in sim uav-1 uav-2 uav-3; do [[ -n "${cont[$s]}" ]] || fail "no container for $s"; done

# --- docker inspect: the hardening as configured ---------------------------------------------
for s in sim uav-1 uav-2 uav-3; do
  c=${cont[$s]}
  capdrop=$(docker inspect -f '{{range .HostConfig.CapDrop}}{{.}} {{end}}' "$c")
  capadd=$(docker inspect -f '{{range .HostConfig.CapAdd}}{{.}} {{end}}' "$c")
  secopt=$(docker inspect -f '{{range .HostConfig.SecurityOpt}}{{.}} {{end}}' "$c")
  ro=$(docker inspect -f '{{.HostConfig.ReadonlyRootfs}}' "$c")
  priv=$(docker inspect -f '{{.HostConfig.Privileged}}' "$c")
  tmpfs=$(docker inspect -f '{{range $k, $v := .HostConfig.Tmpfs}}{{$k}} {{end}}' "$c")
  rw_mounts=$(docker inspect -f '{{range .Mounts}}{{if .RW}}{{.Destination}} {{end}}{{end}}' "$c")
  [[ " $capdrop" == *" ALL "* || " $capdrop" == *" CAP_ALL "* ]] || fail "$s: CapDrop is '$capdrop', not ALL"
  [[ -z "$capadd" ]] || fail "$s: CapAdd is '$capadd'"
  [[ " $secopt" == *" no-new-privileges:true "* || " $secopt" == *" no-new-privileges "* ]] \
    || fail "$s: SecurityOpt is '$secopt', without no-new-privileges"
  [[ $ro == true ]] || fail "$s: ReadonlyRootfs is $ro"
  [[ $priv == false ]] || fail "$s: privileged"
  [[ " $tmpfs" == *" /tmp "* ]] || fail "$s: no tmpfs on /tmp (Tmpfs: '$tmpfs')"
  if [[ $s == sim ]]; then
    [[ "$rw_mounts" == "/out " ]] || fail "sim: writable mounts '$rw_mounts', not only /out"
  else
    [[ -z "$rw_mounts" ]] || fail "$s: writable mounts '$rw_mounts'"
  fi
done
log "ok: docker inspect: CapDrop ALL, no CapAdd, no-new-privileges, ReadonlyRootfs, tmpfs /tmp," \
  "/out the only writable mount (sim), none for the agents"

# --- inside the running containers: the processes' capabilities, NoNewPrivs, writable places ---
wait_log "${cont[sim]}" "all 3 agents joined" 90 || fail "the agents did not join within 90 s"
log "all 3 agents joined $((SECONDS - t_up)) s after 'up'"
# /proc/<pid>/status of every process in the container (PID 1 is docker-init; the program
# is its child; the probing sh is one too). The run lasts about 15 s after the join.
probe='grep -H -E "^(Name|CapEff|CapPrm|CapBnd|NoNewPrivs):" /proc/[0-9]*/status 2>/dev/null
for d in / /home/swarm /usr/local/bin; do
  if (: >"$d/.hardening_probe") 2>/dev/null; then echo "WRITABLE $d"; rm -f "$d/.hardening_probe"; fi
done
if (: >/tmp/.hardening_probe) 2>/dev/null; then echo "TMP_OK"; rm -f /tmp/.hardening_probe; fi'
# All four at once: the run must still be going when each probe runs.
declare -A probe_pid
for s in sim uav-1 uav-2 uav-3; do
  timeout 30 "$docker_cli" exec "${cont[$s]}" sh -c "$probe" >"$work/probe_$s.txt" 2>&1 &
  probe_pid[$s]=$!
done
for s in sim uav-1 uav-2 uav-3; do
  wait "${probe_pid[$s]}" || fail "$s: docker exec failed (did the run end already?): $(cat "$work/probe_$s.txt")"
done
for s in sim uav-1 uav-2 uav-3; do
  res=$(cat "$work/probe_$s.txt")
  # One line per process: NAME CAPEFF CAPPRM CAPBND NONEWPRIVS (from grep -H's FILE:KEY:\tVALUE).
  table=$(awk -F'\t' '
    /\/status:[A-Za-z]+:/ { split($1, a, ":"); f = a[1]; k = a[2]; v[f, k] = $2; files[f] = 1 }
    END { for (f in files) print v[f, "Name"], v[f, "CapEff"], v[f, "CapPrm"], v[f, "CapBnd"], v[f, "NoNewPrivs"] }
  ' <<<"$res")
  program=$([[ $s == sim ]] && echo swarm-sim || echo swarm-agent)
  awk -v p="$program" '$1 == p { found = 1 } END { exit !found }' <<<"$table" \
    || fail "$s: $program not among the processes; see $work/probe_$s.txt"
  # The container's own processes (the program and docker-init), not the probe's sh / grep.
  bad=$(awk '($1 == "swarm-sim" || $1 == "swarm-agent" || $1 == "docker-init") &&
             !($2 ~ /^0+$/ && $3 ~ /^0+$/ && $4 ~ /^0+$/ && $5 == "1")' <<<"$table")
  [[ -z "$bad" ]] || fail "$s: a process with capabilities or without NoNewPrivs (name eff prm bnd nnp): $bad"
  checked=$(awk '$1 == "swarm-sim" || $1 == "swarm-agent" || $1 == "docker-init" { print $1 }' <<<"$table" | sort | paste -sd' ')
  w=$(grep '^WRITABLE' <<<"$res" || true)
  [[ -z "$w" ]] || fail "$s: writable despite read_only: $w"
  grep -q '^TMP_OK' <<<"$res" || fail "$s: /tmp is not writable (the tmpfs)"
  log "ok: $s: $checked: no capabilities (effective, permitted, bounding), NoNewPrivs 1; / and /home/swarm read-only, /tmp writable"
done

# --- the run completes with the in-process outputs ------------------------------------------
code=$(wait_exited "${cont[sim]}" 420) || fail "the sim did not finish within 420 s"
[[ $code -eq 0 ]] || fail "the sim exited $code"
for id in 1 2 3; do
  c=$(wait_exited "${cont[uav-$id]}" 30) || fail "agent $id still running 30 s after the sim"
  [[ $c -eq 0 ]] || fail "agent $id exited $c"
done
log "ok: sim and agents exited 0, $((SECONDS - t_up)) s after 'up'"
for f in summary.json trajectory.csv; do [[ -s "$out/$f" ]] || fail "no $out/$f"; done
timeout 300 "$swarm" run paper_fig5 --in-process --out "$work/ref" -q \
  || fail "the in-process reference run failed"
/usr/bin/python3 "$src/tests/docker/compare_runs.py" equal "$work/ref" "$out" \
  || fail "the hardened compose run differs from the in-process run"

# --- the network: internal -------------------------------------------------------------------
nets=$(docker network ls -q --filter "label=com.docker.compose.project=$project")
[[ $(wc -w <<<"$nets") -eq 1 ]] || fail "expected one network of the project, got: $nets"
[[ $(docker network inspect -f '{{.Internal}}' $nets) == true ]] || fail "the compose network is not internal"
log "ok: the network is internal"

teardown "$project" "$file"
torn_down=1
rm -f "$work/project"
left=$(leftovers "$project")
[[ -z "$left" ]] || fail "left after 'down -v --remove-orphans': $left"
log "ok: torn down, nothing of $project left"
echo "hardening_test: PASS"

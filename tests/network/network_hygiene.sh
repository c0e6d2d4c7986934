#!/usr/bin/env bash
# network_hygiene: a default swarm (swarm-sim + 3 swarm-agent, no network option) must not
# send a single packet off loopback.
#
#   network_hygiene.sh BIN_DIR WORK_DIR DOMAIN
#
# Runs inside a private network namespace (unshare --net) that has `lo` plus a fake uplink
# `uplink0` (veth, 198.51.100.2/24, default route via 198.51.100.1, multicast on, IPv6 off),
# so a participant that wrongly uses every interface believes it can reach a real network.
# tcpdump captures *every* frame on uplink0 (no filter: IP, IPv6, ARP, anything). Passes
# when the swarm run succeeds and the capture holds zero frames. A negative control at the
# end sends one deliberate datagram out of the uplink and checks the capture sees it.
# Nothing leaves the machine: the veth peer `uplink1` sits in the same private namespace,
# which vanishes with its last process.
#
# Needs root, unshare (util-linux), ip (iproute2) and tcpdump; without them it prints a
# loud SKIP message and exits 77 (CTest SKIP_RETURN_CODE). Exit 1 on any failure.
set -u

skip() {
  echo "======================================================================" >&2
  echo "network_hygiene: SKIPPED -- $*" >&2
  echo "network_hygiene: the loopback-only guarantee was NOT checked." >&2
  echo "network_hygiene: run as root with util-linux, iproute2 and tcpdump" >&2
  echo "network_hygiene: (tools/install_deps.sh) to check it." >&2
  echo "======================================================================" >&2
  exit 77
}
fail() { echo "network_hygiene: FAIL: $*" >&2; exit 1; }
log() { echo "network_hygiene: $*"; }

# ---------------------------------------------------------------------------------------
# Outer part: argument and prerequisite checks, then re-run this script in a new netns.
# ---------------------------------------------------------------------------------------
if [[ "${1:-}" != "--inside-netns" ]]; then
  [[ $# -eq 3 ]] || { echo "usage: network_hygiene.sh BIN_DIR WORK_DIR DOMAIN" >&2; exit 2; }
  bin=$1 work=$2 domain=$3
  [[ -n "$work" && "$work" != "/" ]] || { echo "network_hygiene: bad WORK_DIR '$work'" >&2; exit 2; }
  [[ "$domain" =~ ^[0-9]+$ ]] || { echo "network_hygiene: bad DOMAIN '$domain'" >&2; exit 2; }
  for exe in swarm-sim swarm-agent; do
    [[ -x "$bin/$exe" ]] || fail "$bin/$exe is missing (build swarm-sim and swarm-agent)"
  done
  [[ $(id -u) -eq 0 ]] || skip "not root (uid $(id -u)); a private network namespace needs root"
  for tool in unshare ip tcpdump; do
    command -v "$tool" >/dev/null 2>&1 || skip "'$tool' is missing (apt-get install util-linux iproute2 tcpdump)"
  done
  # Root inside an unprivileged container may still be refused a network namespace.
  unshare --net true 2>/dev/null || skip "'unshare --net' is not permitted here (no CAP_SYS_ADMIN?)"
  mkdir -p "$work" || fail "cannot create $work"
  work=$(cd "$work" && pwd)
  bin=$(cd "$bin" && pwd)
  exec unshare --net bash "${BASH_SOURCE[0]}" --inside-netns "$bin" "$work" "$domain"
fi

# ---------------------------------------------------------------------------------------
# Inner part: runs in the private network namespace.
# ---------------------------------------------------------------------------------------
bin=$2 work=$3 domain=$4
cap=$work/uplink0.txt        # tcpdump's one-line-per-frame output
caperr=$work/tcpdump.err     # tcpdump's stderr ("listening on ...", final statistics)
out=$work/out
rm -rf "$out" "$cap" "$caperr" "$work"/sim.log "$work"/agent*.log

declare -A live=()   # PIDs this script started and has not reaped yet
td_pid=""
# shellcheck disable=SC2317  # invoked by the EXIT trap
cleanup() {
  local p
  ((${#live[@]})) || return 0
  echo "network_hygiene: cleanup: stopping PIDs ${!live[*]}" >&2
  for p in "${!live[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${!live[@]}"; do kill -KILL "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  live=()
}
trap cleanup EXIT
trap 'echo "network_hygiene: interrupted" >&2; exit 1' INT TERM

# wait_bounded PID SECONDS: waits at most SECONDS for PID (a child of this shell) and
# sets $rc to its exit status, or to "timeout" (then kills it by PID: "timeout").
wait_bounded() {
  local pid=$1 deadline=$((SECONDS + $2))
  while kill -0 "$pid" 2>/dev/null; do
    if ((SECONDS >= deadline)); then
      kill -TERM "$pid" 2>/dev/null; sleep 0.5; kill -KILL "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null; unset "live[$pid]"
      rc=timeout; return
    fi
    sleep 0.1
  done
  wait "$pid"
  rc=$?
  unset "live[$pid]"
}
count_frames() { if [[ -s "$cap" ]]; then grep -c . "$cap"; else echo 0; fi; }

# The fake uplink. IPv6 goes off before the link comes up, or router solicitations and
# duplicate-address probes would appear on it by themselves.
ip link set lo up || fail "ip link set lo up"
ip link add uplink0 type veth peer name uplink1 || fail "cannot create a veth pair (veth module?)"
if [[ -d /proc/sys/net/ipv6 ]]; then
  sysctl -qw net.ipv6.conf.uplink0.disable_ipv6=1 net.ipv6.conf.uplink1.disable_ipv6=1 \
    || fail "cannot disable IPv6 on the veths"
fi
ip addr add 198.51.100.2/24 dev uplink0 || fail "ip addr add"
ip link set uplink1 up || fail "ip link set uplink1 up"
ip link set uplink0 up multicast on || fail "ip link set uplink0 up"
ip route add default via 198.51.100.1 dev uplink0 || fail "ip route add default"
log "namespace: lo + uplink0 198.51.100.2/24, default via 198.51.100.1"
ip -brief addr show | sed 's/^/  /'
ip route show | sed 's/^/  route: /'

# Capture every frame on the uplink, no filter expression. -l: one line per frame, flushed.
tcpdump -l -n -i uplink0 >"$cap" 2>"$caperr" &
td_pid=$!
live[$td_pid]=1
deadline=$((SECONDS + 5))
until grep -q "listening on uplink0" "$caperr" 2>/dev/null; do
  kill -0 "$td_pid" 2>/dev/null || { cat "$caperr" >&2; fail "tcpdump exited before capturing"; }
  ((SECONDS < deadline)) || { cat "$caperr" >&2; fail "tcpdump not capturing after 5 s"; }
  sleep 0.05
done
log "tcpdump capturing on uplink0 (pid $td_pid)"

# The default swarm: no --dds-* option at all, so every participant must stay on loopback.
log "running swarm-sim paper_fig5 (t_end=5) + agents 1 2 3 on domain $domain"
"$bin/swarm-sim" paper_fig5 --set t_end=5 --out "$out" --domain "$domain" --quiet \
  >"$work/sim.log" 2>&1 &
sim_pid=$!
live[$sim_pid]=1
agent_pids=()
for id in 1 2 3; do
  "$bin/swarm-agent" --id "$id" --domain "$domain" >"$work/agent$id.log" 2>&1 &
  agent_pids+=($!)
  live[$!]=1
done

wait_bounded "$sim_pid" 120
sim_rc=$rc
# The agents leave once the sim has finished; they get 30 s between them.
agent_rcs=()
deadline_agents=$((SECONDS + 30))
for p in "${agent_pids[@]}"; do
  left=$((deadline_agents - SECONDS)); ((left > 0)) || left=1
  wait_bounded "$p" "$left"
  agent_rcs+=("$rc")
done
log "swarm-sim exit: $sim_rc; swarm-agent 1 2 3 exits: ${agent_rcs[*]}"

# Late frames (e.g. a last announcement at shutdown) get half a second to show up.
sleep 0.5
swarm_frames=$(count_frames)

# Negative control: one deliberate datagram out of the uplink (unicast via the default
# route's subnet; the kernel first sends an ARP who-has for 198.51.100.1 out of uplink0,
# which is the frame we expect to see). It never leaves this namespace.
# Bash's /dev/udp needs no extra package; ping (iputils-ping) is only a fallback.
log "negative control: one UDP datagram to 198.51.100.1:9 (bash /dev/udp)"
if ! { echo "network_hygiene negative control" >/dev/udp/198.51.100.1/9; } 2>/dev/null; then
  command -v ping >/dev/null 2>&1 || fail "could not send the control datagram (and no ping)"
  log "negative control: /dev/udp failed, ping -c1 -W1 198.51.100.1 instead"
  ping -c1 -W1 198.51.100.1 >/dev/null 2>&1
fi
deadline=$((SECONDS + 3))
while (($(count_frames) <= swarm_frames && SECONDS < deadline)); do sleep 0.05; done

kill -INT "$td_pid" 2>/dev/null
wait_bounded "$td_pid" 5
td_rc=$rc
total_frames=$(count_frames)
control_frames=$((total_frames - swarm_frames))
grep -E "packets? (captured|received by filter|dropped by kernel)" "$caperr" | sed 's/^/  tcpdump: /'

# ---------------------------------------------------------------------------------------
# Verdict.
# ---------------------------------------------------------------------------------------
fails=0
swarm_ok=1
# describe RC: "139 (SIGSEGV)" for a death by signal, else RC.
describe() { if [[ "$1" =~ ^[0-9]+$ ]] && (($1 > 128)); then echo "$1 (SIG$(kill -l $(($1 - 128)) 2>/dev/null))"; else echo "$1"; fi; }
bad() { echo "network_hygiene: FAIL: $*" >&2; fails=$((fails + 1)); }
show_log() { echo "---- $1 (last 20 lines) ----" >&2; tail -20 "$1" >&2; }

[[ "$sim_rc" == 0 ]] || { bad "swarm-sim exit $(describe "$sim_rc") (wanted 0)"; show_log "$work/sim.log"; swarm_ok=0; }
for i in 0 1 2; do
  id=$((i + 1))
  [[ "${agent_rcs[$i]}" == 0 ]] || {
    bad "swarm-agent --id $id exit $(describe "${agent_rcs[$i]}") (wanted 0)"; show_log "$work/agent$id.log"; swarm_ok=0; }
done
[[ -s "$out/summary.json" ]] || { bad "$out/summary.json is missing or empty"; swarm_ok=0; }

if ((swarm_frames > 0)); then
  bad "$swarm_frames frame(s) appeared on the fake uplink during the default swarm run" \
      "(a participant is not loopback-only); first ones:"
  head -n "$((swarm_frames < 10 ? swarm_frames : 10))" "$cap" >&2
else
  log "ok: 0 frames on the fake uplink during the swarm run"
fi

if ((control_frames < 1)); then
  bad "negative control: the deliberate datagram produced no frame on uplink0 -- the capture does not work"
else
  log "ok: negative control seen ($control_frames frame(s)): $(sed -n "$((swarm_frames + 1))p" "$cap")"
fi
[[ "$td_rc" == 0 ]] || log "note: tcpdump exit $td_rc after SIGINT"

if ((fails > 0)); then
  echo "network_hygiene: $fails failure(s): swarm run $( ((swarm_ok)) && echo ok || echo FAILED )," \
       "$swarm_frames frame(s) on the uplink, negative control $control_frames frame(s);" \
       "logs and capture in $work" >&2
  exit 1
fi
log "PASS"
exit 0

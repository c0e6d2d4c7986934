#!/usr/bin/env bash
# The local launcher (`swarm run` without --in-process) against FAKE swarm-sim / swarm-agent
# shell scripts found through SWARM_BIN_DIR: logs, argument forwarding, progress relay (the
# sim's JSON lines on --progress-fd, not its log), agent
# deaths, sim death / failure, SIGTERM / SIGINT to the launcher, SIGKILL of the launcher, and
# that no process is ever left behind.
#   launcher_test.sh SWARM_BINARY WORK_DIR
# Every wait is bounded; every process is found and cleaned up by its PID (pid files).
set -u
swarm=$1
work=$2
rm -rf "$work"
mkdir -p "$work/bin" "$work/empty_bin"
fails=0
bin=$work/bin

# ---------------------------------------------------------------------------------- fakes
# Behaviour from the environment:
#   FAKE_SIM = ok (default: 1 s, then summary.json + trajectory.csv, exit 0) | fail (exit 1)
#              | die (SIGKILLs itself) | hang (until SIGTERM/SIGINT: exit 130) | nosummary (exit 0)
#   FAKE_SIM_WARN = 1: the sim also reports a warning event
#   FAKE_AGENT_DIE / _FAIL / _DUP / _LINGER / _STUBBORN = comma-separated ids that SIGKILL
#   themselves / exit 1 / exit 3 / ignore the end of the run / ignore SIGTERM.
# Each fake writes STATE/<name>.pid, STATE/<name>.args (one argument a line),
# STATE/<name>.sigign (the SigIgn mask it was started with) and STATE/<name>.fds (what its
# descriptors are).
cat >"$bin/swarm-sim" <<'SH'
#!/usr/bin/env bash
nap() { local i; for ((i = 0; i < $1; i++)); do sleep 0.1; done; }  # tenths; traps stay responsive
out= pfd=
for ((i = 1; i <= $#; i++)); do
  j=$((i + 1))
  [[ ${!i} == --out ]] && out=${!j}
  [[ ${!i} == --progress-fd ]] && pfd=${!j}
done
echo $$ >"$FAKE_STATE/sim.pid"
printf '%s\n' "$@" >"$FAKE_STATE/sim.args"
grep '^SigIgn' /proc/$$/status >"$FAKE_STATE/sim.sigign"
ls -l /proc/$$/fd >"$FAKE_STATE/sim.fds"  # no pipeline: its pipes would be listed
# progress JSON: one event a line on the descriptor of --progress-fd (sim/progress.hpp)
progress() { [[ -n $pfd ]] && printf '%s\n' "$1" >&"$pfd"; }
trap 'echo "[swarm-sim] interrupted"; exit 130' TERM INT
echo "[swarm-sim] t = 0.50 / 1.00 s, a human line in the log only"
echo "fake sim: a line that is not progress"
progress '{"event":"started","scenario":"paper_fig5","uavs":3,"ticks":101,"mode":"lockstep","domain":0}'
progress 'not json: ignored'
progress '{"event":"all_joined","agents":3,"join_s":0.25}'
progress '{"event":"tick","tick":0,"ticks":101,"t":0.0,"t_end":1.0,"ticks_per_s":0}'
progress '{"event":"later","what":"an event the launcher does not know"}'
[[ -n ${FAKE_SIM_WARN:-} ]] && progress '{"event":"warning","message":"agent 3 lost (liveliness expired)"}'
case ${FAKE_SIM:-ok} in
  ok)
    nap 10
    printf 't,id\n1,1\n' >"$out/trajectory.csv"
    cat >"$out/summary.json" <<'JSON'
{"scenario": "paper_fig5", "status": "completed", "mode": "lockstep", "t_end": 1.0, "ticks": 101,
 "uavs": [{"id": 1, "status": "ok", "final_assignment": 2, "final_error_xy": 0.5, "convergence_time": null},
          {"id": 2, "status": "ok", "final_assignment": 1, "final_error_xy": 0.25, "convergence_time": 0.75},
          {"id": 3, "status": "lost", "final_assignment": -1, "final_error_xy": 1.5, "convergence_time": null}],
 "min_pair_distance": {"value": 26.5, "t": 0.5, "pair": [1, 2]},
 "collision_radius": 2.0, "collision": false, "collision_pairs": []}
JSON
    progress '{"event":"tick","tick":101,"ticks":101,"t":1.0,"t_end":1.0,"ticks_per_s":101.5}'
    progress '{"event":"finished","ticks":101,"wall_s":1.0,"ticks_per_s":101}'
    touch "$FAKE_STATE/sim.done"
    printf '%s' '{"event":"warning","message":"a line cut short is not an event"}' >&"$pfd"
    exit 0 ;;
  fail) echo "fake sim: failure, goodbye"; exit 1 ;;
  die) nap 5; echo "fake sim: last words"; kill -KILL $$ ;;
  hang) while :; do sleep 0.1; done ;;
  nosummary) nap 3; touch "$FAKE_STATE/sim.done"; exit 0 ;;
esac
SH
cat >"$bin/swarm-agent" <<'SH'
#!/usr/bin/env bash
in_list() { [[ ",$1," == *",$id,"* ]]; }
id=
for ((i = 1; i <= $#; i++)); do [[ ${!i} == --id ]] && { j=$((i + 1)); id=${!j}; }; done
echo $$ >"$FAKE_STATE/agent_$id.pid"
printf '%s\n' "$@" >"$FAKE_STATE/agent_$id.args"
grep '^SigIgn' /proc/$$/status >"$FAKE_STATE/agent_$id.sigign"
ls -l /proc/$$/fd >"$FAKE_STATE/agent_$id.fds"
echo "fake agent $id up"
trap 'echo "agent '"$id"': SIGTERM"; exit 0' TERM
in_list "${FAKE_AGENT_STUBBORN:-}" && trap '' TERM
in_list "${FAKE_AGENT_DIE:-}" && { sleep 0.3; kill -KILL $$; }
in_list "${FAKE_AGENT_FAIL:-}" && { sleep 0.3; echo "agent $id: sim lost"; exit 1; }
in_list "${FAKE_AGENT_DUP:-}" && { echo "agent $id already live"; exit 3; }
while :; do
  [[ -e $FAKE_STATE/sim.done ]] && ! in_list "${FAKE_AGENT_LINGER:-}" && exit 0
  sleep 0.1
done
SH
chmod +x "$bin/swarm-sim" "$bin/swarm-agent"

# ------------------------------------------------------------------------------- helpers
# alive PID: the process exists and is not a zombie.
alive() {
  local st
  st=$(sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1) || return 1
  [[ -n $st && $st != Z ]]
}
# ours PID: a live process running one of the fakes.
ours() { alive "$1" && tr '\0' ' ' <"/proc/$1/cmdline" 2>/dev/null | grep -qF "$bin/"; }
launcher_pids=()
cleanup() {
  local f p
  for p in "${launcher_pids[@]}"; do alive "$p" && kill -KILL "$p" 2>/dev/null; done
  for f in "$work"/*/state/*.pid; do
    [[ -e $f ]] || continue
    p=$(<"$f")
    ours "$p" && { echo "cleanup: killing leftover $f ($p)"; kill -KILL "$p" 2>/dev/null; }
  done
}
trap cleanup EXIT

fail() { echo "FAIL $case: $*"; fails=$((fails + 1)); }
ok() { echo "ok   $case"; }

# new_case NAME: a fresh folder $dir with state/ (pid files) and out/.
new_case() {
  case=$1
  dir=$work/$case
  mkdir -p "$dir/state"
  export FAKE_STATE=$dir/state
  unset FAKE_SIM FAKE_SIM_WARN FAKE_AGENT_DIE FAKE_AGENT_FAIL FAKE_AGENT_DUP FAKE_AGENT_LINGER FAKE_AGENT_STUBBORN
}
# start ARGS...: `swarm ARGS...` in the background with SWARM_BIN_DIR=$bin; sets lpid.
start() {
  # The fakes write placeholder outputs: no replay page (docs/viewer.md) of those.
  [[ ${1:-} == run ]] && set -- "$@" --no-replay
  SWARM_BIN_DIR=${BIN_DIR:-$bin} "$swarm" "$@" >"$dir/stdout" 2>"$dir/stderr" &
  lpid=$!
  launcher_pids+=("$lpid")
}
# finish SECONDS: waits (bounded) for the launcher; sets rc (124 and a failure on timeout).
finish() {
  local i
  for ((i = 0; i < $1 * 10; i++)); do alive "$lpid" || break; sleep 0.1; done
  if alive "$lpid"; then
    fail "launcher still running after $1 s"
    kill -TERM "$lpid"; sleep 6; alive "$lpid" && kill -KILL "$lpid"
    wait "$lpid"; rc=124; return
  fi
  wait "$lpid"
  rc=$?
}
# run SECONDS ARGS...: start + finish.
run() { local limit=$1; shift; start "$@"; finish "$limit"; }
# wait_for_pids N SECONDS: until N pid files exist (the fakes are up).
wait_for_pids() {
  local i
  for ((i = 0; i < $2 * 10; i++)); do
    [[ $(find "$FAKE_STATE" -name '*.pid' | wc -l) -ge $1 ]] && return 0
    sleep 0.1
  done
  fail "only $(find "$FAKE_STATE" -name '*.pid' | wc -l) of $1 processes started"
  return 1
}
want_rc() { [[ $rc -eq $1 ]] || fail "exit $rc, wanted $1; stderr: $(head -c 2000 "$dir/stderr")"; }
want_err() { grep -qE -- "$1" "$dir/stderr" || fail "stderr lacks /$1/: $(head -c 2000 "$dir/stderr")"; }
want_no_err() { ! grep -qE -- "$1" "$dir/stderr" || fail "stderr has /$1/"; }
want_out() { grep -qE -- "$1" "$dir/stdout" || fail "stdout lacks /$1/: $(head -c 2000 "$dir/stdout")"; }
want_arg() {  # want_arg FILE ARG VALUE: ARG followed by VALUE in the recorded arguments
  grep -qxF -A1 -- "$2" "$FAKE_STATE/$1" && [[ $(grep -xF -A1 -- "$2" "$FAKE_STATE/$1" | sed -n 2p) == "$3" ]] ||
    fail "$1: no '$2 $3' in: $(tr '\n' ' ' <"$FAKE_STATE/$1" 2>/dev/null)"
}
# none_left: no process of this case is alive (checked right after the launcher returned).
none_left() {
  local f p
  for f in "$FAKE_STATE"/*.pid; do
    [[ -e $f ]] || continue
    p=$(<"$f")
    alive "$p" && fail "$(basename "$f" .pid) (pid $p) is still running"
  done
}
no_processes_started() {
  [[ -z $(find "$FAKE_STATE" -name '*.pid') ]] || fail "processes were started: $(ls "$FAKE_STATE")"
}
report() { local before=$fails t0=$SECONDS; "$@"; [[ $fails -eq $before ]] && ok; echo "     ($((SECONDS - t0)) s)"; }

# --------------------------------------------------------------------------------- cases
case_missing_binaries() {
  BIN_DIR=$work/empty_bin run 20 run paper_fig5 --out "$dir/out" -q
  want_rc 1
  want_err "swarm-sim not found in $work/empty_bin"
  [[ ! -e $dir/out/logs ]] || fail "created $dir/out/logs without binaries"
}
new_case missing_binaries; report case_missing_binaries

case_bad_input() {
  cat >"$dir/bad_phi.yaml" <<'YAML'
name: bad_phi
params: {dt: 0.01, phi_deg: 95}
uavs:
  - {id: 1, x: 0, y: 0, z: 20}
targets:
  - {id: 1, x: 10, y: 0}
YAML
  touch "$dir/profile.xml"
  run 20 run "$dir/bad_phi.yaml" --out "$dir/out"
  want_rc 2; want_err "bad_phi.yaml:2: params.phi_deg"
  [[ ! -e $dir/out ]] || fail "bad scenario created $dir/out"
  local args
  for args in "--domain 233" "--domain -1" "--mode bogus" "--dds-interface not.an.ip" \
              "--dds-interface 127.0.0.1 --dds-profile $dir/profile.xml" "--dds-profile $dir/nope.xml" \
              "--join-timeout 0" "--in-process --domain 3" "--in-process --mode realtime" \
              "--set nonsense=1" "--max-rate 0" "--max-rate 100 --mode realtime" \
              "--in-process --max-rate 100"; do
    # shellcheck disable=SC2086
    run 20 run paper_fig5 --out "$dir/out" -q $args
    [[ $rc -eq 2 ]] || fail "'$args': exit $rc, wanted 2"
  done
  no_processes_started
}
new_case bad_input; report case_bad_input

case_success() {
  run 30 run paper_fig5 --out "$dir/out" --domain 7 --dds-interface 127.0.0.1 --join-timeout 2.5 \
      --set kappa=3 --every 5
  want_rc 0
  local f
  for f in sim.log agent_1.log agent_2.log agent_3.log; do
    [[ -e $dir/out/logs/$f ]] || fail "no logs/$f"
  done
  grep -q "fake agent 2 up" "$dir/out/logs/agent_2.log" || fail "agent_2.log lacks the agent's output"
  grep -q "not progress" "$dir/out/logs/sim.log" || fail "sim.log lacks the sim's output"
  want_err "^started sim \(pid [0-9]+\) and 3 agents on domain 7, logs in $dir/out/logs$"
  want_err '^\[swarm-sim\] all 3 agents joined in 0.25 s$'
  want_err '^\[swarm-sim\] t = 0.00 / 1.00 s, tick 0 / 101, 0 ticks/s$'
  want_err '^\[swarm-sim\] t = 1.00 / 1.00 s, tick 101 / 101, 102 ticks/s$'
  want_err '^\[swarm-sim\] done: 101 ticks in 1.00 s \(101 ticks/s\)$'
  want_no_err "not progress|human line|not json|later|cut short"  # the log is not scraped
  want_no_err "warning|error|died"
  grep -q "human line in the log only" "$dir/out/logs/sim.log" || fail "sim.log lacks the sim's own lines"
  # The progress pipe: open in the sim at the number it was given; nothing but stdio (and
  # bash's own script descriptor) in the agents, nor anything this test's parent left open.
  local pfd
  for f in "$FAKE_STATE"/*.fds; do sed -i -n 's/.* \([0-9]*\) -> /\1 /p' "$f"; done  # "FD TARGET"
  pfd=$(grep -xF -A1 -- --progress-fd "$FAKE_STATE/sim.args" | sed -n 2p)
  [[ $pfd =~ ^[0-9]+$ && $pfd -gt 2 ]] || fail "no --progress-fd N (N > 2) for the sim"
  grep -qE "^$pfd pipe:" "$FAKE_STATE/sim.fds" || fail "the sim's fd $pfd is no pipe: $(tr '\n' ' ' <"$FAKE_STATE/sim.fds")"
  [[ $(grep -c pipe: "$FAKE_STATE/sim.fds") -eq 1 ]] || fail "the sim has other pipes: $(tr '\n' ' ' <"$FAKE_STATE/sim.fds")"
  for f in 1 2 3; do
    ! grep -qvE '^([012]|255) ' "$FAKE_STATE/agent_$f.fds" ||
      fail "agent $f inherited descriptors: $(tr '\n' ' ' <"$FAKE_STATE/agent_$f.fds")"
  done
  want_out "^scenario paper_fig5: completed, t = 1 s, 101 ticks$"
  want_out "uav 3: lost, assigned centroid"
  want_out "outputs in $dir/out$"
  want_arg sim.args --out "$dir/out"
  want_arg sim.args --set kappa=3
  want_arg sim.args --every 5
  want_arg sim.args --mode lockstep
  want_arg sim.args --domain 7
  want_arg sim.args --dds-interface 127.0.0.1
  want_arg sim.args --join-timeout 2.5
  [[ $(head -1 "$FAKE_STATE/sim.args") == paper_fig5 ]] || fail "sim's first argument is not the scenario"
  for f in 1 2 3; do
    want_arg "agent_$f.args" --id "$f"
    want_arg "agent_$f.args" --domain 7
    want_arg "agent_$f.args" --dds-interface 127.0.0.1
    want_arg "agent_$f.args" --join-timeout 2.5
  done
  # SIGINT (bit 2 = 0x2) and SIGTERM (bit 15 = 0x4000) must not be ignored in the children,
  # although this background launcher was started with SIGINT ignored.
  for f in "$FAKE_STATE"/*.sigign; do
    local mask=$((16#$(awk '{print $2}' "$f")))
    (( (mask & 0x4002) == 0 )) || fail "$(basename "$f"): SIGINT/SIGTERM ignored ($(<"$f"))"
  done
  none_left
}
new_case success; report case_success

case_quiet_and_mode() {
  run 30 run paper_fig5 --out "$dir/out" -q --mode realtime
  want_rc 0
  [[ ! -s $dir/stdout ]] || fail "-q printed a summary: $(<"$dir/stdout")"
  want_no_err "started|swarm-sim"
  grep -qxF -- --quiet "$FAKE_STATE/sim.args" || fail "--quiet not passed to the sim"
  want_arg sim.args --mode realtime
  want_arg sim.args --domain 0
  want_arg sim.args --join-timeout 30  # the default for 3 UAVs (default_join_timeout_s)
  none_left
}
new_case quiet_and_mode; report case_quiet_and_mode

case_agent_failures() {
  export FAKE_AGENT_DUP=1 FAKE_AGENT_DIE=2 FAKE_AGENT_FAIL=3 FAKE_SIM_WARN=1
  run 30 run paper_fig5 --out "$dir/out"
  want_rc 0
  want_err "^agent 1 \(pid [0-9]+\) refused to start: an agent with id 1 is already live on domain 0"
  want_err "^agent 2 \(pid [0-9]+\) died: killed by signal 9 \(SIGKILL\)"
  want_err "^agent 3 \(pid [0-9]+\) died: exited with status 1"
  want_err "^warning: agents that did not exit 0: 1 \(exited with status 3\), 2 \(killed by signal 9 \(SIGKILL\)\), 3 \(exited with status 1\)"
  # Reported at once, while the sim was still running (before its last progress line).
  local died done_line
  died=$(grep -n "agent 2 (pid" "$dir/stderr" | head -1 | cut -d: -f1)
  done_line=$(grep -n '^\[swarm-sim\] done' "$dir/stderr" | head -1 | cut -d: -f1)
  [[ -n $died && -n $done_line && $died -lt $done_line ]] || fail "agent death not reported before the sim ended"
  want_err '^warning: \[swarm-sim\] agent 3 lost \(liveliness expired\)$'
  want_no_err "cut short"
  want_out "scenario paper_fig5: completed"
  none_left
}
new_case agent_failures; report case_agent_failures

case_agents_outlive_sim() {
  export FAKE_AGENT_LINGER=2,3 FAKE_AGENT_STUBBORN=3
  run 40 run paper_fig5 --out "$dir/out"
  want_rc 0
  want_err "^agent 2 \(pid [0-9]+\) still running 5 s after the sim exited: sending SIGTERM"
  want_err "^agent 3 \(pid [0-9]+\) still running 5 s after the sim exited: sending SIGTERM"
  want_err "^agent 3 \(pid [0-9]+\) still running 3 s after SIGTERM: sending SIGKILL"
  want_err "^warning: agents that did not exit 0: 3 \(killed by signal 9 \(SIGKILL\)\)"
  grep -q "agent 2: SIGTERM" "$dir/out/logs/agent_2.log" || fail "agent 2 never got SIGTERM"
  none_left
}
new_case agents_outlive_sim; report case_agents_outlive_sim

case_sigterm_stops_all() {
  export FAKE_SIM=hang FAKE_AGENT_STUBBORN=3
  start run paper_fig5 --out "$dir/out"
  wait_for_pids 4 15 || return
  sleep 0.3
  kill -TERM "$lpid"
  finish 20
  want_rc 130
  want_err "^interrupted: stopping 4 process\(es\)"
  want_err "^agent 3 \(pid [0-9]+\) still running 5 s after SIGTERM: sending SIGKILL"
  grep -q "interrupted" "$dir/out/logs/sim.log" || fail "the sim did not get SIGTERM"
  none_left
}
new_case sigterm_stops_all; report case_sigterm_stops_all

case_sigint_stops_all() {
  export FAKE_SIM=hang
  start run paper_fig5 --out "$dir/out" -q
  wait_for_pids 4 15 || return
  sleep 0.3
  kill -INT "$lpid"
  finish 20
  want_rc 130
  want_err "^interrupted"
  none_left
}
new_case sigint_stops_all; report case_sigint_stops_all

case_sim_killed() {
  export FAKE_SIM=die
  run 30 run paper_fig5 --out "$dir/out"
  want_rc 1
  want_err "^error: swarm-sim \(pid [0-9]+\) killed by signal 9 \(SIGKILL\); stopping the agents"
  want_err "^last lines of $dir/out/logs/sim.log:"
  want_err "\| fake sim: last words"
  none_left
}
new_case sim_killed; report case_sim_killed

case_sim_fails() {
  export FAKE_SIM=fail
  run 30 run paper_fig5 --out "$dir/out"
  want_rc 1
  want_err "^error: swarm-sim \(pid [0-9]+\) exited with status 1"
  want_err "\| fake sim: failure, goodbye"
  none_left
}
new_case sim_fails; report case_sim_fails

case_no_summary() {
  export FAKE_SIM=nosummary
  mkdir -p "$dir/out"
  echo '{"stale": true}' >"$dir/out/summary.json"  # an earlier run's: must not pass for this one's
  run 30 run paper_fig5 --out "$dir/out"
  want_rc 1
  want_err "summary.json cannot be read"
  none_left
}
new_case no_summary; report case_no_summary

case_launcher_sigkilled() {
  export FAKE_SIM=hang
  start run paper_fig5 --out "$dir/out" -q
  wait_for_pids 4 15 || return
  sleep 0.3
  kill -KILL "$lpid"
  wait "$lpid" 2>/dev/null
  # PR_SET_PDEATHSIG: every child gets SIGTERM when the launcher dies.
  local i f p left
  for ((i = 0; i < 100; i++)); do
    left=
    for f in "$FAKE_STATE"/*.pid; do p=$(<"$f"); alive "$p" && left+=" $(basename "$f" .pid)"; done
    [[ -z $left ]] && break
    sleep 0.1
  done
  [[ -z $left ]] || fail "orphans after the launcher was SIGKILLed:$left"
}
new_case launcher_sigkilled; report case_launcher_sigkilled

echo "$fails failed"
[[ $fails -eq 0 ]]

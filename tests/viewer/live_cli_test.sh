#!/usr/bin/env bash
# `swarm watch` and `swarm run --view` on bad input, as a user meets it (docs/viewer.md "Live view"):
#   live_cli_test.sh SWARM WORK_DIR DOMAIN NETSANDBOX
# A domain with no swarm fails after the bounded --wait (exit 1, saying so); a port in use
# is exit 2 naming it, for watch and for run --view (which then starts nothing); --view with
# --in-process and --port without --view are exit 2. Then, inside NETSANDBOX (a private
# network namespace; exit 3 if any packet tries to leave loopback), a short run with --view
# is fetched (python3 urllib) and the server's socket is checked to be bound to 127.0.0.1 only.
# Multi-process: on its own DOMAIN.
set -uo pipefail
swarm=$1 work=$2 domain=$3 netsandbox=$4
rm -rf "$work" && mkdir -p "$work"
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
# expect RC PATTERN CMD...: exit status RC and stderr matching PATTERN (grep -E)
expect() {
  local rc=$1 pattern=$2; shift 2
  timeout 60 "$@" >"$work/out.txt" 2>"$work/err.txt"
  local got=$?
  if [[ $got -eq $rc ]] && grep -Eq -- "$pattern" "$work/err.txt"; then
    pass "$* -> $rc, \"$(head -c 300 "$work/err.txt" | tr '\n' ' ')\""
  else
    fail "$* -> $got (want $rc, stderr matching '$pattern'): $(cat "$work/err.txt")"
  fi
}

# An empty domain: a clear message after the bounded wait.
start=$(date +%s)
expect 1 "no swarm on DDS domain $domain: nothing published swarm/scenario_info within 2 s" \
  "$swarm" watch --domain "$domain" --wait 2
(( $(date +%s) - start < 20 )) && pass "the empty-domain wait is bounded" || fail "swarm watch waited too long"

# A port in use (a listener of our own on 127.0.0.1).
python3 - "$work/port" <<'PY' &
import socket, sys, time
s = socket.socket(); s.bind(("127.0.0.1", 0)); s.listen(1)
open(sys.argv[1], "w").write(str(s.getsockname()[1]))
time.sleep(60)
PY
holder=$!
for _ in $(seq 100); do [[ -s $work/port ]] && break; sleep 0.1; done
port=$(cat "$work/port")
expect 2 "cannot listen on 127.0.0.1:$port: in use \(--port 0 picks a free port\)" \
  "$swarm" watch --domain "$domain" --port "$port" --wait 1
expect 2 "cannot listen on 127.0.0.1:$port: in use" \
  "$swarm" run paper_fig5 --view --port "$port" --domain "$domain" --out "$work/busy"
[[ ! -e $work/busy/logs ]] && pass "run --view on a busy port started nothing" || fail "run --view started a run"
kill "$holder" 2>/dev/null; wait "$holder" 2>/dev/null

expect 2 "--view watches the swarm of processes" "$swarm" run paper_fig5 --in-process --view --out "$work/inproc"
expect 2 "--port requires --view" "$swarm" run paper_fig5 --port 8080 --out "$work/noview"

if [[ ! -x $netsandbox || $(id -u) -ne 0 ]]; then
  echo "################################################################################"
  echo "# SKIPPED the loopback check: $netsandbox is missing or not root (it needs unshare)."
  echo "################################################################################"
  echo "live_cli_test: $fails failed (loopback check skipped)"
  [[ $fails -eq 0 ]] && exit 77 || exit 1
fi

# Loopback only: inside the sandbox, nothing leaves loopback (exit 3 otherwise), and the
# server's listening socket is 127.0.0.1:PORT.
cat >"$work/sandboxed.sh" <<SH
set -u
# fetch URL FILE (python3's urllib, no proxy)
fetch() { python3 -c 'import sys, urllib.request as u; open(sys.argv[2], "wb").write(u.build_opener(u.ProxyHandler({})).open(sys.argv[1], timeout=5).read())' "\$1" "\$2" 2>/dev/null; }
"$swarm" run paper_fig5 --set t_end=3 --max-rate 100 --view --port 18765 -q --domain $domain --out "$work/sandbox" 2>"$work/sandbox_err.txt" &
run=\$!
for _ in \$(seq 100); do fetch http://127.0.0.1:18765/ "$work/sandbox_page.html" && break; sleep 0.1; done
ss -Hltn "sport = :18765" >"$work/sandbox_listen.txt"
for _ in \$(seq 100); do grep -q '"live"' "$work/sandbox_page.html" && break; sleep 0.1; fetch http://127.0.0.1:18765/ "$work/sandbox_page.html"; done
# live.json once the first telemetry sample is in (the swarm gathers first)
for _ in \$(seq 100); do
  fetch "http://127.0.0.1:18765/live.json?after=0&events=0" "$work/sandbox_poll.json" &&
    grep -q '"samples":[1-9]' "$work/sandbox_poll.json" && break
  sleep 0.1
done
wait \$run
SH
"$netsandbox" "bash $work/sandboxed.sh"
rc=$?
[[ $rc -eq 0 ]] && pass "run --view in netsandbox: exit 0, nothing tried to leave loopback" \
  || fail "run --view in netsandbox: exit $rc (3 = traffic off loopback): $(cat "$work/sandbox_err.txt")"
if [[ $(awk '{print $4}' "$work/sandbox_listen.txt") == "127.0.0.1:18765" && $(wc -l <"$work/sandbox_listen.txt") -eq 1 ]]; then
  pass "the live server listens on 127.0.0.1:18765 only"
else
  fail "listening sockets on port 18765: $(cat "$work/sandbox_listen.txt")"
fi
grep -q '"live"' "$work/sandbox_page.html" && pass "the page served is the live page" || fail "no live page fetched"
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["status"]["samples"] >= 1' "$work/sandbox_poll.json" \
  && pass "live.json carries telemetry" || fail "live.json: $(head -c 300 "$work/sandbox_poll.json")"

echo "live_cli_test: $fails failed"
[[ $fails -eq 0 ]]

#!/usr/bin/env bash
# bare_pattern_smoke.sh BARE_PATTERN PYTHON DOMAIN SCENARIO — see CMakeLists.txt.
set -uo pipefail
bare=$1 python=$2 domain=$3 scenario=$4
fail() { echo "bare_pattern_smoke: $*" >&2; exit 1; }

# Bad arguments: clear error, exit 2, no run.
for args in "run --n 0" "run --pose-peers grid:x" "run --pose-peers -3" "run --pose-peers 2" \
            "run --pose-peers grid:0" "run --pose-partitions" "agent --id 5 --n 3" \
            "run --domain 232" "run --ticks 0" "frobnicate" "run --scenario /nonexistent.yaml" \
            "run --scenario $scenario --n 3" "agent --id 1 --n 3 --pose-schedule /nonexistent"; do
  # shellcheck disable=SC2086
  "$bare" $args >/dev/null 2>&1
  rc=$?
  [[ $rc -eq 2 ]] || fail "'$args' exited $rc, expected 2"
done

for variant in "--pose-peers all" "--pose-peers grid:2 --status-mesh"; do
  # shellcheck disable=SC2086
  out=$("$bare" run --n 3 --ticks 30 --domain "$domain" --join-timeout 60 --stall-timeout 20 \
        --timeout 120 $variant) || fail "run $variant failed"
  echo "$variant: $out"
  "$python" - "$out" <<'PY' || fail "insane result for $variant: $out"
import json, sys
r = json.loads(sys.argv[1])
assert r["agents"] == 3 and r["ticks"] == 30, r
lat = r["tick_latency_ms"]
assert 0 < r["ticks_per_s"] < 1e6, r
assert 0 < lat["p50"] <= lat["p99"] <= lat["max"] < 20000, r
assert 0 <= r["join_s"] < 60, r
assert abs(r["wall_s"] * r["ticks_per_s"] - 30) < 0.5, r
PY
done
# --scenario: the lockstep pose traffic of a scenario, replayed (N and ticks from the scenario).
out=$("$bare" run --scenario "$scenario" --domain "$domain" --join-timeout 60 --stall-timeout 20 \
      --timeout 120 --status-mesh) || fail "run --scenario failed"
echo "--scenario: $out"
"$python" - "$out" <<'PY' || fail "insane result for --scenario: $out"
import json, sys
r = json.loads(sys.argv[1])
assert r["agents"] == 3 and r["pose_peers"] == "schedule" and r["status_mesh"], r
assert r["ticks"] > 1 and abs(r["wall_s"] * r["ticks_per_s"] - r["ticks"]) < 0.5, r
assert r["pose_deliveries"] > 0 and r["mean_pose_peers"] > 0, r
PY
echo "bare_pattern_smoke: ok"

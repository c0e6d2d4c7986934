#!/usr/bin/env bash
# bare_pattern_smoke.sh BARE_PATTERN PYTHON DOMAIN — see CMakeLists.txt.
set -uo pipefail
bare=$1 python=$2 domain=$3
fail() { echo "bare_pattern_smoke: $*" >&2; exit 1; }

# Bad arguments: clear error, exit 2, no run.
for args in "run --n 0" "run --pose-peers grid:x" "run --pose-peers -3" "agent --id 5 --n 3" \
            "run --domain 232" "run --ticks 0" "frobnicate"; do
  # shellcheck disable=SC2086
  "$bare" $args >/dev/null 2>&1
  rc=$?
  [[ $rc -eq 2 ]] || fail "'$args' exited $rc, expected 2"
done

for variant in "--pose-peers all" "--pose-peers grid:3 --pose-partitions" "--pose-peers 1 --pose-partitions"; do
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
echo "bare_pattern_smoke: ok"

#!/usr/bin/env bash
# `swarm view` and the replay of `swarm run` as a user runs them (docs/viewer.md):
#   view_cli_test.sh SWARM WORK_DIR
# Bad input (a missing, truncated or mismatched run folder) exits 2 with a message naming
# the file (and line) and writes no page; --no-replay writes none; `swarm view` of a good
# folder writes the same page `swarm run` wrote.
set -uo pipefail
swarm=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
# expect RC PATTERN CMD...: exit status RC and stderr matching PATTERN (grep -E; "" = empty)
expect() {
  local rc=$1 pattern=$2; shift 2
  "$@" >"$work/out.txt" 2>"$work/err.txt"
  local got=$?
  local matched=1
  if [[ -z $pattern ]]; then [[ ! -s $work/err.txt ]] && matched=0; else grep -Eq -- "$pattern" "$work/err.txt" && matched=0; fi
  if [[ $got -eq $rc && $matched -eq 0 ]]; then
    pass "$* -> $rc, \"$(head -c 200 "$work/err.txt" | tr '\n' ' ')\""
  else
    fail "$* -> $got (want $rc, stderr matching '$pattern'): $(cat "$work/err.txt")"
  fi
}

run=$work/fig5
"$swarm" run paper_fig5 --in-process -q --set t_end=3 --out "$run" || fail "swarm run paper_fig5 (t_end 3)"
[[ -s $run/replay.html ]] && pass "swarm run writes replay.html" || fail "swarm run writes replay.html"
[[ ! -e $run/replay.html.partial ]] && pass "no temporary page left" || fail "replay.html.partial left"
cp "$run/replay.html" "$work/first.html"

# view of the same folder: the same page (its overrides given again).
expect 0 '' "$swarm" view "$run" --set t_end=3
cmp -s "$run/replay.html" "$work/first.html" && pass "swarm view rewrites the identical page" \
  || fail "swarm view page differs from swarm run's"
grep -q 'replay: .*replay.html (' "$work/out.txt" && pass "swarm view prints the page and its size" \
  || fail "swarm view output: $(cat "$work/out.txt")"

# Without the overrides the builtin paper_fig5 (t_end 80) is not the run: exit 2, no page change.
expect 2 'summary.json:0: the run .*is not scenario paper_fig5.*--scenario' "$swarm" view "$run"
cmp -s "$run/replay.html" "$work/first.html" && pass "a failed view keeps the earlier page" || fail "page changed"

# Missing folder / missing files.
expect 2 'no-such-run:0: no such run folder' "$swarm" view "$work/no-such-run"
mkdir -p "$work/empty"
expect 2 'empty/summary.json:0: cannot open' "$swarm" view "$work/empty"
[[ ! -e $work/empty/replay.html ]] && pass "no page for an empty folder" || fail "page written for an empty folder"
mkdir -p "$work/nocsv" && cp "$run/summary.json" "$work/nocsv/"
expect 2 'nocsv/trajectory.csv:0: cannot open' "$swarm" view "$work/nocsv" --set t_end=3

# Truncated trajectory: cut in the middle of a row, and cut at a row boundary.
mkdir -p "$work/cut" && cp "$run/summary.json" "$work/cut/"
head -c 20000 "$run/trajectory.csv" >"$work/cut/trajectory.csv"
lines=$(wc -l <"$work/cut/trajectory.csv")
expect 2 "cut/trajectory.csv:$((lines + 1)): last line has no newline: the file is truncated" \
  "$swarm" view "$work/cut" --set t_end=3
head -n 100 "$run/trajectory.csv" >"$work/cut/trajectory.csv"
expect 2 'cut/trajectory.csv:100: the last row is at tick 32 but the run has 300 ticks: the file is truncated' \
  "$swarm" view "$work/cut" --set t_end=3
[[ ! -e $work/cut/replay.html ]] && pass "no page for a truncated run" || fail "page written for a truncated run"

# Truncated summary.json.
mkdir -p "$work/badjson" && cp "$run/trajectory.csv" "$work/badjson/"
head -c 300 "$run/summary.json" >"$work/badjson/summary.json"
expect 2 'badjson/summary.json:0: not valid JSON' "$swarm" view "$work/badjson" --set t_end=3

# A summary naming a scenario that is not builtin: asks for --scenario.
mkdir -p "$work/custom" && cp "$run/trajectory.csv" "$work/custom/"
sed 's/"scenario": "paper_fig5"/"scenario": "my_own"/' "$run/summary.json" >"$work/custom/summary.json"
expect 2 'custom/summary.json:0: scenario "my_own" is not a builtin scenario.*--scenario FILE' \
  "$swarm" view "$work/custom"

# --no-replay: no page, and an earlier page of the folder is removed by the new run.
expect 0 '' "$swarm" run paper_fig5 --in-process -q --set t_end=2 --no-replay --out "$run"
[[ ! -e $run/replay.html ]] && pass "--no-replay: no replay.html (the earlier one removed)" \
  || fail "--no-replay left a replay.html"

echo "view_cli_test: $fails failed"
[[ $fails -eq 0 ]]

#!/usr/bin/env bash
# Hostile scenario names and folder names run nothing and write nowhere else (issue 13;
# docs/cli.md "Output folders and scenario names").
#   hostile_names_test.sh SWARM_BINARY WORK_DIR PYTHON
#
# - A scenario whose `name:` is not safe for out/<name> (shell metacharacters
#   x'$(touch PWNED)'y, "..", "../../x", an absolute path, ".hidden", "-rf", "a/b") is refused
#   by `swarm run --in-process [--plot]`, `swarm compose` and `swarm-sim` without --out: exit 2, a message
#   naming the file and the key `name` and telling to pass --out; no command runs (no PWNED
#   file), no file appears or changes anywhere under WORK_DIR (and an existing summary.json
#   that the name points at is left as it was).
# - With --out the same scenario runs; with --plot into a folder whose name has quotes, `$(…)`
#   and backticks, the plots are drawn there and nothing runs (no shell: fork/exec of an argv).
# - `swarm plot` on such a folder, and on a folder whose name starts with '-', likewise.
# The plot parts need PYTHON with matplotlib; without it they check only that nothing runs
# (and say so). In-process runs only: no DDS participant is created (swarm-sim refuses the
# name while loading the scenario, before it creates one).
set -u
swarm=$1
work=$2
python=$3
start_dir=$PWD
sim=$(dirname "$swarm")/swarm-sim  # absent with -DSWARM_BUILD_DDS=OFF: then not checked
rm -rf "$work"
mkdir -p "$work/cwd"
work=$(cd "$work" && pwd)
cwd=$work/cwd
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
ok() { echo "ok   $*"; }

have_matplotlib=0
if "$python" -c 'import matplotlib' >/dev/null 2>&1; then have_matplotlib=1; fi

# A short scenario (2 UAVs, 0.2 s) with the given name (a YAML double-quoted scalar).
scenario() {  # scenario FILE NAME_YAML
  cat >"$1" <<YAML
name: $2
params: {dt: 0.01, t_end: 0.2}
uavs:
  - {id: 1, x: 0, y: 0, z: 20}
  - {id: 2, x: 5, y: 0, z: 20}
targets:
  - {id: 1, x: 40, y: 0}
  - {id: 2, x: -40, y: 0}
YAML
}

# What is where under WORK_DIR (paths, sizes, modification times), to see that nothing changed.
# The two snapshot files exist from here on (rewriting them changes no folder's mtime).
: >"$work/snap_before"
: >"$work/snap_after"
snapshot() { find "$work" -path "$work/snap_*" -prune -o -printf '%p %s %T@\n' | sort; }
# Where an injected `touch PWNED…` would land: the working directories used and /.
pwned() {
  find "$work" -name 'PWNED*' 2>/dev/null
  find / "$start_dir" -maxdepth 1 -name 'PWNED*' 2>/dev/null
}

# A victim: an old run that "../../victim" (from $cwd/out) would point at.
mkdir -p "$work/victim"
echo '{"old": true}' >"$work/victim/summary.json"
echo 'old' >"$work/victim/trajectory.csv"

mkdir -p "$work/scenarios"
i=0
# name (YAML) | what it would have done
hostile=(
  "\"x'\$(touch PWNED)'y\""
  "\"..\""
  "\"../../victim\""
  "\"$work/abs_target\""
  "\".hidden\""
  "\"-rf\""
  "\"a/b\""
  "\"\`touch PWNED_bt\`\""
  "\"a;touch PWNED_semi\""
)
for name in "${hostile[@]}"; do
  i=$((i + 1))
  file=$work/scenarios/hostile_$i.yaml
  scenario "$file" "$name"
  "$swarm" validate "$file" >/dev/null 2>&1 || fail "validate hostile_$i: the name itself is valid for validate"
  snapshot >"$work/snap_before"
  for cmd in "run --in-process -q --plot" "run --in-process -q" "compose"; do
    # shellcheck disable=SC2086
    out=$(cd "$cwd" && "$swarm" $cmd "$file" 2>&1)
    rc=$?
    what="$cmd hostile_$i ($name)"
    if [[ $rc -ne 2 ]]; then fail "$what: exit $rc, wanted 2: $(head -3 <<<"$out")"; continue; fi
    grep -qF -- "hostile_$i.yaml:0: name:" <<<"$out" || { fail "$what: message lacks 'FILE:0: name:': $out"; continue; }
    grep -qF -- "--out" <<<"$out" || { fail "$what: message does not mention --out: $out"; continue; }
    ok "$what: exit 2, names the file and the key"
  done
  # swarm-sim itself (refused while loading, before it creates any DDS participant).
  if [[ -x "$sim" ]]; then
    out=$(cd "$cwd" && timeout 30 "$sim" "$file" 2>&1)
    rc=$?
    if [[ $rc -eq 2 ]] && grep -qF -- "hostile_$i.yaml:0: name:" <<<"$out"; then
      ok "swarm-sim hostile_$i: exit 2, names the file and the key"
    else
      fail "swarm-sim hostile_$i: exit $rc, wanted 2 naming the key: $(head -3 <<<"$out")"
    fi
  fi
  snapshot >"$work/snap_after"
  if ! cmp -s "$work/snap_before" "$work/snap_after"; then
    fail "hostile_$i: files changed under $work:"; diff "$work/snap_before" "$work/snap_after" | head -10
  fi
done
[[ ! -e "$work/abs_target" ]] || fail "an absolute name created $work/abs_target"
[[ ! -e "$cwd/out" ]] || fail "a refused run created $cwd/out"
[[ $(cat "$work/victim/summary.json") == '{"old": true}' ]] || fail "the victim's summary.json was changed"
[[ -z "$(pwned)" ]] || fail "a command ran: $(pwned)"

# A file without `name:` takes its stem as the name: "my run" has a space.
scenario "$work/scenarios/tmp.yaml" '"x"'
grep -v '^name:' "$work/scenarios/tmp.yaml" >"$work/scenarios/my run.yaml"
out=$(cd "$cwd" && "$swarm" run "$work/scenarios/my run.yaml" --in-process -q 2>&1)
rc=$?
if [[ $rc -eq 2 ]] && grep -qF "my run.yaml:0: name:" <<<"$out"; then ok "a stem with a space needs --out"; else fail "stem 'my run': exit $rc: $out"; fi

# A safe name: out/<name> under the working directory, as before.
scenario "$work/scenarios/safe.yaml" '"safe_name-1.0"'
if (cd "$cwd" && "$swarm" run "$work/scenarios/safe.yaml" --in-process -q) && [[ -s "$cwd/out/safe_name-1.0/summary.json" ]]; then
  ok "a safe name runs into out/safe_name-1.0"
else
  fail "a safe name did not run into $cwd/out/safe_name-1.0"
fi

# --out: the hostile scenario runs; with --plot into a folder named with quotes, $(…), backticks.
evil_dir="$work/it's \$(touch PWNED_out) \`touch PWNED_bt2\` \"q\""
out=$(cd "$cwd" && "$swarm" run "$work/scenarios/hostile_1.yaml" --in-process -q --plot --out "$evil_dir" 2>&1)
rc=$?
[[ -s "$evil_dir/summary.json" && -s "$evil_dir/trajectory.csv" ]] || fail "run --out '$evil_dir': no outputs (exit $rc): $out"
if [[ $have_matplotlib -eq 1 ]]; then
  [[ $rc -eq 0 ]] || fail "run --plot --out '$evil_dir': exit $rc: $out"
  [[ -s "$evil_dir/top_view.png" ]] && ok "run --plot into a folder with quotes: plots drawn" \
    || fail "run --plot: no top_view.png in '$evil_dir': $out"
else
  echo "NOTE: $python cannot import matplotlib: plots not checked, only that nothing ran"
fi
[[ -z "$(pwned)" ]] && ok "run --plot --out '$evil_dir': nothing ran" || fail "a command ran: $(pwned)"

# swarm plot on that folder, and on a folder whose name starts with '-'.
rm -f "$evil_dir"/*.png
out=$("$swarm" plot "$evil_dir" 2>&1)
rc=$?
if [[ $have_matplotlib -eq 1 ]]; then
  [[ $rc -eq 0 && -s "$evil_dir/assignment.png" ]] && ok "swarm plot on a folder with quotes" \
    || fail "swarm plot '$evil_dir': exit $rc: $out"
fi
mkdir -p "$cwd/-dash"
cp "$evil_dir/summary.json" "$evil_dir/trajectory.csv" "$cwd/-dash/"
out=$(cd "$cwd" && "$swarm" plot -- -dash 2>&1)
rc=$?
if [[ $have_matplotlib -eq 1 ]]; then
  [[ $rc -eq 0 && -s "$cwd/-dash/top_view.png" ]] && ok "swarm plot on a folder named -dash" \
    || fail "swarm plot -- -dash: exit $rc: $out"
fi
[[ -z "$(pwned)" ]] && ok "swarm plot: nothing ran" || fail "a command ran: $(pwned)"

if [[ $fails -ne 0 ]]; then
  echo "hostile_names_test: $fails failure(s)"
  exit 1
fi
echo "hostile_names_test: PASS"

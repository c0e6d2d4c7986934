#!/usr/bin/env bash
# The `swarm` command as a user meets it: exit codes, error messages that name file, line
# and key (or the option), --set, and no output files after bad input. Every check names
# the text it wants: an empty pattern is refused (it would match anything).
#   swarm_cli_test.sh SWARM_BINARY WORK_DIR
set -u
swarm=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fails=0
check() {  # check NAME EXPECTED_RC PATTERN -- COMMAND...   (PATTERN "<nothing>": no output)
  local name=$1 want=$2 pattern=$3
  shift 4
  local out rc
  if [[ -z "$pattern" ]]; then
    echo "FAIL $name: the check has no pattern (it would accept any message)"; fails=$((fails + 1)); return
  fi
  out=$("$@" 2>&1)
  rc=$?
  if [[ $rc -ne $want ]]; then
    echo "FAIL $name: exit $rc, wanted $want"; echo "$out" | head -5; fails=$((fails + 1)); return
  fi
  if [[ "$pattern" == "<nothing>" ]]; then  # the command must print nothing at all
    if [[ -n "$out" ]]; then
      echo "FAIL $name: printed something, wanted nothing"; echo "$out" | head -5; fails=$((fails + 1)); return
    fi
  elif ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL $name: output lacks /$pattern/"; echo "$out" | head -5; fails=$((fails + 1)); return
  fi
  echo "ok   $name"
}

cat >"$work/bad_phi.yaml" <<'YAML'
name: bad_phi
params:
  dt: 0.01
  phi_deg: 95
uavs:
  - {id: 1, x: 0, y: 0, z: 20}
targets:
  - {id: 1, x: 10, y: 0}
YAML
cat >"$work/unknown_key.yaml" <<'YAML'
name: unknown_key
params: {dt: 0.01, t_end: 1}
uavs:
  - {id: 1, x: 0, y: 0, z: 20, speed: 3}
targets:
  - {id: 1, x: 10, y: 0}
YAML
printf 'name: [unclosed\n' >"$work/syntax.yaml"

check validate_builtin 0 "ok" -- "$swarm" validate paper_fig5
check validate_bad_phi 2 "bad_phi.yaml:4: params.phi_deg" -- "$swarm" validate "$work/bad_phi.yaml"
check validate_unknown_key 2 "unknown_key.yaml:4: uavs\[0\]\.speed" -- "$swarm" validate "$work/unknown_key.yaml"
check validate_syntax 2 "syntax.yaml:[0-9]+" -- "$swarm" validate "$work/syntax.yaml"
check validate_missing_file 2 "no_such.yaml" -- "$swarm" validate "$work/no_such.yaml"
check set_unknown 2 "nonsense" -- "$swarm" validate paper_fig5 --set nonsense=3
check set_bad_value 2 "params.kappa" -- "$swarm" validate paper_fig5 --set kappa=abc
check set_ok 0 "ok" -- "$swarm" validate paper_fig5 --set kappa=3 --set repulsion=altitude --set D.l=100
check run_bad_scenario 2 "params.phi_deg" -- "$swarm" run "$work/bad_phi.yaml" --out "$work/out_bad" -q --in-process
if [[ -e "$work/out_bad" ]]; then echo "FAIL run_bad_scenario left $work/out_bad"; fails=$((fails + 1)); fi
check bad_every 2 "every" -- "$swarm" run paper_fig5 --every 0 --out "$work/out_every" --in-process
check unknown_option 2 "frobnicate" -- "$swarm" run --frobnicate
check no_subcommand 2 "subcommand" -- "$swarm"
# An unknown first word is named, with the subcommands there are.
check unknown_subcommand 2 "unknown subcommand 'frobnicate' \(one of: run, validate, " -- "$swarm" frobnicate
check every_negative 2 "--every" -- "$swarm" run paper_fig5 --every -1 --out "$work/out_every_neg" --in-process
check max_rate_negative 2 "--max-rate" -- "$swarm" run paper_fig5 --max-rate -1 --out "$work/out_rate_neg"
check plot_missing_dir 2 "no_such_run" -- "$swarm" plot "$work/no_such_run"
for d in out_every out_every_neg out_rate_neg no_such_run; do
  if [[ -e "$work/$d" ]]; then echo "FAIL a refused command left $work/$d"; fails=$((fails + 1)); fi
done
check run_short 0 "<nothing>" -- "$swarm" run paper_fig5 --set t_end=2 --out "$work/out_ok" -q --in-process
for f in trajectory.csv summary.json; do
  [[ -s "$work/out_ok/$f" ]] || { echo "FAIL run_short: no $f"; fails=$((fails + 1)); }
done
check progress_shown 0 "ticks/s" -- "$swarm" run paper_fig5 --set t_end=1 --out "$work/out_p" --in-process
# Emulated links cross the wire too (MODEL.md §10): a compose swarm takes a `links:` scenario.
check links_compose 0 "swarm-sim" -- "$swarm" compose range_split
# The summary prints times for people: 7.64 s, not the double's 7.640000000000001.
check summary_times 0 "converged at 7\.64 s" -- "$swarm" run paper_fig5 --out "$work/out_fig5" --in-process
summary=$("$swarm" run paper_fig5 --out "$work/out_fig5" --in-process 2>/dev/null)
if grep -qE '[0-9]\.[0-9]{7,}' <<<"$summary"; then
  echo "FAIL summary_precision: a number with more than 6 decimals"; grep -E '[0-9]\.[0-9]{7,}' <<<"$summary"
  fails=$((fails + 1))
else
  echo "ok   summary_precision"
fi

echo "$fails failed"
[[ $fails -eq 0 ]] || exit 1
rm -rf "$work"  # kept only when something failed

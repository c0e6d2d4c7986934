#!/usr/bin/env bash
# Smoke tests of tools/plot_run.py, run by CTest (tests/tools/CMakeLists.txt).
#   plot_run_smoke.sh smoke     PYTHON SWARM  OUT_DIR
#   plot_run_smoke.sh bad_input PYTHON SCRIPT WORK_DIR
# Exit 0 pass, 1 fail, 77 skip (PYTHON cannot import matplotlib).
set -u
mode=$1 python=$2

if ! "$python" -c 'import matplotlib' >/dev/null 2>&1; then
  echo "SKIP: $python cannot import matplotlib (apt-get install python3-matplotlib)"
  exit 77
fi

fail() { echo "FAIL: $*"; exit 1; }
plots=(trajectories_3d.png top_view.png min_separation.png assignment.png)

case $mode in
  smoke)
    swarm=$3 out=$4
    rm -rf "$out"
    "$swarm" run paper_fig5 --out "$out" -q --every 10 --plot --in-process
    rc=$?
    [[ $rc -eq 0 ]] || fail "swarm run --plot exited with $rc"
    for f in "${plots[@]}"; do
      [[ -s $out/$f ]] || fail "$out/$f is missing or empty"
      [[ $(head -c 4 "$out/$f" | tail -c 3) == PNG ]] || fail "$out/$f is not a PNG"
    done
    leftovers=$(find "$out" -name '*.partial')
    [[ -z $leftovers ]] || fail "temporary files left behind: $leftovers"
    echo "ok: ${plots[*]} in $out"
    ;;
  bad_input)
    script=$3 work=$4
    rm -rf "$work"
    mkdir -p "$work/empty" "$work/no_column"
    "$python" "$script" "$work/does_not_exist" >/dev/null 2>&1
    rc=$?
    [[ $rc -eq 2 ]] || fail "missing folder: exit code $rc, expected 2"
    "$python" "$script" "$work/empty" >/dev/null 2>&1
    rc=$?
    [[ $rc -eq 2 ]] || fail "empty folder: exit code $rc, expected 2"
    printf '{"scenario": "x", "collision_radius": 2.0, "footprint_spread": []}\n' \
      > "$work/no_column/summary.json"
    printf 't,id,rx,ry\n0,1,0,0\n' > "$work/no_column/trajectory.csv"
    msg=$("$python" "$script" "$work/no_column" 2>&1)
    rc=$?
    [[ $rc -eq 2 ]] || fail "missing columns: exit code $rc, expected 2"
    [[ $msg == *"missing column"* ]] || fail "missing columns: unexpected message: $msg"
    for f in "${plots[@]}"; do
      [[ ! -e $work/no_column/$f ]] || fail "$f written for bad input"
    done
    [[ -z $(find "$work" -name '*.partial') ]] || fail "temporary files left behind"
    echo "ok: bad input rejected with exit code 2"
    ;;
  *)
    fail "unknown mode $mode"
    ;;
esac

#!/usr/bin/env bash
# Smoke tests of tools/plot_run.py, run by CTest (tests/tools/CMakeLists.txt).
#   plot_run_smoke.sh smoke     PYTHON SWARM  OUT_DIR
#   plot_run_smoke.sh envelope  PYTHON SWARM  OUT_DIR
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

# check_pngs OUT FILE...: each FILE in OUT exists and is a PNG; no temporary file is left.
check_pngs() {
  local out=$1 f
  shift
  for f in "$@"; do
    [[ -s $out/$f ]] || fail "$out/$f is missing or empty"
    [[ $(head -c 4 "$out/$f" | tail -c 3) == PNG ]] || fail "$out/$f is not a PNG"
  done
  leftovers=$(find "$out" -name '*.partial')
  [[ -z $leftovers ]] || fail "temporary files left behind: $leftovers"
}

case $mode in
  smoke)
    swarm=$3 out=$4
    rm -rf "$out"
    "$swarm" run paper_fig5 --out "$out" -q --every 10 --plot --in-process
    rc=$?
    [[ $rc -eq 0 ]] || fail "swarm run --plot exited with $rc"
    check_pngs "$out" "${plots[@]}"
    [[ ! -e $out/limits.png ]] || fail "limits.png written for a scenario without limits"
    echo "ok: ${plots[*]} in $out"
    ;;
  envelope)
    # Obstacles (cylinders and a sphere; a moving cylinder) and vehicle limits: the four
    # plots with the obstacles drawn and limits.png; then a run without limits in the same
    # folder removes that limits.png.
    swarm=$3 out=$4
    rm -rf "$out"
    for scenario in obstacles_static:6 obstacles_moving:1; do
      name=${scenario%%:*} n=${scenario##*:}
      msg=$("$swarm" run "$name" --out "$out/$name" -q --every 10 --plot --in-process 2>&1)
      rc=$?
      [[ $rc -eq 0 ]] || fail "$name: swarm run --plot exited with $rc: $msg"
      check_pngs "$out/$name" "${plots[@]}" limits.png
      [[ $msg == *"limits.png"* ]] || fail "$name: limits.png not reported: $msg"
      [[ $msg == *"; $n obstacle"*" drawn"* ]] || fail "$name: expected $n obstacle(s) drawn: $msg"
      # The replay page carries m and J: limits.png must not fall back to m = J = 1.
      [[ $msg != *"assumed"* ]] || fail "$name: m and J not read from replay.html: $msg"
    done
    [[ $msg == *"(1 moving)"* ]] || fail "obstacles_moving: the moving cylinder not reported: $msg"
    "$swarm" run paper_fig5 --out "$out/obstacles_moving" -q --every 10 --plot --in-process \
      >/dev/null 2>&1 || fail "paper_fig5 into the obstacles_moving folder failed"
    check_pngs "$out/obstacles_moving" "${plots[@]}"
    [[ ! -e $out/obstacles_moving/limits.png ]] \
      || fail "a limits.png of the earlier run survived a run without limits"
    # Per-UAV limits (envelope.uav_limits): limits.png draws each UAV's own bounds too.
    msg=$("$swarm" run mixed_limits --set t_end=20 --out "$out/mixed_limits" -q --every 10 \
      --plot --in-process 2>&1) || fail "mixed_limits --plot failed: $msg"
    check_pngs "$out/mixed_limits" "${plots[@]}" limits.png
    # Without the page limits.png is still drawn, and says it assumed m = J = 1.
    msg=$("$swarm" run local_minimum --out "$out/no_page" -q --every 10 --no-replay --plot \
      --in-process 2>&1) || fail "local_minimum --no-replay --plot failed: $msg"
    check_pngs "$out/no_page" "${plots[@]}" limits.png
    [[ $msg == *"m = J = 1 assumed"* ]] || fail "--no-replay: the assumption not reported: $msg"
    echo "ok: obstacles drawn, limits.png only with limits (per-UAV bounds too), a stale limits.png removed"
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
    # A malformed summary.json envelope (an obstacle of an unknown shape).
    mkdir -p "$work/bad_obstacle"
    printf '%s\n' '{"scenario": "x", "collision_radius": 2.0, "footprint_spread": [],' \
      '"envelope": {"obstacles": [{"id": 1, "shape": "cone", "x": 0, "y": 0}]}}' \
      > "$work/bad_obstacle/summary.json"
    printf 't,id,rx,ry,theta,v,omega,rz,vz,gamma_x,gamma_y,ref_x,ref_y,ref_z,assigned\n' \
      > "$work/bad_obstacle/trajectory.csv"
    printf '0,1,0,0,0,1,0,20,0,1,0,5,0,0,0\n' >> "$work/bad_obstacle/trajectory.csv"
    msg=$("$python" "$script" "$work/bad_obstacle" 2>&1)
    rc=$?
    [[ $rc -eq 2 ]] || fail "bad obstacle: exit code $rc, expected 2 ($msg)"
    [[ $msg == *"obstacles[0]"*"shape"* ]] || fail "bad obstacle: unexpected message: $msg"
    [[ -z $(find "$work/bad_obstacle" -name '*.png') ]] || fail "PNG written for a bad obstacle"
    [[ -z $(find "$work" -name '*.partial') ]] || fail "temporary files left behind"
    echo "ok: bad input rejected with exit code 2"
    ;;
  *)
    fail "unknown mode $mode"
    ;;
esac

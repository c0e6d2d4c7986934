#!/usr/bin/env python3
"""Convergence time against v_max (issue 15): runs a limited scenario in process once per
v_max and prints, per value, the latest and the median UAV convergence time, the largest
speed seen and the faults. MODEL.md §11.2 predicts a cruise at 0.8 v_max.

    python3 tools/sweep_vmax.py --swarm build/swarm                 # far_targets
    python3 tools/sweep_vmax.py --swarm build/swarm --vmax 10 20 40 --scenario far_targets
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile


def run(swarm, scenario, vmax, t_end, out):
    cmd = [swarm, "run", "--in-process", "-q", "--no-replay", "--every", "100", "--out", out,
           scenario, "--set", f"limits.v_max={vmax}", "--set", f"t_end={t_end}"]
    subprocess.run(cmd, check=True)
    with open(f"{out}/summary.json") as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--swarm", default="build/swarm")
    ap.add_argument("--scenario", default="far_targets")
    ap.add_argument("--vmax", type=float, nargs="+", default=[10, 15, 20, 25, 30, 40])
    ap.add_argument("--t-end", type=float, default=400.0)
    args = ap.parse_args()
    print("| v_max [m/s] | converged | latest convergence [s] | median [s] | max v [m/s] | faults |")
    print("|---:|---:|---:|---:|---:|---:|")
    for vmax in args.vmax:
        with tempfile.TemporaryDirectory() as out:
            s = run(args.swarm, args.scenario, vmax, args.t_end, out)
        times = [u["convergence_time"] for u in s["uavs"] if u["convergence_time"] is not None]
        faults = sum(1 for u in s["uavs"] if u["status"] != "active")
        latest = f"{max(times):.1f}" if len(times) == len(s["uavs"]) else "—"
        median = f"{statistics.median(times):.1f}" if times else "—"
        vmax_seen = s["envelope"]["limits"]["v"]["max"]
        print(f"| {vmax:g} | {len(times)}/{len(s['uavs'])} | {latest} | {median} | {vmax_seen:.2f} | {faults} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

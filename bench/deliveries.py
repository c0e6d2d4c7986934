#!/usr/bin/python3
"""Samples delivered per tick, per topic, as the swarm grows (BENCHMARKS.md "Deliveries").

For each N it writes a lattice scenario (UAVs SPACING m apart, all flying the same heading at
the same speed, so the neighbour structure stays that of the lattice for the short run), runs
it distributed in lockstep with `swarm run`, and reads what every agent says it received at
the end of its log:

    [agent 7] received: tick infos T, states S, rows R, poses P (+X replayed); poses needed Q;
              pose recipient changes C

Deliveries per tick of a topic = (sum over agents) / ticks. "Poses needed" is what the
agents' pose-peer tests asked for (sum over agents and ticks of k_i): the measured pose
deliveries are compared with it (= N k on average), and the growth exponent
d log(deliveries) / d log N is fitted between the smallest and the largest N.

Usage: bench/deliveries.py [--swarm build/swarm] [--sizes 4,9,16,36,64] [--spacing 15]
                           [--ticks 50] [--domain 60] [--out out/deliveries]
Exit status: 0 when every run completed and every agent's counts were found, 1 otherwise.
"""

import argparse
import json
import math
import pathlib
import re
import subprocess
import sys

RECEIVED = re.compile(
    r"\[agent (\d+)\] received: tick infos (\d+), states (\d+), rows (\d+), "
    r"poses (\d+) \(\+(\d+) replayed\); poses needed (\d+); pose recipient changes (\d+)")


def lattice_scenario(n, spacing, ticks):
    side = math.ceil(math.sqrt(n))
    uavs = []
    for i in range(n):
        row, col = divmod(i, side)
        uavs.append({"id": i + 1, "x": (col - (side - 1) / 2) * spacing,
                     "y": (row - (side - 1) / 2) * spacing, "z": 20.0, "theta_deg": 0.0,
                     "v": 10.0})
    return {
        "name": f"lattice_{n}",
        "description": f"{n} UAVs on a {spacing} m lattice (deliveries benchmark)",
        # The shipped scenarios' repulsion (rs = 3 m: pose peers within 9 rs + 2 c z = 30.5 m).
        "params": {"dt": 0.01, "t_end": ticks * 0.01, "repulsion": "gaussian3d", "kappa": 2.0,
                   "rs": 3.0, "psi": [1.0, 1.0, 1.0], "S": 3.0,
                   "D": {"l": 1000.0, "w": 1000.0}},
        "uavs": uavs,
        # Targets inside the lattice: tracking errors stay within its size (a target 1 km
        # away makes the paper's linear law run away, docs/faults.md "Vehicle faults").
        "targets": [{"id": 1, "x": spacing / 2, "y": 0.0}, {"id": 2, "x": -spacing / 2, "y": 0.0}],
    }


def run_one(args, n, domain):
    out = pathlib.Path(args.out) / f"n{n}"
    out.mkdir(parents=True, exist_ok=True)
    scen = out / "scenario.json"
    scen.write_text(json.dumps(lattice_scenario(n, args.spacing, args.ticks)))
    run_dir = out / "run"
    cmd = [args.swarm, "run", str(scen), "--out", str(run_dir), "--domain", str(domain),
           "--quiet", "--join-timeout", "120"]
    try:
        proc = subprocess.run(cmd, timeout=args.timeout, capture_output=True, text=True)
    except subprocess.TimeoutExpired:
        print(f"N = {n}: swarm run timed out after {args.timeout} s", file=sys.stderr)
        return None
    if proc.returncode != 0:
        print(f"N = {n}: swarm run exited {proc.returncode}:\n{proc.stderr}", file=sys.stderr)
        return None
    summary = json.loads((run_dir / "summary.json").read_text())
    ticks = summary["ticks"] if "ticks" in summary else args.ticks
    totals = dict(tick_infos=0, states=0, rows=0, poses=0, replayed=0, needed=0, changes=0)
    found = set()
    for log in sorted((run_dir / "logs").glob("agent_*.log")):
        m = None
        for m in RECEIVED.finditer(log.read_text()):
            pass
        if m is None:
            continue
        found.add(int(m.group(1)))
        for key, g in zip(totals, range(2, 9)):
            totals[key] += int(m.group(g))
    if len(found) != n:
        print(f"N = {n}: counts found for {len(found)} of {n} agents", file=sys.stderr)
        return None
    return dict(n=n, ticks=ticks, losses=len(summary["distributed"]["losses"]), **totals)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--swarm", default="build/swarm")
    ap.add_argument("--sizes", default="4,9,16,36,64")
    ap.add_argument("--spacing", type=float, default=15.0)
    ap.add_argument("--ticks", type=int, default=50)
    ap.add_argument("--domain", type=int, default=60)
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--out", default="out/deliveries")
    args = ap.parse_args()
    try:
        sizes = [int(s) for s in args.sizes.split(",")]
    except ValueError:
        ap.error(f"--sizes must be comma-separated integers, got {args.sizes!r}")
    if any(s < 1 for s in sizes) or args.ticks < 1 or args.spacing <= 0:
        ap.error("--sizes, --ticks and --spacing must be positive")
    if not 0 <= args.domain <= 231 - len(sizes):
        ap.error("--domain must leave room for one domain per size (<= 231)")

    rows = []
    for i, n in enumerate(sizes):
        r = run_one(args, n, args.domain + i)
        if r is None:
            return 1
        rows.append(r)

    print(f"lattice spacing {args.spacing} m, {args.ticks} ticks, lockstep; deliveries per tick "
          "(sum over agents / ticks)")
    print("| N | TickInfo | UavState | TargetDistances | N(N-1) | Pose | Pose needed | "
          "k = needed / N | Pose (+replayed) / needed | recipient changes | losses |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        t = r["ticks"]
        ratio = (r["poses"] + r["replayed"]) / r["needed"] if r["needed"] else float("nan")
        print(f"| {r['n']} | {r['tick_infos'] / t:.1f} | {r['states'] / t:.1f} | "
              f"{r['rows'] / t:.1f} | {r['n'] * (r['n'] - 1)} | {r['poses'] / t:.1f} | "
              f"{r['needed'] / t:.1f} | {r['needed'] / t / r['n']:.2f} | {ratio:.2f} | "
              f"{r['changes']} | {r['losses']} |")
    if len(rows) >= 2:
        a, b = rows[0], rows[-1]
        for key in ("rows", "poses", "needed"):
            if a[key] > 0 and b[key] > 0:
                slope = (math.log(b[key] / b["ticks"]) - math.log(a[key] / a["ticks"])) / (
                    math.log(b["n"]) - math.log(a["n"]))
                print(f"growth exponent of {key} per tick, N = {a['n']} -> {b['n']}: {slope:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Runs under datagram loss, side by side with the lossless run (BENCHMARKS.md "Loss").

Each run is `swarm run SCENARIO --mode MODE` inside tests/network/loss_netns.sh PCT: a private
network namespace whose nftables drop PCT % of the UDP datagrams received, at random and
silently (needs root and nft; exit 77 when not available). Per run it reads summary.json and
the namespace's datagram count and prints one markdown table:

  realtime: missed-control fraction, vehicle faults, collision, targets held within 1 m at
            the end, the largest final error of a target's holder, datagrams per tick;
  lockstep: ticks/s, the tick loop's wall time as a multiple of the lossless run's,
            trajectory.csv byte-identical to the lossless run's, datagrams per tick.

Usage: bench/loss.py SCENARIO [--mode realtime|lockstep] [--losses 0,5,10,20] [--t-end S]
                     [--set KEY=VALUE ...] [--swarm build/swarm] [--out out/loss]
                     [--domain 60] [--timeout S]
Run it on an otherwise idle machine: realtime figures depend on the load.
Exit status: 0 when every run completed, 1 otherwise, 77 when the namespace is unavailable.
"""

import argparse
import json
import pathlib
import re
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
NETNS = HERE.parent / "tests" / "network" / "loss_netns.sh"
COUNTS = re.compile(r"loss_netns: udp datagrams received (\d+), dropped (\d+)")
HOLD_M = 1.0  # [m] a target is held when a UAV assigned to it ends within this of it


def run_one(args, pct):
    out = pathlib.Path(args.out) / f"{args.mode}_{pct}"
    cmd = [str(NETNS), str(pct), args.swarm, "run", args.scenario, "--mode", args.mode,
           "--out", str(out), "--quiet", "--domain", str(args.domain), "--no-replay"]
    if args.t_end:
        cmd += ["--set", f"t_end={args.t_end}"]
    for kv in args.set:
        cmd += ["--set", kv]
    try:
        proc = subprocess.run(cmd, timeout=args.timeout, capture_output=True, text=True)
    except subprocess.TimeoutExpired:
        print(f"{pct} %: timed out after {args.timeout} s", file=sys.stderr)
        return None
    if proc.returncode == 77:
        print(proc.stderr.strip(), file=sys.stderr)
        sys.exit(77)
    m = COUNTS.search(proc.stderr)
    if proc.returncode != 0 or m is None:
        print(f"{pct} %: swarm run exited {proc.returncode}:\n{proc.stderr[-2000:]}", file=sys.stderr)
        return None
    s = json.loads((out / "summary.json").read_text())
    return {"pct": pct, "summary": s, "received": int(m.group(1)), "dropped": int(m.group(2)),
            "trajectory": (out / "trajectory.csv").read_bytes()}


def targets_held(s):
    """(targets held within HOLD_M, number of targets, largest final error of a holder)."""
    best = {}
    for u in s["uavs"]:
        t = u.get("final_assignment", -1)
        if t is None or t < 0 or u.get("status") != "active":
            continue
        best[t] = min(best.get(t, float("inf")), u["final_error_xy"])
    n_targets = sum(1 for f in s.get("footprint_spread", []) if f.get("target", -1) >= 0)
    n_targets = max(n_targets, len(best))
    held = sum(1 for e in best.values() if e <= HOLD_M)
    worst = max(best.values()) if best else float("nan")
    return held, n_targets, worst


def faults(s):
    return sum(1 for u in s["uavs"] if u.get("status") != "active")


def failsafe_events(s):
    return sum(1 for e in s.get("events", []) if e.get("event") == "failsafe_entered")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--mode", choices=["realtime", "lockstep"], default="realtime")
    ap.add_argument("--losses", default="0,5,10,20")
    ap.add_argument("--t-end", type=float, default=0.0, help="[s] overrides params.t_end")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scenario parameter for every run (swarm run --set), repeatable")
    ap.add_argument("--swarm", default="build/swarm")
    ap.add_argument("--out", default="out/loss")
    ap.add_argument("--domain", type=int, default=60)
    ap.add_argument("--timeout", type=float, default=600.0)
    args = ap.parse_args()
    losses = [int(x) for x in args.losses.split(",")]
    if 0 not in losses:
        losses = [0] + losses
    runs = {}
    ok = True
    for pct in losses:
        r = run_one(args, pct)
        ok = ok and r is not None
        if r is not None:
            runs[pct] = r
    if 0 not in runs:
        return 1
    base = runs[0]
    name = base["summary"].get("scenario", args.scenario)
    print(f"\n{name}, {args.mode}, {base['summary']['ticks']} ticks, {len(base['summary']['uavs'])} UAVs\n")
    if args.mode == "realtime":
        print("| loss | missed controls | failsafe entries | faults | collision | targets held (1 m) "
              "| largest holder error [m] | incomplete tables | datagrams/tick |")
        print("|---|---|---|---|---|---|---|---|---|")
    else:
        print("| loss | ticks/s | tick loop vs lossless | trajectory = lossless | datagrams/tick |")
        print("|---|---|---|---|---|")
    for pct in losses:
        if pct not in runs:
            print(f"| {pct} % | run failed | | | |")
            continue
        r = runs[pct]
        s = r["summary"]
        d = s["distributed"]
        per_tick = r["received"] / s["ticks"]
        if args.mode == "realtime":
            held, n, worst = targets_held(s)
            tables = d.get("tables", {})
            inc = tables.get("incomplete_table_decisions")
            dec = tables.get("decisions")
            inc_text = f"{inc / dec:.1%}" if inc is not None and dec else "n/a"
            print(f"| {pct} % | {d['missed_fraction']:.1%} | {failsafe_events(s)} | {faults(s)} | "
                  f"{'yes' if s['collision'] else 'no'} | {held} / {n} | {worst:.3g} | {inc_text} | "
                  f"{per_tick:.0f} |")
        else:
            same = r["trajectory"] == base["trajectory"]
            ratio = d["wall_s"] / base["summary"]["distributed"]["wall_s"]
            print(f"| {pct} % | {d['ticks_per_s']:.1f} | {ratio:.1f}x | {'yes' if same else 'NO'} | "
                  f"{per_tick:.0f} |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

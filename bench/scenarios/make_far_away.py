#!/usr/bin/env python3
"""Writes the far-away swarm of issue 15 (not a builtin: 10,000 UAVs is ~1.3 MB of YAML).

N UAVs (default 10,000) on rings 300-3,000 m around four targets at the origin, 30 m apart
along each ring and 90 m between rings, headings drawn with a fixed seed, 20 m altitude,
10 m/s. With --limits the vehicle limits of scenarios/far_targets.yaml are added.

    python3 bench/scenarios/make_far_away.py --limits > /tmp/far_away_limited.yaml
    python3 bench/scenarios/make_far_away.py > /tmp/far_away.yaml
"""
import argparse
import math
import random

LIMITS = """  limits: {v_min: 0.0, v_max: 25.0, omega_max: 1.0, vz_max: 5.0,
           u1_max: 8.0, u2_max: 2.0, u3_max: 5.0}
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--limits", action="store_true")
    args = ap.parse_args()
    rng = random.Random(15)
    name = "far_away_limited" if args.limits else "far_away"
    out = [f"name: {name}",
           f"description: {args.n} UAVs 300-3000 m from four targets (bench/scenarios/make_far_away.py)",
           "params:",
           "  repulsion: gaussian3d",
           "  psi_mode: antisymmetric",
           f"  t_end: {args.t_end}",
           "  D: {l: 40.0, w: 40.0}"]
    if args.limits:
        out.append(LIMITS.rstrip("\n"))
    out.append("uavs:")
    uid, r = 0, 300.0
    while uid < args.n and r <= 3000.0:
        count = int(2 * math.pi * r / 30.0)
        for i in range(count):
            if uid >= args.n:
                break
            a = 2 * math.pi * i / count
            uid += 1
            out.append(f"  - {{id: {uid}, x: {r * math.cos(a):.3f}, y: {r * math.sin(a):.3f}, z: 20.0, "
                       f"theta_deg: {rng.uniform(-180, 180):.2f}, v: 10.0}}")
        r += 90.0
    out.append("targets:")
    for i, (x, y) in enumerate([(-10, -10), (10, -10), (-10, 10), (10, 10)], 1):
        out.append(f"  - {{id: {i}, x: {x}.0, y: {y}.0}}")
    print("\n".join(out))


if __name__ == "__main__":
    main()

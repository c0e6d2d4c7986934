#!/usr/bin/env python3
"""Writes the benchmark scenarios lattice_<N>.yaml (bench/scenarios/, not embedded).

N UAVs on a lattice of COLS columns, 20 m apart, all at 20 m altitude flying east at 10 m/s;
four static targets 300 m ahead. Repulsion reach = cut-off 9 rs (27 m) + Li + Lj (2 x 1.75 m)
= 30.5 m: each UAV's pose peers are its 8 surrounding lattice cells (diagonal 28.3 m < 30.5 m
< 40 m), which `bare_pattern --pose-peers grid:COLS` reproduces. Over the <= 3 s of sim time the
UAVs move <= 30 m east. Caveat, measured: the lattice does not stay a lattice — the UAVs
converge, and at N = 30 agent 1's pose peers grow from 3 to 14 over the 201 ticks, so the
grid fan-out of the bare pattern underestimates the poses of the lockstep run from N = 30 on.

    python3 bench/scenarios/make_lattice.py      # rewrites the files next to this script
"""
import os

SPACING = 20.0   # [m]
T_END = {3: 3.0, 10: 3.0, 30: 2.0, 60: 0.5, 100: 0.5}  # [s] 301 / 301 / 201 / 51 ticks
COLS = {3: 3, 10: 5, 30: 6, 60: 10, 100: 10}

HEADER = """# Benchmark scenario (bench/scenarios/make_lattice.py; not a builtin): {n} UAVs on a
# {cols}-column lattice {sp:.0f} m apart, flying east at 10 m/s, four static targets 300 m
# ahead. Each UAV's pose peers are its 8 lattice neighbours (reach 30.5 m): the pattern of
# `bare_pattern --pose-peers grid:{cols}`. t_end = {t} s ({ticks} ticks of dt = 0.01 s).
name: lattice_{n}
description: >-
  Benchmark: {n} UAVs on a {cols}-column lattice {sp:.0f} m apart flying east, four static
  targets 300 m ahead; the neighbour density of the distributed benchmarks (growing as the
  UAVs converge).

params:
  repulsion: gaussian3d
  kappa: 2.0            # [1/s^2]
  rs: 3.0               # [m] cut-off 9 rs = 27 m
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  dt: 0.01              # [s]
  t_end: {t}            # [s]
  altitude: 20.0        # [m]
  D: {{l: 1000.0, w: 1000.0}}  # [m] holds every UAV and target: greedy assignment for all

uavs:
"""


def uav_lines(n, cols):
    """The `uavs:` entries: ids 1..n on a `cols`-column lattice SPACING apart, flying east."""
    lines = []
    for i in range(n):
        r, c = divmod(i, cols)
        lines.append(
            "  - {{id: {id}, x: {x:.1f}, y: {y:.1f}, z: 20.0, theta_deg: 0.0, v: 10.0}}\n".format(
                id=i + 1, x=c * SPACING, y=r * SPACING))
    return lines


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for n, cols in COLS.items():
        t = T_END[n]
        ticks = int(round(t / 0.01)) + 1
        lines = [HEADER.format(n=n, cols=cols, sp=SPACING, t=t, ticks=ticks)]
        lines += uav_lines(n, cols)
        lines.append("\ntargets:\n")
        cy = (n - 1) // cols * SPACING / 2
        for j, dy in enumerate((-60.0, -20.0, 20.0, 60.0)):
            lines.append("  - {{id: {id}, x: 300.0, y: {y:.1f}, motion: {{type: static}}}}\n".format(
                id=j + 1, y=cy + dy))
        with open(os.path.join(here, "lattice_%d.yaml" % n), "w") as f:
            f.write("".join(lines))


if __name__ == "__main__":
    main()

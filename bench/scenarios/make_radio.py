#!/usr/bin/env python3
"""Writes the radio benchmark scenarios radio_<N>.yaml (bench/scenarios/, not embedded):
the loss benchmark's scenes (BENCHMARKS.md "Loss", bench/loss.py).

N UAVs on a COLS-column lattice 20 m apart at 20 m altitude, flying east at 10 m/s, inside
vehicle limits (MODEL.md §11), and N static targets on a lattice 40 m apart 300 m ahead: one
target per UAV, so the greedy assignment gives every UAV its own and none crowds the centroid
(lattice_30's 26 unassigned UAVs collide at the centroid in process, t ~ 16 s, with or without
loss: no scene to judge a wire by). Repulsion kappa = 20, rs = 4 (the paper's
2 and 3 let crossing UAVs collide in process); holders end 40 m apart, beyond its reach.
t_end = 40 s; dt 0.01 s at N = 10, 0.05 s at N = 30.

    python3 bench/scenarios/make_radio.py      # rewrites the files next to this script
"""
import os

from make_lattice import SPACING, uav_lines  # the UAV lattice, 20 m apart

TARGET_SPACING = 40.0  # [m] target lattice
COLS = {10: 5, 30: 6}
# [s] 100 Hz at N = 10; 20 Hz at N = 30, where 31 processes on 2 cores cannot keep 100 Hz in
# realtime even without loss (BENCHMARKS.md "Loss")
DT = {10: 0.01, 30: 0.05}
T_END = 40.0           # [s]

HEADER = """# Benchmark scenario (bench/scenarios/make_radio.py; not a builtin): {n} UAVs on a
# {cols}-column lattice 20 m apart flying east at 10 m/s inside vehicle limits, and {n} static
# targets on a lattice 40 m apart 300 m ahead: one target per UAV. The scene of the loss
# benchmark (BENCHMARKS.md "Loss"). t_end = {t} s ({ticks} ticks of dt = {dt} s).
name: radio_{n}
description: >-
  Benchmark: {n} UAVs on a lattice flying east inside vehicle limits to {n} static targets
  300 m ahead, one each; the loss benchmark's scene.

params:
  repulsion: gaussian3d
  kappa: 20.0           # [1/s^2] the paper's 2 and rs 3 let crossing UAVs collide in process
  rs: 4.0               # [m] cut-off 9 rs = 36 m
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  dt: {dt}              # [s]
  t_end: {t}            # [s]
  altitude: 20.0        # [m]
  D: {{l: 2000.0, w: 2000.0}}  # [m] holds every UAV and target: greedy assignment for all
  limits: {{v_min: 0.0, v_max: 25.0, omega_max: 1.5, vz_max: 5.0, u1_max: 10.0, u2_max: 5.0, u3_max: 5.0}}

uavs:
"""


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for n, cols in COLS.items():
        ticks = int(round(T_END / DT[n])) + 1
        lines = [HEADER.format(n=n, cols=cols, t=T_END, ticks=ticks, dt=DT[n])]
        lines += uav_lines(n, cols)
        lines.append("\ntargets:\n")
        rows = (n + cols - 1) // cols
        cy = (rows - 1) * SPACING / 2  # the UAV lattice's centre line
        for j in range(n):
            r, c = divmod(j, cols)
            y = cy + (r - (rows - 1) / 2) * TARGET_SPACING
            lines.append("  - {{id: {id}, x: {x:.1f}, y: {y:.1f}, motion: {{type: static}}}}\n".format(
                id=j + 1, x=300.0 + c * TARGET_SPACING, y=y))
        with open(os.path.join(here, "radio_%d.yaml" % n), "w") as f:
            f.write("".join(lines))


if __name__ == "__main__":
    main()

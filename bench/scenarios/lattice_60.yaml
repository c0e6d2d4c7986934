# Benchmark scenario (bench/scenarios/make_lattice.py; not a builtin): 60 UAVs on a
# 10-column lattice 20 m apart, flying east at 10 m/s, four static targets 300 m
# ahead. Each UAV's pose peers are its 8 lattice neighbours (reach 30.5 m): the pattern of
# `bare_pattern --pose-peers grid:10`. t_end = 0.5 s (51 ticks of dt = 0.01 s).
name: lattice_60
description: >-
  Benchmark: 60 UAVs on a 10-column lattice 20 m apart flying east, four static
  targets 300 m ahead; the neighbour density of the distributed benchmarks (growing as the
  UAVs converge).

params:
  repulsion: gaussian3d
  kappa: 2.0            # [1/s^2]
  rs: 3.0               # [m] cut-off 9 rs = 27 m
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  dt: 0.01              # [s]
  t_end: 0.5            # [s]
  altitude: 20.0        # [m]
  D: {l: 1000.0, w: 1000.0}  # [m] holds every UAV and target: greedy assignment for all

uavs:
  - {id: 1, x: 0.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 2, x: 20.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 3, x: 40.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 4, x: 60.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 5, x: 80.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 6, x: 100.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 7, x: 120.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 8, x: 140.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 9, x: 160.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 10, x: 180.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 11, x: 0.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 12, x: 20.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 13, x: 40.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 14, x: 60.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 15, x: 80.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 16, x: 100.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 17, x: 120.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 18, x: 140.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 19, x: 160.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 20, x: 180.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 21, x: 0.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 22, x: 20.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 23, x: 40.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 24, x: 60.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 25, x: 80.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 26, x: 100.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 27, x: 120.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 28, x: 140.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 29, x: 160.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 30, x: 180.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 31, x: 0.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 32, x: 20.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 33, x: 40.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 34, x: 60.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 35, x: 80.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 36, x: 100.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 37, x: 120.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 38, x: 140.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 39, x: 160.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 40, x: 180.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 41, x: 0.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 42, x: 20.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 43, x: 40.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 44, x: 60.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 45, x: 80.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 46, x: 100.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 47, x: 120.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 48, x: 140.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 49, x: 160.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 50, x: 180.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 51, x: 0.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 52, x: 20.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 53, x: 40.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 54, x: 60.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 55, x: 80.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 56, x: 100.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 57, x: 120.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 58, x: 140.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 59, x: 160.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 60, x: 180.0, y: 100.0, z: 20.0, theta_deg: 0.0, v: 10.0}

targets:
  - {id: 1, x: 300.0, y: -10.0, motion: {type: static}}
  - {id: 2, x: 300.0, y: 30.0, motion: {type: static}}
  - {id: 3, x: 300.0, y: 70.0, motion: {type: static}}
  - {id: 4, x: 300.0, y: 110.0, motion: {type: static}}

# Benchmark scenario (bench/scenarios/make_lattice.py; not a builtin): 30 UAVs on a
# 6-column lattice 20 m apart, flying east at 10 m/s, four static targets 300 m
# ahead. Each UAV's pose peers are its 8 lattice neighbours (reach 30.5 m): the pattern of
# `bare_pattern --pose-peers grid:6`. t_end = 2.0 s (201 ticks of dt = 0.01 s).
name: lattice_30
description: >-
  Benchmark: 30 UAVs on a 6-column lattice 20 m apart flying east, four static
  targets 300 m ahead; the neighbour density of the distributed benchmarks (growing as the
  UAVs converge).

params:
  repulsion: gaussian3d
  kappa: 2.0            # [1/s^2]
  rs: 3.0               # [m] cut-off 9 rs = 27 m
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  dt: 0.01              # [s]
  t_end: 2.0            # [s]
  altitude: 20.0        # [m]
  D: {l: 1000.0, w: 1000.0}  # [m] holds every UAV and target: greedy assignment for all

uavs:
  - {id: 1, x: 0.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 2, x: 20.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 3, x: 40.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 4, x: 60.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 5, x: 80.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 6, x: 100.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 7, x: 0.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 8, x: 20.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 9, x: 40.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 10, x: 60.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 11, x: 80.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 12, x: 100.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 13, x: 0.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 14, x: 20.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 15, x: 40.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 16, x: 60.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 17, x: 80.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 18, x: 100.0, y: 40.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 19, x: 0.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 20, x: 20.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 21, x: 40.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 22, x: 60.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 23, x: 80.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 24, x: 100.0, y: 60.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 25, x: 0.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 26, x: 20.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 27, x: 40.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 28, x: 60.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 29, x: 80.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 30, x: 100.0, y: 80.0, z: 20.0, theta_deg: 0.0, v: 10.0}

targets:
  - {id: 1, x: 300.0, y: -20.0, motion: {type: static}}
  - {id: 2, x: 300.0, y: 20.0, motion: {type: static}}
  - {id: 3, x: 300.0, y: 60.0, motion: {type: static}}
  - {id: 4, x: 300.0, y: 100.0, motion: {type: static}}

# Benchmark scenario (bench/scenarios/make_lattice.py; not a builtin): 10 UAVs on a
# 5-column lattice 20 m apart, flying east at 10 m/s, four static targets 300 m
# ahead. Each UAV's pose peers are its 8 lattice neighbours (reach 30.5 m): the pattern of
# `bare_pattern --pose-peers grid:5`. t_end = 3.0 s (301 ticks of dt = 0.01 s).
name: lattice_10
description: >-
  Benchmark: 10 UAVs on a 5-column lattice 20 m apart flying east, four static
  targets 300 m ahead; the neighbour density of the distributed benchmarks (growing as the
  UAVs converge).

params:
  repulsion: gaussian3d
  kappa: 2.0            # [1/s^2]
  rs: 3.0               # [m] cut-off 9 rs = 27 m
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  dt: 0.01              # [s]
  t_end: 3.0            # [s]
  altitude: 20.0        # [m]
  D: {l: 1000.0, w: 1000.0}  # [m] holds every UAV and target: greedy assignment for all

uavs:
  - {id: 1, x: 0.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 2, x: 20.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 3, x: 40.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 4, x: 60.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 5, x: 80.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 6, x: 0.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 7, x: 20.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 8, x: 40.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 9, x: 60.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}
  - {id: 10, x: 80.0, y: 20.0, z: 20.0, theta_deg: 0.0, v: 10.0}

targets:
  - {id: 1, x: 300.0, y: -50.0, motion: {type: static}}
  - {id: 2, x: 300.0, y: -10.0, motion: {type: static}}
  - {id: 3, x: 300.0, y: 30.0, motion: {type: static}}
  - {id: 4, x: 300.0, y: 70.0, motion: {type: static}}

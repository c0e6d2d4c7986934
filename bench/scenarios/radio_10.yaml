# Benchmark scenario (bench/scenarios/make_radio.py; not a builtin): 10 UAVs on a
# 5-column lattice 20 m apart flying east at 10 m/s inside vehicle limits, and 10 static
# targets on a lattice 40 m apart 300 m ahead: one target per UAV. The scene of the loss
# benchmark (BENCHMARKS.md "Loss"). t_end = 40.0 s (4001 ticks of dt = 0.01 s).
name: radio_10
description: >-
  Benchmark: 10 UAVs on a lattice flying east inside vehicle limits to 10 static targets
  300 m ahead, one each; the loss benchmark's scene.

params:
  repulsion: gaussian3d
  kappa: 20.0           # [1/s^2] the paper's 2 and rs 3 let crossing UAVs collide in process
  rs: 4.0               # [m] cut-off 9 rs = 36 m
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  dt: 0.01              # [s]
  t_end: 40.0            # [s]
  altitude: 20.0        # [m]
  D: {l: 2000.0, w: 2000.0}  # [m] holds every UAV and target: greedy assignment for all
  limits: {v_min: 0.0, v_max: 25.0, omega_max: 1.5, vz_max: 5.0, u1_max: 10.0, u2_max: 5.0, u3_max: 5.0}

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
  - {id: 1, x: 300.0, y: -10.0, motion: {type: static}}
  - {id: 2, x: 340.0, y: -10.0, motion: {type: static}}
  - {id: 3, x: 380.0, y: -10.0, motion: {type: static}}
  - {id: 4, x: 420.0, y: -10.0, motion: {type: static}}
  - {id: 5, x: 460.0, y: -10.0, motion: {type: static}}
  - {id: 6, x: 300.0, y: 30.0, motion: {type: static}}
  - {id: 7, x: 340.0, y: 30.0, motion: {type: static}}
  - {id: 8, x: 380.0, y: 30.0, motion: {type: static}}
  - {id: 9, x: 420.0, y: 30.0, motion: {type: static}}
  - {id: 10, x: 460.0, y: 30.0, motion: {type: static}}

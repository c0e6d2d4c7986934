# Benchmark scenario (bench/scenarios/make_radio.py; not a builtin): 30 UAVs on a
# 6-column lattice 20 m apart flying east at 10 m/s inside vehicle limits, and 30 static
# targets on a lattice 40 m apart 300 m ahead: one target per UAV. The scene of the loss
# benchmark (BENCHMARKS.md "Loss"). t_end = 40.0 s (801 ticks of dt = 0.05 s).
name: radio_30
description: >-
  Benchmark: 30 UAVs on a lattice flying east inside vehicle limits to 30 static targets
  300 m ahead, one each; the loss benchmark's scene.

params:
  repulsion: gaussian3d
  kappa: 20.0           # [1/s^2] the paper's 2 and rs 3 let crossing UAVs collide in process
  rs: 4.0               # [m] cut-off 9 rs = 36 m
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  dt: 0.05              # [s]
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
  - {id: 1, x: 300.0, y: -40.0, motion: {type: static}}
  - {id: 2, x: 340.0, y: -40.0, motion: {type: static}}
  - {id: 3, x: 380.0, y: -40.0, motion: {type: static}}
  - {id: 4, x: 420.0, y: -40.0, motion: {type: static}}
  - {id: 5, x: 460.0, y: -40.0, motion: {type: static}}
  - {id: 6, x: 500.0, y: -40.0, motion: {type: static}}
  - {id: 7, x: 300.0, y: 0.0, motion: {type: static}}
  - {id: 8, x: 340.0, y: 0.0, motion: {type: static}}
  - {id: 9, x: 380.0, y: 0.0, motion: {type: static}}
  - {id: 10, x: 420.0, y: 0.0, motion: {type: static}}
  - {id: 11, x: 460.0, y: 0.0, motion: {type: static}}
  - {id: 12, x: 500.0, y: 0.0, motion: {type: static}}
  - {id: 13, x: 300.0, y: 40.0, motion: {type: static}}
  - {id: 14, x: 340.0, y: 40.0, motion: {type: static}}
  - {id: 15, x: 380.0, y: 40.0, motion: {type: static}}
  - {id: 16, x: 420.0, y: 40.0, motion: {type: static}}
  - {id: 17, x: 460.0, y: 40.0, motion: {type: static}}
  - {id: 18, x: 500.0, y: 40.0, motion: {type: static}}
  - {id: 19, x: 300.0, y: 80.0, motion: {type: static}}
  - {id: 20, x: 340.0, y: 80.0, motion: {type: static}}
  - {id: 21, x: 380.0, y: 80.0, motion: {type: static}}
  - {id: 22, x: 420.0, y: 80.0, motion: {type: static}}
  - {id: 23, x: 460.0, y: 80.0, motion: {type: static}}
  - {id: 24, x: 500.0, y: 80.0, motion: {type: static}}
  - {id: 25, x: 300.0, y: 120.0, motion: {type: static}}
  - {id: 26, x: 340.0, y: 120.0, motion: {type: static}}
  - {id: 27, x: 380.0, y: 120.0, motion: {type: static}}
  - {id: 28, x: 420.0, y: 120.0, motion: {type: static}}
  - {id: 29, x: 460.0, y: 120.0, motion: {type: static}}
  - {id: 30, x: 500.0, y: 120.0, motion: {type: static}}

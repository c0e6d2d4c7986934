# Issue 14: a communication range that splits the swarm in two. Two pairs of UAVs 680 m
# apart, each pair 80 m wide, with two targets near each pair; links reach 200 m, so each
# pair hears only itself (MODEL.md §10) and assigns the targets on its own table. All four
# start inside D (800 m x 200 m around the centroid (0, 0)).
name: range_split
description: >-
  Four UAVs in two pairs 680 m apart, two static targets near each pair, and links of 200 m
  range with 10 % loss and a 1-tick delay: the pairs never hear each other, each assigns on
  its own table, and still every target is served once and no two UAVs share one.

params:
  m: 1.0                # [kg]
  J: 1.0                # [kg m^2]
  phi_deg: 85.0         # [deg]
  k1: 1.0               # [1/s]
  k2: 1.0               # [1/s]
  repulsion: gaussian3d
  kappa: 2.0            # [1/s^2]
  rs: 3.0               # [m]
  psi: [1.0, 1.0, 1.0]  # [m]
  psi_mode: antisymmetric
  S: 3.0                # [m]
  dt: 0.01              # [s]
  t_end: 40.0           # [s]
  altitude: 20.0        # [m]
  D: {l: 800.0, w: 200.0}   # [m] every footprint inside from the start
  collision_radius: 2.0 # [m]
  rz_min: 1.0           # [m]
  converge_tol: 1.0     # [m]
  assignment: greedy
  row_age_limit: 0.1    # [s] 10 ticks

links:
  loss: 0.1             # each sample on each directed link
  delay_ticks: 1
  range_m: 200.0        # [m] inside a pair 80 m, between the pairs >= 600 m
  seed: 14

uavs:
  - {id: 1, x: -340, y: 40, z: 20, theta_deg: 0, v: 10}
  - {id: 2, x: -340, y: -40, z: 20, theta_deg: 0, v: 10}
  - {id: 3, x: 340, y: 40, z: 20, theta_deg: 180, v: 10}
  - {id: 4, x: 340, y: -40, z: 20, theta_deg: 180, v: 10}

targets:
  - {id: 1, x: -300, y: 20}
  - {id: 2, x: -300, y: -20}
  - {id: 3, x: 300, y: 20}
  - {id: 4, x: 300, y: -20}

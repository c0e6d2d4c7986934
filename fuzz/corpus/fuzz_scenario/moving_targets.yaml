# Beyond the paper (its "future research"): moving targets. One target drives along +x at
# 1.5 m/s, the other circles at 0.05 rad/s (a lap every ~126 s). The centroid C, and with
# it the search area D, moves; the greedy assignment is recomputed every tick.
name: moving_targets
description: >-
  Four UAVs, starting outside the search area at the corners of a 300 m square, track two
  moving targets: one at constant velocity (1.5 m/s along +x), one on a 30 m circle at
  0.05 rad/s. Shows tracking of moving references (R' and R'' non-zero), a moving
  search area D and the dynamic reassignment as the targets move.

params:
  # Vehicle (MODEL.md §1): unit mass and yaw inertia.
  m: 1.0                # [kg]
  J: 1.0                # [kg m^2]
  # Sensor depression angle: footprint L = cot(phi) * rz ahead (1.75 m at 20 m).
  phi_deg: 85.0         # [deg], 0 < phi < 90
  # Output-error gains (MODEL.md §3), as in the paper: k1 = k2 = 1, K = -k2 I.
  k1: 1.0               # [1/s]
  k2: 1.0               # [1/s]
  # Repulsion (MODEL.md §4).
  repulsion: gaussian3d
  kappa: 2.0            # [1/s^2] gain
  rs: 3.0               # [m] Gaussian length scale
  psi: [1.0, 1.0, 1.0]  # [m] offset Psi
  psi_mode: paper
  S: 3.0                # [m] neighbour range of the altitude profile
  # Time stepping (MODEL.md §6): RK4 with zero-order hold.
  dt: 0.01              # [s]
  t_end: 120.0          # [s]
  altitude: 20.0        # [m] commanded altitude
  # Search area D (MODEL.md §5), centred on the target centroid.
  D: {l: 160.0, w: 160.0}  # [m] length (x) x width (y)
  collision_radius: 2.0 # [m] closer than this counts as a collision
  rz_min: 1.0           # [m] altitude floor (a vehicle at or below it faults)
  converge_tol: 1.0     # [m] footprint-to-reference distance that counts as converged
  assignment: greedy    # MODEL.md §5 global greedy

# UAVs: at the corners of a 300 m square (all outside D, which is 160 m x 160 m around
# the initial centroid (-5, 0)), heading toward the centre; 20 m, 10 m/s.
uavs:
  - {id: 1, x: -150.0, y: -150.0, z: 20.0, theta_deg: 45.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: 150.0, y: -150.0, z: 20.0, theta_deg: 135.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: 150.0, y: 150.0, z: 20.0, theta_deg: -135.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 4, x: -150.0, y: 150.0, z: 20.0, theta_deg: -45.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

# Targets: (x, y) is the start point (constant_velocity) or the centre (circle). At t = 0
# target 1 is at (-60, 20) and target 2 at (20 + 30, -20) = (50, -20) (phase 0).
targets:
  - {id: 1, x: -60.0, y: 20.0, z: 0.0, motion: {type: constant_velocity, vx: 1.5, vy: 0.0}}
  - {id: 2, x: 20.0, y: -20.0, z: 0.0, motion: {type: circle, radius: 30.0, omega: 0.05, phase_deg: 0.0}}

# Beyond the paper (its future work: obstacles): a swarm crosses a field of static obstacles
# (five cylinders and a sphere) under vehicle limits. Obstacle repulsion in the paper's form
# (MODEL.md §12.2) steers the UAVs around; the braking barrier (§12.3) guarantees that no
# body enters an obstacle's 3 m clearance. One UAV ends in a local minimum (stuck).
name: obstacles_static
description: >-
  Six UAVs start in a column 150 m west of four targets and cross a field of five cylinders
  and one sphere. Every body stays outside every obstacle's 3 m clearance (the barrier's
  guarantee for static obstacles); five UAVs get through, UAV 2 meets cylinder 1 almost
  head-on, stops at its clearance and is reported `stuck` (a local minimum, MODEL.md §12.4).

params:
  # Vehicle, sensor, gains, repulsion and time stepping as in the paper scenarios.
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
  t_end: 120.0        # [s]
  altitude: 20.0        # [m]
  D: {l: 120.0, w: 120.0}  # [m]
  collision_radius: 2.0 # [m]
  rz_min: 1.0           # [m]
  converge_tol: 1.0     # [m]
  assignment: greedy
  # Vehicle limits (MODEL.md §11): a small multirotor-like envelope.
  limits:
    v_min: 0.0          # [m/s] no reverse flight
    v_max: 25.0         # [m/s]
    omega_max: 1.0      # [rad/s]
    vz_max: 5.0         # [m/s]
    u1_max: 8.0         # [N] (m = 1 kg: 8 m/s^2 along the heading)
    u2_max: 2.0         # [N m]
    u3_max: 5.0         # [m/s^2]
  # Obstacle repulsion and the stuck rule (MODEL.md §12).
  obstacle: {kappa: 8.0, rs: 10.0, clearance: 3.0}
  stuck: {time: 10.0, progress: 1.0}

uavs:
  - {id: 1, x: -150.0, y: -50.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: -150.0, y: -30.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: -150.0, y: -10.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 4, x: -150.0, y: 10.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 5, x: -150.0, y: 30.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 6, x: -150.0, y: 50.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

targets:
  - {id: 1, x: 150.0, y: -45.0, z: 0.0, motion: {type: static}}
  - {id: 2, x: 150.0, y: -15.0, z: 0.0, motion: {type: static}}
  - {id: 3, x: 150.0, y: 15.0, z: 0.0, motion: {type: static}}
  - {id: 4, x: 150.0, y: 45.0, z: 0.0, motion: {type: static}}

# Cylinders stand on the ground (z from 0 to height); the sphere floats at 20 m.
obstacles:
  - {id: 1, shape: cylinder, x: -60.0, y: -20.0, radius: 8.0, height: 40.0}
  - {id: 2, shape: cylinder, x: -60.0, y: 25.0, radius: 6.0, height: 40.0}
  - {id: 3, shape: cylinder, x: 0.0, y: 0.0, radius: 10.0, height: 60.0}
  - {id: 4, shape: cylinder, x: 60.0, y: -35.0, radius: 8.0, height: 40.0}
  - {id: 5, shape: cylinder, x: 60.0, y: 30.0, radius: 8.0, height: 40.0}
  - {id: 6, shape: sphere, x: 0.0, y: 45.0, z: 20.0, radius: 6.0, clearance: 2.0}

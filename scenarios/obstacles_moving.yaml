# Beyond the paper: a moving obstacle through a swarm that holds its targets. The cylinder
# drives east at 3 m/s through the four target footprints; the UAVs give way (obstacle
# repulsion, MODEL.md §12.2) and return. The barrier's guarantee is for static obstacles
# only (§12.3); summary.json reports the smallest clearance margin, and here none is breached.
name: obstacles_moving
description: >-
  Four UAVs hold four targets 40 m apart; a cylinder (radius 5 m, clearance 3 m) drives
  east at 3 m/s straight through the group. The UAVs dodge it and return to their targets.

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
  t_end: 100.0        # [s]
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
  obstacle: {kappa: 4.0, rs: 8.0, clearance: 3.0}
  stuck: {time: 20.0, progress: 1.0}

uavs:
  - {id: 1, x: -40.0, y: -60.0, z: 20.0, theta_deg: 90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: 40.0, y: -60.0, z: 20.0, theta_deg: 90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: -40.0, y: 60.0, z: 20.0, theta_deg: -90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 4, x: 40.0, y: 60.0, z: 20.0, theta_deg: -90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

targets:
  - {id: 1, x: -20.0, y: -20.0, z: 0.0, motion: {type: static}}
  - {id: 2, x: 20.0, y: -20.0, z: 0.0, motion: {type: static}}
  - {id: 3, x: -20.0, y: 20.0, z: 0.0, motion: {type: static}}
  - {id: 4, x: 20.0, y: 20.0, z: 0.0, motion: {type: static}}

# At t = 0 the cylinder is 150 m west; it crosses x = 0 at t = 50 s.
obstacles:
  - {id: 1, shape: cylinder, x: -150.0, y: -18.0, radius: 5.0, height: 50.0, motion: {type: constant_velocity, vx: 3.0, vy: 0.0}}

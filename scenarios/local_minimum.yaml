# Beyond the paper: the local minimum every potential field has, shown honestly. A UAV flies
# head-on at a cylinder with its target straight behind it: on that line attraction and
# obstacle repulsion point along the same axis, so nothing turns the UAV aside; the barrier
# (MODEL.md §12.3) stops it short of the clearance and it stays there. The stuck rule
# (§12.4) reports it: summary.json events[] holds a `stuck` event for UAV 1.
name: local_minimum
description: >-
  One UAV, one target 200 m ahead, a cylinder of radius 10 m exactly in between: the UAV
  stops in front of the obstacle, makes no progress, and is reported `stuck` (a local
  minimum of the potential field; nothing in the law escapes it).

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
  t_end: 60.0        # [s]
  altitude: 20.0        # [m]
  D: {l: 40.0, w: 40.0}  # [m]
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
  obstacle: {kappa: 2.0, rs: 5.0, clearance: 3.0}
  stuck: {time: 10.0, progress: 1.0}

uavs:
  - {id: 1, x: -100.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

targets:
  - {id: 1, x: 100.0, y: 0.0, z: 0.0, motion: {type: static}}

obstacles:
  - {id: 1, shape: cylinder, x: 0.0, y: 0.0, radius: 10.0, height: 60.0}

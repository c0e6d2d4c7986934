# Beyond the paper: vehicle limits per UAV (MODEL.md §11). Four UAVs ~600 m from four
# targets share the swarm-wide envelope of far_targets, but two of them carry limits of their
# own: UAV 3 a lower top speed, UAV 4 a lower top speed, turn rate and thrust. Each key a UAV
# gives overrides params.limits for that UAV; the rest come from params.limits.
name: mixed_limits
description: >-
  Four UAVs about 600 m from four targets inside the swarm-wide limits of far_targets;
  UAVs 3 and 4 are slower vehicles (v_max 12 m/s; UAV 4 also omega_max 0.5 rad/s and
  u1_max 4 N): they cruise at the governor's 9.6 m/s while UAVs 1 and 2 cruise at 20 m/s,
  and all four converge inside their own limits.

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
  t_end: 100.0          # [s]
  altitude: 20.0        # [m]
  D: {l: 200.0, w: 200.0}  # [m]
  collision_radius: 2.0 # [m]
  rz_min: 1.0           # [m]
  converge_tol: 1.0     # [m]
  assignment: greedy
  # Swarm-wide vehicle limits (MODEL.md §11): every UAV's unless it gives its own.
  limits:
    v_min: 0.0          # [m/s] no reverse flight
    v_max: 25.0         # [m/s]
    omega_max: 1.0      # [rad/s]
    vz_max: 5.0         # [m/s]
    u1_max: 8.0         # [N] (m = 1 kg: 8 m/s^2 along the heading)
    u2_max: 2.0         # [N m]
    u3_max: 5.0         # [m/s^2]

# UAVs: about 600 m west and south of the targets; 3 and 4 with limits of their own.
uavs:
  - {id: 1, x: -100.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: -100.0, y: 60.0, z: 20.0, theta_deg: 90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: -100.0, y: 120.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0,
     limits: {v_max: 12.0}}
  - {id: 4, x: -100.0, y: 180.0, z: 20.0, theta_deg: -90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0,
     limits: {v_max: 12.0, omega_max: 0.5, u1_max: 4.0}}

targets:
  - {id: 1, x: 480.0, y: 60.0, z: 0.0, motion: {type: static}}
  - {id: 2, x: 520.0, y: 60.0, z: 0.0, motion: {type: static}}
  - {id: 3, x: 480.0, y: 100.0, z: 0.0, motion: {type: static}}
  - {id: 4, x: 520.0, y: 100.0, z: 0.0, motion: {type: static}}

# Beyond the paper (its future work: saturated vehicles): targets 1-3 km away under vehicle
# limits. Without limits the linear law commands ~1000 m/s^2 here and runs away (README
# "Runaway dynamics"); with them the error governor (MODEL.md §11.2) caps the footprint's
# speed at 0.8 v_max = 20 m/s and every state and input stays inside its bound.
name: far_targets
description: >-
  Six UAVs 1.1 to 2.6 km from six targets, headed every which way (some straight away
  from them), fly inside a speed band [0, 25] m/s, |omega| <= 1 rad/s, |vz| <= 5 m/s and
  bounded u1, u2, u3: they turn, cruise at the governor's 20 m/s and converge, no fault.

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
  t_end: 200.0        # [s]
  altitude: 20.0        # [m]
  D: {l: 300.0, w: 300.0}  # [m]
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

# UAVs: 1.1-2.6 km from the targets' centroid (1500, 1000), headings random-ish.
uavs:
  - {id: 1, x: 0.0, y: 0.0, z: 20.0, theta_deg: 180.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: -1000.0, y: 200.0, z: 20.0, theta_deg: 90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: 600.0, y: 400.0, z: 20.0, theta_deg: -135.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 4, x: 1500.0, y: -1000.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 5, x: 2800.0, y: 2500.0, z: 20.0, theta_deg: 45.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 6, x: -500.0, y: 2000.0, z: 20.0, theta_deg: -90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

targets:
  - {id: 1, x: 1440.0, y: 940.0, z: 0.0, motion: {type: static}}
  - {id: 2, x: 1560.0, y: 940.0, z: 0.0, motion: {type: static}}
  - {id: 3, x: 1440.0, y: 1060.0, z: 0.0, motion: {type: static}}
  - {id: 4, x: 1560.0, y: 1060.0, z: 0.0, motion: {type: static}}
  - {id: 5, x: 1500.0, y: 880.0, z: 0.0, motion: {type: static}}
  - {id: 6, x: 1500.0, y: 1120.0, z: 0.0, motion: {type: static}}

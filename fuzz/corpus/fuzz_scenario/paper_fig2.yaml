# Paper Fig. 2 (Schumacher et al., ACC 2006, section III-C): three UAVs, one static
# target at the origin, NO repulsion. The paper reports that two of the UAVs collide.
# The paper gives no values for m, J, phi, kappa, rs, Psi, S, l, w or the headings; the
# values below are this project's choice (see MODEL.md §7).
name: paper_fig2
description: >-
  Paper Fig. 2: three UAVs fly from (-100, -100), (100, 100) and (0, 100) to one static
  target at the origin with no repulsion. Shows the baseline tracking controller alone:
  nothing keeps the UAVs apart as they converge on the same reference (the paper reports
  two of them colliding).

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
  repulsion: none
  kappa: 2.0            # [1/s^2] gain
  rs: 3.0               # [m] Gaussian length scale
  psi: [1.0, 1.0, 1.0]  # [m] offset Psi
  psi_mode: paper
  S: 3.0                # [m] neighbour range of the altitude profile
  # Time stepping (MODEL.md §6): RK4 with zero-order hold.
  dt: 0.01              # [s]
  t_end: 30.0           # [s]
  altitude: 20.0        # [m] commanded altitude
  # Search area D (MODEL.md §5), centred on the target centroid.
  D: {l: 40.0, w: 40.0} # [m] length (x) x width (y)
  collision_radius: 2.0 # [m] closer than this counts as a collision
  rz_min: 1.0           # [m] altitude floor (a vehicle at or below it faults)
  converge_tol: 1.0     # [m] footprint-to-reference distance that counts as converged
  assignment: greedy    # MODEL.md §5 global greedy

# UAVs: all at 20 m, commanded to 20 m, flying at 10 m/s, no yaw or climb rate.
uavs:
  - {id: 1, x: -100.0, y: -100.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: 100.0, y: 100.0, z: 20.0, theta_deg: -120.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: 0.0, y: 100.0, z: 20.0, theta_deg: -60.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

# One static target at the origin (its z is ground level).
targets:
  - {id: 1, x: 0.0, y: 0.0, z: 0.0, motion: {type: static}}

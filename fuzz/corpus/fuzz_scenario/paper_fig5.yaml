# Paper Fig. 5 (sections III-D, III-E): two static targets at (+-40, 0, 0) and three UAVs.
# The search area D (120 m x 60 m, centred on the centroid (0, 0)) holds both targets; the
# UAVs inside D are assigned by global greedy, the rest fly to the centroid. The paper
# reports two UAVs taking the targets and the third going to the centroid.
name: paper_fig5
description: >-
  Paper Fig. 5: three UAVs and two static targets at (40, 0) and (-40, 0) with 3-D
  Gaussian repulsion. Shows the search area D and the greedy task assignment: the paper
  reports two UAVs taking the targets and the third, left without one, going to the
  centroid (0, 0).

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
  t_end: 80.0           # [s]
  altitude: 20.0        # [m] commanded altitude
  # Search area D (MODEL.md §5), centred on the target centroid.
  D: {l: 120.0, w: 60.0}  # [m] length (x) x width (y)
  collision_radius: 2.0 # [m] closer than this counts as a collision
  rz_min: 1.0           # [m] altitude floor (a vehicle at or below it faults)
  converge_tol: 1.0     # [m] footprint-to-reference distance that counts as converged
  assignment: greedy    # MODEL.md §5 global greedy

# UAVs: all at 20 m, commanded to 20 m, flying at 10 m/s, no yaw or climb rate.
uavs:
  - {id: 1, x: -100.0, y: -100.0, z: 20.0, theta_deg: 30.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: 100.0, y: 100.0, z: 20.0, theta_deg: -150.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: -10.0, y: 160.0, z: 20.0, theta_deg: -80.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

# Two static targets on the x axis; their centroid (0, 0) is the centre of D.
targets:
  - {id: 1, x: 40.0, y: 0.0, z: 0.0, motion: {type: static}}
  - {id: 2, x: -40.0, y: 0.0, z: 0.0, motion: {type: static}}

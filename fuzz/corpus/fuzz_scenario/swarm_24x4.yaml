# A swarm-sized run: 24 UAVs on a ring of radius 160 m around the origin (15 deg apart,
# about 41.9 m between neighbours), all outside D (200 m x 200 m, centred on the
# centroid (0, 0); its corners are 141.4 m from the centre), each heading at the centre.
# Four static targets at (+-50, +-50). Antisymmetric Psi breaks the symmetry between the
# many UAVs that end up sharing the centroid or crowding a target.
name: swarm_24x4
description: >-
  24 UAVs starting on a 160 m ring outside the search area and heading inward, four
  static targets at (+-50, +-50). Shows assignment and repulsion at swarm size: at most
  four UAVs can hold the four targets, the other twenty are sent to the centroid and are
  to be kept apart by Gaussian repulsion with antisymmetric Psi (symmetry breaking by
  id); the neighbour culling of MODEL.md §4 matters here.

params:
  # Vehicle (MODEL.md §1): unit mass and yaw inertia.
  m: 1.0                # [kg]
  J: 1.0                # [kg m^2]
  # Sensor depression angle: footprint L = cot(phi) * rz ahead (1.75 m at 20 m).
  phi_deg: 85.0         # [deg], 0 < phi < 90
  # Output-error gains (MODEL.md §3), as in the paper: k1 = k2 = 1, K = -k2 I.
  k1: 1.0               # [1/s]
  k2: 1.0               # [1/s]
  # Repulsion (MODEL.md §4). The paper-figure values (kappa 2, rs 3) let the twenty UAVs
  # sharing the centroid collide (measured: min distance 0.31 m, 20 pairs); kappa 5 and
  # rs 6 keep every pair apart (min 3.8 m) while the crowd settles within ~20 m of C.
  repulsion: gaussian3d
  kappa: 5.0            # [1/s^2] gain
  rs: 6.0               # [m] Gaussian length scale (cut-off 9 rs = 54 m)
  psi: [1.0, 1.0, 1.0]  # [m] offset Psi
  psi_mode: antisymmetric
  S: 3.0                # [m] neighbour range of the altitude profile
  # Time stepping (MODEL.md §6): RK4 with zero-order hold.
  dt: 0.01              # [s]
  t_end: 60.0           # [s]
  altitude: 20.0        # [m] commanded altitude
  # Search area D (MODEL.md §5), centred on the target centroid.
  D: {l: 200.0, w: 200.0}  # [m] length (x) x width (y)
  collision_radius: 2.0 # [m] closer than this counts as a collision
  rz_min: 1.0           # [m] altitude floor (a vehicle at or below it faults)
  converge_tol: 1.0     # [m] footprint-to-reference distance that counts as converged
  assignment: greedy    # MODEL.md §5 global greedy

# UAVs: UAV k at angle 15 (k - 1) deg on the 160 m ring, heading toward the origin.
uavs:
  - {id: 1, x: 160.0, y: 0.0, z: 20.0, theta_deg: 180.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 2, x: 154.55, y: 41.41, z: 20.0, theta_deg: -165.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 3, x: 138.56, y: 80.0, z: 20.0, theta_deg: -150.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 4, x: 113.14, y: 113.14, z: 20.0, theta_deg: -135.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 5, x: 80.0, y: 138.56, z: 20.0, theta_deg: -120.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 6, x: 41.41, y: 154.55, z: 20.0, theta_deg: -105.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 7, x: 0.0, y: 160.0, z: 20.0, theta_deg: -90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 8, x: -41.41, y: 154.55, z: 20.0, theta_deg: -75.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 9, x: -80.0, y: 138.56, z: 20.0, theta_deg: -60.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 10, x: -113.14, y: 113.14, z: 20.0, theta_deg: -45.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 11, x: -138.56, y: 80.0, z: 20.0, theta_deg: -30.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 12, x: -154.55, y: 41.41, z: 20.0, theta_deg: -15.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 13, x: -160.0, y: 0.0, z: 20.0, theta_deg: 0.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 14, x: -154.55, y: -41.41, z: 20.0, theta_deg: 15.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 15, x: -138.56, y: -80.0, z: 20.0, theta_deg: 30.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 16, x: -113.14, y: -113.14, z: 20.0, theta_deg: 45.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 17, x: -80.0, y: -138.56, z: 20.0, theta_deg: 60.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 18, x: -41.41, y: -154.55, z: 20.0, theta_deg: 75.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 19, x: 0.0, y: -160.0, z: 20.0, theta_deg: 90.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 20, x: 41.41, y: -154.55, z: 20.0, theta_deg: 105.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 21, x: 80.0, y: -138.56, z: 20.0, theta_deg: 120.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 22, x: 113.14, y: -113.14, z: 20.0, theta_deg: 135.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 23, x: 138.56, y: -80.0, z: 20.0, theta_deg: 150.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}
  - {id: 24, x: 154.55, y: -41.41, z: 20.0, theta_deg: 165.0, v: 10.0, omega: 0.0, vz: 0.0, altitude_cmd: 20.0}

# Four static targets at the corners of a 100 m square; centroid (0, 0).
targets:
  - {id: 1, x: 50.0, y: 50.0, z: 0.0, motion: {type: static}}
  - {id: 2, x: -50.0, y: 50.0, z: 0.0, motion: {type: static}}
  - {id: 3, x: -50.0, y: -50.0, z: 0.0, motion: {type: static}}
  - {id: 4, x: 50.0, y: -50.0, z: 0.0, motion: {type: static}}

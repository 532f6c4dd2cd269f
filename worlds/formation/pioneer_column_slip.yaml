# Four Pioneer-3DX-class robots in a column on Bullet with 9 N m motors: far more torque than the
# wheels can put on the ground (about 3.4 N m each at rest), so the inner law must live with slip.
# `relay` learns each wheel's traction limit (docs/ALGORITHM.md section 8, step 4) and learns the
# virtual leader hop by hop along the path graph (section 9).
name: pioneer-column-slip
robot: ../../models/pioneer/pioneer.urdf
tau_max: 9.0           # N m per wheel
duration: 12.0         # s
dt: 0.001              # s
log_every: 10          # trace.csv every 10 ms (the metrics see every tick)
reference:
  - {t: 0.0, v: 0.4, omega: 0.0}
  - {t: 5.0, v: 0.4, omega: 0.3}
controller: {law: relay}
graph: {topology: path, pinned: [0]}
formation:
  shape: {kind: column, spacing: 0.8}
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0}
  - {x: -0.9, y: 0.3, yaw: 0.0}
  - {x: -1.6, y: -0.3, yaw: 0.2}
  - {x: -2.5, y: 0.2, yaw: -0.2}
engine: bullet

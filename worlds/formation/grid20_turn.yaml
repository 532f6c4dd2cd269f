# Twenty burgers start in a loose grid and close into a tight 5 x 4 grid that turns left as one
# rigid body: the outer column runs faster than the inner one (each slot's own speed).
name: grid20-turn
robot: ../../models/burger/burger.urdf
tau_max: 0.02          # N m per wheel
duration: 20.0         # s
dt: 0.001              # s
reference:
  - {t: 0.0, v: 0.2, omega: 0.0}
  - {t: 6.0, v: 0.2, omega: 0.15}
controller: {law: timeopt-local}
graph: {topology: ring, pinned: [0]}
formation:
  shape: {kind: grid, spacing: 0.3, columns: 5}
robots: {count: 20, columns: 5, spacing: 0.45, yaw: 0.0}

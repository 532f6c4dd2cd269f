# Twenty burgers start in a loose grid and close into a tight 5 x 4 grid that turns left as one
# rigid body: the outer column runs faster than the inner one (each slot's own speed).
name: grid20-turn
robot: ../../models/burger/burger.urdf
tau_max: 0.02          # N m per wheel
duration: 20.0         # s
dt: 0.001              # s
log_every: 10          # trace.csv every 10 ms (the metrics see every tick)
reference:
  - {t: 0.0, v: 0.2, omega: 0.0}
  - {t: 6.0, v: 0.2, omega: 0.15}
controller: {law: timeopt-local}
graph: {topology: ring, pinned: [0]}
# the robots' grid runs along +x by rows down -y; heading +y (yaw pi/2) it is the formation's own
# order (rows behind, robot 0 leftmost), so each robot closes straight in on its slot
formation:
  shape: {kind: grid, spacing: 0.3, columns: 5}
  origin: {x: 0.9, y: 0.3, yaw: 1.5707963267948966}
robots: {count: 20, columns: 5, spacing: 0.45, yaw: 1.5707963267948966}

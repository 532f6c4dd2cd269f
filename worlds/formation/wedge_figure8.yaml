# Six burgers take a wedge behind the first and hold it along a figure eight: a left circle of
# radius 1 m, then a right one (the virtual leader's reference schedule). The wedge is 1.5 m wide,
# narrower than the turn: with the turn's centre inside the shape, the slots beyond it would run
# backwards and their robots would have to turn about. The velocity law is the
# inner loop on each robot's own wheel-speed reference (docs/ALGORITHM.md section 9).
name: wedge-figure8
robot: ../../models/burger/burger.urdf
tau_max: 0.02          # N m per wheel, below where a burger's wheels slip on Bullet
duration: 50.3         # s: one full eight (2 x 2 pi / 0.25 s)
dt: 0.001              # s
log_every: 10          # trace.csv every 10 ms (the metrics see every tick)
reference:
  - {t: 0.0, v: 0.25, omega: 0.25}
  - {t: 25.133, v: 0.25, omega: -0.25}
controller: {law: timeopt-local}
graph: {topology: complete, pinned: [0]}
formation:
  shape: {kind: wedge, spacing: 0.35}
# each robot starts behind and outside its slot, on its own side of the wedge (odd robots left, even
# right), so no path crosses another: on Bullet robots collide
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0}
  - {x: -0.6, y: 0.45, yaw: 0.3}
  - {x: -0.5, y: -0.55, yaw: -0.3}
  - {x: -1.0, y: 0.9, yaw: 0.0}
  - {x: -1.1, y: -0.8, yaw: 0.5}
  - {x: -1.4, y: 1.3, yaw: -0.5}

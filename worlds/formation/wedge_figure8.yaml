# Six burgers take a wedge behind the first and hold it along a figure eight: a left circle of
# radius 0.4 m, then a right one (the virtual leader's reference schedule). The velocity law is the
# inner loop on each robot's own wheel-speed reference (docs/ALGORITHM.md section 9).
name: wedge-figure8
robot: ../../models/burger/burger.urdf
tau_max: 0.02          # N m per wheel, below where a burger's wheels slip on Bullet
duration: 30.0         # s: one full eight (2 x 2 pi / 0.5 s) and a little more
dt: 0.001              # s
reference:
  - {t: 0.0, v: 0.2, omega: 0.5}
  - {t: 12.566, v: 0.2, omega: -0.5}
  - {t: 25.133, v: 0.2, omega: 0.0}
controller: {law: timeopt-local}
graph: {topology: complete, pinned: [0]}
formation:
  shape: {kind: wedge, spacing: 0.35}
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0}
  - {x: -0.5, y: 0.5, yaw: 0.3}
  - {x: -0.5, y: -0.5, yaw: -0.3}
  - {x: -1.0, y: 1.0, yaw: 0.0}
  - {x: -1.0, y: 0.0, yaw: 0.5}
  - {x: -1.0, y: -1.0, yaw: -0.5}

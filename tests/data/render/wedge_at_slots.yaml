# Four burgers that start on their wedge slots (`start: slots`) and drive a left arc for half a
# second: the render tests' formation run, whose rings lie under the robots at t = 0.
name: render-wedge-at-slots
robot: ../../../models/burger/burger.urdf
tau_max: 0.05          # N m per wheel
duration: 0.5          # s
dt: 0.001              # s
reference: {v: 0.2, omega: 0.5}
controller: {law: timeopt-local}
graph: {topology: complete, pinned: [0]}
formation:
  shape: {kind: wedge, spacing: 0.5}
  start: slots
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0}
  - {x: 0.0, y: 0.0, yaw: 0.0}
  - {x: 0.0, y: 0.0, yaw: 0.0}
  - {x: 0.0, y: 0.0, yaw: 0.0}
